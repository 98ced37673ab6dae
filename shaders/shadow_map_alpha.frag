#version 460
#extension GL_GOOGLE_include_directive : require
// Pass 1b, shadow map, alpha-tested instances: no depth where the surface's alpha is below
// the material's cutoff, the same test as the RT shadows' (alpha_test.glsl), so PCF's fence
// has the RT fence's holes.
#define VOLTEX_ALPHA_SCENE_SET 1
#include "alpha_test.glsl"

layout(location = 0) in vec2 inUv0;
layout(location = 1) in vec2 inUv1;
layout(location = 2) in float inVertexAlpha;
layout(location = 3) flat in uint inMaterial;

void main() {
    if (!materialBlocks(inMaterial, inUv0, inUv1, inVertexAlpha)) discard;
}
