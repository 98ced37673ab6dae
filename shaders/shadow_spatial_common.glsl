// The spatial filter's footprints and its 1D oriented filter, shared by its two stages
// (shadow_spatial_along.comp, shadow_spatial_across.comp).
#include "shadow_denoise_common.glsl"

const int kTaps = 10;           // per side
const float kMaxRadius = 32.0;  // pixels

// Footprints (Gaussian sigmas, pixels) across and along a penumbra `width` pixels wide, for
// a pixel with `history` accumulated frames and an orientation estimate of this `coherence`.
//   noise : what one sample per pixel needs, kNoise px, shrinking as 1/sqrt(history);
//   across: no more than a fraction of the penumbra's width (its ramp: wider would widen the
//           penumbra itself), that fraction larger while the history is short and noise,
//           not bias, dominates the error;
//   along : the noise footprint, but only where the orientation is coherent (an edge or a
//           line); elsewhere (a corner, noise) the across one, isotropically.
struct Footprint {
    float along, across, perpendicular;
};
const float kNoise = 5.0;
Footprint chooseFootprint(float width, float history, float coherence) {
    float h = max(history, 1.0);
    float noise = kNoise * inversesqrt(h);
    float fraction = mix(0.15, 0.25, 1.0 / h);
    Footprint f;
    f.across = min(min(noise, fraction * width), kMaxRadius);
    float alongNoise = 3.0 / h;
    f.along = min(mix(f.across, max(alongNoise, f.across), smoothstep(0.3, 0.7, coherence)), kMaxRadius);
    // How far from the line the along filter's taps may stray (rounded to pixels, or with
    // the orientation a little off): a small part of the penumbra's width, so that a
    // penumbra narrower than a pixel is averaged only along itself.
    f.perpendicular = clamp(0.25 * width, 0.1, 0.5);
    return f;
}

// Widest penumbra (pixels) of the 3x3 tiles around this workgroup's tile, for every light
// (a workgroup of either spatial stage is one tile and loops over the lights; stageAux holds
// the tiles), -1 where none of them holds a penumbra. The workgroup's invocations fetch 9
// texels per light between them and meet in shared memory (as float bits + 1: radii are >= 0,
// so the bits order as the floats and 0 stays "none"): one round of fetches for every light,
// not 9 texels per pixel per light, and most lights of most tiles stop right after it.
shared uint sWidestBits[VOLTEX_MAX_SHADOW_LIGHTS];
void loadWidestNearbyPenumbrae() {
    const uint threads = uint(VOLTEX_DENOISE_TILE * VOLTEX_DENOISE_TILE);
    uint t = gl_LocalInvocationIndex;
    for (uint l = t; l < uint(VOLTEX_MAX_SHADOW_LIGHTS); l += threads) sWidestBits[l] = 0u;
    barrier();
    ivec2 tilesSize = (ivec2(shadowLights.viewport.xy) + VOLTEX_DENOISE_TILE - 1) / VOLTEX_DENOISE_TILE;
    for (uint i = t; i < 9u * shadowLights.counts.x; i += threads) {
        uint layer = i / 9u, k = i % 9u;
        ivec2 tile = ivec2(gl_WorkGroupID.xy) + ivec2(int(k % 3u) - 1, int(k / 3u) - 1);
        if (all(greaterThanEqual(tile, ivec2(0))) && all(lessThan(tile, tilesSize))) {
            vec2 info = texelFetch(stageAux, ivec3(tile, int(layer)), 0).xy;
            if (info.y > 0.0) atomicMax(sWidestBits[layer], floatBitsToUint(max(info.x, 0.0)) + 1u);
        }
    }
    barrier();
}
// After loadWidestNearbyPenumbrae(); uniform per workgroup.
float widestNearbyPenumbra(uint layer) {
    uint bits = sWidestBits[layer];
    return bits == 0u ? -1.0 : uintBitsToFloat(bits - 1u);
}

// Gaussian filter of stageInput's x along the screen direction `dir` (unit) with `sigma`
// pixels; each tap is a whole pixel (one per pixel along dir's major axis, or every
// stride-th), weighted by its distance along dir, by its distance from the line
// (`sigmaPerp`: a tap rounded off the line samples the signal across it) and by geometry:
// only samples on the pixel's plane with a similar normal count -- the same normal where the
// light straddles the horizon (`sameFace`): there visibility follows the normal itself.
//
// `twoSided` > 0: the taps before and after the pixel are averaged apart, and where the two
// means disagree by more than that (more than noise and the penumbra's own slope explain),
// only the side that agrees with the pixel itself is kept -- an edge that ends or turns (a
// thin shadow's tip), or an umbra's border, is not averaged with the light beyond it.
float filterLine(ivec3 id, vec3 P, vec3 n, vec2 dir, float sigma, float sigmaPerp, bool sameFace, float twoSided) {
    float major = max(abs(dir.x), abs(dir.y));
    float stepLength = 1.0 / major;  // along dir per pixel of its major axis
    float radius = min(2.5 * sigma, kMaxRadius);
    float stride = max(1.0, ceil(radius / (stepLength * float(kTaps))));
    vec2 across = vec2(-dir.y, dir.x);
    float footprint = pixelFootprint(P);
    float center = texelFetch(stageInput, id, 0).x;
    vec2 sums = vec2(0.0), weights = vec2(0.0);  // before, after
    for (int k = -kTaps; k <= kTaps; ++k) {
        vec2 offset = dir * (float(k) * stride * stepLength);
        if (k == 0 || length(offset) > radius) continue;
        ivec2 d = ivec2(round(offset));
        ivec2 q = id.xy + d;
        if (!insideViewport(q)) continue;
        vec4 Pq = texelFetch(gPosition, q, 0);
        if (Pq.w == 0.0 || !withinReach(uint(id.z), Pq.xyz)) continue;
        vec3 nq = normalize(texelFetch(gNormal, q, 0).xyz);
        float s = dot(vec2(d), dir), t = dot(vec2(d), across);
        float plane = abs(dot(n, Pq.xyz - P));
        float facing = sameFace ? step(0.99999, dot(n, nq)) : smoothstep(0.8, 0.95, dot(n, nq));
        float w = exp(-0.5 * (s * s / (sigma * sigma) + t * t / (sigmaPerp * sigmaPerp))) *
                  exp(-plane / (footprint * (1.0 + 0.25 * length(vec2(d))))) * facing;
        int side = k < 0 ? 0 : 1;
        sums[side] += w * texelFetch(stageInput, ivec3(q, id.z), 0).x;
        weights[side] += w;
    }
    if (twoSided > 0.0 && min(weights.x, weights.y) > 0.0) {
        vec2 means = sums / weights;
        if (abs(means.x - means.y) > twoSided) {
            int keep = abs(means.x - center) <= abs(means.y - center) ? 0 : 1;
            return (center + sums[keep]) / (1.0 + weights[keep]);
        }
    }
    return (center + sums.x + sums.y) / (1.0 + weights.x + weights.y);
}
