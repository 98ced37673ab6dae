// Soft RT shadow pass (issue 10, docs/soft_shadows.md): for every shadowed light -- the sun
// with its angular diameter, sphere-sized point and spot lights -- `samples` rays per pixel
// toward points sampled on the light, written as (visibility, mean hit distance) into one
// layer per light of an RG16F array that the shadow denoiser reads.
//
// Inputs : G-buffer position and geometric normal (set 0, as the hard pass), TLAS, the
//          frame's ShadowLightsUniform (set 1, one slice per frame in flight).
// Outputs: raw visibility, RG16F, a layer per light, written whole every frame.
// Two variants trace the same rays with the same GLSL (soft_shadow_common.glsl):
//   RayQuery  compute shader, 8x8 workgroups
//   Pipeline  raygen + miss + a hit group of a closest-hit shader that reports the hit
//             distance and the alpha test's any-hit shader (non-opaque geometry only)
// Both read GpuScene's scene set (set 2) where a ray meets an alpha-tested material.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/ray_tracing_pipeline.h"
#include "gpu/resources.h"
#include "renderer/gbuffer_pass.h"
#include "renderer/rt_accel.h"
#include "renderer/rt_shadow.h"

namespace voltex {

class RtSoftShadowPass {
public:
    RtSoftShadowPass(const GpuContext& ctx, RtShadowVariant variant, VkDescriptorSetLayout sceneSetLayout);

    // (Re)creates the raw visibility for this size and light count (the old one retired) and
    // writes fresh descriptor sets.
    void setInputs(const GBuffer& gbuffer, const RtAccel& accel, const PerFrameUniform& lights, uint32_t layers);
    void record(CommandRecorder& rec) const;
    const Image& rawVisibility() const { return raw_; }
    uint32_t layers() const { return layers_; }

private:
    const GpuContext& ctx_;
    RtShadowVariant variant_;
    VkShaderStageFlags stage_;
    VkPipelineBindPoint bindPoint_;
    UniqueDescriptorSetLayout gbufferLayout_, dataLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;           // RayQuery
    VisibilityRayPipeline rtPipeline_;  // Pipeline
    DescriptorPool pool_;
    VkDescriptorSet sets_[2] = {};
    Image raw_;
    uint32_t layers_ = 0;
    const GBuffer* gbuffer_ = nullptr;
    const RtAccel* accel_ = nullptr;
    const PerFrameUniform* lights_ = nullptr;
};

}  // namespace voltex
