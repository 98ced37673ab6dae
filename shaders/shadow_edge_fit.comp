#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Denoiser stage 4: the edge fit (docs/soft_shadows.md, "The edge fit"). The spatial stages
// average samples; across a ramp a fraction of a pixel wide that cannot tell where within it a
// pixel's centre lies, and on the first frames of any penumbra it is noise. But this frame's
// rays say more than their mean: each pixel's one ray went toward a known point of the light
// (the sample sequence is recomputed here), so whether it was blocked says on which side of
// the hard shadow's edge a known point of the receiver lies -- the point whose ray toward the
// light's centre passes where this ray met the occluder, P + t (e - (e.n / a.n) a) for the
// ray's offset e from the light's axis a, an occluder t away and the receiver's normal n.
// Those points of a window, lit or blocked, bound where a straight edge can run: for each of
// kAngles orientations every blocked point must lie on one side and every lit one on the
// other, which leaves an interval of offsets. Averaged over every edge that fits (uniformly
// over orientation and offset), the pixel's visibility is the light's profile across that
// edge at the pixel's centre: the disc's visible share at that signed distance from the edge,
// over the disc's extent along the edge's normal (the cone of directions projected onto the
// receiver). The largest window (radius 2..kMaxRadius) in which some edge fits is used: a
// longer edge is known better, a curving one fits only a small window. Where no edge fits,
// two parallel ones may (a thin occluder's shadow, or light through a gap: stripFit()); where
// neither does (a corner, noise) the filtered value stays.
//
// Where the light straddles the surface's horizon and no ray of the window met an occluder,
// visibility is the part of the light above the horizon, known exactly from the normal (a
// faceted sphere's terminator: constant per face, which its few samples per face estimate
// badly).
//
// Only with one ray per pixel per frame (`--shadow-rays 1`; with more the filtered mean is
// the better estimate). The fit replaces the filtered value while the pixel's history is
// short and fades out over kFitFrames frames (by then a still pixel's own samples know its
// visibility better). Input: this frame's raw (visibility, hit distance) per light; aux:
// this frame's accumulation (its history length); the output is the spatial stages' result,
// rewritten in place.
#include "shadow_denoise_common.glsl"
#include "shadow_sample_sequence.glsl"

layout(local_size_x = VOLTEX_DENOISE_TILE, local_size_y = VOLTEX_DENOISE_TILE) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rg16f) uniform image2DArray filtered;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_SIDE_OUTPUT, r32ui) uniform writeonly uimage2DArray labels;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_PREV_LABELS) uniform utexture2DArray previousLabels;

const int kMaxRadius = 4;     // the widest window: 9x9 pixels
const int kAngles = 64;       // edge orientations over the full turn (which side is lit, too)
const float kFitFrames = 16.0;
const int kSide = VOLTEX_DENOISE_TILE + 2 * kMaxRadius;
const int kTaps = (2 * kMaxRadius + 1) * (2 * kMaxRadius + 1);

// The tile and its halo: positions and normals once, per light the raw sample and the offset
// of its ray's direction from the light's axis (e = direction - axis; 0: no usable ray).
shared vec4 sPosition[kSide * kSide];  // w 0: background
shared vec3 sNormal[kSide * kSide];
shared vec2 sRaw[kSide * kSide];       // visibility, hit distance
shared vec3 sOffset[kSide * kSide];
shared uint sSeen;                     // bit 0 some lit sample, bit 1 some blocked one

int sharedIndex(ivec2 local) { return local.y * kSide + local.x; }

void loadGeometry() {
    ivec2 origin = ivec2(gl_WorkGroupID.xy) * VOLTEX_DENOISE_TILE - kMaxRadius;
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += gl_WorkGroupSize.x * gl_WorkGroupSize.y) {
        ivec2 q = origin + ivec2(int(i) % kSide, int(i) / kSide);
        bool inside = insideViewport(q);
        sPosition[i] = inside ? texelFetch(gPosition, q, 0) : vec4(0.0);
        sNormal[i] = inside ? normalize(texelFetch(gNormal, q, 0).xyz) : vec3(0.0, 0.0, 1.0);
    }
}

