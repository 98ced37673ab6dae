// TEMPORARY (branch alpha): a stand-in for GpuScene's scene set (shared/material.h) so the
// alpha-tested shadow passes can be built and tested before main's "GpuScene: the scene set"
// lands. Replaced by GpuScene::sceneSetLayout()/sceneSet() at that merge; nothing else uses it.
#pragma once

#include <vector>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "renderer/gpu_scene.h"

namespace voltex {

class TempSceneSet {
public:
    TempSceneSet(const GpuContext& ctx, const GpuScene& scene);
    VkDescriptorSetLayout layout() const { return layout_; }
    VkDescriptorSet set() const { return set_; }
    // Every resource the set exposes, for declaring reads.
    std::vector<const Buffer*> buffers() const;
    std::vector<const Image*> textures() const { return scene_.textures(); }

private:
    const GpuScene& scene_;
    Buffer materials_, instances_, attributes_;
    std::vector<UniqueSampler> samplers_;
    UniqueDescriptorSetLayout layout_;
    UniqueDescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace voltex
