// TonemapPass (pass 5): HDR -> display, a compute pass (8x8).
//
// Inputs : HDR RGBA16F from lighting, frame uniform (view mode).
// Outputs: RGBA8 UNORM storage image, sRGB-encoded in the shader (debug views pass
//          through), left in TRANSFER_SRC_OPTIMAL for readback to PNG.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"

namespace voltex {

class TonemapPass {
public:
    TonemapPass(const GpuContext& ctx, uint32_t width, uint32_t height);
    void setInputs(VkImageView hdr, const Buffer& frameUniform);
    void record(VkCommandBuffer cmd) const;
    const Image& output() const { return output_; }

private:
    const GpuContext& ctx_;
    uint32_t width_, height_;
    Image output_;
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace voltex
