#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Denoiser stage 3, the spatial filter's first half: along the shadow's edge. Input: the
// temporal accumulation; aux: the tiles. Per pixel it finds
//   - the edge's orientation: the structure tensor of the accumulated visibility over a 7x7
//     window (6x6 cells of 2x2 gradients), and how coherent it is;
//   - the penumbra's width from the window's mean hit distance (the hit distance pre-blurred:
//     one frame's single ray is a noisy estimate, and a lit pixel has none of its own);
//   - two footprints: across the edge no wider than a fraction of the penumbra (wider would
//     widen the penumbra itself), along it as wide as the noise needs (visibility is nearly
//     constant along an edge, so that blur costs no sharpness). Both shrink as 1/sqrt(history).
// It filters along the edge (isotropically where the orientation is not coherent: noise, a
// corner) and writes (visibility, across footprint, edge normal); stage 4
// (shadow_spatial_across.comp) filters across the edge. Taps are weighted by plane distance and
// normal so no shadow leaks across a geometric edge. Tiles with no penumbra near them are
// written unfiltered straight to the denoised output, which stage 4 then leaves alone
// (and to this stage's output, which stage 4's taps from tiles nearby read): wholly lit and
// umbral regions stay exactly 1 and 0. One workgroup per tile loops over every light: a
// workgroup per tile and light cost more to launch than most of them had to do (most tiles
// of most lights only pass through).
#include "shadow_spatial_common.glsl"

layout(local_size_x = VOLTEX_DENOISE_TILE, local_size_y = VOLTEX_DENOISE_TILE) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rgba16f) uniform writeonly image2DArray filtered;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_SIDE_OUTPUT, rg16f) uniform writeonly image2DArray denoised;

const int kHalo = 3;  // the orientation window: 7x7 pixels around each pixel
const int kSide = VOLTEX_DENOISE_TILE + 2 * kHalo;
shared vec3 sAcc[kSide][kSide];  // (visibility, hit * occlusion, occlusion); visibility < 0: background

// World displacement of one pixel's step along screen direction dir on this surface: central
// differences of the G-buffer positions where both neighbours lie on the pixel's plane,
// one-sided where one does, face-on footprint where neither does.
vec3 axisStep(ivec2 px, vec3 P, vec3 n, ivec2 axis) {
    float tolerance = 2.0 * pixelFootprint(P);
    vec3 sum = vec3(0.0);
    float count = 0.0;
    for (int s = -1; s <= 1; s += 2) {
        ivec2 q = px + s * axis;
        if (!insideViewport(q)) continue;
        vec4 Pq = texelFetch(gPosition, q, 0);
        if (Pq.w == 0.0 || abs(dot(n, Pq.xyz - P)) > tolerance) continue;
        sum += float(s) * (Pq.xyz - P);
        count += 1.0;
    }
    return count > 0.0 ? sum / count : vec3(pixelFootprint(P), 0.0, 0.0);
}
vec3 surfaceStep(ivec2 px, vec3 P, vec3 n, vec2 dir) {
    return axisStep(px, P, n, ivec2(1, 0)) * dir.x + axisStep(px, P, n, ivec2(0, 1)) * dir.y;
}