void loadLight(uint layer) {
    ivec2 origin = ivec2(gl_WorkGroupID.xy) * VOLTEX_DENOISE_TILE - kMaxRadius;
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += gl_WorkGroupSize.x * gl_WorkGroupSize.y) {
        ivec2 q = origin + ivec2(int(i) % kSide, int(i) / kSide);
        vec4 P = sPosition[i];
        sRaw[i] = vec2(1.0, 0.0);
        sOffset[i] = vec3(0.0);
        LightView v;
        if (P.w == 0.0 || !viewLight(layer, P.xyz, sNormal[i], v)) continue;
        vec2 raw = texelFetch(stageInput, ivec3(q, int(layer)), 0).xy;
        sRaw[i] = raw;
        atomicOr(sSeen, raw.x > 0.5 ? 1u : 2u);
        // A ray below the horizon was never traced (counted blocked, hit distance 0).
        vec3 dir = sampleDirection(q, layer, v, 0u, 1u, 0u);
        if (dot(sNormal[i], dir) > 0.0) sOffset[i] = dir - v.axis;
    }
}

// Integral of the disc's visible fraction F(u) = (acos(-u) + u sqrt(1 - u^2)) / pi, the
// profile of a uniform disc across a straight edge (u: the signed distance of the disc's
// centre beyond the edge, in radii), from -infinity to u.
float discProfile(float u) {
    u = clamp(u, -1.0, 1.0);
    return (acos(-u) + u * sqrt(1.0 - u * u)) / 3.14159265;
}
float discProfileIntegral(float u) {
    if (u >= 1.0) return u;
    if (u <= -1.0) return 0.0;
    float s = 1.0 - u * u;
    return (u * acos(-u) + sqrt(s) - s * sqrt(s) / 3.0) / 3.14159265;
}

// The part of the light above the horizon of a surface of normal n (no occluder): the
// disc's profile at the axis' height above the horizon, in the disc's radii.
float aboveHorizon(LightView v, vec3 n) {
    float na = dot(n, v.axis);
    float sinMax = sqrt(max(0.0, 1.0 - v.cosMax * v.cosMax));
    return discProfile(na / max(sinMax * sqrt(max(1.0 - na * na, 1e-12)), 1e-12));
}

// Whether a tap at Q with normal nQ, offset d pixels from the pixel, shows the pixel's
// surface (P, n): on its plane (within a tolerance growing with distance), with its normal.
bool sameSurface(vec4 Q, vec3 nQ, vec3 P, vec3 n, float footprint, ivec2 d) {
    return Q.w != 0.0 && dot(n, nQ) >= 0.99 && abs(dot(n, Q.xyz - P)) <= 0.05 * footprint * (1.0 + length(vec2(d)));
}
bool sameSurface(int i, vec3 P, vec3 n, float footprint, ivec2 d) {
    return sameSurface(sPosition[i], sNormal[i], P, n, footprint, d);
}

// The usable rays around the pixel being fitted, this frame's (points 0 .. kTaps - 1) and, where
// nothing moved, last frame's (kTaps .. 2 kTaps - 1, around where the pixel was), as points of
// its receiver's plane (2D, relative to the pixel's own surface point), and which of them were
// lit. Point j is tap j % kTaps, offset (k % kSide9 - kMaxRadius, k / kSide9 - kMaxRadius)
// from the pixel (its window's ring: the Chebyshev distance). A still surface's hard shadow is
// the same in both frames, and last frame's rays went toward other points of the light from
// other points of the surface: twice the constraints on where the edge runs.
const int kSide9 = 2 * kMaxRadius + 1;
const int kPoints = 2 * kTaps;
vec2 gPoint[kPoints];
uint gLit[(kPoints + 31) / 32], gUsable[(kPoints + 31) / 32];
int gPointCount;
bool tapBit(uint words[(kPoints + 31) / 32], int j) { return (words[j >> 5] & (1u << uint(j & 31))) != 0u; }
int tapRing(int j) {
    int k = j % kTaps;
    return max(abs(k % kSide9 - kMaxRadius), abs(k / kSide9 - kMaxRadius));
}
void addPoint(int j, vec2 point, bool lit) {
    gPoint[j] = point;
    gUsable[j >> 5] |= 1u << uint(j & 31);
    if (lit) gLit[j >> 5] |= 1u << uint(j & 31);
}
const float kHuge = 3.0e38;

// The mean over c in [lo, hi] of the disc's share below c, F(c / h) (h: the disc's half-extent
// along the edge's normal).
float meanProfile(float lo, float hi, float h) {
    return h * (discProfileIntegral(hi / h) - discProfileIntegral(lo / h)) / max(hi - lo, 1e-30);
}

