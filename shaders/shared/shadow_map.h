// Directional shadow map (PCF source, and the fallback when no ray tracing exists).
#ifndef VOLTEX_SHADOW_MAP_H
#define VOLTEX_SHADOW_MAP_H
#include "interop.h"

VOLTEX_BEGIN_NAMESPACE

struct ShadowUniform {
    mat4 lightViewProj;  // world -> light clip space, orthographic, fitted to the scene bounds
    vec4 params;         // x 1/resolution, y PCF kernel radius (texels), z normal offset (world),
                         // w constant depth bias (light clip-space depth units)
};
VOLTEX_ASSERT_SIZE(ShadowUniform, 80);

// Shadow map draw push constants: the instance's model matrix, and for alpha-tested draws
// instance = (scene instance, material, 1 if the mesh has COLOR_0, 0).
struct ShadowDrawPushConstants {
    mat4 model;
    uvec4 instance;
};
VOLTEX_ASSERT_SIZE(ShadowDrawPushConstants, 80);

VOLTEX_END_NAMESPACE
#endif
