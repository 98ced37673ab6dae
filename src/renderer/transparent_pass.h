// TransparentPass: glTF BLEND surfaces, composited over the lit deferred image
// (docs/materials.md, "Blended materials").
//
// Inputs : FrameUniform and ShadowLightsUniform (per frame), the TLAS, the G-buffer's position
//          (where the opaque surface lies), the IBL, GpuScene's scene set (set 2).
// Outputs: the lighting pass's HDR image (RGBA16F), blended layers composited in place; per
//          frame, the pixels where blended surfaces lay beyond what a pixel composites
//          (VOLTEX_TRANSPARENT_MAX_LAYERS drawn, VOLTEX_TRANSPARENT_MAX_HITS looked at).
//
// Per pixel, a view ray that sees only the blended instances (TLAS mask) finds them nearest
// first, up to VOLTEX_TRANSPARENT_MAX_LAYERS before the opaque surface. Each layer is shaded
// as the deferred pass shades the G-buffer (lighting_common.glsl: one BRDF and ambient) and
// shadowed by rays toward every light, sampled as the soft shadow pass samples them
// (shadow_sampling.glsl) but averaged in the frame -- a layer has no history to denoise --
// where five probe rays find a penumbra (transparent_common.glsl, layerLightVisibility); the
// layers are composited front to back with the "over" operator.
// The order is therefore exact per pixel -- intersecting or self-overlapping blended meshes
// included -- where a rasterised forward pass sorts whole objects.
//
// Why rays and not rasterisation: every blended fragment needs its own shadow rays, and the
// GPUs this renderer serves without ray queries (NVIDIA H100/H200) cannot trace from a
// fragment shader; a ray-generation shader can. The H100 also rasterises slowly and
// computes fast. Two variants trace the same rays with the same GLSL
// (transparent_common.glsl):
//   RayQuery  compute shader, 8x8 workgroups
//   Pipeline  raygen + miss + a hit group of transparent.rchit (view rays' nearest hit) and
//             rt_alpha.rahit (shadow rays' alpha test)
// Without ray tracing (PCF) there is no such pass: the G-buffer draws blended materials as
// stochastic coverage instead (gbuffer.frag).
#pragma once

#include "gpu/pipelines.h"
#include "gpu/ray_tracing_pipeline.h"
#include "gpu/resources.h"
#include "renderer/gbuffer_pass.h"
#include "renderer/ibl.h"
#include "renderer/rt_accel.h"
#include "renderer/rt_shadow.h"

namespace voltex {

class TransparentPass {
public:
    struct Inputs {
        const PerFrameUniform* frameUniform;  // FrameUniform
        const PerFrameUniform* shadowLights;  // ShadowLightsUniform
        const RtAccel* accel;
        const GBuffer* gbuffer;
        const Image* hdr;  // read and written
        const Ibl* ibl;
    };

    // `sceneSetLayout`: GpuScene::sceneSetLayout() of the scene it will trace (set 2).
    TransparentPass(const GpuContext& ctx, RtShadowVariant variant, VkDescriptorSetLayout sceneSetLayout);
    // Writes fresh descriptor sets (the previous ones are retired with their pool).
    void setInputs(const Inputs& inputs);
    void record(CommandRecorder& rec) const;
    // Pixels of frame-in-flight slot `frame`'s last frame with a blended surface left out
    // (0 if the pass did not run); the slot's frame must have completed. Resets the count.
    uint32_t takeDroppedPixels(uint32_t frame);

private:
    const GpuContext& ctx_;
    RtShadowVariant variant_;
    VkPipelineBindPoint bindPoint_;
    UniqueDescriptorSetLayout dataLayout_, ambientLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;           // RayQuery
    VisibilityRayPipeline rtPipeline_;  // Pipeline
    PerFrameReadback stats_;            // gpu::TransparentStats
    DescriptorPool pool_;
    VkDescriptorSet sets_[2] = {};
    Inputs in_{};
};

// The warning for `pixels` pixels of a frame that left blended surfaces undrawn (empty for 0).
std::string droppedBlendedLayersWarning(uint32_t pixels);

}  // namespace voltex
