#version 460
#extension GL_GOOGLE_include_directive : require
// SSGI 4/4, upsample: trace resolution -> full resolution. Each output pixel blends the 2x2
// trace texels around it with bilinear weights times geometryWeight() against its own
// G-buffer position and normal, so AO and indirect light do not bleed across depth edges
// or creases. Where no neighbour matches (a thin feature the trace never sampled), the
// best-matching one is taken, and failing that the pixel is left open (AO 1, no indirect).
#include "ssgi_common.glsl"

layout(set = 0, binding = VOLTEX_BINDING_SSGI_GBUFFER_POSITION) uniform texture2D gPosition;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_GBUFFER_NORMAL) uniform texture2D gNormal;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_POSITION, rgba32f) uniform readonly image2D tPosition;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_NORMAL, rgba16f) uniform readonly image2D tNormal;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_SOURCE, rgba16f) uniform readonly image2D source;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_TARGET, rgba16f) uniform writeonly image2D target;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(target)))) return;
    vec4 p4 = texelFetch(gPosition, p, 0);
    if (p4.w == 0.0) {
        imageStore(target, p, vec4(0.0, 0.0, 0.0, 1.0));
        return;
    }
    vec3 n = normalize(texelFetch(gNormal, p, 0).xyz);
    ivec2 traceSize = imageSize(source);
    // Trace texel t holds full-res pixel t * divisor.
    vec2 f = vec2(p) / float(pc.config.w);
    ivec2 base = ivec2(floor(f));
    vec2 frac = f - vec2(base);
    vec4 sum = vec4(0.0), best = vec4(0.0, 0.0, 0.0, 1.0);
    float weight = 0.0, bestWeight = 0.05;
    for (int j = 0; j <= 1; ++j)
        for (int i = 0; i <= 1; ++i) {
            ivec2 t = min(base + ivec2(i, j), traceSize - 1);
            float bilinear = (i == 0 ? 1.0 - frac.x : frac.x) * (j == 0 ? 1.0 - frac.y : frac.y);
            vec4 t4 = imageLoad(tPosition, t);
            if (t4.w == 0.0) continue;
            float g = geometryWeight(p4.xyz, n, t4.xyz, imageLoad(tNormal, t).xyz);
            vec4 value = imageLoad(source, t);
            sum += value * (bilinear * g);
            weight += bilinear * g;
            if (g > bestWeight) {
                bestWeight = g;
                best = value;
            }
        }
    imageStore(target, p, weight > 1e-3 ? sum / weight : best);
}
