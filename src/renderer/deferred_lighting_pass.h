// DeferredLightingPass (pass 4): PBR lighting from the G-buffer, a compute pass (8x8).
//
// Inputs : frame uniform (set 0); G-buffer (set 1); set 2 = the spec's "group 2":
//          0 shadow map, 1 comparison sampler, 2 ShadowUniform, 3 irradiance,
//          4 prefiltered radiance, 5 BRDF LUT, 6 SSGI, 7 RT shadow mask, 8 its sampler.
// Outputs: HDR colour RGBA16F, and the shadow factor it applied as R8 (the dump's
//          shadow.png), written as storage images (set 3), left in SHADER_READ_ONLY_OPTIMAL.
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
        const Buffer* frameUniform;
        const GBuffer* gbuffer;
        VkImageView shadowMap;
        VkSampler shadowSampler;
        const Buffer* shadowUniform;
        VkImageView irradiance, prefiltered, brdfLut;
        VkSampler iblSampler;
        VkImageView ssgi;
        VkSampler ssgiSampler;
        VkImageView rtShadow;
    };

    DeferredLightingPass(const GpuContext& ctx, uint32_t width, uint32_t height);
    void setInputs(const Inputs& inputs);  // writes the descriptor sets; call after resizes
    void record(VkCommandBuffer cmd) const;

    const Image& hdr() const { return hdr_; }
    const Image& shadowFactor() const { return shadowFactor_; }

private:
    const GpuContext& ctx_;
    uint32_t width_, height_;
    Image hdr_;
    Image shadowFactor_;
    UniqueSampler rtSampler_;
    UniqueDescriptorSetLayout frameLayout_, gbufferLayout_, lightingLayout_, outputLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet sets_[4] = {};
};

}  // namespace voltex
