#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#extension GL_EXT_control_flow_attributes : require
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
// two parallel ones may (a thin occluder's shadow, or light through a gap: stripSums()); where
// neither does (a corner, noise) the filtered value stays.
//
// Where the light straddles the surface's horizon and no ray of the window met an occluder,
// visibility is the part of the light above the horizon, known exactly from the normal (a
// faceted sphere's terminator: constant per face, which its few samples per face estimate
// badly).
//
// Where nothing moved and the light did not change, last frame's rays are points too (their
// labels kept, 2 bits per light; their directions recomputed one frame back).
//
// Only with one ray per pixel per frame (`--shadow-rays 1`; with more the filtered mean is
// the better estimate) and penumbrae under kMaxFitWidth pixels face-on (wider ones the
// spatial stages resolve). The fit replaces the filtered value while the pixel's history is
// short and fades out over kFitFrames frames (by then a still pixel's own samples know its
// visibility better). Input: this frame's raw (visibility, hit distance) per light; aux:
// this frame's accumulation (its history length); last frame's ray labels (the temporal stage
// keeps them); the output is the spatial stages' result, rewritten in place.
//
// One workgroup per item of the temporal stage's work list (edge_fit.h): a tile and a light
// with a pixel to fit. Per item: the window loaded (loadGeometry(), loadLight()), each pixel
// prepared (prepareFit(): the gates, its usable taps), then the sweep shared out over the
// workgroup (kHalfChunks), then the strip fit for the pixels no straight edge fits.
#include "shadow_denoise_common.glsl"
#include "shadow_sample_sequence.glsl"
#include "shared/edge_fit.h"

// Four invocations per pixel of the 8x8 tile: the first 64 are the pixels; all of them load
// the window and sweep (kThreads items a round). With one per pixel a tile with many pixels to
// fit swept for many rounds while the rest of the GPU had finished (its time was the slowest
// tile's); four shorten them fourfold, and keep four times the warps resident.
const uint kPixels = VOLTEX_DENOISE_TILE * VOLTEX_DENOISE_TILE;
const uint kThreads = 4u * kPixels;
layout(local_size_x = kThreads) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rg16f) uniform image2DArray filtered;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_PREV_LABELS) uniform utexture2DArray previousLabels;
// The work list (edge_fit.h): one workgroup per item, a tile and a light.
layout(std430, set = 0, binding = VOLTEX_BINDING_DENOISE_FIT_LIST) readonly buffer EdgeFitList {
    EdgeFitListHeader header;
    uint items[];
} fitList;
ivec2 gTile;  // the item's tile
layout(constant_id = 1) const uint kRowGroups = VOLTEX_EDGE_FIT_ROW_GROUPS;  // (constant 0: none)

// The strip fit's widest window: 5x5 (a bar's two edges are close; on the 0.53-degree sun at
// 1080p wider windows changed no figure by 0.001, and cost half the stage on lavapipe).
const int kStripRadius = 2;
const int kMaxRadius = 4;        // the widest window: 9x9 pixels
const int kAngles = 32;          // edge orientations over half a turn (5.6 degrees apart)
const float kFitFrames = VOLTEX_EDGE_FIT_FRAMES;
// Penumbrae wider than this on screen (face-on: penumbraPixels()) are the spatial stages' own,
// which resolve them within the issue's targets; the fit is for the narrow ones they cannot.
const float kMaxFitWidth = 4.0;
const int kSide = VOLTEX_DENOISE_TILE + 2 * kMaxRadius;
const float kPi = 3.14159265;
const float kHuge = 3.0e38;

// The tile and its halo. Positions and normals once; per light each pixel's ray label (0
// blocked, 1 lit, 2 no ray) and, in tiles with both labels, its point on the receiver: where
// the ray toward the light's centre from there passes the point this pixel's ray met the
// occluder (or, lit, would have: the occluder distance from its neighbours), in world space --
// the same for every pixel that fits it. Last frame's too (labels, surface, points), over the
// same window shifted by the tile's motion, where last frame's rays are valid.
shared vec4 sPosition[kSide * kSide];  // w 0: background
shared uint sNormal[kSide * kSide];     // octahedral, packSnorm2x16 (normalOf())
shared vec2 sRaw[kSide * kSide];       // visibility, hit distance
shared uint sLabel[kSide * kSide];
shared vec3 sPoint[kSide * kSide];
shared vec4 sPrevPosition[kSide * kSide];
shared uint sPrevNormal[kSide * kSide];
shared uint sPrevLabel[kSide * kSide];
shared vec3 sPrevPoint[kSide * kSide];
shared uint sBoundary[kSide * kSide];  // bit 0: this frame's point can bound an edge, bit 1: last frame's
shared uint sSeen;                     // bit 0 some lit sample, bit 1 some blocked one
shared ivec2 sShift;                   // last frame's window: this tile's moved by this

