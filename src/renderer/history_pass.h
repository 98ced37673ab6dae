// HistoryPass: keeps the frame before for temporal filters -- the shadow factor lighting
// applied, and the G-buffer's surface: position and geometric normal packed in one texel
// (shaders/history_surface.glsl) -- copied by a compute dispatch before this frame overwrites
// them.
//
// Inputs : this frame's images before they are redrawn (sampled).
// Outputs: History, written whole (storage images); persistent across frames, recreated
//          with the size.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"

namespace voltex {

struct History {
    History(const GpuContext& ctx, uint32_t width, uint32_t height);
    Image shadowFactor;
    Image surface;  // position, and the geometric normal packed in w (shaders/history_surface.glsl)
};

class HistoryPass {
public:
    struct Inputs {
        const Image* shadowFactor = nullptr;
        const Image* position = nullptr;
        const Image* normal = nullptr;
    };
    explicit HistoryPass(const GpuContext& ctx);
    // Writes a fresh descriptor set (the previous one is retired with its pool).
    void setInputs(const Inputs& in, const History& out);
    void record(CommandRecorder& rec) const;

private:
    const GpuContext& ctx_;
    Inputs in_;
    const History* out_ = nullptr;
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace voltex
