#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#extension GL_EXT_ray_query : require
// Soft RT shadows, ray-query variant: every light's visibility and hit distance per pixel.
#include "soft_shadow_common.glsl"

layout(local_size_x = VOLTEX_RT_SHADOW_WORKGROUP, local_size_y = VOLTEX_RT_SHADOW_WORKGROUP) in;
layout(set = VOLTEX_SET_SOFT_DATA, binding = VOLTEX_BINDING_SOFT_TLAS) uniform accelerationStructureEXT tlas;
#define VOLTEX_ALPHA_SCENE_SET VOLTEX_SET_RT_SCENE
#define VOLTEX_ALPHA_RAY_QUERY
#include "alpha_test.glsl"

bool traceOccluded(vec3 origin, vec3 dir, float tMax, out float hitT) {
    // Any hit that stops the ray will do (TerminateOnFirstHit, alpha-tested candidates
    // confirmed by alpha_test.glsl); its distance is the denoiser's estimate.
    return traceShadowRayQuery(origin, dir, tMax, hitT);
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(shadowLights.viewport.x) || px.y >= int(shadowLights.viewport.y)) return;
    writeSoftShadows(px);
}
