#include "renderer/scene_materials.h"

#include <algorithm>

namespace voltex {

namespace {

uint32_t bindlessIndex(PackedMaterials& out, const BindlessTexture& t) {
    auto it = std::find(out.textures.begin(), out.textures.end(), t);
    if (it != out.textures.end()) return uint32_t(it - out.textures.begin());
    out.textures.push_back(t);
    return uint32_t(out.textures.size() - 1);
}

gpu::MaterialGpu pack(PackedMaterials& out, const Scene& scene, const Material& m) {
    gpu::MaterialGpu g{};
    g.baseColorFactor = m.baseColorFactor;
    g.emissive = glm::vec4(m.emissiveFactor * m.emissiveStrength, m.normalScale);
    g.params = glm::vec4(m.metallic, m.roughness, m.occlusionStrength, m.alphaTested() ? m.shadowAlphaCutoff() : 0.0f);
    uint32_t flags = 0;
    if (m.alphaMode == AlphaMode::Mask) flags |= VOLTEX_MATERIAL_ALPHA_MASK;
    if (m.alphaMode == AlphaMode::Blend) flags |= VOLTEX_MATERIAL_ALPHA_BLEND;
    if (m.doubleSided) flags |= VOLTEX_MATERIAL_DOUBLE_SIDED;
    const TextureRef* slots[VOLTEX_TEXTURE_SLOTS] = {&m.baseColorTexture, &m.metallicRoughnessTexture,
                                                     &m.normalTexture, &m.occlusionTexture, &m.emissiveTexture};
    uint32_t index[VOLTEX_TEXTURE_SLOTS] = {};
    for (uint32_t s = 0; s < VOLTEX_TEXTURE_SLOTS; ++s) {
        const TextureRef& ref = *slots[s];
        glm::mat3 uv(1.0f);
        if (ref.valid() && size_t(ref.texture) < scene.textures.size()) {
            index[s] = bindlessIndex(out, {ref.texture, ref.sampler});
            flags |= VOLTEX_MATERIAL_HAS_TEXTURE(s);
            if (ref.texCoord == 1) flags |= VOLTEX_MATERIAL_TEXCOORD1(s);
            uv = ref.transform.matrix();
        }
        // Rows of the 2x3 affine part (glm is column-major: uv[column][row]).
        g.uvTransform[2 * s] = glm::vec4(uv[0][0], uv[1][0], uv[2][0], 0.0f);
        g.uvTransform[2 * s + 1] = glm::vec4(uv[0][1], uv[1][1], uv[2][1], 0.0f);
    }
    g.textures = glm::uvec4(index[0], index[1], index[2], index[3]);
    g.textures2 = glm::uvec4(index[4], flags, 0u, 0u);
    return g;
}

}  // namespace

PackedMaterials packMaterials(const Scene& scene) {
    PackedMaterials out;
    out.textures.push_back({});  // the white texel
    for (const Material& m : scene.materials) out.materials.push_back(pack(out, scene, m));
    if (out.materials.empty()) out.materials.push_back(pack(out, scene, Material{}));
    return out;
}

}  // namespace voltex
