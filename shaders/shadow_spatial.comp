#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Denoiser stages 3 and 4, the spatial filter, separable: horizontal (input: the temporal
// accumulation, aux: the tiles; writes visibility and the footprint it chose) then vertical
// (input: the horizontal result, reusing its footprint). The footprint is the widest
// penumbra of the 3x3 tiles around the pixel, narrowed as the pixel's history grows (more
// frames, less spatial help needed). Taps are weighted by a Gaussian and by geometry: only
// samples on the pixel's plane with a similar normal count, so no shadow leaks across a
// geometric edge. Tiles with no penumbra near them are copied unfiltered.
#include "shadow_denoise_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rg16f) uniform writeonly image2DArray filtered;
layout(push_constant) uniform SpatialPush {
    uint vertical;  // 0: horizontal pass, 1: vertical pass
} pc;

const int kTaps = 8;            // per side
const float kMaxRadius = 32.0;  // pixels

// The footprint: half the penumbra's width (its ramp, no wider: more would widen the
// penumbra itself), but no wider than the noise needs -- about 8 px for one sample per pixel,
// shrinking as 1/sqrt(history) as frames accumulate. A penumbra narrower than a pixel (a
// near-point light) is left unfiltered: blurring it would only widen the edge. The width comes
// from the pixel's own mean hit distance where it has seen occluders, else from the widest
// penumbra among the 3x3 tiles around it (a lit pixel at a penumbra's outer edge). Returns 0
// where no tile nearby holds a penumbra.
float chooseRadius(ivec2 px, uint layer, vec4 acc, vec3 P) {
    ivec2 tile = px / VOLTEX_DENOISE_TILE;
    ivec2 tilesSize = (ivec2(shadowLights.viewport.xy) + VOLTEX_DENOISE_TILE - 1) / VOLTEX_DENOISE_TILE;
    float widest = -1.0;  // no penumbra near
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
            ivec2 t = tile + ivec2(x, y);
            if (any(lessThan(t, ivec2(0))) || any(greaterThanEqual(t, tilesSize))) continue;
            vec2 info = texelFetch(stageAux, ivec3(t, int(layer)), 0).xy;
            if (info.y > 0.0) widest = max(widest, info.x);
        }
    if (widest < 0.0) return 0.0;
    float width = acc.z > 0.05 ? penumbraPixels(layer, P, acc.y / acc.z) : widest;
    float radius = min(min(0.3 * width, 6.0 * inversesqrt(acc.w)), kMaxRadius);
    return radius < 0.5 ? 0.0 : radius;
}

void main() {
    ivec3 id = ivec3(gl_GlobalInvocationID);
    if (!insideViewport(id.xy) || uint(id.z) >= shadowLights.counts.x) return;
    vec4 center = texelFetch(stageInput, id, 0);
    vec4 position = texelFetch(gPosition, id.xy, 0);
    float radius = pc.vertical != 0u ? center.y : 0.0;
    if (position.w != 0.0 && pc.vertical == 0u && !hardLight(id.z))
        radius = chooseRadius(id.xy, uint(id.z), center, position.xyz);
    if (position.w != 0.0 && !withinReach(uint(id.z), position.xyz)) radius = 0.0;
    if (radius == 0.0) {
        imageStore(filtered, id, vec4(center.x, 0.0, 0.0, 0.0));
        return;
    }
    vec3 P = position.xyz;
    vec3 n = normalize(texelFetch(gNormal, id.xy, 0).xyz);
    float footprint = pixelFootprint(P);
    ivec2 axis = pc.vertical != 0u ? ivec2(0, 1) : ivec2(1, 0);
    float step = max(1.0, radius / float(kTaps));
    float sigma = 0.5 * radius;
    float sum = center.x, weights = 1.0;
    for (int k = -kTaps; k <= kTaps; ++k) {
        float offset = float(k) * step;
        if (k == 0 || abs(offset) > radius) continue;
        ivec2 q = id.xy + axis * int(round(offset));
        if (!insideViewport(q)) continue;
        vec4 Pq = texelFetch(gPosition, q, 0);
        if (Pq.w == 0.0 || !withinReach(uint(id.z), Pq.xyz)) continue;
        vec3 nq = normalize(texelFetch(gNormal, q, 0).xyz);
        float plane = abs(dot(n, Pq.xyz - P));
        float w = exp(-0.5 * offset * offset / (sigma * sigma)) *
                  exp(-plane / (footprint * (1.0 + 0.25 * abs(offset)))) *
                  smoothstep(0.8, 0.95, dot(n, nq));
        sum += w * texelFetch(stageInput, ivec3(q, id.z), 0).x;
        weights += w;
    }
    imageStore(filtered, id, vec4(sum / weights, radius, 0.0, 0.0));
}
