// A scene beyond the device's limits is refused in one sentence before anything is built, and
// a skinned mesh past maxComputeWorkGroupCount[0] workgroups is deformed whole. The device's
// limits are lowered (GpuContextOptions::limitCaps) so that small scenes reach them: lavapipe's
// own take 128 MiB of vertices or 4.2M skinned vertices.
#include <cmath>
#include <functional>

#include "common/errors.h"
#include "gpu_test_support.h"
#include "renderer/gpu_scene.h"

namespace voltex {
namespace {

std::string userErrorOf(const std::function<void()>& body) {
    try {
        body();
    } catch (const UserError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(DeviceLimits, SceneBuffersAboveMaxStorageBufferRangeAreRefusedBeforeUpload) {
    GpuContextOptions::LimitCaps caps;
    caps.maxStorageBufferRange = 4096;  // 128 vertices
    auto ctx = test::makeContext(0, caps);
    ASSERT_EQ(ctx->properties().limits.maxStorageBufferRange, 4096u);
    const Scene scene = loadScene("builtin:default");
    const std::string e = userErrorOf([&] { GpuScene gpu(*ctx, scene); });
    EXPECT_NE(e.find("vertices take"), std::string::npos) << e;
    EXPECT_NE(e.find(ctx->deviceName() + "'s limit of 4096 bytes for one storage buffer (maxStorageBufferRange)"),
              std::string::npos)
        << e;
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(DeviceLimits, AccelerationStructuresAboveTheDevicesCountsAreRefused) {
    {
        GpuContextOptions::LimitCaps caps;
        caps.maxPrimitiveCount = 2;
        auto ctx = test::makeContext(0, caps);
        test::requireRayTracing(*ctx);
        const std::string e =
            userErrorOf([&] { renderDemoFrame(*ctx, test::options("builtin:default", ShadowMode::RayQuery, 64, 36)); });
        EXPECT_NE(e.find("triangles, above " + ctx->deviceName() +
                         "'s limit of 2 per acceleration structure (maxPrimitiveCount)"),
                  std::string::npos)
            << e;
        EXPECT_VALIDATION_CLEAN(*ctx);
    }
    GpuContextOptions::LimitCaps caps;
    caps.maxInstanceCount = 1;
    auto ctx = test::makeContext(0, caps);
    const std::string e =
        userErrorOf([&] { renderDemoFrame(*ctx, test::options("builtin:instances", ShadowMode::RayQuery, 64, 36)); });
    EXPECT_NE(e.find("instances are above " + ctx->deviceName() +
                     "'s limit of 1 per acceleration structure (maxInstanceCount)"),
              std::string::npos)
        << e;
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// The skinned column of animated_shadows.gltf has 104 vertices: two workgroups of 64. With one
// workgroup allowed along x the grid is 1 x 2, and the second row must deform vertices 64 to
// 103 (gl_GlobalInvocationID.x alone would redo 0 to 63 and leave the rest at rest).
TEST(DeviceLimits, SkinningPastTheWorkgroupCountLimitDeformsEveryVertex) {
    const std::string file = (std::filesystem::path(VOLTEX_TEST_DATA_DIR) / "gltf/animated_shadows.gltf").string();
    auto positions = [&](const GpuContextOptions::LimitCaps& caps, float time) {
        auto ctx = test::makeContext(0, caps);
        DemoOptions o = test::options(file, ShadowMode::Pcf, 160, 90);
        o.time = time;
        DemoFrame f = renderDemoFrame(*ctx, o);
        EXPECT_VALIDATION_CLEAN(*ctx);
        return f.pipeline->readPositions();
    };
    GpuContextOptions::LimitCaps oneColumn;
    oneColumn.maxComputeWorkGroupCountX = 1;
    const ImageRgb32f wide = positions({}, 1.0f), narrow = positions(oneColumn, 1.0f), rest = positions({}, 0.0f);
    ASSERT_EQ(wide.pixels.size(), narrow.pixels.size());
    size_t differ = 0, moved = 0;
    for (size_t i = 0; i < wide.pixels.size(); ++i) {
        const glm::vec3 a = wide.pixels[i], b = narrow.pixels[i], r = rest.pixels[i];
        if (std::isnan(a.x) != std::isnan(b.x) || (!std::isnan(a.x) && a != b)) ++differ;
        if (std::isnan(a.x) != std::isnan(r.x) || (!std::isnan(a.x) && glm::distance(a, r) > 1e-3f)) ++moved;
    }
    EXPECT_EQ(differ, 0u) << "the 2D grid deformed the mesh otherwise than the 1D one";
    EXPECT_GT(moved, 50u) << "the pose at t = 1 must differ from t = 0 for the comparison to mean anything";
}

// The edge fit (--edge-fit) needs more compute shared memory than Vulkan guarantees and
// subgroup sums and shuffles; a device without them is refused in one sentence, not run.
TEST(DeviceLimits, EdgeFitWithoutItsSharedMemoryOrSubgroupOperationsIsRefused) {
    auto refusal = [](const GpuContextOptions::LimitCaps& caps) {
        auto ctx = test::makeContext(0, caps);
        test::requireRayTracing(*ctx);
        DemoOptions o = test::options("builtin:default", ShadowMode::RayQuery, 64, 36);
        o.edgeFit = true;
        const std::string e = userErrorOf([&] { renderDemoFrame(*ctx, o); });
        EXPECT_VALIDATION_CLEAN(*ctx);
        return e;
    };
    GpuContextOptions::LimitCaps small;
    small.maxComputeSharedMemorySize = 16384;  // Vulkan's least
    const std::string memory = refusal(small);
    EXPECT_NE(memory.find("--edge-fit needs 25 KiB of compute shared memory; this device has 16 KiB."), std::string::npos)
        << memory;
    GpuContextOptions::LimitCaps noShuffle;
    noShuffle.computeSubgroupOperations = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_VOTE_BIT |
                                          VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;
    const std::string subgroups = refusal(noShuffle);
    EXPECT_NE(subgroups.find("--edge-fit needs subgroups of at least 8 invocations with vote, arithmetic and "
                             "shuffle operations"),
              std::string::npos)
        << subgroups;
    // And with the device's own, it renders.
    EXPECT_EQ(refusal({}), "(no error)");
}

}  // namespace
}  // namespace voltex