// One straight edge: for each orientation m, every blocked point must project below the
// offset and every lit one above it. Per window radius r (Chebyshev rings 2 .. kMaxRadius)
// the offsets that fit, [l, u], weight the pixel's (the origin's) profile across them: the
// visible share at offset c is F(-c / h). -1 where no edge fits any window.
float halfPlaneFit(vec2 B1p, vec2 B2p, float extent) {
    float numerator[kMaxRadius + 1], denominator[kMaxRadius + 1];
    for (int r = 0; r <= kMaxRadius; ++r) numerator[r] = denominator[r] = 0.0;
    for (int a = 0; a < kAngles; ++a) {
        float theta = (float(a) + 0.5) * (kTwoPi / float(kAngles));
        vec2 m = vec2(cos(theta), sin(theta));
        // Per ring: the blocked points' largest projection, the lit ones' smallest; a window's
        // interval is over its rings.
        float lo[kMaxRadius + 1], hi[kMaxRadius + 1];
        for (int r = 0; r <= kMaxRadius; ++r) {
            lo[r] = -kHuge;
            hi[r] = kHuge;
        }
        for (int j = 0; j < gPointCount; ++j) {
            if (!tapBit(gUsable, j)) continue;
            int ring = tapRing(j);
            float s = dot(gPoint[j], m);
            if (tapBit(gLit, j)) hi[ring] = min(hi[ring], s);
            else lo[ring] = max(lo[ring], s);
        }
        float h = extent * length(vec2(dot(m, B1p), dot(m, B2p))) + 1e-30;
        float l = -kHuge, u = kHuge;
        for (int r = 0; r <= kMaxRadius; ++r) {
            l = max(l, lo[r]);
            u = min(u, hi[r]);
            // Both a lit and a blocked point within the window, and an edge between them.
            if (r < 2 || l <= -kHuge || u >= kHuge || u <= l) continue;
            numerator[r] += (u - l) * meanProfile(-u, -l, h);
            denominator[r] += u - l;
        }
    }
    for (int r = kMaxRadius; r >= 2; --r)
        if (denominator[r] > 0.0) return clamp(numerator[r] / denominator[r], 0.0, 1.0);
    return -1.0;
}

// Two parallel edges, where one does not fit: a thin occluder's shadow (blocked points inside
// a strip [c1, c2], lit ones outside it) or a gap's light (the other way round) -- a fence's
// bars, a slat. Per orientation the inside points' range [bmin, bmax] must hold no outside
// point; c1 then lies in [L1, bmin] and c2 in [bmax, L2], L1 and L2 the nearest outside points
// beyond it, and the pixel sees the share of the disc outside (or inside) the strip. Windows
// from radius kMaxRadius down to 1 (a bar's two edges are close); -1 where none fits.
float stripFit(vec2 B1p, vec2 B2p, float extent) {
    float numerator[kMaxRadius + 1], denominator[kMaxRadius + 1];
    for (int r = 0; r <= kMaxRadius; ++r) numerator[r] = denominator[r] = 0.0;
    for (int a = 0; a < kAngles; ++a) {
        float theta = (float(a) + 0.5) * (kTwoPi / float(kAngles));
        vec2 m = vec2(cos(theta), sin(theta));
        float h = extent * length(vec2(dot(m, B1p), dot(m, B2p))) + 1e-30;
        for (int litInside = 0; litInside < 2; ++litInside) {
            // The inside points' range per window (rings accumulated outward).
            float bmin[kMaxRadius + 1], bmax[kMaxRadius + 1], L1[kMaxRadius + 1], L2[kMaxRadius + 1];
            for (int r = 0; r <= kMaxRadius; ++r) {
                bmin[r] = L2[r] = kHuge;
                bmax[r] = L1[r] = -kHuge;
            }
            for (int j = 0; j < gPointCount; ++j) {
                if (!tapBit(gUsable, j) || int(tapBit(gLit, j)) != litInside) continue;
                float s = dot(gPoint[j], m);
                for (int r = tapRing(j); r <= kMaxRadius; ++r) {
                    bmin[r] = min(bmin[r], s);
                    bmax[r] = max(bmax[r], s);
                }
            }
            uint bad = 0u;  // bit r: an outside point within window r's inside range
            for (int j = 0; j < gPointCount; ++j) {
                if (!tapBit(gUsable, j) || int(tapBit(gLit, j)) == litInside) continue;
                float s = dot(gPoint[j], m);
                for (int r = tapRing(j); r <= kMaxRadius; ++r) {
                    if (s >= bmin[r] && s <= bmax[r]) bad |= 1u << uint(r);
                    else if (s < bmin[r]) L1[r] = max(L1[r], s);
                    else L2[r] = min(L2[r], s);
                }
            }
            for (int r = 1; r <= kMaxRadius; ++r) {
                if ((bad & (1u << uint(r))) != 0u || bmin[r] >= kHuge || L1[r] <= -kHuge || L2[r] >= kHuge) continue;
                float inside = meanProfile(bmax[r], L2[r], h) - meanProfile(L1[r], bmin[r], h);
                float w = (bmin[r] - L1[r]) * (L2[r] - bmax[r]);
                numerator[r] += w * (litInside == 1 ? inside : 1.0 - inside);
                denominator[r] += w;
            }
        }
    }
    for (int r = kMaxRadius; r >= 1; --r)
        if (denominator[r] > 0.0) return clamp(numerator[r] / denominator[r], 0.0, 1.0);
    return -1.0;
}

