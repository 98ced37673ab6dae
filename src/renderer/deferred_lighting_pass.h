// DeferredLightingPass (pass 4): PBR lighting from the G-buffer, a compute pass (8x8).
//
// Inputs : per-frame FrameUniform (set 0); G-buffer (set 1); set 2 = the spec's "group 2":
//          0 shadow map, 1 comparison sampler, 2 per-frame ShadowUniform, 3 irradiance,
//          4 prefiltered radiance, 5 BRDF LUT, 6 SSGI, 7 RT shadow mask, 8 its sampler,
//          9 denoised per-light visibility (soft shadows), 10 the per-frame light list.
// Outputs: HDR colour RGBA16F, and the shadow factor it applied as R8 (the dump's
//          shadow.png), written whole as storage images (set 3).
// The shadow source (RT mask, PCF or none) is a uniform, not a pipeline variant: every
// binding stays valid in every mode, so the same pass serves every backend.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "renderer/gbuffer_pass.h"

namespace voltex {

class DeferredLightingPass {
public:
    struct Inputs {
        const PerFrameUniform* frameUniform;
        const GBuffer* gbuffer;
        const Image* shadowMap;
        VkSampler shadowSampler;
        const PerFrameUniform* shadowUniform;
        const Image *irradiance, *prefiltered, *brdfLut;
        VkSampler iblSampler;
        const Image* ssgi;
        VkSampler ssgiSampler;
        const Image* rtShadow;
        const Image* visibility;              // RG16F array, a layer per light
        const PerFrameUniform* shadowLights;  // ShadowLightsUniform
    };

    DeferredLightingPass(const GpuContext& ctx, uint32_t width, uint32_t height);
    // Recreates the outputs (the old ones are retired); call setInputs() after.
    void resize(uint32_t width, uint32_t height);
    // Writes fresh descriptor sets (the previous ones are retired with their pool).
    void setInputs(const Inputs& inputs);
    void record(CommandRecorder& rec) const;

    const Image& hdr() const { return hdr_; }
    const Image& shadowFactor() const { return shadowFactor_; }

private:
    const GpuContext& ctx_;
    uint32_t width_ = 0, height_ = 0;
    Image hdr_;
    Image shadowFactor_;
    Inputs in_{};
    UniqueSampler rtSampler_;
    UniqueDescriptorSetLayout frameLayout_, gbufferLayout_, lightingLayout_, outputLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet sets_[4] = {};
};

}  // namespace voltex
