// The bare shadow-ray kernel: the RT shadow pass's rays traced with nothing around them.
//
// generateShadowRays() runs rt_bare_gen.comp once over the pipeline's G-buffer; it calls the
// pass's own rtShadowSetup() (rt_shadow_common.glsl), so origins (with the self-intersection
// offset) and directions are bit-identical to what the pass traces. The per-pixel result is
// read back and reordered on the CPU into the order in which the pass's 8x8 workgroups visit
// the pixels (tile by tile, rows within a tile), in two lists:
//   rays   the traced rays only: the bare kernel proper, every SIMD lane or warp slot busy;
//   dense  every pixel, non-traced ones flagged (origin.w = 0): the same kernel then runs with
//          the pass's own lane occupancy, so the pass's cost splits into
//          occupancy (dense - compact) and G-buffer reads + setup + mask store (pass - dense).
// The ray count is therefore counted on the CPU, once, from this readback; no timed kernel
// carries a counter.
//
// BareShadowKernel uploads one list once (device-local) and times one dispatch per call with
// GPU timestamps: rt_bare.comp (ray query) or rt_bare.rgen + rt_shadow.rmiss (pipeline).
#pragma once

#include <cstdint>
#include <vector>

#include "gpu/gpu_timer.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "renderer/deferred_pipeline.h"
#include "renderer/rt_shadow.h"
#include "shaders/shared/rt_bare.h"

namespace voltex::bench {

struct ShadowRays {
    uint32_t width = 0, height = 0;
    uint64_t coveredPixels = 0;         // pixels with geometry (the G-buffer coverage bit)
    std::vector<gpu::BareRay> rays;     // the traced rays only, 8x8-tile order
    std::vector<uint32_t> pixels;       // y * width + x of each ray
    std::vector<gpu::BareRay> dense;    // every pixel, 8x8-tile order, origin.w = 0 if no ray
};

// The rays of the pipeline's last frame (call after renderFrame()). RT backends only.
ShadowRays generateShadowRays(const GpuContext& ctx, const DeferredPipeline& pipeline);

class BareShadowKernel {
public:
    BareShadowKernel(const GpuContext& ctx, RtShadowVariant variant, const RtAccel& accel,
                     const std::vector<gpu::BareRay>& rays);
    // Traces every ray once; GPU milliseconds of the dispatch.
    double trace();
    // 1 = occluded, per list entry, from the last trace().
    std::vector<uint32_t> readHits() const;

private:

    const GpuContext& ctx_;
    RtShadowVariant variant_;
    const RtAccel& accel_;
    uint32_t count_ = 0;
    Buffer rays_, hits_;
    UniqueDescriptorSetLayout setLayout_;
    UniqueDescriptorSetLayout emptyLayout_;  // set 1: unused (the scene set is set 2, as in the RT passes)
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
    VisibilityRayPipeline rtPipeline_;  // ray-tracing-pipeline variant only
    GpuTimer timer_;
};

}  // namespace voltex::bench
