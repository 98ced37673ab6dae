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
const int kAngles = 32;       // edge orientations over half a turn (5.6 degrees apart)
const float kFitFrames = 16.0;
const int kSide = VOLTEX_DENOISE_TILE + 2 * kMaxRadius;
const float kPi = 3.14159265;
const int kTaps = (2 * kMaxRadius + 1) * (2 * kMaxRadius + 1);

// The tile and its halo: positions and normals once, per light the raw sample and the offset
// of its ray's direction from the light's axis (e = direction - axis; only in tiles with both
// labels).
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

// A pixel's ray label from its raw sample: 1 lit, 0 blocked (a traced ray that met something
// has a hit distance), 2 no ray (background, beyond the light's reach, or below the horizon:
// those the soft pass counts 0 without tracing).
uint rayLabel(vec4 P, vec2 raw) { return P.w == 0.0 ? 2u : raw.x > 0.5 ? 1u : raw.y > 0.0 ? 0u : 2u; }
uint rayLabel(int i) { return rayLabel(sPosition[i], sRaw[i]); }

// This frame's raw samples of one light over the tile and its halo, and whether they hold both
// labels (sSeen); then, only where they do, each traced ray's offset from the light's axis.
// Must be called in uniform control flow: it ends with a barrier.
void loadLight(uint layer) {
    ivec2 origin = ivec2(gl_WorkGroupID.xy) * VOLTEX_DENOISE_TILE - kMaxRadius;
    const uint threads = gl_WorkGroupSize.x * gl_WorkGroupSize.y;
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += threads) {
        ivec2 q = origin + ivec2(int(i) % kSide, int(i) / kSide);
        vec2 raw = insideViewport(q) ? texelFetch(stageInput, ivec3(q, int(layer)), 0).xy : vec2(1.0, 0.0);
        sRaw[i] = raw;
        // Blocked here includes rays below the horizon: the terminator's faces are fitted too.
        if (sPosition[i].w != 0.0) atomicOr(sSeen, raw.x > 0.5 ? 1u : 2u);
    }
    barrier();
    if (sSeen != 3u) return;  // uniform
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += threads) {
        ivec2 q = origin + ivec2(int(i) % kSide, int(i) / kSide);
        sOffset[i] = vec3(0.0);
        LightView v;
        if (rayLabel(int(i)) < 2u && viewLight(layer, sPosition[i].xyz, sNormal[i], v))
            sOffset[i] = sampleDirection(q, layer, v, 0u, 1u, 0u) - v.axis;
    }
    barrier();
}

