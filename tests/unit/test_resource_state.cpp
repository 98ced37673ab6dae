// The barrier rules of gpu/resource_state.h, without a GPU: what planBarrier() derives from a
// resource's state and a declared use. (The GPU tests then run every frame under
// synchronization validation, which checks the barriers these plans become.)
#include <gtest/gtest.h>

#include "gpu/resource_state.h"

namespace voltex {
namespace {

using namespace access;

ResourceState after(std::initializer_list<std::pair<Access, bool>> uses, bool image = true) {
    ResourceState s;
    for (const auto& [use, discard] : uses) s = planBarrier(s, use, image, discard).after;
    return s;
}

TEST(ResourceState, FirstUseOfAnImageTransitionsFromUndefined) {
    BarrierPlan p = planBarrier({}, storageWrite(kCompute), true, false);
    EXPECT_TRUE(p.needed);
    EXPECT_EQ(p.oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
    EXPECT_EQ(p.newLayout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(p.srcStages, VK_PIPELINE_STAGE_2_NONE);  // nothing to wait for
    EXPECT_EQ(p.after.writeStages, kCompute);
    EXPECT_EQ(p.after.writeAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

TEST(ResourceState, ReadAfterWriteMakesTheWriteVisible) {
    ResourceState written = after({{storageWrite(kCompute), true}});
    BarrierPlan p = planBarrier(written, sampledRead(kCompute), true, false);
    EXPECT_TRUE(p.needed);
    EXPECT_EQ(p.srcStages, kCompute);
    EXPECT_EQ(p.srcAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    EXPECT_EQ(p.dstAccess, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    EXPECT_EQ(p.oldLayout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(p.newLayout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

TEST(ResourceState, SecondReadInTheSameStageNeedsNoBarrier) {
    ResourceState read1 = after({{storageWrite(kCompute), true}, {sampledRead(kCompute), false}});
    EXPECT_FALSE(planBarrier(read1, sampledRead(kCompute), true, false).needed);
}

TEST(ResourceState, ReadInANewStageChainsFromTheTransition) {
    // Lighting (compute) and then an RT shader read the same G-buffer target.
    ResourceState read1 = after({{kColorAttachmentWrite, true}, {sampledRead(kCompute), false}});
    BarrierPlan p = planBarrier(read1, sampledRead(kRayTracing), true, false);
    EXPECT_TRUE(p.needed);
    EXPECT_EQ(p.oldLayout, p.newLayout);  // already SHADER_READ_ONLY: no second transition
    EXPECT_NE(p.srcStages & kCompute, 0u);
}

TEST(ResourceState, ReadsCoveredByAnyStageReadNeedNoBarrier) {
    ResourceState uploaded = after({{kTransferWrite, true}, {kAnyShaderSampledRead, false}});
    EXPECT_FALSE(planBarrier(uploaded, sampledRead(kFragment), true, false).needed);
    EXPECT_FALSE(planBarrier(uploaded, sampledRead(kCompute), true, false).needed);
}

TEST(ResourceState, WriteAfterReadWaitsForTheReaders) {
    // Next frame's G-buffer write after this frame's lighting read.
    ResourceState read = after({{kColorAttachmentWrite, true}, {sampledRead(kCompute), false}});
    BarrierPlan p = planBarrier(read, kColorAttachmentWrite, true, true);
    EXPECT_TRUE(p.needed);
    EXPECT_NE(p.srcStages & kCompute, 0u);
    EXPECT_EQ(p.oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);  // discard: contents not kept
    EXPECT_EQ(p.after.readStages, VK_PIPELINE_STAGE_2_NONE);
}

TEST(ResourceState, WriteAfterWriteInTheSameLayoutStillOrders) {
    ResourceState written = after({{storageWrite(kCompute), true}});
    BarrierPlan p = planBarrier(written, storageReadWrite(kCompute), true, false);
    EXPECT_TRUE(p.needed);
    EXPECT_EQ(p.oldLayout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(p.newLayout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(p.srcAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

TEST(ResourceState, HostWrittenBuffersNeedNoBarrierToBeRead) {
    // Uniform slices and TLAS instances: the submission makes host writes visible.
    EXPECT_FALSE(planBarrier({}, kAccelBuildInput, false, false).needed);
}

TEST(ResourceState, BufferWriteThenHostRead) {
    ResourceState copied = after({{{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT}, false}}, false);
    BarrierPlan p = planBarrier(copied, kHostRead, false, false);
    EXPECT_TRUE(p.needed);
    EXPECT_EQ(p.srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    EXPECT_EQ(p.dstStages, VK_PIPELINE_STAGE_2_HOST_BIT);
}

TEST(ResourceState, AccelerationStructureRebuildAfterTrace) {
    // Frame N traces the TLAS; frame N+1 rebuilds it: write-after-read on its storage.
    ResourceState built = after({{kAccelBuildWrite, false}, {accelRead(kRayTracing), false}}, false);
    BarrierPlan p = planBarrier(built, kAccelBuildWrite, false, false);
    EXPECT_TRUE(p.needed);
    EXPECT_NE(p.srcStages & kRayTracing, 0u);
    EXPECT_NE(p.srcStages & kAccelBuild, 0u);
}

}  // namespace
}  // namespace voltex
