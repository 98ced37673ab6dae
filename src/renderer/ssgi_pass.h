// SsgiPass (pass 2): screen-space indirect diffuse and ambient occlusion from the G-buffer.
//
// Inputs : G-buffer position (w = coverage), geometric normal, shading normal, albedo,
//          material (metallic); the frame uniform (camera, sun, sceneScale.x = scene radius);
//          the light list (ShadowLightsUniform: the point and spot lights).
// Outputs: output(), RGBA16F at full resolution, sampled by the lighting pass at set 2
//          binding 6:
//            rgb  indirect diffuse irradiance / pi (cosine-weighted mean incoming radiance
//                 from on-screen surfaces; lighting multiplies it by the diffuse albedo)
//            a    ambient occlusion, 1 = open, 0 = fully occluded
// Internals (trace resolution = half by default): position RGBA32F, normal RGBA16F and
//          first-bounce radiance RGBA16F, two RGBA16F ping-pong buffers.
//
// Four compute dispatches (shaders/shared/ssgi.h): prepare -> trace (visibility bitmask,
// Therrien et al. 2023) -> denoise x, y (depth/normal aware) -> upsample (depth/normal
// aware). The world radius is a fraction of the scene radius and every threshold is
// relative, so a scene scaled by 0.01 or 100 gives the same result.
//
// The first bounce is a DIRECT-ONLY, UNSHADOWED estimate computed here from the G-buffer:
// albedo * (1 - metallic) * E / pi, E the irradiance of the sun and of every point and spot
// light (until 2026-12-22 the sun's alone: a room lit by lamps had no indirect light). SSGI
// runs before the shadow passes, and the alternative, the previous frame's lit HDR, does not exist in a headless one-frame run;
// so light bounces off surfaces that are in fact in shadow (an overestimate of the bounce
// from shadowed ground, documented in docs/ibl_ssgi.md).
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "renderer/gbuffer_pass.h"

namespace voltex {

struct SsgiSettings {
    float radius = 0.08f;           // world radius of the search, times the scene radius
    float thickness = 0.5f;         // assumed depth of every on-screen surface, times radius
    float maxScreenRadius = 0.12f;  // cap on the search radius, times the trace height
    uint32_t slices = 2;            // directions per pixel (rotated by a 4x4 pattern)
    uint32_t steps = 6;             // samples per direction and side
    bool halfResolution = true;     // trace at half resolution, upsample edge-aware
};

class SsgiPass {
public:
    SsgiPass(const GpuContext& ctx, uint32_t width, uint32_t height, const SsgiSettings& settings = {});
    ~SsgiPass();
    // Recreates the size-dependent images (the old ones are retired: a frame in flight may
    // still use them); call setInputs() after.
    void resize(uint32_t width, uint32_t height);
    // Writes fresh descriptor sets (the previous ones are retired with their pool).
    void setInputs(const GBuffer& gbuffer, const PerFrameUniform& frameUniform, const PerFrameUniform& lights);
    void record(CommandRecorder& rec) const;
    VkImageView output() const { return output_.view(); }
    VkSampler sampler() const { return sampler_; }
    const Image& outputImage() const { return output_; }

private:
    const GpuContext& ctx_;
    SsgiSettings settings_;
    uint32_t width_ = 0, height_ = 0, traceWidth_ = 0, traceHeight_ = 0;
    Image position_, normal_, radiance_, pingPong_[2], output_;
    const GBuffer* gbuffer_ = nullptr;
    const PerFrameUniform* frameUniform_ = nullptr;
    const PerFrameUniform* lights_ = nullptr;
    UniqueSampler sampler_;
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline prepare_, trace_, denoise_, upsample_;
    DescriptorPool pool_;
    enum { kPrepare, kTrace, kDenoiseX, kDenoiseY, kUpsample, kSetCount };
    VkDescriptorSet sets_[kSetCount] = {};
};

}  // namespace voltex
