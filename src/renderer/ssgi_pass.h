// SsgiPass (pass 2): screen-space indirect diffuse and ambient occlusion from the G-buffer.
//
// Inputs : G-buffer, frame uniform.
// Outputs: RGBA16F, rgb = indirect diffuse irradiance, a = ambient occlusion (1 = open),
//          left in SHADER_READ_ONLY_OPTIMAL; the lighting pass samples it at binding 6.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "renderer/gbuffer_pass.h"

namespace voltex {

class SsgiPass {
public:
    SsgiPass(const GpuContext& ctx, uint32_t width, uint32_t height);
    ~SsgiPass();
    void setInputs(const GBuffer& gbuffer, const Buffer& frameUniform);
    void record(VkCommandBuffer cmd) const;
    VkImageView output() const;
    VkSampler sampler() const;

private:
    const GpuContext& ctx_;
};

}  // namespace voltex
