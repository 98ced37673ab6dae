// Golden images of the built-in scenes, compared with a tolerance (lavapipe and GPUs differ in
// the last bits of rasterisation and transcendental functions).
//
// To accept intended changes: scripts/approve-goldens (re-renders and overwrites
// tests/golden/*.png; review the diff before committing).
#include <cstdlib>

#include "gpu_test_support.h"
#include "scene/image_io.h"

namespace voltex {
namespace {

struct Golden {
    const char* file;
    const char* scene;
    ShadowMode mode;
    bool iblAndSsgi = false;
};

void PrintTo(const Golden& g, std::ostream* os) { *os << g.file; }

class GoldenImage : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenImage, MatchesWithinTolerance) {
    const Golden& g = GetParam();
    auto ctx = test::makeContext();
    DemoOptions o = test::options(g.scene, g.mode, 320, 180);
    o.ibl = o.ssgi = g.iblAndSsgi;
    DemoFrame f = renderDemoFrame(*ctx, o);
    Image8 image = f.pipeline->readFinal();
    std::filesystem::path golden = std::filesystem::path(VOLTEX_GOLDEN_DIR) / g.file;
    writePng(test::outputDir("golden") / g.file, image);
    if (std::getenv("VOLTEX_APPROVE_GOLDENS")) {
        writePng(golden, image);
        GTEST_SKIP() << "approved " << golden;  // only under scripts/approve-goldens
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden << " is missing: run scripts/approve-goldens";
    Image8 expected = readPng(golden);
    ASSERT_EQ(expected.width, image.width);
    ASSERT_EQ(expected.height, image.height);
    ASSERT_EQ(expected.channels, image.channels);
    size_t off = 0;
    double sum = 0;
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        int d = std::abs(int(image.pixels[i]) - int(expected.pixels[i]));
        sum += d;
        off += d > 12;
    }
    double mean = sum / double(image.pixels.size());
    EXPECT_LT(mean, 1.5) << "mean absolute difference per channel (0-255)";
    EXPECT_LT(double(off) / double(image.pixels.size()), 0.005)
        << off << " channel values differ by more than 12; see " << test::outputDir("golden") / g.file;
    EXPECT_VALIDATION_CLEAN(*ctx);
}

INSTANTIATE_TEST_SUITE_P(BuiltinScenes, GoldenImage,
                         ::testing::Values(Golden{"default_rayquery.png", "builtin:default", ShadowMode::RayQuery},
                                           Golden{"default_pcf.png", "builtin:default", ShadowMode::Pcf},
                                           Golden{"terrain_pipeline.png", "builtin:terrain", ShadowMode::Pipeline},
                                           Golden{"default_ibl_ssgi.png", "builtin:default", ShadowMode::RayQuery, true}),
                         [](const auto& info) {
                             std::string n = info.param.file;
                             return n.substr(0, n.find('.'));
                         });

// One golden per material feature: the generated files of tests/data/gltf/materials (their
// README says what each must look like), ray-query backend, hard sun, IBL and SSGI off.
#define MATERIAL(name, file) Golden{"material_" name ".png", VOLTEX_TEST_DATA_DIR "/gltf/materials/" file, ShadowMode::RayQuery}
INSTANTIATE_TEST_SUITE_P(MaterialFiles, GoldenImage,
                         ::testing::Values(MATERIAL("normal_map_tangents", "normal_map_tangents.gltf"),
                                           MATERIAL("normal_map_rotated", "normal_map_rotated.gltf"),
                                           MATERIAL("normal_map_morphed", "normal_map_morphed.gltf"),
                                           MATERIAL("normal_map_generated", "normal_map_generated.gltf"),
                                           MATERIAL("normal_map_mirrored", "normal_map_mirrored.gltf"),
                                           MATERIAL("occlusion", "occlusion.gltf"),
                                           MATERIAL("emissive", "emissive.gltf"),
                                           MATERIAL("metallic_roughness", "metallic_roughness.gltf"),
                                           MATERIAL("texture_transform", "texture_transform.gltf"),
                                           MATERIAL("texcoord1_only", "texcoord1_only.gltf"),
                                           MATERIAL("vertex_colors", "vertex_colors.gltf"),
                                           MATERIAL("samplers", "samplers.gltf"),
                                           MATERIAL("double_sided", "double_sided.gltf"),
                                           MATERIAL("alpha_mask", "alpha_mask.gltf"),
                                           MATERIAL("alpha_blend", "alpha_blend.gltf"),
                                           // Without rays: blended as stochastic coverage in the G-buffer.
                                           Golden{"material_alpha_blend_pcf.png",
                                                  VOLTEX_TEST_DATA_DIR "/gltf/materials/alpha_blend.gltf", ShadowMode::Pcf},
                                           MATERIAL("obj_features", "features.obj")),
                         [](const auto& info) {
                             std::string n = info.param.file;
                             return n.substr(0, n.find('.'));
                         });
#undef MATERIAL

}  // namespace
}  // namespace voltex
