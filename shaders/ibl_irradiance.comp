#version 460
#extension GL_GOOGLE_include_directive : require
// IBL precompute 3: irradiance cube. Stores E(n) / pi, the cosine-weighted mean radiance,
// so the lighting pass multiplies it by the diffuse albedo and nothing else.
//
// A deterministic Riemann sum over every texel of one small environment mip (16x16x6 =
// 1536 texels, each with its exact solid angle) rather than Monte Carlo: irradiance is
// smooth, so this is noise-free and accurate to well under 1% (tests/gpu/test_ibl.cpp
// checks it against closed forms). Each workgroup stages 64 source texels at a time in
// shared memory, so a texel is fetched once per workgroup instead of once per thread. The
// sum is normalised by sum(cos * solid angle) (= pi up to discretisation), which makes a
// constant environment come out exact.
#include "shared/ibl.h"
#include "ibl_common.glsl"

#define TILE (VOLTEX_IBL_WORKGROUP * VOLTEX_IBL_WORKGROUP)

layout(local_size_x = VOLTEX_IBL_WORKGROUP, local_size_y = VOLTEX_IBL_WORKGROUP) in;
layout(set = 0, binding = VOLTEX_BINDING_IBL_SOURCE) uniform samplerCube environment;
layout(set = 0, binding = VOLTEX_BINDING_IBL_TARGET, rgba16f) uniform writeonly imageCube target;
layout(push_constant) uniform Push { IblPushConstants pc; };

shared vec4 tileDir[TILE];       // xyz unit direction, w solid angle
shared vec3 tileRadiance[TILE];

void main() {
    uvec3 id = gl_GlobalInvocationID;
    uint size = pc.config.y, sourceSize = pc.config.z;
    vec3 n = normalize(cubeDirection(id.z, texelCentre(id.xy, size)));
    uint texelCount = sourceSize * sourceSize * 6u;
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint base = 0u; base < texelCount; base += TILE) {
        uint t = base + gl_LocalInvocationIndex;
        if (t < texelCount) {
            uint face = t / (sourceSize * sourceSize), rest = t % (sourceSize * sourceSize);
            uvec2 xy = uvec2(rest % sourceSize, rest / sourceSize);
            vec3 dir = normalize(cubeDirection(face, texelCentre(xy, sourceSize)));
            tileDir[gl_LocalInvocationIndex] = vec4(dir, texelSolidAngle(xy, sourceSize));
            tileRadiance[gl_LocalInvocationIndex] = textureLod(environment, dir, pc.params.x).rgb;
        } else {
            tileDir[gl_LocalInvocationIndex] = vec4(0.0);
            tileRadiance[gl_LocalInvocationIndex] = vec3(0.0);
        }
        barrier();
        for (uint k = 0u; k < TILE; ++k) {
            float w = max(dot(n, tileDir[k].xyz), 0.0) * tileDir[k].w;
            sum += tileRadiance[k] * w;
            weight += w;
        }
        barrier();
    }
    if (id.x < size && id.y < size) imageStore(target, ivec3(id), vec4(sum / weight, 1.0));
}
