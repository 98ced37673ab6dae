#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#extension GL_EXT_ray_query : require
// Soft RT shadows, ray-query variant: every light's visibility and hit distance per pixel.
#include "soft_shadow_common.glsl"

layout(local_size_x = VOLTEX_RT_SHADOW_WORKGROUP, local_size_y = VOLTEX_RT_SHADOW_WORKGROUP) in;
layout(set = VOLTEX_SET_SOFT_DATA, binding = VOLTEX_BINDING_SOFT_TLAS) uniform accelerationStructureEXT tlas;

bool traceOccluded(vec3 origin, vec3 dir, float tMax, out float hitT) {
    // Any hit will do (TerminateOnFirstHit); its distance is the denoiser's estimate.
    rayQueryEXT rq;
    rayQueryInitializeEXT(rq, tlas, gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsOpaqueEXT, 0xFF, origin,
                          0.0, dir, tMax);
    while (rayQueryProceedEXT(rq)) {
    }
    bool hit = rayQueryGetIntersectionTypeEXT(rq, true) != gl_RayQueryCommittedIntersectionNoneEXT;
    hitT = hit ? rayQueryGetIntersectionTEXT(rq, true) : 0.0;
    return hit;
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(shadowLights.viewport.x) || px.y >= int(shadowLights.viewport.y)) return;
    writeSoftShadows(px);
}