// One light's pixel, the tile and its halo of that light in sAcc.
void filterAlong(ivec3 id, vec4 center, vec4 position, float widest) {
    uint layer = uint(id.z);
    if (position.w == 0.0 || !withinReach(layer, position.xyz)) {
        imageStore(filtered, id, vec4(center.x, 0.0, 1.0, 0.0));
        return;
    }
    ivec2 c = ivec2(gl_LocalInvocationID.xy) + kHalo;
    // Two orientation estimates over the window (background skipped): the gradient of the
    // Gaussian-blurred visibility (its first moment about the weighted mean: robust to the
    // noise of one sample per pixel, but zero at the middle of a thin line) and the structure
    // tensor of the 6x6 cells' 2x2 gradients (sees lines, but noise dominates it inside a wide
    // penumbra). Plus the Gaussian-weighted hit distance of the window's occluded samples.
    vec3 tensor = vec3(0.0);
    vec2 moment = vec2(0.0), offsetSum = vec2(0.0);
    float weightSum = 0.0, weightSq = 0.0, valueSum = 0.0;
    float hitSum = 0.0, occlusionSum = 0.0;
    for (int y = -kHalo; y <= kHalo; ++y)
        for (int x = -kHalo; x <= kHalo; ++x) {
            vec3 a = sAcc[c.y + y][c.x + x];
            vec2 o = vec2(x, y);
            float w = exp(-0.125 * dot(o, o));  // sigma 2 px
            if (a.x >= 0.0) {
                hitSum += w * a.y;
                occlusionSum += w * a.z;
                weightSum += w;
                weightSq += w * w * dot(o, o);
                valueSum += w * a.x;
                moment += w * a.x * o;
                offsetSum += w * o;
            }
            if (x == kHalo || y == kHalo) continue;
            float v00 = a.x, v10 = sAcc[c.y + y][c.x + x + 1].x;
            float v01 = sAcc[c.y + y + 1][c.x + x].x, v11 = sAcc[c.y + y + 1][c.x + x + 1].x;
            if (min(min(v00, v10), min(v01, v11)) < 0.0) continue;
            vec2 g = 0.5 * vec2(v10 + v11 - v00 - v01, v01 + v11 - v00 - v10);
            vec2 oc = o + 0.5;
            tensor += exp(-0.125 * dot(oc, oc)) * vec3(g.x * g.x, g.x * g.y, g.y * g.y);
        }
    float mean = valueSum / weightSum;
    vec2 gradient = moment - mean * offsetSum;  // sum w (v - mean) o
    // Its signal against the noise it would show from independent per-tap noise of variance
    // mean (1 - mean) / history (an upper bound: the samples are stratified over neighbours).
    float noiseVar = max(mean * (1.0 - mean), 0.01) / max(center.w, 1.0) * 0.5 * weightSq;
    float snr = length(gradient) * inversesqrt(noiseVar);
    // The structure tensor's dominant direction and coherence in [0, 1].
    float trace = tensor.x + tensor.z;
    float diff = sqrt((tensor.x - tensor.z) * (tensor.x - tensor.z) + 4.0 * tensor.y * tensor.y);
    float tensorCoherence = trace > 1e-6 ? diff / trace : 0.0;
    // The eigenvector of the larger eigenvalue; (0, 1) where that is the y axis exactly.
    vec2 e = vec2(tensor.x - tensor.z + diff, 2.0 * tensor.y);
    vec2 normal = dot(e, e) > 1e-12 ? normalize(e) : vec2(0.0, 1.0);
    float gradientCoherence = smoothstep(2.0, 4.0, snr);
    float coherence = tensorCoherence;
    if (gradientCoherence > 0.0 && gradientCoherence >= smoothstep(0.3, 0.7, tensorCoherence)) {
        normal = normalize(gradient);
        coherence = mix(0.3, 0.7, gradientCoherence);  // as chooseFootprint reads it
    }

    vec3 P = position.xyz;
    vec3 n = normalize(texelFetch(gNormal, id.xy, 0).xyz);
    // The penumbra's width in pixels across the edge: the world width over the world length of
    // one pixel's step along the edge's normal on screen (a surface seen at a grazing angle is
    // foreshortened along one screen direction). Where the light straddles the horizon the
    // partial visibility spans the whole face: as wide as the noise needs.
    float width = widest;
    if (occlusionSum > 0.05) {
        vec3 step = surfaceStep(id.xy, P, n, normal);
        width = penumbraWorld(layer, P, hitSum / occlusionSum) / max(length(step), 1e-12);
    }
    bool horizon = straddlesHorizon(layer, P, n);
    if (horizon) width = kMaxRadius * 8.0;
    Footprint f = chooseFootprint(width, center.w, coherence);
    vec2 tangent = vec2(-normal.y, normal.x);
    float value = center.x;
    if (f.along >= 0.5)
        value = filterLine(id, P, n, tangent, f.along, f.perpendicular, horizon, 0.35);
    imageStore(filtered, id, vec4(value, f.across, normal));
}

void main() {
    loadWidestNearbyPenumbrae();
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    bool inside = insideViewport(px);
    vec4 position = inside ? texelFetch(gPosition, px, 0) : vec4(0.0);
    ivec2 origin = ivec2(gl_WorkGroupID.xy) * VOLTEX_DENOISE_TILE - kHalo;
    for (uint layer = 0u; layer < shadowLights.counts.x; ++layer) {
        ivec3 id = ivec3(px, int(layer));
        float widest = hardLight(layer) ? -1.0 : widestNearbyPenumbra(layer);  // uniform per workgroup
        vec4 center = inside ? texelFetch(stageInput, id, 0) : vec4(1.0, 0.0, 0.0, 1.0);
        if (widest < 0.0) {
            if (inside) {
                imageStore(denoised, id, vec4(center.x, 0.0, 0.0, 0.0));
                // Stage 4 skips this tile but its taps from tiles nearby may land here.
                imageStore(filtered, id, vec4(center.x, 0.0, 1.0, 0.0));
            }
            continue;
        }
        // The tile and its halo into shared memory (a workgroup's pixels share most of their
        // windows), once the last light's readers are done with it.
        barrier();
        for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += uint(VOLTEX_DENOISE_TILE * VOLTEX_DENOISE_TILE)) {
            ivec2 local = ivec2(int(i) % kSide, int(i) / kSide);
            ivec2 q = origin + local;
            vec3 value = vec3(-1.0, 0.0, 0.0);
            if (insideViewport(q) && texelFetch(gPosition, q, 0).w != 0.0) value = texelFetch(stageInput, ivec3(q, id.z), 0).xyz;
            sAcc[local.y][local.x] = value;
        }
        barrier();
        if (inside) filterAlong(id, center, position, widest);
    }
}
