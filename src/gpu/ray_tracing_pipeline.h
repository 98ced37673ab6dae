// A ray-tracing pipeline of one raygen and one miss shader for visibility rays, with its
// shader binding table.
//
// Groups: 0 raygen, 1 miss, 2 a triangle hit group: empty (hits need a record to index, but
// with opaque geometry and SkipClosestHitShader no hit shader ever runs), or with a
// closest-hit shader where the ray wants its hit distance (soft shadows), and/or an any-hit
// shader (the shadow passes' alpha test, rt_alpha.rahit: one hit group for all geometry;
// opaque geometry never invokes it). Each region starts
// at the device's shaderGroupBaseAlignment and each record at shaderGroupHandleAlignment.
// Used by the RT shadow pass and the benchmark's bare kernel, so both trace alike.
#pragma once

#include <string_view>

#include "gpu/resources.h"

namespace voltex {

class VisibilityRayPipeline {
public:
    VisibilityRayPipeline() = default;
    VisibilityRayPipeline(const GpuContext& ctx, VkPipelineLayout layout, std::string_view raygen,
                          std::string_view miss, const char* name, std::string_view closestHit = {},
                          std::string_view anyHit = {});

    VkPipeline pipeline() const { return pipeline_; }
    explicit operator bool() const { return bool(pipeline_); }
    // Binds nothing: the caller binds the pipeline and its descriptor sets first.
    void traceRays(VkCommandBuffer cmd, uint32_t width, uint32_t height) const;

private:
    UniquePipeline pipeline_;
    Buffer sbt_;  // host-written once: visible to every later submission without a barrier
    PFN_vkCmdTraceRaysKHR traceRays_ = nullptr;
    VkStridedDeviceAddressRegionKHR raygen_{}, miss_{}, hit_{}, callable_{};
};

}  // namespace voltex
