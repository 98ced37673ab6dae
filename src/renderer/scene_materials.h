// The scene's materials as the GPU reads them (shaders/shared/material.h): one MaterialGpu per
// Material, and the bindless texture table they index -- every distinct (texture, sampler)
// pair a material uses, after the white texel at index 0 that stands in for an empty slot.
// CPU-only, so the packing is unit-tested without a device; GpuScene uploads the result.
#pragma once

#include <vector>

#include "scene/scene.h"
#include "shaders/shared/material.h"

namespace voltex {

struct BindlessTexture {
    int32_t texture = -1;  // Scene::textures index; -1 = the 1x1 white texel
    SamplerDesc sampler;
    bool operator==(const BindlessTexture&) const = default;
};

struct PackedMaterials {
    std::vector<gpu::MaterialGpu> materials;  // one per Scene::materials (at least one)
    std::vector<BindlessTexture> textures;    // [0] = white; then in first-use order
};

// A slot whose texture index is out of range is packed as empty (loaders never produce one).
PackedMaterials packMaterials(const Scene& scene);

}  // namespace voltex
