// Alpha-tested shadows (issue 11 deliverable 2): the fence's holes reach the mask in every
// backend, and opaque-only scenes keep their masks bit for bit. (The fence scenes against the
// Embree reference are in test_rt_reference.cpp; soft shadows in test_soft_shadows.cpp.)
#include <algorithm>

#include "gpu_test_support.h"
#include "scene/image_io.h"

namespace voltex {
namespace {

size_t litPixels(const Image8& mask) {
    return size_t(std::count_if(mask.pixels.begin(), mask.pixels.end(), [](uint8_t v) { return v >= 128; }));
}

Image8 renderMask(const GpuContext& ctx, const std::string& scene, ShadowMode mode, uint32_t w = 480,
                  uint32_t h = 270) {
    DemoFrame f = renderDemoFrame(ctx, test::options(scene, mode, w, h));
    return f.pipeline->readShadowFactor();
}

// The same fence as alpha-tested MASK and forced opaque: light comes through the gaps, holes
// and the cut-away parts of the leaves in every backend, PCF included (its shadow map
// discards where the alpha test fails).
TEST(AlphaShadows, HolesLetLightThroughInEveryBackend) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    for (ShadowMode mode : {ShadowMode::RayQuery, ShadowMode::Pipeline, ShadowMode::Pcf}) {
        const Image8 alpha = renderMask(*ctx, "builtin:fence", mode);
        const Image8 opaque = renderMask(*ctx, "builtin:fence_opaque", mode);
        const size_t a = litPixels(alpha), o = litPixels(opaque), total = alpha.pixels.size();
        SCOPED_TRACE(int(mode));
        // The gaps are 18 of every 43 texels between the rails: well over 2% of the image.
        EXPECT_GT(a, o + total / 50) << "lit pixels: alpha-tested " << a << ", opaque " << o << " of " << total;
        // And nothing the opaque fence lets through is dark with holes in it.
        size_t darker = 0;
        for (size_t i = 0; i < total; ++i) darker += alpha.pixels[i] < 128 && opaque.pixels[i] >= 128;
        EXPECT_LT(darker, total / 1000) << "pixels lit behind the opaque fence but shadowed by the alpha-tested one";
    }
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// Blend casts its coverage thresholded at 0.5: gaps of alpha 0.3 and holes of 0.45 pass
// light, slats of 0.7 stop it. Both RT variants agree bit for bit.
TEST(AlphaShadows, BlendIsThresholdedCoverage) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    const Image8 rq = renderMask(*ctx, "builtin:fence_blend", ShadowMode::RayQuery);
    const Image8 pl = renderMask(*ctx, "builtin:fence_blend", ShadowMode::Pipeline);
    const Image8 opaque = renderMask(*ctx, "builtin:fence_opaque", ShadowMode::RayQuery);
    EXPECT_EQ(rq.pixels, pl.pixels);
    EXPECT_GT(litPixels(rq), litPixels(opaque) + rq.pixels.size() / 50);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// A deforming (morphed) alpha-tested mesh is built ALLOW_UPDATE, refitted every frame from the
// deformed vertices, and still non-opaque: with its morph weight 0 its shadow is the rigid
// fence's, pixel for pixel, in both RT variants (the alpha test reads the deformed copy's
// texture coordinates through the scene set).
TEST(AlphaShadows, DeformingAlphaTestedMeshesKeepTheirHoles) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    const Scene rigid = test::hardSunScene("builtin:fence");
    Scene morphed = rigid;
    bool found = false;
    for (Mesh& m : morphed.meshes)
        if (m.name == "fence card") {
            m.deformation.targetPositions = {std::vector<glm::vec3>(m.vertices.size(), glm::vec3(0.0f, 0.0f, 1.0f))};
            m.deformation.targetNormals = {{}};  // one (empty: no normal deltas) per target
            m.deformation.defaultWeights = {0.0f};
            found = true;
        }
    ASSERT_TRUE(found);
    for (ShadowBackend backend : {ShadowBackend::RayQuery, ShadowBackend::Pipeline}) {
        RenderSettings rs;
        rs.width = 480;
        rs.height = 270;
        rs.backend = backend;
        rs.ibl.enabled = false;
        DeferredPipeline a(*ctx, rigid, rs);
        a.renderFrame();
        DeferredPipeline b(*ctx, morphed, rs);
        // Two poses (the default weights): the mesh is deformed in compute, its BLAS rebuilt,
        // then refitted, from the deformed vertex buffer.
        for (int k = 0; k < 2; ++k) {
            b.update({.pose = Pose{}});
            b.renderFrame();
        }
        ASSERT_NE(b.accelStats(), nullptr);
        EXPECT_EQ(b.accelStats()->deformingBlases, 1u);
        EXPECT_EQ(b.accelStats()->alphaTestedBlases, 2u);  // the card and the leaf
        EXPECT_EQ(b.accelStats()->blasRebuilds, 1u);
        EXPECT_EQ(b.accelStats()->blasRefits, 1u);
        const Image8 ma = a.readShadowFactor(), mb = b.readShadowFactor();
        ASSERT_EQ(ma.pixels.size(), mb.pixels.size());
        size_t differing = 0;
        for (size_t i = 0; i < ma.pixels.size(); ++i) differing += ma.pixels[i] != mb.pixels[i];
        EXPECT_EQ(differing, 0u) << "backend " << int(backend);
    }
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// Opaque-only scenes keep the fast opaque path, so their masks are those main rendered before
// alpha testing existed, bit for bit. The baselines in tests/data/opaque_masks were written by
// deferred_demo at dbca2c3 (main before this work), on lavapipe:
//   deferred_demo --scene builtin:NAME --shadows MODE --width 480 --height 270 --ibl off
//     --ssgi off --sun-angle 0 --dump-dir DIR   ->   DIR/shadow.png = NAME_MODE.png
// Another driver may rasterise or trace a pixel differently, so elsewhere this only reports.
TEST(AlphaShadows, OpaqueScenesMasksAreUnchanged) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    const bool lavapipe = ctx->deviceName().find("llvmpipe") != std::string::npos;
    const std::filesystem::path dir = std::filesystem::path(VOLTEX_TEST_DATA_DIR) / "opaque_masks";
    const struct {
        const char* scene;
        ShadowMode mode;
        const char* file;
    } cases[] = {
        {"builtin:default", ShadowMode::RayQuery, "default_rayquery.png"},
        {"builtin:default", ShadowMode::Pipeline, "default_pipeline.png"},
        {"builtin:default", ShadowMode::Pcf, "default_pcf.png"},
        {"builtin:thin", ShadowMode::RayQuery, "thin_rayquery.png"},
        {"builtin:thin", ShadowMode::Pipeline, "thin_pipeline.png"},
        {"builtin:instances", ShadowMode::RayQuery, "instances_rayquery.png"},
        {"builtin:instances", ShadowMode::Pipeline, "instances_pipeline.png"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.file);
        const Image8 mask = renderMask(*ctx, c.scene, c.mode);
        Image8 base = readPng(dir / c.file);
        ASSERT_EQ(base.width, mask.width);
        ASSERT_EQ(base.height, mask.height);
        size_t differing = 0;
        for (size_t i = 0; i < size_t(mask.width) * mask.height; ++i)
            differing += mask.pixels[i * mask.channels] != base.pixels[i * base.channels];
        if (lavapipe)
            EXPECT_EQ(differing, 0u) << c.scene << ": the opaque scene's mask changed";
        else
            std::cout << "[opaque masks] " << c.file << ": " << differing << " pixels differ on " << ctx->deviceName()
                      << " (the baseline is lavapipe's)\n";
    }
    EXPECT_VALIDATION_CLEAN(*ctx);
}

}  // namespace
}  // namespace voltex
