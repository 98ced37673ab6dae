// Soft shadow rays toward every shadowed light (docs/soft_shadows.md), shared by both RT
// variants: the light list, the sample sequence, the cone / spherical-cap sampling and the
// per-light loop. A variant defines traceOccluded() and includes this file: the rays, and so
// the raw visibility, are the same in both.
#include "shared/bindings.h"
#include "shared/shadow_lights.h"

layout(set = VOLTEX_SET_RT_GBUFFER, binding = VOLTEX_BINDING_RT_POSITION) uniform texture2D gPosition;
layout(set = VOLTEX_SET_RT_GBUFFER, binding = VOLTEX_BINDING_RT_NORMAL) uniform texture2D gNormal;
layout(set = VOLTEX_SET_SOFT_DATA, binding = VOLTEX_BINDING_SOFT_OUTPUT, rg16f) uniform writeonly image2DArray softOut;
layout(std140, set = VOLTEX_SET_SOFT_DATA, binding = VOLTEX_BINDING_SOFT_LIGHTS) uniform ShadowLightsBlock {
    ShadowLightsUniform shadowLights;
};

#include "shadow_sampling.glsl"

// Every light's layer for pixel px. Background: fully visible (nothing to shadow).
void writeSoftShadows(ivec2 px) {
    vec4 position = texelFetch(gPosition, px, 0);
    uint lights = shadowLights.counts.x;
    if (position.w == 0.0) {
        for (uint i = 0u; i < lights; ++i) imageStore(softOut, ivec3(px, i), vec4(1.0, 0.0, 0.0, 0.0));
        return;
    }
    vec3 n = normalize(texelFetch(gNormal, px, 0).xyz);
    for (uint i = 0u; i < lights; ++i)
        imageStore(softOut, ivec3(px, i), vec4(lightVisibility(px, i, position.xyz, n), 0.0, 0.0));
}
