// The frame model (issue 9): continuous frames in flight, resize, per-frame scene updates,
// history, deferred destruction, and synchronization validation actually being on.
// Every test runs under the validation layer with synchronization validation; any message
// fails it (EXPECT_VALIDATION_CLEAN).
#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "common/errors.h"
#include "gpu/frame_ring.h"
#include "gpu_test_support.h"
#include "scene/image_io.h"

namespace voltex {
namespace {

size_t differingPixels(const Image8& a, const Image8& b) {
    EXPECT_EQ(a.pixels.size(), b.pixels.size());
    size_t n = 0;
    for (size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i) n += a.pixels[i] != b.pixels[i];
    return n;
}

RenderSettings settings(ShadowBackend backend, uint32_t w, uint32_t h) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.backend = backend;
    return rs;
}

class FrameModel : public ::testing::TestWithParam<ShadowBackend> {};

TEST_P(FrameModel, ContinuousFramesMatchASingleFrame) {
    auto ctx = test::makeContext();
    if (GetParam() != ShadowBackend::Pcf) test::requireRayTracing(*ctx);
    Scene scene = test::hardSunScene("builtin:default");
    DeferredPipeline single(*ctx, scene, settings(GetParam(), 120, 80));
    single.renderFrame();
    const Image8 expected = single.readFinal();

    DeferredPipeline continuous(*ctx, scene, settings(GetParam(), 120, 80));
    for (int i = 0; i < 5; ++i) continuous.submitFrame();  // no wait between frames
    continuous.finish();
    EXPECT_EQ(continuous.framesSubmitted(), 5u);
    EXPECT_EQ(continuous.takeCompletedTimings().size(), 5u);
    EXPECT_EQ(differingPixels(continuous.readFinal(), expected), 0u);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST_P(FrameModel, ResizeGivesTheImageOfAPipelineMadeAtThatSize) {
    auto ctx = test::makeContext();
    if (GetParam() != ShadowBackend::Pcf) test::requireRayTracing(*ctx);
    Scene scene = test::hardSunScene("builtin:default");
    RenderSettings rs = settings(GetParam(), 160, 90);
    rs.ssgi = true;  // its half-resolution images and descriptor sets are size-dependent too
    DeferredPipeline p(*ctx, scene, rs);
    p.submitFrame();
    p.resize(96, 64);  // while the first frame may still be in flight
    EXPECT_GT(ctx->retiredCount(), 0u) << "the old targets must wait for the frame in flight";
    p.submitFrame();
    p.submitFrame();
    p.finish();
    const Image8 resized = p.readFinal();
    ASSERT_EQ(resized.width, 96u);
    ASSERT_EQ(resized.height, 64u);
    EXPECT_EQ(p.readShadowFactor().width, 96u);
    EXPECT_EQ(p.readPositions().pixels.size(), 96u * 64u);
    EXPECT_EQ(ctx->retiredCount(), 0u) << "retired objects must be destroyed once their frames completed";

    rs.width = 96;
    rs.height = 64;
    DeferredPipeline fresh(*ctx, scene, rs);
    fresh.renderFrame();
    EXPECT_EQ(differingPixels(resized, fresh.readFinal()), 0u);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST_P(FrameModel, CameraAndLightChangesApplyToTheNextFrame) {
    auto ctx = test::makeContext();
    if (GetParam() != ShadowBackend::Pcf) test::requireRayTracing(*ctx);
    Scene scene = test::hardSunScene("builtin:default");
    DeferredPipeline p(*ctx, scene, settings(GetParam(), 120, 80));
    p.renderFrame();
    const Image8 before = p.readShadowFactor();

    Scene changed = scene;
    changed.light.direction = glm::normalize(glm::vec3(0.6f, -0.5f, 0.3f));
    changed.camera.eye += glm::vec3(2.0f, 1.0f, 0.0f);
    SceneUpdate update;
    update.camera = changed.camera;
    update.light = changed.light;
    p.update(update);
    p.submitFrame();
    p.finish();
    const Image8 after = p.readShadowFactor();
    EXPECT_GT(differingPixels(before, after), after.pixels.size() / 50) << "the update did not reach the frame";

    DeferredPipeline fresh(*ctx, changed, settings(GetParam(), 120, 80));
    fresh.renderFrame();
    EXPECT_EQ(differingPixels(after, fresh.readShadowFactor()), 0u);
    EXPECT_EQ(differingPixels(p.readFinal(), fresh.readFinal()), 0u);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST_P(FrameModel, HistoryHoldsThePreviousFrame) {
    auto ctx = test::makeContext();
    if (GetParam() != ShadowBackend::Pcf) test::requireRayTracing(*ctx);
    Scene scene = test::hardSunScene("builtin:default");
    RenderSettings rs = settings(GetParam(), 120, 80);
    rs.history = true;
    DeferredPipeline p(*ctx, scene, rs);
    p.renderFrame();
    const Image8 first = p.readShadowFactor();
    SceneUpdate update;
    update.light = scene.light;
    update.light->direction = glm::normalize(glm::vec3(-0.5f, -0.6f, 0.4f));
    p.update(update);
    p.renderFrame();
    EXPECT_EQ(differingPixels(p.readPreviousShadowFactor(), first), 0u);
    EXPECT_GT(differingPixels(p.readShadowFactor(), first), first.pixels.size() / 50);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, FrameModel,
                         ::testing::Values(ShadowBackend::RayQuery, ShadowBackend::Pipeline, ShadowBackend::Pcf),
                         [](const auto& info) { return std::string(backendName(info.param)); });

// An instance moved between frames moves its RT shadow: the TLAS is rebuilt in the frame,
// and the mask agrees with Embree tracing the moved scene.
class MovedInstance : public ::testing::TestWithParam<ShadowBackend> {};

TEST_P(MovedInstance, ItsRtShadowFollowsAndMatchesEmbree) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    DemoOptions o = test::options("builtin:default", GetParam() == ShadowBackend::RayQuery ? ShadowMode::RayQuery
                                                                                          : ShadowMode::Pipeline);
    DemoFrame f = renderDemoFrame(*ctx, o);
    const Image8 before = f.pipeline->readShadowFactor();

    // The tall box (instance 1) slides 3 m along x and turns 40 degrees; two frames render
    // while the change is in flight.
    const uint32_t box = 1;
    const glm::mat4 moved = glm::translate(glm::mat4(1.0f), glm::vec3(3.0f, 0.0f, 1.0f)) *
                            f.scene.instances[box].transform *
                            glm::rotate(glm::mat4(1.0f), glm::radians(40.0f), glm::vec3(0, 1, 0));
    SceneUpdate update;
    update.instanceTransforms.push_back({box, moved});
    f.pipeline->update(update);
    f.pipeline->submitFrame();
    f.pipeline->submitFrame();
    f.pipeline->finish();
    EXPECT_EQ(f.pipeline->accelStats()->tlasRebuilds, 1u);
    const Image8 after = f.pipeline->readShadowFactor();
    EXPECT_GT(differingPixels(before, after), size_t(1000)) << "the shadow did not move";

    const std::filesystem::path dir = test::outputDir(std::string("moved_instance_") + backendName(GetParam()));
    writeDump(dir, f, *ctx, o);
    Scene reference = f.scene;
    reference.instances[box].transform = moved;
    reference::EmbreeScene embree(reference);
    reference::DumpData dump = reference::readDump(dir);
    reference::ReferenceMask mask = reference::traceReference(embree, dump, f.pipeline->light().direction, embree.radius());
    reference::writeDiffImage(dir / "diff.png", dump.shadow, mask);
    const reference::Agreement a = reference::compareMasks(dump.shadow, mask);
    EXPECT_GT(a.refOccluded, 1000u);
    EXPECT_GE(a.fraction(), 0.999) << "see " << dir / "diff.png";
    // And the scene as it was before the move does NOT explain the new mask.
    reference::EmbreeScene stale(f.scene);
    const reference::Agreement old =
        reference::compareMasks(dump.shadow, reference::traceReference(stale, dump, f.pipeline->light().direction, stale.radius()));
    EXPECT_GT(old.lightLeaks + old.acne, 500u) << "the move must matter to the reference too";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

INSTANTIATE_TEST_SUITE_P(RtBackends, MovedInstance, ::testing::Values(ShadowBackend::RayQuery, ShadowBackend::Pipeline),
                         [](const auto& info) { return std::string(backendName(info.param)); });

// Every shadow mode, every view, IBL/SSGI on and off: zero messages from the validation
// layer with synchronization validation, over several frames in flight.
TEST(SyncValidation, EveryModeAndViewIsClean) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    Scene scene = test::hardSunScene("builtin:default");
    for (ShadowBackend b : {ShadowBackend::RayQuery, ShadowBackend::Pipeline, ShadowBackend::Pcf})
        for (bool extras : {true, false})
            for (uint32_t view : {0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u}) {
                if (!extras && view != 0) continue;
                RenderSettings rs = settings(b, 48, 32);
                rs.viewMode = view;
                rs.ibl.enabled = extras;
                rs.ssgi = extras;
                rs.history = extras;
                DeferredPipeline p(*ctx, scene, rs);
                for (int i = 0; i < 3; ++i) p.submitFrame();
                p.finish();
                (void)p.readFinal();
                EXPECT_VALIDATION_CLEAN(*ctx) << backendName(b) << " view " << view << (extras ? " ibl+ssgi" : "");
            }
}

// The layer must really be checking synchronization: an unsynchronized write-after-write
// is reported. (If this fails, every "clean" result above means nothing.)
TEST(SyncValidation, IsOnAndCatchesAMissingBarrier) {
    auto ctx = test::makeContext();
    Buffer src(*ctx, 256, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "hazard src");
    Buffer dst(*ctx, 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "hazard dst");
    ctx->submitAndWait([&](CommandRecorder& rec) {
        VkBufferCopy region{0, 0, 256};
        vkCmdCopyBuffer(rec, src, dst, 1, &region);
        vkCmdCopyBuffer(rec, src, dst, 1, &region);  // no barrier: a write-after-write hazard
    });
    EXPECT_GT(ctx->validationCounters().errors, 0u);
}

// Deferred destruction: an object retired while work is in flight lives until that work
// completes; with nothing in flight it goes at once.
// A refused update changes nothing. The sun turned on over a scene that already has the most
// point and spot lights a frame holds would make the light list one too long: update()
// refuses it before it changes anything (until 2026-12-22 it took the camera and the sun and
// the next frame threw from inside its recording, which left the frame ring open, so every
// frame after threw too). Then the pipeline renders on, and the lights the last frame drew
// are what readVisibility() may read: a light added since is refused, not read from a layer
// its images do not have.
TEST(FrameModelUpdates, ARefusedUpdateChangesNothing) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    Scene scene = loadScene("builtin:room");
    ASSERT_FALSE(scene.light.enabled());
    const std::vector<LocalLight> few(scene.localLights.begin(), scene.localLights.begin() + 2);
    std::vector<LocalLight> most = scene.localLights;
    while (most.size() < VOLTEX_MAX_SHADOW_LIGHTS) most.push_back(scene.localLights[most.size() % scene.localLights.size()]);
    scene.localLights = most;
    DeferredPipeline p(*ctx, scene, settings(ShadowBackend::RayQuery, 64, 48));
    p.renderFrame();

    DirectionalLight sun;
    sun.angularDiameter = glm::radians(1.0f);
    Camera moved = p.camera();
    moved.eye += glm::vec3(1.0f, 0.0f, 0.0f);
    EXPECT_THROW(p.update({.camera = moved, .light = sun}), UserError);
    EXPECT_FALSE(p.light().enabled());
    EXPECT_EQ(p.camera().eye, scene.camera.eye);
    EXPECT_THROW(p.update({.instanceTransforms = {{uint32_t(scene.instances.size()), glm::mat4(1.0f)}}}),
                 std::out_of_range);
    EXPECT_NO_THROW(p.renderFrame());
    EXPECT_EQ(p.lightCount(), VOLTEX_MAX_SHADOW_LIGHTS);

    p.update({.localLights = few});
    p.renderFrame();
    p.update({.localLights = most});
    EXPECT_THROW((void)p.readVisibility(2), std::out_of_range);  // the last frame drew 2 lights
    EXPECT_NO_THROW((void)p.readVisibility(1));
    p.renderFrame();
    EXPECT_NO_THROW((void)p.readVisibility(VOLTEX_MAX_SHADOW_LIGHTS - 1));
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// A frame whose recording throws is ended without being submitted (FrameRing::abandon()), and
// the ring begins the next one in the same slot.
TEST(FrameModelUpdates, AnAbandonedFrameLeavesTheRingUsable) {
    auto ctx = test::makeContext();
    FrameRing ring(*ctx, 4);
    (void)ring.begin();
    EXPECT_THROW((void)ring.begin(), std::logic_error);  // still open
    ring.abandon();
    EXPECT_EQ(ring.framesSubmitted(), 0u);
    (void)ring.begin();
    ring.submit();
    ring.abandon();  // nothing open: nothing to do
    (void)ring.begin();
    ring.submit();
    ring.waitIdle();
    EXPECT_EQ(ring.framesSubmitted(), 2u);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(DeferredDestruction, RetiredObjectsOutliveTheirSubmissions) {
    auto ctx = test::makeContext();
    ctx->retire(Buffer(*ctx, 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "idle"));
    EXPECT_EQ(ctx->retiredCount(), 0u);

    Scene scene = test::hardSunScene("builtin:default");
    DeferredPipeline p(*ctx, scene, settings(ShadowBackend::Pcf, 64, 48));
    p.submitFrame();
    ctx->retire(Buffer(*ctx, 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "busy"));
    EXPECT_EQ(ctx->retiredCount(), 1u);
    p.finish();
    ctx->waitIdle();
    EXPECT_EQ(ctx->retiredCount(), 0u);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// 200 continuous frames hold resident memory flat (frames 10 vs 200): nothing is allocated
// per frame. The figures go to docs/architecture.md.
TEST(FrameModelMemory, TwoHundredFramesHoldResidentMemoryFlat) {
#if defined(__SANITIZE_ADDRESS__)
    // ASan's quarantine keeps freed blocks resident (up to 256 MB) to catch use after free, so
    // resident memory grows under it whatever the frame loop does; the ordinary build checks.
    GTEST_SKIP() << "resident memory is not measurable under AddressSanitizer";
#endif
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    DemoOptions o = test::options("builtin:default", ShadowMode::RayQuery, 64, 48);
    o.ibl = true;
    o.ssgi = true;
    o.frames = 200;
    DemoFrame f = renderDemoFrame(*ctx, o);
    ASSERT_GT(f.residentMiBAtFrame10, 0.0);
    EXPECT_EQ(f.frames, 200u);
    EXPECT_GT(f.medianFrameMs, 0.0);
    EXPECT_LT(f.residentMiBAtEnd - f.residentMiBAtFrame10, 2.0)
        << "resident " << f.residentMiBAtFrame10 << " MiB at frame 10, " << f.residentMiBAtEnd << " MiB at frame 200";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

}  // namespace
}  // namespace voltex