int sharedIndex(ivec2 local) { return local.y * kSide + local.x; }

// Unit normals in 32 bits (octahedral): the window's normals at a third of vec3's shared memory.
uint packNormal(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 e = n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return packSnorm2x16(e);
}
vec3 unpackNormal(uint bits) {
    vec2 e = unpackSnorm2x16(bits);
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.xy += vec2(n.x >= 0.0 ? -t : t, n.y >= 0.0 ? -t : t);
    return normalize(n);
}
vec3 normalOf(int i) { return unpackNormal(sNormal[i]); }
vec3 prevNormalOf(int i) { return unpackNormal(sPrevNormal[i]); }

void loadGeometry() {
    ivec2 origin = gTile * VOLTEX_DENOISE_TILE - kMaxRadius;
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += kThreads) {
        ivec2 q = origin + ivec2(int(i) % kSide, int(i) / kSide);
        bool inside = insideViewport(q);
        sPosition[i] = inside ? texelFetch(gPosition, q, 0) : vec4(0.0);
        sNormal[i] = packNormal(inside ? normalize(texelFetch(gNormal, q, 0).xyz) : vec3(0.0, 0.0, 1.0));
    }
    if (gl_LocalInvocationIndex == 0u) {
        ivec2 centre = clamp(origin + kSide / 2, ivec2(0), ivec2(shadowLights.viewport.xy) - 1);
        sShift = ivec2(floor(texelFetch(gMotion, centre, 0).xy + 0.5));
    }
}

// Whether last frame's rays may be fitted with this frame's: they met this frame's geometry
// (nothing moved), the light did not change, and its sequence did not restart (last frame's
// directions are this one's one index back).
bool previousRaysValid(uint layer) {
    uint params = shadowLights.lights[layer].params.y;
    return shadowLights.rays.y != 0.0 && (params & VOLTEX_LIGHT_FLAG_RESET_HISTORY) == 0u &&
           (params >> VOLTEX_LIGHT_FRAMES_SHIFT) >= 1u;
}

// The point on the receiver (P, n) that a ray `framesBack` frames ago from pixel q stands for:
// P + t (e - (e.n / a.n) a), e its direction's offset from the light's axis a, t the occluder's
// distance (see the header).
vec3 edgePoint(ivec2 q, uint layer, vec3 P, vec3 n, float t, uint framesBack) {
    LightView v;
    if (!viewLight(layer, P, n, v)) return P;
    vec3 e = sampleDirection(q, layer, v, 0u, 1u, framesBack) - v.axis;
    return P + t * (e - (dot(e, n) / dot(v.axis, n)) * v.axis);
}

