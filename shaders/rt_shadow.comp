#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#extension GL_EXT_ray_query : require
// Pass 3, RT shadow (ray-query variant): one shadow ray per G-buffer pixel, R8 mask out,
// 1 = lit, 0 = occluded.
#include "rt_shadow_common.glsl"

layout(local_size_x = VOLTEX_RT_SHADOW_WORKGROUP, local_size_y = VOLTEX_RT_SHADOW_WORKGROUP) in;
layout(set = VOLTEX_SET_RT_DATA, binding = VOLTEX_BINDING_RT_TLAS) uniform accelerationStructureEXT tlas;
#define VOLTEX_ALPHA_SCENE_SET VOLTEX_SET_RT_SCENE
#define VOLTEX_ALPHA_RAY_QUERY
#include "alpha_test.glsl"

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(u.width) || px.y >= int(u.height)) return;
    ShadowRay ray;
    float mask;
    if (rtShadowSetup(px, ray, mask)) {
        // Any hit that stops the ray will do: opaque geometry commits its own hits, alpha-tested
        // candidates are confirmed where their alpha reaches the cutoff (alpha_test.glsl).
        float hitT;
        mask = traceShadowRayQuery(ray.origin, ray.direction, kRayTMax, hitT) ? 0.0 : 1.0;
    }
    imageStore(rtShadowOut, px, vec4(mask));
}
