// RT shadow masks against the independent Embree reference, per the dump contract.
//
// For every test scene: render with the ray-query and the ray-tracing-pipeline variants and
// with PCF, write the dump, rebuild the scene from info.json and trace it on the CPU. RT must
// agree on >= 99.9% of the pixels away from shadow edges and silhouettes; the two RT
// variants must produce bit-identical masks; PCF is measured the same way (reported, and
// recorded in build/test-output/agreement.tsv for docs/rt_shadows.md).
#include <fstream>
#include <iomanip>

#include "gpu_test_support.h"

namespace voltex {
namespace {

struct RefScene {
    const char* name;
    const char* scene;
    float scale;
    glm::vec3 translate;
    uint32_t width = 640, height = 360;
};

const RefScene kScenes[] = {
    {"default", "builtin:default", 1.0f, {0, 0, 0}},
    {"instances", "builtin:instances", 1.0f, {0, 0, 0}},
    {"diorama_0_01", "builtin:default", 0.01f, {0, 0, 0}},
    {"city_x100_20km", "builtin:default", 100.0f, {20000.0f, 0.0f, 0.0f}},
    {"terrain_sun8deg", "builtin:terrain", 1.0f, {0, 0, 0}},
    // Full resolution so the 2 cm slat shadows are wider than the edge band.
    {"thin", "builtin:thin", 1.0f, {0, 0, 0}, 1280, 720},
    {"engine_glb", "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
     1.0f, {0, 0, 0}},
    // Alpha-tested shadows (issue 11): a MASK fence card and leaf cards (TEXCOORD_1, COLOR_0
    // alpha) over a floor, the sun 30 and 8 degrees up, and the fence as BLEND (coverage
    // thresholded at 0.5, nearest filtering). Full resolution: the knot holes' shadows are a
    // few centimetres across.
    {"fence_sun30", "builtin:fence", 1.0f, {0, 0, 0}, 1280, 720},
    {"fence_sun8", "builtin:fence8", 1.0f, {0, 0, 0}, 1280, 720},
    {"fence_blend", "builtin:fence_blend", 1.0f, {0, 0, 0}, 1280, 720},
};

// Appends one row: scene, backend, agreement away from edges (the criterion), agreement on
// every covered pixel (edges included, where PCF's softness and resolution show), counts.
// Readable names in test logs instead of gtest's byte dump.
void PrintTo(const RefScene& s, std::ostream* os) { *os << s.name; }

void record(const std::string& scene, const char* backend, const test::ReferenceResult& r) {
    const reference::Agreement& a = r.agreement;
    std::filesystem::path file = std::filesystem::path(VOLTEX_TEST_OUTPUT_DIR) / "agreement.tsv";
    std::ofstream out(file, std::ios::app);
    out << scene << '\t' << backend << '\t' << std::fixed << std::setprecision(3)
        << 100.0 * a.fraction() << '\t' << 100.0 * r.allPixels.fraction() << '\t' << a.compared << '\t'
        << a.lightLeaks << '\t' << a.acne << '\n';
    std::cout << "[agreement] " << scene << " " << backend << ": " << std::setprecision(3)
              << 100.0 * a.fraction() << "% of " << a.compared << " px (leaks " << a.lightLeaks
              << ", acne " << a.acne << ", lit " << a.refLit << ", occluded " << a.refOccluded
              << "); all covered pixels: " << 100.0 * r.allPixels.fraction() << "%\n";
}

class RtReference : public ::testing::TestWithParam<RefScene> {};

TEST_P(RtReference, BothRtVariantsMatchEmbreeAndEachOther) {
    const RefScene& s = GetParam();
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);

    Image8 masks[2];
    const ShadowMode modes[2] = {ShadowMode::RayQuery, ShadowMode::Pipeline};
    const char* names[2] = {"rayquery", "pipeline"};
    for (int v = 0; v < 2; ++v) {
        DemoOptions o = test::options(s.scene, modes[v], s.width, s.height);
        o.scale = s.scale;
        o.translate = s.translate;
        DemoFrame f = renderDemoFrame(*ctx, o);
        ASSERT_EQ(std::string(backendName(f.choice.backend)), names[v]);
        test::ReferenceResult r =
            test::checkAgainstReference(f, *ctx, o, std::string(s.name) + "_" + names[v]);
        record(s.name, names[v], r);
        ASSERT_EQ(r.info.backend.value_or(""), names[v]);
        // The scene must actually test something: both lit and shadowed pixels.
        EXPECT_GT(r.agreement.compared, size_t(o.width) * o.height / 10);
        EXPECT_GT(r.agreement.refLit, 1000u);
        EXPECT_GT(r.agreement.refOccluded, 1000u);
        EXPECT_GE(r.agreement.fraction(), 0.999)
            << names[v] << " disagrees with Embree; see " << test::outputDir(std::string(s.name) + "_" + names[v])
            << "/diff.png (red = light leak, blue = acne)";
        masks[v] = f.pipeline->readShadowFactor();
    }
    ASSERT_EQ(masks[0].pixels.size(), masks[1].pixels.size());
    size_t differing = 0;
    for (size_t i = 0; i < masks[0].pixels.size(); ++i) differing += masks[0].pixels[i] != masks[1].pixels[i];
    EXPECT_EQ(differing, 0u) << "ray-query and pipeline masks differ";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST_P(RtReference, PcfIsMeasuredAgainstTheSameReference) {
    const RefScene& s = GetParam();
    auto ctx = test::makeContext();
    DemoOptions o = test::options(s.scene, ShadowMode::Pcf, s.width, s.height);
    o.scale = s.scale;
    o.translate = s.translate;
    DemoFrame f = renderDemoFrame(*ctx, o);
    test::ReferenceResult r = test::checkAgainstReference(f, *ctx, o, std::string(s.name) + "_pcf");
    record(s.name, "pcf", r);
    // PCF is approximate by design; it must still be a shadow map of this scene, not noise.
    EXPECT_GT(r.agreement.fraction(), 0.5);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

INSTANTIATE_TEST_SUITE_P(Scenes, RtReference, ::testing::ValuesIn(kScenes),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace voltex
