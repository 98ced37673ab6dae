#version 460
#extension GL_GOOGLE_include_directive : require
// Pass 1b, shadow map, alpha-tested instances: depth from the sun plus what the fragment
// shader's alpha test needs: texture coordinates (binding 0's uv, binding 1's uv1), COLOR_0
// alpha and the material (push constants; the scene set is read by the fragment stage only).
#include "shared/shadow_map.h"

layout(location = 0) in vec3 inPosition;
layout(location = 2) in vec2 inUv;
layout(location = 4) in vec2 inUv1;
layout(location = 5) in vec4 inColor;
layout(std140, set = 0, binding = 0) uniform ShadowBlock { ShadowUniform shadow; };
layout(push_constant) uniform PushBlock { ShadowDrawPushConstants draw; };

layout(location = 0) out vec2 outUv0;
layout(location = 1) out vec2 outUv1;
layout(location = 2) out float outVertexAlpha;
layout(location = 3) flat out uint outMaterial;

void main() {
    gl_Position = shadow.lightViewProj * (draw.model * vec4(inPosition, 1.0));
    outUv0 = inUv;
    outUv1 = inUv1;
    outVertexAlpha = draw.instance.z != 0u ? inColor.a : 1.0;
    outMaterial = draw.instance.y;
}
