// The NVIDIA H100's images (tests/data/nvidia/, rendered by the same binary with the
// ray-tracing-pipeline backend) against lavapipe's, rendered here with the same options.
//
// Stated tolerance: shadow masks agree on >= 99.8% of pixels (the differences are
// rasterisation of edge pixels); final colours differ by at most 1.5/255 on average per
// channel with < 1% of channel values off by more than 16/255 (transcendental functions and
// interpolation precision differ between the two drivers).
#include <cmath>
#include <iostream>

#include "gpu_test_support.h"
#include "scene/image_io.h"

namespace voltex {
namespace {

struct Parity {
    const char* dir;
    const char* scene;
};

// The H100's dumps (scripts/nvidia-run-6 and -7) and lavapipe's frame here are rendered
// with the same fixed settings: no ground, no FXAA, a 25 000 lux sun and an exposure whose
// scale is 1 (EV100 = log2(10^4 / 1.2)). Fixed, because the automatic exposure follows the
// frame's own luminance, so a driver difference would move every pixel of both images.
DemoOptions parityOptions(const Parity& p, uint32_t w, uint32_t h) {
    DemoOptions o = test::options(p.scene, ShadowMode::Pipeline, w, h);
    o.ground = DemoOptions::Ground::Off;
    o.fxaa = false;
    o.exposureEv100 = float(std::log2(10000.0 / 1.2));
    o.sunIntensity = 25000.0f;
    return o;
}

class NvidiaParity : public ::testing::TestWithParam<Parity> {};

TEST_P(NvidiaParity, LavapipeMatchesTheH100WithinTolerance) {
    std::filesystem::path dir = std::filesystem::path(VOLTEX_TEST_DATA_DIR) / "nvidia" / GetParam().dir;
    Image8 nvFinal = readPng(dir / "final.png");
    Image8 nvShadow = readPng(dir / "shadow.png");
    auto ctx = test::makeContext();
    DemoFrame f = renderDemoFrame(*ctx, parityOptions(GetParam(), nvFinal.width, nvFinal.height));
    Image8 final = f.pipeline->readFinal();
    Image8 shadow = f.pipeline->readShadowFactor();
    writePng(test::outputDir("nvidia_parity") / (std::string(GetParam().dir) + "_lavapipe.png"), final);
    ASSERT_EQ(final.pixels.size(), nvFinal.pixels.size());
    ASSERT_EQ(shadow.pixels.size(), nvShadow.pixels.size());

    size_t same = 0;
    for (size_t i = 0; i < shadow.pixels.size(); ++i) same += (shadow.pixels[i] >= 128) == (nvShadow.pixels[i] >= 128);
    EXPECT_GE(double(same) / shadow.pixels.size(), 0.998);

    double sum = 0;
    size_t off = 0;
    for (size_t i = 0; i < final.pixels.size(); ++i) {
        int d = std::abs(int(final.pixels[i]) - int(nvFinal.pixels[i]));
        sum += d;
        off += d > 16;
    }
    std::cout << "[parity] " << GetParam().dir << ": masks agree on "
              << 100.0 * double(same) / shadow.pixels.size() << "% of pixels; final colour mean |diff| "
              << sum / final.pixels.size() << "/255, " << 100.0 * double(off) / final.pixels.size()
              << "% of channel values off by > 16\n";
    EXPECT_LT(sum / final.pixels.size(), 1.5);
    EXPECT_LT(double(off) / final.pixels.size(), 0.01);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

INSTANTIATE_TEST_SUITE_P(
    H100, NvidiaParity,
    ::testing::Values(Parity{"default_small", "builtin:default"},
                      Parity{"engine_small", "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"},
                      // The transparent pass's raygen/closest-hit variant (scripts/nvidia-run-7):
                      // blended surfaces composited over the lit image with their RT shadows.
                      Parity{"alpha_blend", VOLTEX_TEST_DATA_DIR "/gltf/materials/alpha_blend.gltf"},
                      Parity{"fence_blend", "builtin:fence_blend"}),
    [](const auto& info) { return std::string(info.param.dir); });

}  // namespace
}  // namespace voltex