// The fitted visibility at the tile's pixel `c` (shared index coordinates), or -1 where no
// edge fits or the fit does not apply.
float fitVisibility(uint layer, ivec2 px, ivec2 c) {
    vec4 P = sPosition[sharedIndex(c)];
    vec3 n = sNormal[sharedIndex(c)];
    LightView v;
    if (!viewLight(layer, P.xyz, n, v)) return -1.0;
    float footprint = pixelFootprint(P.xyz);
    // Taps show this surface when on its plane (within a tolerance growing with distance)
    // with its normal.
    // The occluder's distance: the mean over the window's blocked rays that met one.
    vec2 hits = vec2(0.0);
    bool blockedNear = false;
    for (int j = 0; j < kTaps; ++j) {
        ivec2 d = ivec2(j % kSide9, j / kSide9) - kMaxRadius;
        int i = sharedIndex(c + d);
        vec2 raw = sRaw[i];
        if (raw.x > 0.5 || raw.y <= 0.0 || !sameSurface(i, P.xyz, n, footprint, d)) continue;
        hits += vec2(raw.y, 1.0);
        if (max(abs(d.x), abs(d.y)) <= 2) blockedNear = true;
    }
    if (straddlesHorizon(layer, P.xyz, n)) return hits.y == 0.0 ? aboveHorizon(v, n) : -1.0;
    if (!blockedNear) return -1.0;
    float t = hits.x / hits.y;

    // Each usable tap's edge point on the receiver's plane, relative to P.
    vec3 u1 = normalize(abs(n.z) < 0.9 ? cross(n, vec3(0.0, 0.0, 1.0)) : cross(n, vec3(1.0, 0.0, 0.0)));
    vec3 u2 = cross(n, u1);
    float an = dot(v.axis, n);
    for (int k = 0; k < gLit.length(); ++k) gLit[k] = gUsable[k] = 0u;
    for (int j = 0; j < kTaps; ++j) {
        ivec2 d = ivec2(j % kSide9, j / kSide9) - kMaxRadius;
        int i = sharedIndex(c + d);
        vec3 e = sOffset[i];
        if (e == vec3(0.0) || !sameSurface(i, P.xyz, n, footprint, d)) continue;
        vec3 q = sPosition[i].xyz - P.xyz + t * (e - (dot(e, n) / an) * v.axis);
        addPoint(j, vec2(dot(q, u1), dot(q, u2)), sRaw[i].x > 0.5);
    }
    // Last frame's, where its rays met this frame's geometry and light: the same sequence one
    // frame earlier, from last frame's surface points around where this pixel was.
    gPointCount = kTaps;
    uint params = shadowLights.lights[layer].params.y;
    if (shadowLights.rays.y != 0.0 && (params & VOLTEX_LIGHT_FLAG_RESET_HISTORY) == 0u &&
        (params >> VOLTEX_LIGHT_FRAMES_SHIFT) >= 1u) {
        gPointCount = kPoints;
        ivec2 was = ivec2(floor(vec2(px) + texelFetch(gMotion, px, 0).xy + 0.5));
        uint shift = 2u * (layer % uint(VOLTEX_DENOISE_LABELS_PER_TEXEL));
        for (int j = 0; j < kTaps; ++j) {
            ivec2 d = ivec2(j % kSide9, j / kSide9) - kMaxRadius;
            ivec2 q = was + d;
            if (!insideViewport(q)) continue;
            uint label = (texelFetch(previousLabels, ivec3(q, int(layer) / VOLTEX_DENOISE_LABELS_PER_TEXEL), 0).x >> shift) & 3u;
            if (label > 1u) continue;
            vec4 Q = texelFetch(gPrevPosition, q, 0);
            vec3 nQ = normalize(texelFetch(gPrevNormal, q, 0).xyz);
            LightView vQ;
            if (!sameSurface(Q, nQ, P.xyz, n, footprint, d) || !viewLight(layer, Q.xyz, nQ, vQ)) continue;
            vec3 e = sampleDirection(q, layer, vQ, 0u, 1u, 1u) - vQ.axis;
            vec3 point = Q.xyz - P.xyz + t * (e - (dot(e, n) / an) * v.axis);
            addPoint(kTaps + j, vec2(dot(point, u1), dot(point, u2)), label == 1u);
        }
    }
    // The disc's half-extent along an in-plane direction m: the cone's basis projected onto
    // the receiver along the axis, scaled by the occluder's distance.
    vec3 b1 = normalize(abs(v.axis.z) < 0.9 ? cross(v.axis, vec3(0.0, 0.0, 1.0)) : cross(v.axis, vec3(1.0, 0.0, 0.0)));
    vec3 b2 = cross(v.axis, b1);
    vec3 B1 = b1 - (dot(b1, n) / an) * v.axis, B2 = b2 - (dot(b2, n) / an) * v.axis;
    vec2 B1p = vec2(dot(B1, u1), dot(B1, u2)), B2p = vec2(dot(B2, u1), dot(B2, u2));
    float extent = t * sqrt(max(0.0, 1.0 - v.cosMax * v.cosMax));
    float fit = halfPlaneFit(B1p, B2p, extent);
    return fit >= 0.0 ? fit : stripFit(B1p, B2p, extent);
}

