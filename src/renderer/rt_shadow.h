// RT shadow pass (pass 3, the spec's rt_shadow.rs): one shadow ray per G-buffer pixel toward
// the sun, written as an R8 mask (1 = lit, 0 = occluded) that the lighting pass samples.
//
// Inputs : G-buffer position and geometric normal (group 0), TLAS (group 1 binding 0),
//          RtShadowUniform (group 1 binding 2, one slice per frame in flight), GpuScene's
//          scene set (set 2: materials, instances, geometry, textures), read only where a ray
//          meets an alpha-tested material (alpha_test.glsl).
// Outputs: RtShadowResources::shadow_texture, R8_UNORM, written whole every frame.
// Two variants trace the same rays with the same shared GLSL (rt_shadow_common.glsl):
//   RayQuery  compute shader, 8x8 workgroups (VK_KHR_ray_query)
//   Pipeline  raygen + miss + a hit group with the alpha test's any-hit shader, and a shader
//             binding table (VK_KHR_ray_tracing_pipeline only, e.g. NVIDIA H100/H200 which
//             expose no ray queries)
#pragma once

#include "gpu/pipelines.h"
#include "gpu/ray_tracing_pipeline.h"
#include "gpu/resources.h"
#include "renderer/gbuffer_pass.h"
#include "renderer/rt_accel.h"

namespace voltex {

// The spec's RtShadowResources: the mask texture, its view, the uniform buffer and the size.
// resize() recreates the mask (the old one is retired: a frame in flight may still read it).
struct RtShadowResources {
    RtShadowResources(const GpuContext& ctx, uint32_t width, uint32_t height);
    void resize(const GpuContext& ctx, uint32_t width, uint32_t height);
    VkImageView shadow_view() const { return shadow_texture.view(); }

    Image shadow_texture;            // R8_UNORM, STORAGE | SAMPLED
    PerFrameUniform uniform_buffer;  // RtShadowUniform, a host-visible slice per frame in flight
    uint32_t width = 0;
    uint32_t height = 0;
};

enum class RtShadowVariant { RayQuery, Pipeline };

// Set 0 of both RT shadow passes (hard and soft): the G-buffer's position and geometric normal.
UniqueDescriptorSetLayout createRtGBufferLayout(const GpuContext& ctx, VkShaderStageFlags stage, const char* name);
void writeRtGBufferSet(VkDevice device, VkDescriptorSet set, const GBuffer& gbuffer);

class RtShadowPass {
public:
    // `sceneSetLayout`: GpuScene::sceneSetLayout() of the scenes it will trace (set 2).
    RtShadowPass(const GpuContext& ctx, RtShadowVariant variant, VkDescriptorSetLayout sceneSetLayout);

    // Writes fresh descriptor sets for the G-buffer, TLAS and resources (the previous ones are
    // retired with their pool); call again after a resize.
    void setInputs(const GBuffer& gbuffer, const RtAccel& accel, const RtShadowResources& resources);
    // Writes this frame's uniform slice for this light and records the trace.
    void record(CommandRecorder& rec, RtShadowResources& resources, const glm::vec3& lightDirection) const;

private:
    const GpuContext& ctx_;
    RtShadowVariant variant_;
    VkShaderStageFlags stage_;
    VkPipelineBindPoint bindPoint_;
    UniqueDescriptorSetLayout gbufferLayout_, dataLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;           // RayQuery: the compute pipeline
    VisibilityRayPipeline rtPipeline_;  // Pipeline: raygen + miss and the binding table
    DescriptorPool pool_;
    VkDescriptorSet sets_[2] = {};
    const GBuffer* gbuffer_ = nullptr;
    const RtAccel* accel_ = nullptr;
};

}  // namespace voltex
