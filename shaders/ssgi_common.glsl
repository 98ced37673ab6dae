// Declarations and helpers shared by the SSGI compute shaders (shared/ssgi.h lists them).
// Every length test is relative (to the scene radius or the view distance), so a scene
// scaled by 0.01 or 100 gives the same image.
#ifndef VOLTEX_SSGI_COMMON_GLSL
#define VOLTEX_SSGI_COMMON_GLSL
#extension GL_EXT_samplerless_texture_functions : require
#include "shared/frame.h"
#include "shared/ssgi.h"

const float PI = 3.14159265358979;

layout(local_size_x = VOLTEX_SSGI_WORKGROUP, local_size_y = VOLTEX_SSGI_WORKGROUP) in;
layout(std140, set = 0, binding = VOLTEX_BINDING_SSGI_FRAME) uniform FrameBlock { FrameUniform frame; };
layout(push_constant) uniform Push { SsgiPushConstants pc; };

// How much a neighbour q belongs to the same surface as p, for the depth/normal-aware
// filters: its distance from p's tangent plane relative to p's view distance (depth edges),
// and the agreement of the normals (creases).
float geometryWeight(vec3 p, vec3 n, vec3 q, vec3 nq) {
    float viewDistance = max(length(frame.cameraPos.xyz - p), 1e-30);
    float planeDistance = abs(dot(n, q - p)) / viewDistance;
    float planeWeight = clamp(1.0 - planeDistance / 0.01, 0.0, 1.0);
    float c = max(dot(n, nq), 0.0);
    c *= c;
    c *= c;
    float normalWeight = c * c;  // cos^8
    return planeWeight * normalWeight;
}

#endif
