#version 460
#extension GL_GOOGLE_include_directive : require
// IBL precompute 4: one mip of the GGX-prefiltered radiance cube, the first half of the
// split sum (Karis 2013): sum(L(l) n.l) / sum(n.l) over l importance-sampled from GGX with
// n = v = r. Roughness = mip / (mips - 1); mip 0 (roughness 0) is the environment itself.
//
// Mip-filtered importance sampling (Colbert and Krivanek, GPU Gems 3 ch. 20): each sample
// reads the environment mip whose texel covers the sample's share of the lobe's solid
// angle, 1 / (N pdf), so 32-64 samples give a smooth result instead of fireflies.
#include "shared/ibl.h"
#include "ibl_common.glsl"

layout(local_size_x = VOLTEX_IBL_WORKGROUP, local_size_y = VOLTEX_IBL_WORKGROUP) in;
layout(set = 0, binding = VOLTEX_BINDING_IBL_SOURCE) uniform samplerCube environment;
layout(set = 0, binding = VOLTEX_BINDING_IBL_TARGET, rgba16f) uniform writeonly imageCube target;
layout(push_constant) uniform Push { IblPushConstants pc; };

void main() {
    uvec3 id = gl_GlobalInvocationID;
    uint size = pc.config.y;
    if (id.x >= size || id.y >= size) return;
    vec3 n = normalize(cubeDirection(id.z, texelCentre(id.xy, size)));
    float roughness = pc.params.x;
    if (roughness == 0.0) {
        imageStore(target, ivec3(id), vec4(textureLod(environment, n, 0.0).rgb, 1.0));
        return;
    }
    float alpha = roughness * roughness;
    uint count = pc.config.x;
    float texelSolidAngle0 = pc.params.y;
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint i = 0u; i < count; ++i) {
        vec3 h = importanceSampleGGX(hammersley(i, count), alpha, n);
        float NdotH = dot(n, h);
        vec3 l = 2.0 * NdotH * h - n;
        float NdotL = dot(n, l);
        if (NdotL <= 0.0) continue;
        // pdf(l) = D(h) (n.h) / (4 v.h), and v.h = n.h here.
        float pdf = distributionGGX(NdotH, alpha) * 0.25;
        float sampleSolidAngle = 1.0 / (float(count) * pdf + 1e-6);
        float lod = max(0.5 * log2(sampleSolidAngle / texelSolidAngle0) + 1.0, 0.0);
        sum += textureLod(environment, l, lod).rgb * NdotL;
        weight += NdotL;
    }
    imageStore(target, ivec3(id), vec4(sum / max(weight, 1e-6), 1.0));
}
