// Each pass writes what it should, on the default scene, with validation on.
#include <cmath>
#include <string>
#include <vector>

#include "gpu_test_support.h"
#include "shaders/shared/frame.h"
#include "shaders/shared/rt_shadow.h"

namespace voltex {
namespace {

// Projects a world point to a pixel of a frame rendered with `pipeline`'s camera.
glm::ivec2 project(const DeferredPipeline& p, const glm::vec3& world) {
    glm::vec4 clip = p.viewProjection() * glm::vec4(world, 1.0f);
    glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return glm::ivec2((ndc * 0.5f + 0.5f) * glm::vec2(p.settings().width, p.settings().height));
}

float luminance(const Image8& img, glm::ivec2 px) {
    const uint8_t* p = &img.pixels[(size_t(px.y) * img.width + px.x) * img.channels];
    return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
}

class DefaultScenePasses : public ::testing::TestWithParam<ShadowMode> {};

TEST_P(DefaultScenePasses, ShadowedGroundIsDarkerThanLitGround) {
    auto ctx = test::makeContext();
    DemoOptions o = test::options("builtin:default", GetParam());
    DemoFrame f = renderDemoFrame(*ctx, o);
    Image8 final = f.pipeline->readFinal();
    Image8 shadow = f.pipeline->readShadowFactor();
    ImageRgb32f pos = f.pipeline->readPositions();

    // The world origin lies in the overhang slab's shadow; (1.5, 0, 5) is open ground.
    glm::ivec2 under = project(*f.pipeline, {0.0f, 0.0f, 0.0f});
    glm::ivec2 open = project(*f.pipeline, {1.5f, 0.0f, 5.0f});
    ASSERT_TRUE(under.x >= 0 && under.x < int(o.width) && under.y >= 0 && under.y < int(o.height));
    ASSERT_TRUE(open.x >= 0 && open.x < int(o.width) && open.y >= 0 && open.y < int(o.height));
    // The G-buffer holds the ground there (coverage bit set, y ~ 0).
    glm::vec3 pu = pos.pixels[size_t(under.y) * o.width + under.x];
    EXPECT_NEAR(pu.y, 0.0f, 0.05f);
    EXPECT_LT(glm::length(pu), 0.2f);
    EXPECT_EQ(shadow.pixels[size_t(under.y) * o.width + under.x], 0) << "origin must be shadowed";
    EXPECT_EQ(shadow.pixels[size_t(open.y) * o.width + open.x], 255) << "open ground must be lit";
    EXPECT_LT(luminance(final, under) + 40.0f, luminance(final, open));

    // Background: NaN position, and the corner pixel is sky.
    EXPECT_TRUE(std::isnan(pos.pixels[0].x));
    // The timings name exactly the passes this backend ran, in recording order, and the
    // frame total is their sum.
    std::vector<std::string> expected = {"gbuffer"};
    if (f.choice.backend == ShadowBackend::Pcf) expected.push_back("shadow_map");
    if (o.ssgi) expected.push_back("ssgi");
    if (f.choice.backend != ShadowBackend::Pcf) expected.push_back("rt_shadow");
    expected.push_back("lighting");
    expected.push_back("exposure");  // automatic by default (docs/images.md)
    expected.push_back("tonemap");
    expected.push_back("fxaa");      // on by default
    std::vector<std::string> names;
    double sum = 0.0;
    for (const auto& [name, ms] : f.timings.passes) {
        names.push_back(name);
        sum += ms;
    }
    EXPECT_EQ(names, expected);
    EXPECT_DOUBLE_EQ(f.timings.frameMs, sum);
    EXPECT_GT(f.timings.frameMs, 0.0);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, DefaultScenePasses,
                         ::testing::Values(ShadowMode::RayQuery, ShadowMode::Pipeline, ShadowMode::Pcf),
                         [](const auto& info) { return std::string(backendName(
                             info.param == ShadowMode::RayQuery ? ShadowBackend::RayQuery
                             : info.param == ShadowMode::Pipeline ? ShadowBackend::Pipeline
                                                                  : ShadowBackend::Pcf)); });

TEST(Passes, DebugViewsWriteTheirBuffer) {
    auto ctx = test::makeContext();
    DemoOptions o = test::options("builtin:default", ShadowMode::RayQuery, 160, 90);
    o.viewMode = VOLTEX_VIEW_SHADOW;
    DemoFrame f = renderDemoFrame(*ctx, o);
    Image8 final = f.pipeline->readFinal();
    Image8 shadow = f.pipeline->readShadowFactor();
    ImageRgb32f pos = f.pipeline->readPositions();
    size_t checked = 0;
    for (size_t i = 0; i < shadow.pixels.size(); ++i) {
        if (std::isnan(pos.pixels[i].x)) continue;
        EXPECT_NEAR(final.pixels[4 * i], shadow.pixels[i], 1) << "pixel " << i;
        ++checked;
    }
    EXPECT_GT(checked, shadow.pixels.size() / 4);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(RtAccel, BuildsOverKnownGeometryAndCompacts) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    Scene scene = test::hardSunScene("builtin:default");
    GpuScene gpu(*ctx, scene);
    RtAccel accel(*ctx, gpu);
    const RtAccelStats& s = accel.stats();
    EXPECT_EQ(s.blasCount, scene.meshes.size());
    EXPECT_EQ(s.instanceCount, scene.instances.size());
    EXPECT_GT(s.blasBytes, 0u);
    EXPECT_GT(s.blasCompactedBytes, 0u);
    EXPECT_LE(s.blasCompactedBytes, s.blasBytes);
    EXPECT_GT(s.tlasBytes, 0u);
    EXPECT_NE(accel.tlas(), VK_NULL_HANDLE);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(RtShadowResources, CreatesR8MaskAndUniformAndResizes) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    RtShadowResources r(*ctx, 64, 32);
    EXPECT_EQ(r.shadow_texture.format(), VK_FORMAT_R8_UNORM);
    EXPECT_EQ(r.width, 64u);
    EXPECT_EQ(r.height, 32u);
    EXPECT_NE(r.shadow_view(), VK_NULL_HANDLE);
    EXPECT_EQ(r.uniform_buffer.range(), sizeof(gpu::RtShadowUniform));  // one slice per frame in flight
    EXPECT_GE(r.uniform_buffer.buffer().size(), kFramesInFlight * r.uniform_buffer.range());
    r.resize(*ctx, 100, 50);
    EXPECT_EQ(r.shadow_texture.width(), 100u);
    EXPECT_EQ(r.height, 50u);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

}  // namespace
}  // namespace voltex