// Integral of the disc's visible fraction F(u) = (acos(-u) + u sqrt(1 - u^2)) / pi, the
// profile of a uniform disc across a straight edge (u: the signed distance of the disc's
// centre beyond the edge, in radii), from -infinity to u.
float discProfile(float u) {
    u = clamp(u, -1.0, 1.0);
    return (acos(-u) + u * sqrt(1.0 - u * u)) / kPi;
}
float discProfileIntegral(float u) {
    if (u >= 1.0) return u;
    if (u <= -1.0) return 0.0;
    float s = 1.0 - u * u;
    return (u * acos(-u) + sqrt(s) - s * sqrt(s) / 3.0) / kPi;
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

// The usable rays around the pixel being fitted, this frame's and, where nothing moved, last
// frame's (around where the pixel was), as points of its receiver's plane (2D, relative to the
// pixel's own surface point), and which of them were lit. A still surface's hard shadow is the
// same in both frames, and last frame's rays went toward other points of the light from other
// points of the surface: twice the constraints on where the edge runs. Stored ring by ring
// (the Chebyshev distance of their pixel from the pixel, or from where it was): ring r's
// points end at gRingEnd[r], so a window of radius r is the first gRingEnd[r] points.
const int kPoints = 2 * kTaps;
vec2 gPoint[kPoints];
uint gLit[(kPoints + 31) / 32];
int gRingEnd[kMaxRadius + 1];
int gPointCount;
vec3 gLitSum, gBlockedSum;  // the points' sums and counts, per label
bool isLit(int j) { return (gLit[j >> 5] & (1u << uint(j & 31))) != 0u; }
void addPoint(vec2 point, bool lit) {
    int j = gPointCount++;
    gPoint[j] = point;
    if (lit) gLit[j >> 5] |= 1u << uint(j & 31);
    if (lit) gLitSum += vec3(point, 1.0);
    else gBlockedSum += vec3(point, 1.0);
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
float halfPlaneFit(vec2 B1p, vec2 B2p, float extent, vec2 towardLit) {
    float numerator[kMaxRadius + 1], denominator[kMaxRadius + 1];
    for (int r = 0; r <= kMaxRadius; ++r) numerator[r] = denominator[r] = 0.0;
    // Every lit point projects beyond every blocked one along an edge's normal m, so m lies
    // within 90 degrees of the lit points' mean minus the blocked ones': half a turn around it.
    float theta0 = atan(towardLit.y, towardLit.x) - 0.5 * kPi;
    for (int a = 0; a < kAngles; ++a) {
        float theta = theta0 + (float(a) + 0.5) * (kPi / float(kAngles));
        vec2 m = vec2(cos(theta), sin(theta));
        float h = extent * length(vec2(dot(m, B1p), dot(m, B2p))) + 1e-30;
        // The blocked points' largest projection and the lit ones' smallest, over the window
        // as it grows ring by ring; once no edge fits, no larger window's does.
        float l = -kHuge, u = kHuge;
        int j = 0;
        for (int r = 0; r <= kMaxRadius; ++r) {
            for (; j < gRingEnd[r]; ++j) {
                float s = dot(gPoint[j], m);
                if (isLit(j)) u = min(u, s);
                else l = max(l, s);
            }
            if (u <= l) break;
            // Both a lit and a blocked point within the window, and an edge between them.
            if (r < 2 || l <= -kHuge || u >= kHuge) continue;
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
    // A strip along m is the one along -m: half a turn.
    for (int a = 0; a < kAngles; ++a) {
        float theta = (float(a) + 0.5) * (kPi / float(kAngles));
        vec2 m = vec2(cos(theta), sin(theta));
        float h = extent * length(vec2(dot(m, B1p), dot(m, B2p))) + 1e-30;
        for (int litInside = 0; litInside < 2; ++litInside) {
            // The inside points' range per window (rings accumulated outward).
            float bmin[kMaxRadius + 1], bmax[kMaxRadius + 1], L1[kMaxRadius + 1], L2[kMaxRadius + 1];
            for (int r = 0; r <= kMaxRadius; ++r) {
                bmin[r] = L2[r] = kHuge;
                bmax[r] = L1[r] = -kHuge;
            }
            int j = 0;
            for (int r = 0; r <= kMaxRadius; ++r) {
                if (r > 0) {
                    bmin[r] = bmin[r - 1];
                    bmax[r] = bmax[r - 1];
                }
                for (; j < gRingEnd[r]; ++j) {
                    if (int(isLit(j)) != litInside) continue;
                    float s = dot(gPoint[j], m);
                    bmin[r] = min(bmin[r], s);
                    bmax[r] = max(bmax[r], s);
                }
            }
            uint bad = 0u;  // bit r: an outside point within window r's inside range
            j = 0;
            for (int ring = 0; ring <= kMaxRadius; ++ring)
                for (; j < gRingEnd[ring]; ++j) {
                    if (int(isLit(j)) == litInside) continue;
                    float s = dot(gPoint[j], m);
                    for (int r = ring; r <= kMaxRadius; ++r) {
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
    // The occluder's distance: the mean over the window's blocked rays that met one. And
    // whether the pixel's 5x5 pixels hold both labels: every penumbra pixel's do but for the
    // widest penumbrae' middles, and most pixels of a tile an edge crosses do not.
    vec2 hits = vec2(0.0);
    bool blockedNear = false, litNear = false;
    for (int y = -kMaxRadius; y <= kMaxRadius; ++y)
        for (int x = -kMaxRadius; x <= kMaxRadius; ++x) {
            ivec2 d = ivec2(x, y);
            int i = sharedIndex(c + d);
            vec2 raw = sRaw[i];
            bool near = max(abs(x), abs(y)) <= 2;
            if ((raw.x <= 0.5 && raw.y <= 0.0) || (raw.x > 0.5 && !near) || !sameSurface(i, P.xyz, n, footprint, d))
                continue;
            if (raw.x > 0.5) {
                litNear = true;
                continue;
            }
            hits += vec2(raw.y, 1.0);
            blockedNear = blockedNear || near;
        }
    if (straddlesHorizon(layer, P.xyz, n)) return hits.y == 0.0 ? aboveHorizon(v, n) : -1.0;
    if (!blockedNear || !litNear) return -1.0;
    float t = hits.x / hits.y;

    // Each usable tap's edge point on the receiver's plane, relative to P.
    vec3 u1 = normalize(abs(n.z) < 0.9 ? cross(n, vec3(0.0, 0.0, 1.0)) : cross(n, vec3(1.0, 0.0, 0.0)));
    vec3 u2 = cross(n, u1);
    float an = dot(v.axis, n);
    for (int k = 0; k < gLit.length(); ++k) gLit[k] = 0u;
    gLitSum = gBlockedSum = vec3(0.0);
    gPointCount = 0;
    // Last frame's, where its rays met this frame's geometry and light: the same sequence one
    // frame earlier, from last frame's surface points around where this pixel was.
    uint params = shadowLights.lights[layer].params.y;
    bool previous = shadowLights.rays.y != 0.0 && (params & VOLTEX_LIGHT_FLAG_RESET_HISTORY) == 0u &&
                    (params >> VOLTEX_LIGHT_FRAMES_SHIFT) >= 1u;
    ivec2 was = ivec2(floor(vec2(px) + texelFetch(gMotion, px, 0).xy + 0.5));
    int labelLayer = int(layer) / VOLTEX_DENOISE_LABELS_PER_TEXEL;
    uint labelShift = 2u * (layer % uint(VOLTEX_DENOISE_LABELS_PER_TEXEL));
    for (int r = 0; r <= kMaxRadius; ++r) {
        for (int y = -r; y <= r; ++y)
            for (int x = -r; x <= r; ++x) {
                ivec2 d = ivec2(x, y);
                if (max(abs(x), abs(y)) != r) continue;
                int i = sharedIndex(c + d);
                if (rayLabel(i) == 2u || !sameSurface(i, P.xyz, n, footprint, d)) continue;
                vec3 e = sOffset[i];
                vec3 q = sPosition[i].xyz - P.xyz + t * (e - (dot(e, n) / an) * v.axis);
                addPoint(vec2(dot(q, u1), dot(q, u2)), sRaw[i].x > 0.5);
            }
        for (int y = -r; y <= r && previous; ++y)
            for (int x = -r; x <= r; ++x) {
                ivec2 d = ivec2(x, y);
                ivec2 q = was + d;
                if (max(abs(x), abs(y)) != r || !insideViewport(q)) continue;
                uint label = (texelFetch(previousLabels, ivec3(q, labelLayer), 0).x >> labelShift) & 3u;
                if (label > 1u) continue;
                vec4 Q = texelFetch(gPrevPosition, q, 0);
                vec3 nQ = normalize(texelFetch(gPrevNormal, q, 0).xyz);
                LightView vQ;
                if (!sameSurface(Q, nQ, P.xyz, n, footprint, d) || !viewLight(layer, Q.xyz, nQ, vQ)) continue;
                vec3 e = sampleDirection(q, layer, vQ, 0u, 1u, 1u) - vQ.axis;
                vec3 point = Q.xyz - P.xyz + t * (e - (dot(e, n) / an) * v.axis);
                addPoint(vec2(dot(point, u1), dot(point, u2)), label == 1u);
            }
        gRingEnd[r] = gPointCount;
    }
    // The disc's half-extent along an in-plane direction m: the cone's basis projected onto
    // the receiver along the axis, scaled by the occluder's distance.
    vec3 b1 = normalize(abs(v.axis.z) < 0.9 ? cross(v.axis, vec3(0.0, 0.0, 1.0)) : cross(v.axis, vec3(1.0, 0.0, 0.0)));
    vec3 b2 = cross(v.axis, b1);
    vec3 B1 = b1 - (dot(b1, n) / an) * v.axis, B2 = b2 - (dot(b2, n) / an) * v.axis;
    vec2 B1p = vec2(dot(B1, u1), dot(B1, u2)), B2p = vec2(dot(B2, u1), dot(B2, u2));
    float extent = t * sqrt(max(0.0, 1.0 - v.cosMax * v.cosMax));
    // A window of one label has no edge to fit (most pixels of a tile an edge crosses).
    if (gLitSum.z == 0.0 || gBlockedSum.z == 0.0) return -1.0;
    float fit = halfPlaneFit(B1p, B2p, extent, gLitSum.xy / gLitSum.z - gBlockedSum.xy / gBlockedSum.z);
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
    int i = sharedIndex(c);
    uint label = rayLabel(i);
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
