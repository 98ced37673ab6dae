// TonemapPass (pass 5): HDR -> display, a compute pass (8x8).
//
// Inputs : HDR RGBA16F from lighting, per-frame FrameUniform (view mode), the exposure:
//          ExposurePass's result buffer (automatic) or a manual scale (push constant).
// Outputs: RGBA8 UNORM storage image, written whole, sRGB-encoded in the shader (debug views
//          pass through, unexposed); read back to PNG, or FXAA's input (sampled).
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
    void setInputs(const Image& hdr, const PerFrameUniform& frameUniform, const Buffer& exposure);
    // Automatic: HDR values are scaled by the exposure buffer's scale; else by manualScale.
    void setExposure(bool automatic, float manualScale) {
        autoExposure_ = automatic;
        manualScale_ = manualScale;
    }
    void record(CommandRecorder& rec) const;
    const Image& output() const { return output_; }

private:
    const GpuContext& ctx_;
    uint32_t width_ = 0, height_ = 0;
    Image output_;
    const Image* hdr_ = nullptr;
    const PerFrameUniform* frameUniform_ = nullptr;
    const Buffer* exposure_ = nullptr;
    bool autoExposure_ = true;
    float manualScale_ = 1.0f;
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace voltex