// One light over the workgroup's tile: this frame's rays loaded, and the fit blended into the
// filtered value at the pixel. Returns the pixel's ray label (VOLTEX_DENOISE_LABELS_NONE's 2
// where it traced no ray). Called in uniform control flow (the barriers).
uint fitLight(uint layer, ivec2 px, ivec2 c) {
    barrier();  // the last light's window is no longer read; the geometry is loaded
    if (gl_LocalInvocationIndex == 0u) sSeen = 0u;
    barrier();
    loadLight(layer);
    barrier();
    int i = sharedIndex(c);
    uint label = sOffset[i] == vec3(0.0) ? 2u : sRaw[i].x > 0.5 ? 1u : 0u;
    if (sSeen != 3u || !insideViewport(px) || sPosition[i].w == 0.0) return label;  // nothing to fit
    ivec3 id = ivec3(px, int(layer));
    float history = texelFetch(stageAux, id, 0).w;
    float weight = clamp(1.0 - (history - 1.0) / kFitFrames, 0.0, 1.0);
    if (weight <= 0.0) return label;
    float fit = fitVisibility(layer, px, c);
    if (fit >= 0.0) {
        float value = imageLoad(filtered, id).x;
        imageStore(filtered, id, vec4(mix(value, fit, weight), 0.0, 0.0, 0.0));
    }
    return label;
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    ivec2 c = ivec2(gl_LocalInvocationID.xy) + kMaxRadius;
    uint lights = shadowLights.counts.x;
    // The fit reads one ray per pixel; with more the filtered mean is the better estimate, and
    // next frame finds no labels.
    if (shadowLights.counts.y != 1u) {  // uniform
        for (uint l = 0u; l < lights && insideViewport(px); l += uint(VOLTEX_DENOISE_LABELS_PER_TEXEL))
            imageStore(labels, ivec3(px, int(l) / VOLTEX_DENOISE_LABELS_PER_TEXEL), uvec4(VOLTEX_DENOISE_LABELS_NONE));
        return;
    }
    loadGeometry();
    // The loop and its barriers are uniform per workgroup (the light count, hardLight(), sSeen).
    uint word = VOLTEX_DENOISE_LABELS_NONE;
    for (uint layer = 0u; layer < lights; ++layer) {
        uint shift = 2u * (layer % uint(VOLTEX_DENOISE_LABELS_PER_TEXEL));
        if (!hardLight(layer)) word = (word & ~(3u << shift)) | (fitLight(layer, px, c) << shift);
        if ((layer + 1u) % uint(VOLTEX_DENOISE_LABELS_PER_TEXEL) == 0u || layer + 1u == lights) {
            if (insideViewport(px))
                imageStore(labels, ivec3(px, int(layer) / VOLTEX_DENOISE_LABELS_PER_TEXEL), uvec4(word));
            word = VOLTEX_DENOISE_LABELS_NONE;
        }
    }
}
