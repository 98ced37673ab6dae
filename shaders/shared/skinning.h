// Skinning and morphing (renderer/skinning_pass.cpp, shaders/skinning.comp): one dispatch per
// deforming mesh writes its posed vertices into the scene's deformed vertex buffer, at the
// same offsets as the base vertices, so every consumer (G-buffer, shadow map, BLAS refit)
// reads one buffer with the same ranges.
//
//   morph:  p' = p + sum_t w_t * dP_t,  n' = n + sum_t w_t * dN_t,  t' = t + sum_t w_t * dT_t
//   skin:   M = sum_k weight_k * joint[joints_k];  p'' = M p',  n'' = mat3(M) n',
//           t''.xyz = mat3(M) t'.xyz, t''.w = t.w (tangents are surface directions, like the
//           G-buffer's model-matrix transform; a joint matrix with a negative determinant would
//           flip the handedness, which is not handled)
//           (joint = world(joint node) * inverseBind: skinned vertices come out in world space)
// Tangents (VertexAttributes::tangent) are deformed only for meshes that have them
// (Mesh::hasTangents), from the base attributes into GpuScene's deformed attribute copy; the
// G-buffer re-orthogonalises them against the deformed normal, as it does for rigid meshes.
#ifndef VOLTEX_SKINNING_H
#define VOLTEX_SKINNING_H
#include "interop.h"

#define VOLTEX_SKINNING_WORKGROUP 64
#define VOLTEX_NO_SKIN 0xFFFFFFFFu

// ---- Set 0.
#define VOLTEX_BINDING_SKIN_BASE 0      // float[]: the scene's vertices as loaded (8 floats each)
#define VOLTEX_BINDING_SKIN_OUT 1       // float[]: the deformed vertex buffer
#define VOLTEX_BINDING_SKIN_INFLUENCE 2 // SkinInfluence[] of the skinned meshes
#define VOLTEX_BINDING_SKIN_MORPH 3     // vec4[]: per target, per vertex (dP, 0), (dN, 0)
                                        //   [, (dT, 0) where the mesh's morph.w is 3]
#define VOLTEX_BINDING_SKIN_JOINTS 4    // mat4[]: this frame's joint matrices (host-written slices)
#define VOLTEX_BINDING_SKIN_WEIGHTS 5   // float[]: this frame's morph weights (host-written slices)
#define VOLTEX_BINDING_SKIN_BASE_ATTRIBUTES 6 // float[]: VertexAttributes as loaded (8 floats each)
#define VOLTEX_BINDING_SKIN_OUT_ATTRIBUTES 7  // float[]: the deformed attribute copy (tangents written)
#define VOLTEX_SKIN_ATTRIBUTE_FLOATS 8        // sizeof(VertexAttributes) / 4; tangent at 0..3

VOLTEX_BEGIN_NAMESPACE

struct SkinInfluence {
    uvec4 joints;  // indices into the instance's joints
    vec4 weights;  // summing to 1
};
VOLTEX_ASSERT_SIZE(SkinInfluence, 32);

struct SkinningPushConstants {
    uvec4 range;  // x first vertex (in the scene buffer), y vertex count, z first influence
                  // (VOLTEX_NO_SKIN: not skinned), w first joint matrix (this frame's slice)
    uvec4 morph;  // x first morph vec4, y target count, z first weight (this frame's),
                  // w vec4s per target per vertex: 2 (dP, dN) or 3 (dP, dN, dT)
    uvec4 tangents;  // x 1: deform this mesh's tangents (it has them), 0: leave them; yzw unused
};
VOLTEX_ASSERT_SIZE(SkinningPushConstants, 48);

VOLTEX_END_NAMESPACE
#endif
