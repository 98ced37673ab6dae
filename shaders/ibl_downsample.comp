#version 460
#extension GL_GOOGLE_include_directive : require
// IBL precompute 2: environment mip m-1 -> mip m. Children are weighted by their solid
// angle, so each mip holds the true mean radiance over its texels and a small bright source
// (a sun in an HDR map) keeps its energy all the way down the chain.
#include "shared/ibl.h"
#include "ibl_common.glsl"

layout(local_size_x = VOLTEX_IBL_WORKGROUP, local_size_y = VOLTEX_IBL_WORKGROUP) in;
layout(set = 0, binding = VOLTEX_BINDING_IBL_SOURCE, rgba16f) uniform readonly imageCube source;
layout(set = 0, binding = VOLTEX_BINDING_IBL_TARGET, rgba16f) uniform writeonly imageCube target;
layout(push_constant) uniform Push { IblPushConstants pc; };

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= pc.config.y || id.y >= pc.config.y) return;
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint j = 0u; j < 2u; ++j)
        for (uint i = 0u; i < 2u; ++i) {
            uvec2 child = id.xy * 2u + uvec2(i, j);
            float w = texelSolidAngle(child, pc.config.z);
            sum += imageLoad(source, ivec3(child, id.z)).rgb * w;
            weight += w;
        }
    imageStore(target, ivec3(id), vec4(sum / weight, 1.0));
}
