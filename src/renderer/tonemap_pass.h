// TonemapPass (pass 5): HDR -> display, a compute pass (8x8).
//
// Inputs : HDR RGBA16F from lighting, per-frame FrameUniform (view mode).
// Outputs: RGBA8 UNORM storage image, written whole, sRGB-encoded in the shader (debug views
//          pass through); read back to PNG.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"

namespace voltex {

class TonemapPass {
public:
    TonemapPass(const GpuContext& ctx, uint32_t width, uint32_t height);
    // Recreates the output (the old one is retired); call setInputs() after.
    void resize(uint32_t width, uint32_t height);
    // Writes a fresh descriptor set (the previous one is retired with its pool).
    void setInputs(const Image& hdr, const PerFrameUniform& frameUniform);
    void record(CommandRecorder& rec) const;
    const Image& output() const { return output_; }

private:
    const GpuContext& ctx_;
    uint32_t width_ = 0, height_ = 0;
    Image output_;
    const Image* hdr_ = nullptr;
    const PerFrameUniform* frameUniform_ = nullptr;
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace voltex