// This frame's raw samples of one light over the tile and its halo, and whether they hold both
// labels (sSeen); then, only where they do, the points (this frame's and last frame's). Called
// in uniform control flow; ends with a barrier.
void loadLight(uint layer) {
    ivec2 origin = gTile * VOLTEX_DENOISE_TILE - kMaxRadius;
    const uint threads = kThreads;
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += threads) {
        ivec2 q = origin + ivec2(int(i) % kSide, int(i) / kSide);
        vec2 raw = insideViewport(q) ? texelFetch(stageInput, ivec3(q, int(layer)), 0).xy : vec2(1.0, 0.0);
        sRaw[i] = raw;
        sLabel[i] = rayLabel(sPosition[i], raw);
        // Blocked here includes rays below the horizon: the terminator's faces are fitted too.
        if (sPosition[i].w != 0.0) atomicOr(sSeen, raw.x > 0.5 ? 1u : 2u);
    }
    barrier();
    if (sSeen != 3u) return;  // uniform
    bool previous = previousRaysValid(layer);
    int labelLayer = int(layer) / VOLTEX_DENOISE_LABELS_PER_TEXEL;
    uint labelShift = 2u * (layer % uint(VOLTEX_DENOISE_LABELS_PER_TEXEL));
    // A ray whose light straddles its surface's horizon maps to no point of it (a.n near 0
    // sends the point to infinity): no ray, for the fit.
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += threads)
        if (sLabel[i] < 2u && straddlesHorizon(layer, sPosition[i].xyz, normalOf(int(i)))) sLabel[i] = 2u;
    barrier();
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += threads) {
        ivec2 local = ivec2(int(i) % kSide, int(i) / kSide);
        // The occluder's distance: the ray's own hit, or for a lit ray its 5x5's mean (kept in
        // sRaw[i].y, which for a lit ray is no hit: nothing else reads it).
        float t = sRaw[i].y;
        if (sLabel[i] == 1u) {
            vec2 hits = vec2(0.0);
            for (int y = -2; y <= 2; ++y)
                for (int x = -2; x <= 2; ++x) {
                    ivec2 l = clamp(local + ivec2(x, y), ivec2(0), ivec2(kSide - 1));
                    if (sLabel[sharedIndex(l)] == 0u) hits += vec2(sRaw[sharedIndex(l)].y, 1.0);
                }
            t = hits.y > 0.0 ? hits.x / hits.y : 0.0;
            sRaw[i].y = t;
        }
        // Last frame's: its occluder distance is unknown (only labels are kept); this frame's
        // here stands for it (the same place, give or take the motion).
        ivec2 p = origin + local + sShift;
        sPrevLabel[i] = 2u;
        if (previous && t > 0.0 && insideViewport(p)) {
            uint label = (texelFetch(previousLabels, ivec3(p, labelLayer), 0).x >> labelShift) & 3u;
            vec4 Q = texelFetch(gPrevPosition, p, 0);
            vec3 nQ = normalize(texelFetch(gPrevNormal, p, 0).xyz);
            sPrevPosition[i] = Q;
            sPrevNormal[i] = packNormal(nQ);
            if (label < 2u && Q.w != 0.0 && !straddlesHorizon(layer, Q.xyz, nQ)) sPrevLabel[i] = label;
        }
    }
    barrier();
    // Which points can bound an edge at all (sBoundary): those with a point of another label
    // (the same frame's) within 2 pixels. A point deeper inside its label's region lies behind
    // its neighbours along every orientation that fits, by more than the points' offsets from
    // their pixels (a fraction of the penumbra) can undo, so the largest blocked and the
    // smallest lit projections are the boundary's. Measured (the 0.53-degree sun at 1080p): the
    // same figures to 0.001; within 1 pixel the first frame's leaks grew from 0.11% to 0.13%
    // (offsets at grazing angles reach past a neighbour).
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += threads) {
        ivec2 local = ivec2(int(i) % kSide, int(i) / kSide);
        uint own = sLabel[i], prevOwn = sPrevLabel[i], flags = 0u;
        for (int y = -2; y <= 2; ++y)
            for (int x = -2; x <= 2; ++x) {
                ivec2 l = local + ivec2(x, y);
                if (any(lessThan(l, ivec2(0))) || any(greaterThanEqual(l, ivec2(kSide)))) continue;
                if (sLabel[sharedIndex(l)] != own) flags |= 1u;
                if (sPrevLabel[sharedIndex(l)] != prevOwn) flags |= 2u;
            }
        sBoundary[i] = flags;
        // Only those need their points (the sample sequence recomputed, this frame's and last
        // frame's).
        ivec2 q = origin + local;
        if ((flags & 1u) != 0u && own < 2u) sPoint[i] = edgePoint(q, layer, sPosition[i].xyz, normalOf(int(i)), sRaw[i].y, 0u);
        if ((flags & 2u) != 0u && prevOwn < 2u)
            sPrevPoint[i] = edgePoint(q + sShift, layer, sPrevPosition[i].xyz, prevNormalOf(int(i)), sRaw[i].y, 1u);
    }
    barrier();
}

