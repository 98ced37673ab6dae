#version 460
#extension GL_GOOGLE_include_directive : require
// Pass 1, G-buffer: transforms one instance's mesh to world and clip space.
#include "shared/bindings.h"
#include "shared/frame.h"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
layout(location = 3) in vec4 inTangent;  // VertexAttributes (binding 1): xyz, w = bitangent sign
layout(location = 4) in vec2 inUv1;
layout(location = 5) in vec4 inColor;    // COLOR_0, linear (white where the mesh has none)

layout(std140, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_FRAME_UNIFORM) uniform FrameBlock {
    FrameUniform frame;
};
layout(std430, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_SCENE_PREV_VERTICES) readonly buffer PrevVertices {
    float prevVertexData[];  // last frame's vertices (deformed meshes move; the rest repeat)
};
layout(std430, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_SCENE_PREV_MODELS) readonly buffer PrevModels {
    mat4 prevModels[];
};
layout(push_constant) uniform PushBlock { DrawPushConstants draw; };

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec2 outUv;
layout(location = 3) out vec4 outClip;      // this frame's clip position
layout(location = 4) out vec4 outPrevClip;  // where the same point was last frame
layout(location = 5) out vec4 outTangent;   // world xyz, w = bitangent sign
layout(location = 6) out vec2 outUv1;
layout(location = 7) out vec4 outColor;

mat3 cofactor(mat3 m) {
    // Transforms normals like the inverse transpose, up to a positive-or-negative scale that
    // the normalisation removes; exact for non-uniform scales and cheap (three crosses).
    return mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
}

void main() {
    vec4 world = draw.model * vec4(inPosition, 1.0);
    outWorldPos = world.xyz;
    outNormal = cofactor(mat3(draw.model)) * inNormal;
    // Tangents are directions on the surface: they transform with the model matrix itself.
    // A mirroring transform flips the bitangent (the determinant's sign).
    outTangent = vec4(mat3(draw.model) * inTangent.xyz, inTangent.w * sign(determinant(mat3(draw.model))));
    outUv = inUv;
    outUv1 = inUv1;
    outColor = inColor;
    gl_Position = frame.viewProj * world;
    const uint v = uint(gl_VertexIndex);  // includes the draw's vertex offset
    const vec3 prevPosition = vec3(prevVertexData[8u * v], prevVertexData[8u * v + 1u], prevVertexData[8u * v + 2u]);
    outClip = gl_Position;
    outPrevClip = frame.prevViewProj * (prevModels[draw.geometry.z] * vec4(prevPosition, 1.0));
}
