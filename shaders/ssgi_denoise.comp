#version 460
#extension GL_GOOGLE_include_directive : require
// SSGI 3/4, denoise: a depth/normal-aware 5-tap blur along x (config.z = 0) or y (1) at
// trace resolution. Taps 1, 1, 1, 1 with half weight on the two ends: every 4-periodic
// pattern phase of the trace gets the same total weight, so the 4x4 slice/step pattern
// averages out exactly on flat regions.
#include "ssgi_common.glsl"

layout(set = 0, binding = VOLTEX_BINDING_SSGI_POSITION, rgba32f) uniform readonly image2D tPosition;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_NORMAL, rgba16f) uniform readonly image2D tNormal;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_SOURCE, rgba16f) uniform readonly image2D source;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_TARGET, rgba16f) uniform writeonly image2D target;

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    ivec2 isize = imageSize(target);
    if (any(greaterThanEqual(q, isize))) return;
    vec4 p4 = imageLoad(tPosition, q);
    if (p4.w == 0.0) {
        imageStore(target, q, vec4(0.0, 0.0, 0.0, 1.0));
        return;
    }
    vec3 n = imageLoad(tNormal, q).xyz;
    ivec2 axis = pc.config.z == 0u ? ivec2(1, 0) : ivec2(0, 1);
    vec4 sum = vec4(0.0);
    float weight = 0.0;
    for (int i = -2; i <= 2; ++i) {
        ivec2 t = q + axis * i;
        if (any(lessThan(t, ivec2(0))) || any(greaterThanEqual(t, isize))) continue;
        vec4 t4 = imageLoad(tPosition, t);
        if (t4.w == 0.0) continue;
        float w = (abs(i) == 2 ? 0.5 : 1.0) * geometryWeight(p4.xyz, n, t4.xyz, imageLoad(tNormal, t).xyz);
        sum += imageLoad(source, t) * w;
        weight += w;
    }
    imageStore(target, q, weight > 0.0 ? sum / weight : imageLoad(source, q));
}
