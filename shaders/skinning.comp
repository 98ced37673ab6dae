#version 460
#extension GL_GOOGLE_include_directive : require
// Morph targets, then linear-blend skinning, one thread per vertex of one deforming mesh.
#include "shared/skinning.h"

layout(local_size_x = VOLTEX_SKINNING_WORKGROUP) in;
layout(std430, set = 0, binding = VOLTEX_BINDING_SKIN_BASE) readonly buffer Base { float base[]; };
layout(std430, set = 0, binding = VOLTEX_BINDING_SKIN_OUT) writeonly buffer Out { float outVertices[]; };
layout(std430, set = 0, binding = VOLTEX_BINDING_SKIN_INFLUENCE) readonly buffer Influences { SkinInfluence influences[]; };
layout(std430, set = 0, binding = VOLTEX_BINDING_SKIN_MORPH) readonly buffer Morph { vec4 morph[]; };
layout(std430, set = 0, binding = VOLTEX_BINDING_SKIN_JOINTS) readonly buffer Joints { mat4 joints[]; };
layout(std430, set = 0, binding = VOLTEX_BINDING_SKIN_WEIGHTS) readonly buffer Weights { float weights[]; };
layout(push_constant) uniform Push { SkinningPushConstants pc; };

void main() {
    const uint i = gl_GlobalInvocationID.x;
    if (i >= pc.range.y) return;
    const uint v = pc.range.x + i;
    vec3 p = vec3(base[v * 8 + 0], base[v * 8 + 1], base[v * 8 + 2]);
    vec3 n = vec3(base[v * 8 + 3], base[v * 8 + 4], base[v * 8 + 5]);
    for (uint t = 0; t < pc.morph.y; ++t) {
        const float w = weights[pc.morph.z + t];
        const uint m = pc.morph.x + (t * pc.range.y + i) * 2;
        p += w * morph[m].xyz;
        n += w * morph[m + 1].xyz;
    }
    if (pc.range.z != VOLTEX_NO_SKIN) {
        const SkinInfluence s = influences[pc.range.z + i];
        mat4 M = mat4(0.0);
        for (int k = 0; k < 4; ++k)
            if (s.weights[k] != 0.0) M += s.weights[k] * joints[pc.range.w + s.joints[k]];
        p = (M * vec4(p, 1.0)).xyz;
        n = mat3(M) * n;
    }
    outVertices[v * 8 + 0] = p.x;
    outVertices[v * 8 + 1] = p.y;
    outVertices[v * 8 + 2] = p.z;
    outVertices[v * 8 + 3] = n.x;
    outVertices[v * 8 + 4] = n.y;
    outVertices[v * 8 + 5] = n.z;
    outVertices[v * 8 + 6] = base[v * 8 + 6];
    outVertices[v * 8 + 7] = base[v * 8 + 7];
}
