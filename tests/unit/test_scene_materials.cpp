// packMaterials (renderer/scene_materials.h): the CPU half of the scene set, checked without a
// GPU -- which slots are flagged, the bindless table's sharing, and the uv transform rows.
#include <gtest/gtest.h>

#include <glm/gtc/constants.hpp>

#include "renderer/scene_materials.h"

namespace voltex {
namespace {

Scene twoTextures() {
    Scene s;
    s.textures.resize(2);
    return s;
}

TEST(SceneMaterials, EmptySlotsIndexTheWhiteTexel) {
    Scene s = twoTextures();
    s.materials.push_back(Material{});
    const PackedMaterials p = packMaterials(s);
    ASSERT_EQ(p.materials.size(), 1u);
    ASSERT_EQ(p.textures.size(), 1u);
    EXPECT_EQ(p.textures[0].texture, -1);
    const gpu::MaterialGpu& g = p.materials[0];
    EXPECT_EQ(g.textures, glm::uvec4(0));
    EXPECT_EQ(g.textures2.x, 0u);
    EXPECT_EQ(g.textures2.y, VOLTEX_MATERIAL_DOUBLE_SIDED);  // the struct's default
    EXPECT_EQ(g.params.w, 0.0f) << "opaque: no shadow alpha test";
}

TEST(SceneMaterials, SlotsFlagsAndSharedTableEntries) {
    Scene s = twoTextures();
    Material m;
    m.baseColorTexture.texture = 0;
    m.emissiveTexture.texture = 0;  // same texture and sampler: one table entry
    m.normalTexture.texture = 1;
    m.normalTexture.texCoord = 1;
    m.occlusionTexture.texture = 1;
    m.occlusionTexture.sampler.wrapS = TextureWrap::ClampToEdge;  // another sampler: its own entry
    m.metallicRoughnessTexture.texture = 7;                       // out of range: empty
    m.alphaMode = AlphaMode::Mask;
    m.alphaCutoff = 0.3f;
    m.doubleSided = false;
    m.emissiveFactor = {1, 2, 3};
    m.emissiveStrength = 2;
    m.normalScale = 0.5f;
    s.materials.push_back(m);
    const PackedMaterials p = packMaterials(s);
    ASSERT_EQ(p.textures.size(), 4u);  // white, tex 0, tex 1 repeat, tex 1 clamp
    const gpu::MaterialGpu& g = p.materials[0];
    EXPECT_EQ(g.textures[VOLTEX_SLOT_BASE_COLOR], 1u);
    EXPECT_EQ(g.textures2.x, 1u) << "emissive shares base colour's entry";
    EXPECT_EQ(g.textures[VOLTEX_SLOT_NORMAL], 2u);
    EXPECT_EQ(g.textures[VOLTEX_SLOT_OCCLUSION], 3u);
    EXPECT_EQ(g.textures[VOLTEX_SLOT_METALLIC_ROUGHNESS], 0u);
    const uint32_t flags = g.textures2.y;
    EXPECT_TRUE(flags & VOLTEX_MATERIAL_HAS_TEXTURE(VOLTEX_SLOT_BASE_COLOR));
    EXPECT_FALSE(flags & VOLTEX_MATERIAL_HAS_TEXTURE(VOLTEX_SLOT_METALLIC_ROUGHNESS));
    EXPECT_TRUE(flags & VOLTEX_MATERIAL_TEXCOORD1(VOLTEX_SLOT_NORMAL));
    EXPECT_FALSE(flags & VOLTEX_MATERIAL_TEXCOORD1(VOLTEX_SLOT_BASE_COLOR));
    EXPECT_TRUE(flags & VOLTEX_MATERIAL_ALPHA_MASK);
    EXPECT_FALSE(flags & VOLTEX_MATERIAL_DOUBLE_SIDED);
    EXPECT_FLOAT_EQ(g.params.w, 0.3f);
    EXPECT_EQ(glm::vec3(g.emissive), glm::vec3(2, 4, 6));
    EXPECT_FLOAT_EQ(g.emissive.w, 0.5f);
}

TEST(SceneMaterials, BlendShadowsAreThresholdedAtOneHalf) {
    Scene s;
    Material m;
    m.alphaMode = AlphaMode::Blend;
    m.alphaCutoff = 0.9f;  // ignored by Blend
    s.materials.push_back(m);
    const gpu::MaterialGpu g = packMaterials(s).materials[0];
    EXPECT_TRUE(g.textures2.y & VOLTEX_MATERIAL_ALPHA_BLEND);
    EXPECT_FLOAT_EQ(g.params.w, 0.5f);
}

TEST(SceneMaterials, TextureTransformRowsMatchTheExtension) {
    Scene s = twoTextures();
    Material m;
    m.baseColorTexture.texture = 0;
    m.baseColorTexture.transform.offset = {0.5f, 0.25f};
    m.baseColorTexture.transform.rotation = glm::half_pi<float>();
    m.baseColorTexture.transform.scale = {2.0f, 3.0f};
    s.materials.push_back(m);
    const gpu::MaterialGpu g = packMaterials(s).materials[0];
    // uv' = T R S uv with R = [c s; -s c] in glTF's v-down uv space (TextureTransform::matrix).
    // At 90 degrees: S(1, 1) = (2, 3); R(2, 3) = (3, -2); + offset = (3.5, -1.75).
    const glm::vec3 uv(1.0f, 1.0f, 1.0f);
    EXPECT_NEAR(glm::dot(glm::vec3(g.uvTransform[0]), uv), 3.5f, 1e-5f);
    EXPECT_NEAR(glm::dot(glm::vec3(g.uvTransform[1]), uv), -1.75f, 1e-5f);
    // Empty slots keep the identity.
    EXPECT_EQ(glm::vec3(g.uvTransform[2 * VOLTEX_SLOT_NORMAL]), glm::vec3(1, 0, 0));
    EXPECT_EQ(glm::vec3(g.uvTransform[2 * VOLTEX_SLOT_NORMAL + 1]), glm::vec3(0, 1, 0));
}

}  // namespace
}  // namespace voltex
