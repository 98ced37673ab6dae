#version 460
#extension GL_GOOGLE_include_directive : require
// Pass 1b, shadow map, alpha-tested instances: depth from the sun plus what the fragment
// shader's alpha test needs (texture coordinates, COLOR_0 alpha, the material).
#include "shared/shadow_map.h"
#define VOLTEX_ALPHA_SCENE_SET 1
#include "alpha_test.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 2) in vec2 inUv;
layout(std140, set = 0, binding = 0) uniform ShadowBlock { ShadowUniform shadow; };
layout(push_constant) uniform PushBlock { ShadowDrawPushConstants draw; };

layout(location = 0) out vec2 outUv0;
layout(location = 1) out vec2 outUv1;
layout(location = 2) out float outVertexAlpha;
layout(location = 3) flat out uint outMaterial;

void main() {
    gl_Position = shadow.lightViewProj * (draw.model * vec4(inPosition, 1.0));
    uint instance = draw.instance.x;
    // gl_VertexIndex includes the draw's vertexOffset: an index into the whole vertex buffer,
    // which the attributes parallel.
    uint v = uint(gl_VertexIndex);
    outUv0 = inUv;
    outUv1 = alphaVertexUv1(v);
    outVertexAlpha = (alphaInstances[instance].flags & VOLTEX_INSTANCE_HAS_COLORS) != 0u ? alphaVertexColorAlpha(v) : 1.0;
    outMaterial = alphaInstances[instance].material;
}
