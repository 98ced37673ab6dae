// FxaaPass (pass 6): FXAA 3.11 over the tonemapped image, a compute pass (8x8).
//
// Inputs : the tonemap pass's RGBA8 UNORM output (sRGB-encoded values), sampled bilinearly.
// Outputs: RGBA8 UNORM storage image, written whole: the final image (PNG, the viewer).
// Only the final view runs it (RenderSettings::fxaa); debug views and the dumps' shadow and
// visibility images never pass through it.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"

namespace voltex {

class FxaaPass {
public:
    FxaaPass(const GpuContext& ctx, uint32_t width, uint32_t height);
    // Recreates the output (the old one is retired); call setInputs() after.
    void resize(uint32_t width, uint32_t height);
    // Writes a fresh descriptor set (the previous one is retired with its pool).
    void setInputs(const Image& ldr);
    void record(CommandRecorder& rec) const;
    const Image& output() const { return output_; }

private:
    const GpuContext& ctx_;
    uint32_t width_ = 0, height_ = 0;
    Image output_;
    const Image* ldr_ = nullptr;
    UniqueSampler sampler_;
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace voltex
