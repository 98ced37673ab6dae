// The scene's materials and geometry as every shading or shadow-testing shader sees them:
// one storage buffer of MaterialGpu (the glTF metallic-roughness model, complete), one entry
// per scene instance saying where its triangles are and which material they use, and one
// bindless array of textures (each a texture + sampler pair; index 0 is a 1x1 white texel).
//
// Owned by GpuScene (renderer/gpu_scene.h), which writes the "scene set" once at load. The
// G-buffer binds it as set 1; the RT shadow passes bind it to test alpha where a hit lands on
// an alpha-tested material (an any-hit shader, or the ray-query candidate loop).
#ifndef VOLTEX_MATERIAL_H
#define VOLTEX_MATERIAL_H
#include "interop.h"

// ---- The scene set (GpuScene::sceneSetLayout()).
#define VOLTEX_BINDING_SCENE_MATERIALS 0    // MaterialGpu[]
#define VOLTEX_BINDING_SCENE_INSTANCES 1    // InstanceGpu[], by scene instance (= TLAS custom index)
#define VOLTEX_BINDING_SCENE_GEOMETRY 2     // float[]: the drawn vertices (voltex::Vertex, 8 floats)
#define VOLTEX_BINDING_SCENE_TRIANGLES 3    // uint[]: the scene's index buffer
#define VOLTEX_BINDING_SCENE_ATTRIBUTES 4   // float[]: voltex::VertexAttributes (8 floats) per vertex
#define VOLTEX_BINDING_SCENE_TEXTURES 5     // sampler2D[] (variable count, partially bound): last

// Texture slots of a material, in MaterialGpu::textures order.
#define VOLTEX_SLOT_BASE_COLOR 0
#define VOLTEX_SLOT_METALLIC_ROUGHNESS 1
#define VOLTEX_SLOT_NORMAL 2
#define VOLTEX_SLOT_OCCLUSION 3
#define VOLTEX_SLOT_EMISSIVE 4
#define VOLTEX_TEXTURE_SLOTS 5

// MaterialGpu::flags.
#define VOLTEX_MATERIAL_HAS_TEXTURE(slot) (1u << (slot))        // slot has a texture
#define VOLTEX_MATERIAL_TEXCOORD1(slot) (1u << (8u + (slot)))   // slot samples TEXCOORD_1
#define VOLTEX_MATERIAL_ALPHA_MASK (1u << 16)
#define VOLTEX_MATERIAL_ALPHA_BLEND (1u << 17)
#define VOLTEX_MATERIAL_DOUBLE_SIDED (1u << 18)

// InstanceGpu::flags.
#define VOLTEX_INSTANCE_ALPHA_TESTED 1u   // its material's alpha decides where shadow rays pass
#define VOLTEX_INSTANCE_HAS_COLORS 2u     // its mesh has COLOR_0 (VertexAttributes::color)

VOLTEX_BEGIN_NAMESPACE

struct MaterialGpu {
    vec4 baseColorFactor;  // linear RGBA
    vec4 emissive;         // rgb: emissiveFactor * emissiveStrength; w: normal scale
    vec4 params;           // x metallic, y roughness, z occlusion strength, w alpha cutoff
                           // (Mask: alphaCutoff; Blend: the 0.5 its shadows are thresholded at)
    uvec4 textures;        // bindless index per slot 0-3 (0 = white where the slot is empty)
    uvec4 textures2;       // x: slot 4's index; y: flags (VOLTEX_MATERIAL_*); zw unused
    // Per slot, KHR_texture_transform as two rows of a 2x3 matrix: uv' = (dot(row0.xyz, (u, v, 1)),
    // dot(row1.xyz, (u, v, 1))). Identity where the file has none.
    vec4 uvTransform[2 * VOLTEX_TEXTURE_SLOTS];
};
VOLTEX_ASSERT_SIZE(MaterialGpu, 240);

struct InstanceGpu {
    uint firstIndex;    // into the scene's index buffer
    uint vertexOffset;  // added to every index
    uint material;      // into MaterialGpu[]
    uint flags;         // VOLTEX_INSTANCE_*
};
VOLTEX_ASSERT_SIZE(InstanceGpu, 16);

VOLTEX_END_NAMESPACE
#endif
