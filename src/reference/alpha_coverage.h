// Alpha coverage on the CPU, for the Embree reference's alpha-tested shadows (issue 11).
//
// A shadow ray that reaches a triangle of an alpha-tested material (Material::alphaTested():
// MASK, and BLEND by thresholded coverage) is stopped only where the surface's alpha at the
// hit is >= Material::shadowAlphaCutoff(). The alpha is, as glTF defines it,
//   baseColorFactor.a * baseColorTexture.a (level 0) * COLOR_0.a (where the mesh has COLOR_0)
// at the hit's texture coordinate (TEXCOORD_0 or _1 as the slot says, through its
// KHR_texture_transform). The texture is sampled as the GPU samples its level 0 with
// textureLod(..., 0.0): lambda = 0 selects the sampler's magFilter (Vulkan: lambda <= 0 is
// magnification), nearest or bilinear, with the sampler's wrap per axis; texels are unorm8
// (alpha is never sRGB-decoded). Written independently of the GPU code, from the specs.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace voltex::reference {

// Texture alpha at uv of a width x height RGBA8 image (rgba: 4 bytes per texel, top row
// first: v = 0 is row 0), filtered and wrapped as `sampler` on level 0. Returns 0..1.
float sampleAlphaLevel0(const voltex::Texture& texture, const voltex::SamplerDesc& sampler, glm::vec2 uv);

// One alpha-tested material as the reference needs it.
struct AlphaMaterial {
    float factorAlpha = 1.0f;   // baseColorFactor.a
    float cutoff = 0.5f;        // shadowAlphaCutoff()
    int32_t texture = -1;       // index into the coverage's textures, -1 = none
    uint32_t texCoord = 0;
    glm::mat3 transform{1.0f};  // KHR_texture_transform
    voltex::SamplerDesc sampler;
};

// A triangle of an alpha-tested material: its corners' texture coordinates and COLOR_0 alpha.
struct AlphaTriangle {
    uint32_t material = 0;      // index into AlphaCoverage::materials
    glm::vec2 uv0[3];
    glm::vec2 uv1[3];
    float colorAlpha[3] = {1.0f, 1.0f, 1.0f};
};

struct AlphaCoverage {
    std::vector<AlphaMaterial> materials;
    std::vector<voltex::Texture> textures;  // only those alpha-tested materials sample
    std::vector<AlphaTriangle> triangles;

    // The surface alpha at barycentrics (u, v) of triangle `t` (the point
    // (1-u-v) * p0 + u * p1 + v * p2, Embree's and Vulkan's convention).
    float alpha(uint32_t t, float u, float v) const;
    // True where a shadow ray is stopped: alpha >= the material's cutoff.
    bool blocks(uint32_t t, float u, float v) const { return alpha(t, u, v) >= materials[triangles[t].material].cutoff; }
};

// Builds the material table (and copies the textures they sample) for the scene's
// alpha-tested materials; `materialIndex[m]` is material m's index in it, or -1.
AlphaCoverage makeAlphaCoverage(const voltex::Scene& scene, std::vector<int32_t>& materialIndex);

// Appends triangle `t` (indices t*3 .. t*3+2) of `mesh` to coverage.triangles.
void addAlphaTriangle(AlphaCoverage& coverage, uint32_t material, const voltex::Mesh& mesh, size_t firstIndex);

}  // namespace voltex::reference
