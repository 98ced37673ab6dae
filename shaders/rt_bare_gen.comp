#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// voltex_bench: writes the RT shadow pass's ray for every pixel (dense, row-major), with the
// pass's own setup function, so the bare kernel traces bit-identical rays. Runs once per
// configuration, outside every timed region.
#include "rt_shadow_common.glsl"
#include "shared/rt_bare.h"

layout(local_size_x = VOLTEX_RT_SHADOW_WORKGROUP, local_size_y = VOLTEX_RT_SHADOW_WORKGROUP) in;
layout(std430, set = VOLTEX_SET_BARE_GEN, binding = VOLTEX_BINDING_BARE_GEN_RAYS) writeonly buffer Rays {
    BareRay rays[];
};

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(u.width) || px.y >= int(u.height)) return;
    ShadowRay ray;
    float mask;
    bool traced = rtShadowSetup(px, ray, mask);
    uint i = uint(px.y) * u.width + uint(px.x);
    rays[i].origin = vec4(ray.origin, traced ? 1.0 : 0.0);
    rays[i].direction = vec4(ray.direction, kRayTMax);
}