// The disc's visible fraction F(u) = (acos(-u) + u sqrt(1 - u^2)) / pi, the profile of a
// uniform disc across a straight edge (u: the signed distance of the disc's centre beyond the
// edge, in radii), and its integral from -infinity to u.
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
// The mean over c in [lo, hi] of the disc's share below c, F(c / h) (h: the disc's half-extent
// along the edge's normal).
float meanProfile(float lo, float hi, float h) {
    return h * (discProfileIntegral(hi / h) - discProfileIntegral(lo / h)) / max(hi - lo, 1e-30);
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

// The pixel's window: which of its 9x9 taps are usable points of its surface, this frame's
// (bits 0..80) and last frame's (81..161), in shared memory per pixel (the sweep's items read
// other pixels' windows). Taps are visited ring by ring (ring r: the Chebyshev distance r, the
// 8r pixels that a window of radius r adds), with the ring loops unrolled so that every
// per-ring value is a register; tap k of ring r is bit ringStart(r) + k.
const int kTaps = (2 * kMaxRadius + 1) * (2 * kMaxRadius + 1);
shared uint sUsable[kPixels][6];
int ringStart(int r) { return r == 0 ? 0 : (2 * r - 1) * (2 * r - 1); }
int ringTaps(int r) { return r == 0 ? 1 : 8 * r; }
ivec2 ringTap(int r, int k) {
    if (r == 0) return ivec2(0);
    int side = k / (2 * r), t = k - side * 2 * r;
    return side == 0 ? ivec2(-r + t, -r) : side == 1 ? ivec2(r, -r + t) : side == 2 ? ivec2(r - t, r) : ivec2(-r, r - t);
}
bool usable(uint pixel, int bit) { return (sUsable[pixel][bit >> 5] & (1u << uint(bit & 31))) != 0u; }

// The sweep is shared out: the pixels of a tile that need it are few (an edge crosses a tile in
// a band a few pixels wide), and one that must fall back to the strip fit costs eight times one
// that does not, so a pixel per invocation left most of each warp waiting. Instead the tile's
// pixels that need a fit take a slot, and every invocation takes an item: a slot's share of the
// orientations (kHalfChunks or kStripChunks of them per slot), in rounds of kThreads items. An
// item's per-window sums go to sItemSums; the slot's pixel adds them up.
const uint kHalfChunks = 4u;    // 8 orientations an item: 16 slots a round
const uint kStripChunks = 32u;  // 1 orientation (both strip kinds) an item: 2 slots a round
shared uint sSlotPixel[kPixels];   // the pixel's index in the tile
shared vec2 sSlotFit[kPixels];     // its occluder distance and the half-turn's start angle
shared uint sSlots, sStripSlots;
shared uint sStripSlot[kPixels];   // strip slot -> slot
// Per window radius (numerator, denominator): the straight edge's 2..kMaxRadius, the strip's
// 1..kStripRadius, from index 0.
const int kSums = kMaxRadius - 1;
shared vec2 sItemSums[kThreads][kSums];

// Everything an item needs of its slot's pixel: where it is, its surface's plane (u1, u2) and
// the disc's half-extent along an in-plane direction m, h(m) = extent |(m.B1p, m.B2p)| (the
// cone's basis projected onto the receiver along the axis, scaled by the occluder's distance).
struct FitFrame {
    uint pixel;
    ivec2 c;  // its shared index coordinates
    vec3 P;   // its surface point, which projections are taken from
    vec3 u1, u2;
    vec2 B1p, B2p;
    float extent;
    float theta0;
};
FitFrame fitFrame(uint layer, uint slot) {
    FitFrame f;
    f.pixel = sSlotPixel[slot];
    f.c = ivec2(int(f.pixel) % VOLTEX_DENOISE_TILE, int(f.pixel) / VOLTEX_DENOISE_TILE) + kMaxRadius;
    f.P = sPosition[sharedIndex(f.c)].xyz;
    vec3 n = normalOf(sharedIndex(f.c));
    float t = sSlotFit[slot].x;
    f.theta0 = sSlotFit[slot].y;
    LightView v;
    viewLight(layer, f.P, n, v);  // true: the slot was taken after it was
    f.u1 = normalize(abs(n.z) < 0.9 ? cross(n, vec3(0.0, 0.0, 1.0)) : cross(n, vec3(1.0, 0.0, 0.0)));
    f.u2 = cross(n, f.u1);
    float an = dot(v.axis, n);
    vec3 b1 = normalize(abs(v.axis.z) < 0.9 ? cross(v.axis, vec3(0.0, 0.0, 1.0)) : cross(v.axis, vec3(1.0, 0.0, 0.0)));
    vec3 b2 = cross(v.axis, b1);
    vec3 B1 = b1 - (dot(b1, n) / an) * v.axis, B2 = b2 - (dot(b2, n) / an) * v.axis;
    f.B1p = vec2(dot(B1, f.u1), dot(B1, f.u2));
    f.B2p = vec2(dot(B2, f.u1), dot(B2, f.u2));
    f.extent = t * sqrt(max(0.0, 1.0 - v.cosMax * v.cosMax));
    return f;
}

// The in-plane unit vector at orientation `a` of a half turn starting at theta0.
vec3 orientation(FitFrame f, float theta0, int a, out vec2 m2) {
    float theta = theta0 + (float(a) + 0.5) * (kPi / float(kAngles));
    m2 = vec2(cos(theta), sin(theta));
    return m2.x * f.u1 + m2.y * f.u2;
}
// The disc's half-extent along m2 (FitFrame).
float halfExtent(FitFrame f, vec2 m2) { return f.extent * length(vec2(dot(m2, f.B1p), dot(m2, f.B2p))) + 1e-30; }

// One straight edge: for each orientation m (a unit vector of the plane, in world space),
// every blocked point must project below the offset and every lit one above it. Per window
// radius r (2 .. kMaxRadius) the offsets that fit, [l, u], weight the pixel's profile across
// them: the visible share at offset c is F(-c / h). An item's kHalfAngles orientations of the
// half turn from `a0`, side by side in registers (each point is read once for all of them);
// sums[r - 2] = (numerator, denominator).
const int kHalfAngles = kAngles / int(kHalfChunks);
void halfPlaneSums(FitFrame f, bool previous, int a0, out vec2 sums[kSums]) {
    [[unroll]] for (int r = 0; r < kSums; ++r) sums[r] = vec2(0.0);
    // Every lit point projects beyond every blocked one along an edge's normal, so it lies
    // within 90 degrees of the lit points' mean minus the blocked ones': half a turn around it.
    vec3 m[kHalfAngles];
    float base[kHalfAngles], l[kHalfAngles], u[kHalfAngles];
    [[unroll]] for (int j = 0; j < kHalfAngles; ++j) {
        vec2 m2;
        m[j] = orientation(f, f.theta0, a0 + j, m2);
        base[j] = dot(f.P, m[j]);
        // The blocked points' largest projection and the lit ones' smallest, over the window
        // as it grows ring by ring; once no edge fits, no larger window's does.
        l[j] = -kHuge;
        u[j] = kHuge;
    }
    [[unroll]] for (int r = 0; r <= kMaxRadius; ++r) {
        for (int k = 0; k < ringTaps(r); ++k) {
            int i = sharedIndex(f.c + ringTap(r, k));
            uint boundary = sBoundary[i];
            [[unroll]] for (int frame = 0; frame < 2; ++frame) {
                if ((boundary & (1u << frame)) == 0u ||
                    (frame == 0 ? !usable(f.pixel, ringStart(r) + k) : !previous || !usable(f.pixel, kTaps + ringStart(r) + k)))
                    continue;
                vec3 p = frame == 0 ? sPoint[i] : sPrevPoint[i];
                if ((frame == 0 ? sLabel[i] : sPrevLabel[i]) == 1u) {
                    [[unroll]] for (int j = 0; j < kHalfAngles; ++j) u[j] = min(u[j], dot(p, m[j]) - base[j]);
                } else {
                    [[unroll]] for (int j = 0; j < kHalfAngles; ++j) l[j] = max(l[j], dot(p, m[j]) - base[j]);
                }
            }
        }
        // Both a lit and a blocked point within the window, and an edge between them.
        if (r >= 2)
            [[unroll]] for (int j = 0; j < kHalfAngles; ++j)
                if (l[j] > -kHuge && u[j] < kHuge && u[j] > l[j]) {
                    vec2 m2;
                    orientation(f, f.theta0, a0 + j, m2);
                    sums[r - 2] += vec2((u[j] - l[j]) * meanProfile(-u[j], -l[j], halfExtent(f, m2)), u[j] - l[j]);
                }
    }
}

// Two parallel edges, where one does not fit: a thin occluder's shadow (blocked points inside
// a strip [c1, c2], lit ones outside it) or a gap's light (the other way round) -- a fence's
// bars, a slat. Per orientation the inside points' range [bmin, bmax] must hold no outside
// point; c1 then lies in [L1, bmin] and c2 in [bmax, L2], L1 and L2 the nearest outside points
// beyond it, and the pixel sees the share of the disc outside (or inside) the strip. Windows
// from radius kStripRadius down to 1. One orientation `a` of the
// half turn (a strip along m is the one along -m), both kinds of strip at once (index: the
// inside label); sums as halfPlaneSums().
void stripSums(FitFrame f, bool previous, int a, out vec2 sums[kSums]) {
    [[unroll]] for (int r = 0; r < kSums; ++r) sums[r] = vec2(0.0);
    vec2 m2;
    vec3 m = orientation(f, 0.0, a, m2);
    float base = dot(f.P, m);
    float h = halfExtent(f, m2);
    // Each label's range per window (rings accumulated outward): the inside range of the
    // strip whose inside holds that label.
    vec2 bmin[kStripRadius + 1], bmax[kStripRadius + 1], L1[kStripRadius + 1], L2[kStripRadius + 1];
    vec2 lo = vec2(kHuge), hi = vec2(-kHuge);
    [[unroll]] for (int r = 0; r <= kStripRadius; ++r) {
        for (int k = 0; k < ringTaps(r); ++k) {
            int i = sharedIndex(f.c + ringTap(r, k));
            uint boundary = sBoundary[i];
            [[unroll]] for (int frame = 0; frame < 2; ++frame) {
                if ((boundary & (1u << frame)) == 0u ||
                    (frame == 0 ? !usable(f.pixel, ringStart(r) + k) : !previous || !usable(f.pixel, kTaps + ringStart(r) + k)))
                    continue;
                float s = dot(frame == 0 ? sPoint[i] : sPrevPoint[i], m) - base;
                if ((frame == 0 ? sLabel[i] : sPrevLabel[i]) == 1u) {
                    lo.y = min(lo.y, s);
                    hi.y = max(hi.y, s);
                } else {
                    lo.x = min(lo.x, s);
                    hi.x = max(hi.x, s);
                }
            }
        }
        bmin[r] = lo;
        bmax[r] = hi;
        L1[r] = vec2(-kHuge);
        L2[r] = vec2(kHuge);
    }
    // Every point is outside the strip of the other label: bit r (x) / 8 + r (y), an outside
    // point within window r's inside range.
    uint bad = 0u;
    [[unroll]] for (int ring = 0; ring <= kStripRadius; ++ring)
        for (int k = 0; k < ringTaps(ring); ++k) {
            int i = sharedIndex(f.c + ringTap(ring, k));
            uint boundary = sBoundary[i];
            [[unroll]] for (int frame = 0; frame < 2; ++frame) {
                if ((boundary & (1u << frame)) == 0u ||
                    (frame == 0 ? !usable(f.pixel, ringStart(ring) + k) : !previous || !usable(f.pixel, kTaps + ringStart(ring) + k)))
                    continue;
                float s = dot(frame == 0 ? sPoint[i] : sPrevPoint[i], m) - base;
                // A lit point is outside the blocked strip (x), a blocked one outside the lit one (y).
                int kind = (frame == 0 ? sLabel[i] : sPrevLabel[i]) == 1u ? 0 : 1;
                [[unroll]] for (int r = ring; r <= kStripRadius; ++r) {
                    float b0 = kind == 0 ? bmin[r].x : bmin[r].y, b1 = kind == 0 ? bmax[r].x : bmax[r].y;
                    if (s >= b0 && s <= b1) bad |= 1u << uint(8 * kind + r);
                    else if (s < b0) {
                        if (kind == 0) L1[r].x = max(L1[r].x, s);
                        else L1[r].y = max(L1[r].y, s);
                    } else {
                        if (kind == 0) L2[r].x = min(L2[r].x, s);
                        else L2[r].y = min(L2[r].y, s);
                    }
                }
            }
        }
    [[unroll]] for (int r = 1; r <= kStripRadius; ++r)
        [[unroll]] for (int kind = 0; kind < 2; ++kind) {
            float b0 = kind == 0 ? bmin[r].x : bmin[r].y, b1 = kind == 0 ? bmax[r].x : bmax[r].y;
            float l1 = kind == 0 ? L1[r].x : L1[r].y, l2 = kind == 0 ? L2[r].x : L2[r].y;
            if ((bad & (1u << uint(8 * kind + r))) != 0u || b0 >= kHuge || l1 <= -kHuge || l2 >= kHuge) continue;
            float inside = meanProfile(b1, l2, h) - meanProfile(l1, b0, h);
            float weight = (b0 - l1) * (l2 - b1);
            sums[r - 1] += vec2(weight * (kind == 1 ? inside : 1.0 - inside), weight);
        }
}

// The fitted visibility over a slot's items' sums (`items` of them from sItemSums[first], window
// radius r at index r - minRadius): the largest window (radius maxRadius down to minRadius)
// some edge fits; -1 where none does.
float combineSums(uint first, uint items, int minRadius, int maxRadius) {
    vec2 sums[kSums];
    [[unroll]] for (int r = 0; r < kSums; ++r) sums[r] = vec2(0.0);
    for (uint k = 0u; k < items; ++k)
        [[unroll]] for (int r = 0; r < kSums; ++r) sums[r] += sItemSums[first + k][r];
    for (int r = maxRadius; r >= minRadius; --r)
        if (sums[r - minRadius].y > 0.0) return clamp(sums[r - minRadius].x / sums[r - minRadius].y, 0.0, 1.0);
    return -1.0;
}

// The pixel's part before the sweep: its window's usable taps, and where the fit applies with
// no sweep (the terminator) or not at all. Returns the visibility where that decides it (-1:
// the fit does not apply), or -2 with `slot` taken for the sweep.
float prepareFit(uint layer, ivec2 c, out uint slot) {
    slot = 0u;
    vec4 P = sPosition[sharedIndex(c)];
    vec3 n = normalOf(sharedIndex(c));
    LightView v;
    if (!viewLight(layer, P.xyz, n, v)) return -1.0;
    float footprint = pixelFootprint(P.xyz);
    // A face the light straddles, none of whose rays met an occluder: the part above the horizon
    // (its rays carry no point, but still show an occluder).
    if (straddlesHorizon(layer, P.xyz, n)) {
        bool occluded = false;
        [[unroll]] for (int r = 0; r <= kMaxRadius; ++r)
            for (int k = 0; k < ringTaps(r); ++k) {
                ivec2 d = ringTap(r, k);
                int i = sharedIndex(c + d);
                occluded = occluded || (sRaw[i].x <= 0.5 && sRaw[i].y > 0.0 &&
                                        sameSurface(sPosition[i], normalOf(i), P.xyz, n, footprint, d));
            }
        return occluded ? -1.0 : aboveHorizon(v, n);
    }
    // Only next to the edge: both labels within the 3x3 (of any surface; most pixels of a
    // listed tile have not). Pixels farther out (within the 5x5, as before) took
    // a third more of the stage's work on lavapipe and changed the 0.53-degree sun at 1080p by
    // under 0.001 (the first frame's leaks 0.102% -> 0.109%).
    uint seen = 0u;
    [[unroll]] for (int r = 0; r <= 1; ++r)
        for (int k = 0; k < ringTaps(r); ++k) {
            uint label = sLabel[sharedIndex(c + ringTap(r, k))];
            if (label < 2u) seen |= 1u << label;
        }
    if (seen != 3u) return -1.0;
    // The occluder's distance: the mean over the window's blocked rays that met one. And
    // whether the pixel's 5x5 pixels of its own surface hold both labels: every penumbra
    // pixel's do but for the widest penumbrae' middles. And which taps are usable points of
    // this surface, and the labels' centroids.
    bool previous = previousRaysValid(layer);
    [[unroll]] for (int k = 0; k < 6; ++k) sUsable[gl_LocalInvocationIndex][k] = 0u;
    vec2 hits = vec2(0.0);
    vec4 litSum = vec4(0.0), blockedSum = vec4(0.0);
    bool blockedNear = false, litNear = false;
    [[unroll]] for (int r = 0; r <= kMaxRadius; ++r)
        for (int k = 0; k < ringTaps(r); ++k) {
            ivec2 d = ringTap(r, k);
            int bit = ringStart(r) + k, i = sharedIndex(c + d);
            uint label = sLabel[i];
            if (label < 2u && sameSurface(sPosition[i], normalOf(i), P.xyz, n, footprint, d)) {
                sUsable[gl_LocalInvocationIndex][bit >> 5] |= 1u << uint(bit & 31);
                // The centroids over the points that can bound an edge (the others have none).
                vec4 point = (sBoundary[i] & 1u) != 0u ? vec4(sPoint[i], 1.0) : vec4(0.0);
                if (label == 1u) {
                    litNear = litNear || r <= 2;
                    litSum += point;
                } else {
                    hits += vec2(sRaw[i].y, 1.0);
                    blockedNear = blockedNear || r <= 2;
                    blockedSum += point;
                }
            }
            bit += kTaps;
            if (previous && sPrevLabel[i] < 2u && sameSurface(sPrevPosition[i], prevNormalOf(i), P.xyz, n, footprint, d))
                sUsable[gl_LocalInvocationIndex][bit >> 5] |= 1u << uint(bit & 31);
        }
    if (!blockedNear || !litNear || litSum.w == 0.0 || blockedSum.w == 0.0) return -1.0;
    float t = hits.x / hits.y;
    if (penumbraPixels(layer, P.xyz, t) >= kMaxFitWidth) return -1.0;
    vec3 u1 = normalize(abs(n.z) < 0.9 ? cross(n, vec3(0.0, 0.0, 1.0)) : cross(n, vec3(1.0, 0.0, 0.0)));
    vec3 u2 = cross(n, u1);
    vec3 towardLit = litSum.xyz / litSum.w - blockedSum.xyz / blockedSum.w;
    slot = atomicAdd(sSlots, 1u);
    sSlotPixel[slot] = gl_LocalInvocationIndex;
    sSlotFit[slot] = vec2(t, atan(dot(towardLit, u2), dot(towardLit, u1)) - 0.5 * kPi);
    return -2.0;
}

// The item's light over its tile: this frame's rays loaded, the fit (prepared per pixel, swept
// by items, see kHalfChunks) blended into the filtered value at the pixel. Called in uniform
// control flow (the barriers).
void fitLight(uint layer) {
    loadLight(layer);
    if (sSeen != 3u) return;  // uniform: nothing to fit (the list holds a superset)
    // The first kPixels invocations are the tile's pixels.
    const bool pixel = gl_LocalInvocationIndex < kPixels;
    ivec2 local = ivec2(int(gl_LocalInvocationIndex) % VOLTEX_DENOISE_TILE, int(gl_LocalInvocationIndex) / VOLTEX_DENOISE_TILE);
    ivec2 px = gTile * VOLTEX_DENOISE_TILE + local, c = local + kMaxRadius;
    int i = sharedIndex(c);
    ivec3 id = ivec3(px, int(layer));
    float weight = 0.0, fit = -1.0;
    uint mySlot = 0u;
    if (pixel && insideViewport(px) && sPosition[i].w != 0.0) {
        float history = texelFetch(stageAux, id, 0).w;
        weight = clamp(1.0 - (history - 1.0) / kFitFrames, 0.0, 1.0);
        if (weight > 0.0) fit = prepareFit(layer, c, mySlot);
    }
    barrier();
    const bool previous = previousRaysValid(layer);
    const uint item = gl_LocalInvocationIndex;
    // The straight edge's items, then the strip's for the slots no straight edge fits.
    const uint slots = sSlots, halfSlotsPerRound = kThreads / kHalfChunks;
    for (uint first = 0u; first < slots; first += halfSlotsPerRound) {  // uniform
        uint slot = first + item / kHalfChunks;
        if (slot < slots) {
            vec2 sums[kSums];
            halfPlaneSums(fitFrame(layer, slot), previous, int(item % kHalfChunks) * kHalfAngles, sums);
            sItemSums[item] = sums;
        }
        barrier();
        if (item < halfSlotsPerRound && first + item < slots) {
            // Slot first + item's sums are items kHalfChunks * item ...; its result goes back to
            // its pixel through sSlotFit.y (its start angle is no longer needed).
            float value = combineSums(item * kHalfChunks, kHalfChunks, 2, kMaxRadius);
            sSlotFit[first + item].y = value;
            if (value < 0.0) sStripSlot[atomicAdd(sStripSlots, 1u)] = first + item;
        }
        barrier();
    }
    const uint stripSlots = sStripSlots, stripSlotsPerRound = kThreads / kStripChunks;
    for (uint first = 0u; first < stripSlots; first += stripSlotsPerRound) {  // uniform
        uint strip = first + item / kStripChunks;
        if (strip < stripSlots) {
            vec2 sums[kSums];
            stripSums(fitFrame(layer, sStripSlot[strip]), previous, int(item % kStripChunks), sums);
            sItemSums[item] = sums;
        }
        barrier();
        if (item < stripSlotsPerRound && first + item < stripSlots)
            sSlotFit[sStripSlot[first + item]].y = combineSums(item * kStripChunks, kStripChunks, 1, kStripRadius);
        barrier();
    }
    if (fit == -2.0) fit = sSlotFit[mySlot].y;
    if (fit >= 0.0) {
        float value = imageLoad(filtered, id).x;
        imageStore(filtered, id, vec4(mix(value, fit, weight), 0.0, 0.0, 0.0));
    }
}

void main() {
    uint item = gl_WorkGroupID.y * kRowGroups + gl_WorkGroupID.x;
    if (item >= fitList.header.dispatch.w) return;  // uniform: the last row's tail
    uint code = fitList.items[item];
    uint tile = code & VOLTEX_EDGE_FIT_TILE_MASK;
    gTile = ivec2(tile % viewportTilesX(), tile / viewportTilesX());
    if (gl_LocalInvocationIndex == 0u) {
        sSeen = 0u;
        sSlots = 0u;
        sStripSlots = 0u;
    }
    loadGeometry();
    barrier();  // the geometry is loaded, the counters cleared
    fitLight(code >> VOLTEX_EDGE_FIT_LAYER_SHIFT);
}
