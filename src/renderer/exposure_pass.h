// ExposurePass (pass 4b): the automatic exposure's light meter, a compute pass (one workgroup).
//
// Inputs : HDR RGBA16F from lighting (sampled).
// Outputs: a 16-byte storage buffer, gpu::ExposureResult (shaders/shared/exposure.h): the
//          geometric mean luminance, the EV100 chosen and the scale tonemap applies. Written
//          every frame it runs; the tonemap pass of the same frame reads it.
// Deterministic (a fixed-order sum in one workgroup), so a frame's exposure is reproducible.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "shaders/shared/exposure.h"

namespace voltex {

class ExposurePass {
public:
    explicit ExposurePass(const GpuContext& ctx);
    // Writes a fresh descriptor set for this HDR image (the previous one is retired).
    void setInputs(const Image& hdr);
    void record(CommandRecorder& rec) const;
    const Buffer& result() const { return result_; }
    // Reads the buffer back (waits for the GPU).
    gpu::ExposureResult readResult() const;

    // The scale tonemap applies for a manual EV100 (shared/exposure.h's model).
    static float scaleForEv100(float ev100);
    // The grid step (pixels) the meter reads an image of this size with.
    static uint32_t gridStep(uint32_t width, uint32_t height);

private:
    const GpuContext& ctx_;
    const Image* hdr_ = nullptr;
    Buffer result_;
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace voltex
