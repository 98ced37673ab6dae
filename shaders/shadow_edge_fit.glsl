#extension GL_EXT_samplerless_texture_functions : require
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_vote : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_shuffle : require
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
// with a pixel to fit. Per item: the window's geometry and rays loaded (loadWindow()), each
// pixel prepared (prepareFit(): the gates that need no point), the points computed where some
// pixel needs the sweep (loadPoints()), then one subgroup per such pixel (fitPixel()): its
// usable points, the straight edge, else the strip.
#include "shadow_denoise_common.glsl"
#include "shadow_sample_sequence.glsl"
#include "shared/edge_fit.h"

// Four invocations per pixel of the 8x8 tile: the first 64 are the pixels; all of them load
// the window, and each subgroup sweeps a pixel at a time (a tile's pixels to fit are spread over
// its subgroups: 8 of 32 on NVIDIA, 4 of 64; on lavapipe 8 of its 32 subgroups of 8).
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
// The straight edge's widest window: 7x7. (9x9 until 2026-12-24 (e): on the 0.53-degree sun at
// 1080p it changed the first frame's penumbra error by under 0.0001 and the orbit's by 0.002,
// 0.090 -> 0.092, for a third more of the window to load and sweep.)
const int kMaxRadius = 3;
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
// Per subgroup (loadWindow()): bit 0 some lit sample, bit 1 some blocked one; the nearest
// occluder (float bits). Sized for the smallest subgroups a variant serves.
shared uint sSeenPart[kThreads / VOLTEX_EDGE_FIT_LANES];
shared uint sNearestPart[kThreads / VOLTEX_EDGE_FIT_LANES];
float gNearestHit;  // the window's nearest occluder
shared uint sCandidates;  // the tile's pixels that need the sweep (sCandidate[], below)
shared ivec2 sShift;                   // last frame's window: this tile's moved by this

int sharedIndex(ivec2 local) { return local.y * kSide + local.x; }

// Unit normals in 32 bits (octahedral): the window's normals at a third of vec3's shared memory.
uint packNormal(vec3 n) { return packSnorm2x16(octahedralEncode(n)); }
vec3 unpackNormal(uint bits) { return octahedralDecode(unpackSnorm2x16(bits)); }
vec3 normalOf(int i) { return unpackNormal(sNormal[i]); }
vec3 prevNormalOf(int i) { return unpackNormal(sPrevNormal[i]); }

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

// The tile and its halo: positions, normals, this frame's raw samples of the item's light and
// their labels, each invocation's texels fetched at once; whether they hold both labels and the
// nearest blocked ray's occluder, as each subgroup's share (no counter to clear first, so one
// barrier for all of it: windowSeen(), gNearestHit). Called in uniform control flow; ends with
// a barrier. (Until 2026-12-25 the geometry and the light's samples were loaded one after the
// other, a barrier after each.)
void loadWindow(uint layer) {
    ivec2 origin = gTile * VOLTEX_DENOISE_TILE - kMaxRadius;
    uint seen = 0u, nearest = floatBitsToUint(kHuge);
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += kThreads) {
        ivec2 q = origin + ivec2(int(i) % kSide, int(i) / kSide);
        bool inside = insideViewport(q);
        vec4 P = inside ? texelFetch(gPosition, q, 0) : vec4(0.0);
        vec3 n = inside ? normalize(texelFetch(gNormal, q, 0).xyz) : vec3(0.0, 0.0, 1.0);
        vec2 raw = inside ? texelFetch(stageInput, ivec3(q, int(layer)), 0).xy : vec2(1.0, 0.0);
        sPosition[i] = P;
        sNormal[i] = packNormal(n);
        sRaw[i] = raw;
        uint label = rayLabel(P, raw);
        // A ray whose light straddles its surface's horizon maps to no point of it (a.n near 0
        // sends the point to infinity): no ray, for the fit. (The normal as the window keeps it.)
        if (label < 2u && straddlesHorizon(layer, P.xyz, normalOf(int(i)))) label = 2u;
        sLabel[i] = label;
        // Blocked here includes rays below the horizon: the terminator's faces are fitted too.
        if (P.w != 0.0) seen |= raw.x > 0.5 ? 1u : 2u;
        if (label == 0u) nearest = min(nearest, floatBitsToUint(raw.y));  // positive: ordered as uints
    }
    seen = subgroupOr(seen);
    nearest = subgroupMin(nearest);
    if (subgroupElect()) {
        sSeenPart[gl_SubgroupID] = seen;
        sNearestPart[gl_SubgroupID] = nearest;
    }
    if (gl_LocalInvocationIndex == 0u) {
        ivec2 centre = clamp(origin + kSide / 2, ivec2(0), ivec2(shadowLights.viewport.xy) - 1);
        sShift = ivec2(floor(texelFetch(gMotion, centre, 0).xy + 0.5));
        sCandidates = 0u;
    }
    barrier();
    uint hit = floatBitsToUint(kHuge);
    for (uint k = 0u; k < gl_NumSubgroups; ++k) hit = min(hit, sNearestPart[k]);
    gNearestHit = uintBitsToFloat(hit);
}
uint windowSeen() {
    uint seen = 0u;
    for (uint k = 0u; k < gl_NumSubgroups; ++k) seen |= sSeenPart[k];
    return seen;
}

// The points of the window's rays (this frame's and last frame's), where some pixel of the tile
// needs the sweep. Called in uniform control flow; ends with a barrier.
void loadPoints(uint layer) {
    ivec2 origin = gTile * VOLTEX_DENOISE_TILE - kMaxRadius;
    const bool previous = previousRaysValid(layer);
    int labelLayer = int(layer) / VOLTEX_DENOISE_LABELS_PER_TEXEL;
    uint labelShift = 2u * (layer % uint(VOLTEX_DENOISE_LABELS_PER_TEXEL));
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += kThreads) {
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
        uint prevLabel = 2u;
        if (previous && t > 0.0 && insideViewport(p)) {
            uint label = (texelFetch(previousLabels, ivec3(p, labelLayer), 0).x >> labelShift) & 3u;
            vec4 Q = texelFetch(gPrevSurface, p, 0);
            vec3 nQ = Q.w != 0.0 ? unpackHistoryNormal(Q.w) : vec3(0.0, 0.0, 1.0);
            sPrevPosition[i] = Q;
            sPrevNormal[i] = packNormal(nQ);
            if (label < 2u && Q.w != 0.0 && !straddlesHorizon(layer, Q.xyz, nQ)) prevLabel = label;
        }
        sPrevLabel[i] = prevLabel;
    }
    barrier();
    // Which points can bound an edge at all (sBoundary): those with a point of another label
    // (the same frame's) within 2 pixels. A point deeper inside its label's region lies behind
    // its neighbours along every orientation that fits, by more than the points' offsets from
    // their pixels (a fraction of the penumbra) can undo, so the largest blocked and the
    // smallest lit projections are the boundary's. Measured (the 0.53-degree sun at 1080p): the
    // same figures to 0.001; within 1 pixel the first frame's leaks grew from 0.11% to 0.13%
    // (offsets at grazing angles reach past a neighbour).
    for (uint i = gl_LocalInvocationIndex; i < uint(kSide * kSide); i += kThreads) {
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
        float t = sRaw[i].y;
        if ((flags & 1u) != 0u && own < 2u) sPoint[i] = edgePoint(q, layer, sPosition[i].xyz, normalOf(int(i)), t, 0u);
        if ((flags & 2u) != 0u && prevOwn < 2u)
            sPrevPoint[i] = edgePoint(q + sShift, layer, sPrevPosition[i].xyz, prevNormalOf(int(i)), t, 1u);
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

// A pixel's window is visited ring by ring (ring r: the Chebyshev distance r, the 8r pixels
// that a window of radius r adds); tap k of ring r has index ringStart(r) + k, so the window of
// radius r is the taps below ringStart(r + 1).
const int kTaps = (2 * kMaxRadius + 1) * (2 * kMaxRadius + 1);
int ringStart(int r) { return r == 0 ? 0 : (2 * r - 1) * (2 * r - 1); }
ivec2 ringTap(int r, int k) {
    if (r == 0) return ivec2(0);
    int side = k / (2 * r), t = k - side * 2 * r;
    return side == 0 ? ivec2(-r + t, -r) : side == 1 ? ivec2(r, -r + t) : side == 2 ? ivec2(r - t, r) : ivec2(-r, r - t);
}
int ringOf(int tap) { return tap < 1 ? 0 : tap < 9 ? 1 : tap < 25 ? 2 : tap < 49 ? 3 : 4; }
ivec2 tapOffset(int tap) {
    int r = ringOf(tap);
    return ringTap(r, tap - ringStart(r));
}

// The sweep: one subgroup per pixel to fit, one orientation per invocation. (Until 2026-12-24
// (d) a workgroup-wide round of items, a slot's share of the orientations each, with barriers
// between rounds: a warp's lanes then swept different pixels' windows, diverging at every tap,
// and waited at every round for the tile's slowest pixel.) The subgroup first lists its pixel's
// usable points in shared memory (sList, ring by ring), then every lane reads the same list
// entries (a broadcast) for its own orientations; a pixel's result is a subgroup sum, and
// nothing waits for another pixel. (Session (d) handed each point from the lane that held its
// tap to the others with subgroupShuffle instead, in a loop over ballot bits: every step waited
// on the one before, and the taps held in registers through the sweep left NVIDIA room for two
// workgroups per SM -- 0.54 ms for the 1080p sun on the H100, against 0.058 ms up to the
// sweep.) Each lane gathers one tap of every kMinSubgroupSize of the window (kBatches) and
// sweeps kLaneAngles orientations; with NVIDIA's 32 lanes that is 3 taps and one orientation.
// kMinSubgroupSize: the smallest subgroup the variant serves (the wrappers
// shadow_edge_fit.comp, 32, and shadow_edge_fit_lanes8.comp, 8, for lavapipe's), which bounds
// both. A compile-time size, not a specialization constant: arrays sized by one cannot be
// initialised or returned in GLSL, and every array here must be indexed by constants only
// (unrolled loops), or a GPU keeps it in memory instead of registers.
const uint kMinSubgroupSize = VOLTEX_EDGE_FIT_LANES;
const uint kBatches = (uint(kTaps) + kMinSubgroupSize - 1u) / kMinSubgroupSize;
const uint kLaneAngles = (uint(kAngles) + kMinSubgroupSize - 1u) / kMinSubgroupSize;

// The pixels of the tile that need the sweep (their index in the tile), with their fit weight.
shared uint sCandidate[kPixels];
shared float sCandidateWeight[kPixels];

// The subgroups that sweep, each with its list: at most kSweepSlots (NVIDIA's 8 subgroups of
// 32, AMD's 4 of 64; lavapipe's 32 of 8 sweep 8 at a time, its workgroup runs on one thread
// anyway). A list holds every tap's points, both frames': 6 KiB in all.
const uint kSweepSlots = 8u;
const uint kListPoints = 2u * uint(kTaps);
shared uvec2 sList[kSweepSlots * kListPoints];
// Whether the lists are guarded by subgroupBarrier() (the host's choice: shadow_denoise_pass.cpp).
layout(constant_id = 2) const bool kSubgroupBarrier = true;
// A listed point: its plane coordinates, x's lowest bit replaced by whether it is lit (an
// ulp, far below the points' offsets).
uvec2 packPoint(vec2 p, bool lit) { return uvec2((floatBitsToUint(p.x) & ~1u) | uint(lit), floatBitsToUint(p.y)); }
// The list entries [i, i + kListReads) of a list ending at `end` (> i), the last one repeated
// past it: the loads are issued together instead of each after the last one's use, and a
// repeated point changes nothing (every use of a point is a min, a max or a flag).
const uint kListReads = 4u;
uvec2[kListReads] listEntries(uint i, uint end) {
    uvec2 e[kListReads];
    [[unroll]] for (uint k = 0u; k < kListReads; ++k) e[k] = sList[min(i + k, end - 1u)];
    return e;
}
// A subgroup's list: where it starts in sList, and where each ring's points end.
struct PointList {
    uint first;
    uint end[kMaxRadius + 1];
};

// A pixel's frame for the sweep: its surface point P and plane (u1, u2: points are taken in
// these coordinates, relative to P), and the disc's half-extent along an in-plane direction
// m2, h(m2) = extent |(m2.B1p, m2.B2p)| (the cone's basis projected onto the receiver along the
// axis, scaled by the occluder's distance).
struct FitFrame {
    vec3 P, u1, u2;
    vec2 B1p, B2p;
    float extent;
};
float halfExtent(FitFrame f, vec2 m2) { return f.extent * length(vec2(dot(m2, f.B1p), dot(m2, f.B2p))) + 1e-30; }
// The in-plane direction at orientation `a` of the half turn from theta0.
vec2 orientation(float theta0, uint a) {
    float theta = theta0 + (float(a) + 0.5) * (kPi / float(kAngles));
    return vec2(cos(theta), sin(theta));
}
vec2 planePoint(FitFrame f, vec3 p) {
    vec3 q = p - f.P;
    return vec2(dot(q, f.u1), dot(q, f.u2));
}

// The fitted visibility after one more window (windows from the smallest: the largest in
// which some edge fits wins), from the lanes' sums over its edges; -1 while none fits.
float windowValue(vec2 sums, float value) {
    vec2 total = subgroupAdd(sums);
    return total.y > 0.0 ? clamp(total.x / total.y, 0.0, 1.0) : value;
}
// Whether no larger window can fit an edge either: none fits this one, and every orientation's
// interval is bounded on both sides (a wider window's points only shrink a bounded interval;
// an unbounded one, a label missing from this window, may still close into a fitting one).
bool noWiderFit(vec2 sums, bool unbounded) { return subgroupAdd(sums.y) == 0.0 && !subgroupAny(unbounded); }

// One straight edge, per orientation m (an in-plane unit vector): every blocked point must
// project below the edge's offset and every lit one above it, which leaves an interval [l, u]
// of offsets; window radius r (2 .. kMaxRadius) adds (u - l) times the pixel's mean profile
// across that interval (the visible share at offset c is F(-c / h)) and (u - l). Per lane its
// kLaneAngles orientations. The windows grow ring by ring, so each window's interval is the
// running one once its rings are done.
float halfPlaneFit(PointList list, FitFrame f, float theta0) {
    // The interval per orientation and per entry of a read (kListReads intervals side by side,
    // merged at each window's end: each its own chain of min and max, not one chain for all).
    float l[kListReads][kLaneAngles], u[kListReads][kLaneAngles], h[kLaneAngles];
    vec2 cs[kLaneAngles];
    [[unroll]] for (uint j = 0u; j < kLaneAngles; ++j) {
        // The lanes past kAngles (a subgroup wider than kAngles) sweep too, unused.
        cs[j] = orientation(theta0, gl_SubgroupInvocationID + j * gl_SubgroupSize);
        h[j] = halfExtent(f, cs[j]);
        [[unroll]] for (uint k = 0u; k < kListReads; ++k) {
            l[k][j] = -kHuge;
            u[k][j] = kHuge;
        }
    }
    float value = -1.0;
    uint start = list.first;
    [[unroll]] for (int r = 2; r <= kMaxRadius; ++r) {
        // Window r adds ring r (rings 0..2 for the first).
        const uint end = list.first + list.end[r];
        for (uint i = start; i < end; i += kListReads) {
            uvec2 e[kListReads] = listEntries(i, end);
            [[unroll]] for (uint k = 0u; k < kListReads; ++k) {
                vec2 p = uintBitsToFloat(e[k]);
                bool lit = (e[k].x & 1u) != 0u;
                [[unroll]] for (uint j = 0u; j < kLaneAngles; ++j) {
                    float s = dot(p, cs[j]);
                    u[k][j] = lit ? min(u[k][j], s) : u[k][j];
                    l[k][j] = lit ? l[k][j] : max(l[k][j], s);
                }
            }
        }
        start = end;
        vec2 sums = vec2(0.0);
        bool unbounded = false;
        [[unroll]] for (uint j = 0u; j < kLaneAngles; ++j) {
            float lo = l[0][j], hi = u[0][j];
            [[unroll]] for (uint k = 1u; k < kListReads; ++k) {
                lo = max(lo, l[k][j]);
                hi = min(hi, u[k][j]);
            }
            bool used = gl_SubgroupInvocationID + j * gl_SubgroupSize < uint(kAngles);
            bool bounded = lo > -kHuge && hi < kHuge;
            unbounded = unbounded || (used && !bounded);
            if (used && bounded && hi > lo) sums += vec2((hi - lo) * meanProfile(-hi, -lo, h[j]), hi - lo);
        }
        // The windows' value is kept only while it fits (the first window's -1 otherwise), so
        // where none fits and none wider can, the rest of the rings change nothing.
        if (value < 0.0 && r < kMaxRadius && noWiderFit(sums, unbounded)) return -1.0;
        value = windowValue(sums, value);
    }
    return value;
}

// Two parallel edges, where one does not fit: a thin occluder's shadow (blocked points inside
// a strip [c1, c2], lit ones outside it) or a gap's light (the other way round) -- a fence's
// bars, a slat. Per orientation the inside points' range [bmin, bmax] must hold no outside
// point; c1 then lies in [L1, bmin] and c2 in [bmax, L2], L1 and L2 the nearest outside points
// beyond it, and the pixel sees the share of the disc outside (or inside) the strip. Windows
// of radius 1 and kStripRadius (2). Orientations over a half turn from 0 (a strip along m is
// the one along -m); both kinds of strip at once (x: the blocked points inside, y: the lit
// ones).
struct StripWindow {
    vec2 bmin, bmax, L1, L2;
    uint bad;  // bit kind: an outside point within the window's inside range of that kind
};
void stripRange(inout StripWindow w, float s, bool lit) {
    if (lit) {
        w.bmin.y = min(w.bmin.y, s);
        w.bmax.y = max(w.bmax.y, s);
    } else {
        w.bmin.x = min(w.bmin.x, s);
        w.bmax.x = max(w.bmax.x, s);
    }
}
// A point against the window's inside range of the other label: a lit point is outside the
// blocked strip (x), a blocked one outside the lit one (y).
void stripBound(inout StripWindow w, float s, bool lit) {
    float b0 = lit ? w.bmin.x : w.bmin.y, b1 = lit ? w.bmax.x : w.bmax.y;
    if (s >= b0 && s <= b1) w.bad |= lit ? 1u : 2u;
    else if (s < b0) {
        if (lit) w.L1.x = max(w.L1.x, s);
        else w.L1.y = max(w.L1.y, s);
    } else {
        if (lit) w.L2.x = min(w.L2.x, s);
        else w.L2.y = min(w.L2.y, s);
    }
}
// The window's share of the sums: both kinds, each weighted by its intervals' product.
vec2 stripSums(StripWindow w, float h) {
    vec2 sums = vec2(0.0);
    [[unroll]] for (int kind = 0; kind < 2; ++kind) {
        float b0 = kind == 0 ? w.bmin.x : w.bmin.y, b1 = kind == 0 ? w.bmax.x : w.bmax.y;
        float l1 = kind == 0 ? w.L1.x : w.L1.y, l2 = kind == 0 ? w.L2.x : w.L2.y;
        if ((w.bad & (1u << uint(kind))) != 0u || b0 >= kHuge || l1 <= -kHuge || l2 >= kHuge) continue;
        float inside = meanProfile(b1, l2, h) - meanProfile(l1, b0, h);
        float weight = (b0 - l1) * (l2 - b1);
        sums += vec2(weight * (kind == 1 ? inside : 1.0 - inside), weight);
    }
    return sums;
}
// Window [first, end) of the list (rings 0..r): each label's range per orientation, then every
// point against the other label's.
vec2 stripWindow(uint first, uint end, vec2 m2[kLaneAngles], float h[kLaneAngles]) {
    StripWindow w[kLaneAngles];
    [[unroll]] for (uint j = 0u; j < kLaneAngles; ++j)
        w[j] = StripWindow(vec2(kHuge), vec2(-kHuge), vec2(-kHuge), vec2(kHuge), 0u);
    for (uint i = first; i < end; i += kListReads) {
        uvec2 e[kListReads] = listEntries(i, end);
        [[unroll]] for (uint k = 0u; k < kListReads; ++k)
            [[unroll]] for (uint j = 0u; j < kLaneAngles; ++j)
                stripRange(w[j], dot(uintBitsToFloat(e[k]), m2[j]), (e[k].x & 1u) != 0u);
    }
    for (uint i = first; i < end; i += kListReads) {
        uvec2 e[kListReads] = listEntries(i, end);
        [[unroll]] for (uint k = 0u; k < kListReads; ++k)
            [[unroll]] for (uint j = 0u; j < kLaneAngles; ++j)
                stripBound(w[j], dot(uintBitsToFloat(e[k]), m2[j]), (e[k].x & 1u) != 0u);
    }
    vec2 sums = vec2(0.0);
    [[unroll]] for (uint j = 0u; j < kLaneAngles; ++j)
        if (gl_SubgroupInvocationID + j * gl_SubgroupSize < uint(kAngles)) sums += stripSums(w[j], h[j]);
    return sums;
}
// Windows of radius 1 .. kStripRadius, one at a time (side by side they held twice the
// registers; window 1's points, at most 18, are read twice more).
float stripFit(PointList list, FitFrame f) {
    vec2 m2[kLaneAngles];
    float h[kLaneAngles];
    [[unroll]] for (uint j = 0u; j < kLaneAngles; ++j) {
        m2[j] = orientation(0.0, gl_SubgroupInvocationID + j * gl_SubgroupSize);
        h[j] = halfExtent(f, m2[j]);
    }
    float value = -1.0;
    [[unroll]] for (int r = 1; r <= kStripRadius; ++r)
        value = windowValue(stripWindow(list.first, list.first + list.end[r], m2, h), value);
    return value;
}

// The fit of one pixel (tile index `pixel`) by its subgroup (sweep slot `slot`), in
// subgroup-uniform control flow: its window's usable points listed, the gates that need them,
// the straight edge, else the strip. Returns the fitted visibility, -1 where none fits.
float fitPixel(uint layer, uint pixel, bool previous, uint slot) {
    ivec2 c = ivec2(int(pixel) % VOLTEX_DENOISE_TILE, int(pixel) / VOLTEX_DENOISE_TILE) + kMaxRadius;
    FitFrame f;
    f.P = sPosition[sharedIndex(c)].xyz;
    vec3 n = normalOf(sharedIndex(c));
    LightView v;
    viewLight(layer, f.P, n, v);  // true: the pixel was taken after it was
    float footprint = pixelFootprint(f.P);
    f.u1 = normalize(abs(n.z) < 0.9 ? cross(n, vec3(0.0, 0.0, 1.0)) : cross(n, vec3(1.0, 0.0, 0.0)));
    f.u2 = cross(n, f.u1);
    // The window's taps, kBatches per lane: which are usable points of this surface (listed,
    // this frame's and last frame's), the occluder's distance (the mean over its blocked rays
    // that met one), whether both labels lie within the 5x5, and the labels' centroids (over
    // this frame's points that can bound an edge).
    PointList list;
    list.first = slot * kListPoints;
    uint listed = 0u;  // uniform
    vec2 hits = vec2(0.0);
    vec3 litSum = vec3(0.0), blockedSum = vec3(0.0);
    bool blockedNear = false, litNear = false;
    if (kSubgroupBarrier) subgroupBarrier();  // the subgroup's last pixel's sweep has read its list
    // Not unrolled: nothing here is an array indexed by the batch, and batches side by side
    // would hold their taps' registers at once.
    [[dont_unroll]] for (uint b = 0u; b < kBatches; ++b) {
        int tap = int(b * gl_SubgroupSize + gl_SubgroupInvocationID);
        bool has0 = false, has1 = false, lit0 = false, lit1 = false;
        vec2 p0 = vec2(0.0), p1 = vec2(0.0);
        if (tap < kTaps) {
            ivec2 d = tapOffset(tap);
            int i = sharedIndex(c + d);
            uint label = sLabel[i], boundary = sBoundary[i];
            bool near = ringOf(tap) <= 2;
            if (label < 2u && sameSurface(sPosition[i], normalOf(i), f.P, n, footprint, d)) {
                if (label == 1u) litNear = litNear || near;
                else {
                    hits += vec2(sRaw[i].y, 1.0);
                    blockedNear = blockedNear || near;
                }
                if ((boundary & 1u) != 0u) {
                    p0 = planePoint(f, sPoint[i]);
                    has0 = true;
                    lit0 = label == 1u;
                    if (lit0) litSum += vec3(p0, 1.0);
                    else blockedSum += vec3(p0, 1.0);
                }
            }
            uint prevLabel = sPrevLabel[i];
            if (previous && (boundary & 2u) != 0u && prevLabel < 2u &&
                sameSurface(sPrevPosition[i], prevNormalOf(i), f.P, n, footprint, d)) {
                p1 = planePoint(f, sPrevPoint[i]);
                has1 = true;
                lit1 = prevLabel == 1u;
            }
        }
        // The batch's points go to the list in tap order (so ring by ring); each ring's end is
        // the offset past its last tap's points.
        uint count = uint(has0) + uint(has1);
        uint offset = listed + subgroupExclusiveAdd(count);
        if (has0) sList[list.first + offset] = packPoint(p0, lit0);
        if (has1) sList[list.first + offset + uint(has0)] = packPoint(p1, lit1);
        [[unroll]] for (int r = 0; r <= kMaxRadius; ++r) {
            int last = ringStart(r + 1) - 1 - int(b * gl_SubgroupSize);  // its lane in this batch
            if (last >= 0 && last < int(gl_SubgroupSize)) list.end[r] = subgroupShuffle(offset + count, uint(last));
        }
        listed += subgroupAdd(count);
    }
    if (kSubgroupBarrier) subgroupBarrier();  // the list is written
    hits = subgroupAdd(hits);
    litSum = subgroupAdd(litSum);
    blockedSum = subgroupAdd(blockedSum);
    if (!subgroupAny(blockedNear) || !subgroupAny(litNear) || litSum.z == 0.0 || blockedSum.z == 0.0) return -1.0;
    float t = hits.x / hits.y;
    if (penumbraPixels(layer, f.P, t) >= kMaxFitWidth) return -1.0;
    float an = dot(v.axis, n);
    vec3 b1 = normalize(abs(v.axis.z) < 0.9 ? cross(v.axis, vec3(0.0, 0.0, 1.0)) : cross(v.axis, vec3(1.0, 0.0, 0.0)));
    vec3 b2 = cross(v.axis, b1);
    vec3 B1 = b1 - (dot(b1, n) / an) * v.axis, B2 = b2 - (dot(b2, n) / an) * v.axis;
    f.B1p = vec2(dot(B1, f.u1), dot(B1, f.u2));
    f.B2p = vec2(dot(B2, f.u1), dot(B2, f.u2));
    f.extent = t * sqrt(max(0.0, 1.0 - v.cosMax * v.cosMax));
    // Every lit point projects beyond every blocked one along an edge's normal, so it lies
    // within 90 degrees of the lit points' mean minus the blocked ones': half a turn around it.
    vec2 towardLit = litSum.xy / litSum.z - blockedSum.xy / blockedSum.z;
    float value = halfPlaneFit(list, f, atan(towardLit.y, towardLit.x) - 0.5 * kPi);
    return value >= 0.0 ? value : stripFit(list, f);
}

// The pixel's part before the sweep (one invocation per pixel), where the fit applies with no
// sweep (the terminator) or not at all: the visibility where that decides it, -1 where the fit
// does not apply, -2 where the pixel needs the sweep.
float prepareFit(uint layer, ivec2 c) {
    vec4 P = sPosition[sharedIndex(c)];
    vec3 n = normalOf(sharedIndex(c));
    LightView v;
    if (!viewLight(layer, P.xyz, n, v)) return -1.0;
    // A face the light straddles, none of whose rays met an occluder: the part above the horizon
    // (its rays carry no point, but still show an occluder).
    if (straddlesHorizon(layer, P.xyz, n)) {
        float footprint = pixelFootprint(P.xyz);
        bool occluded = false;
        for (int tap = 0; tap < kTaps; ++tap) {
            ivec2 d = tapOffset(tap);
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
    for (int tap = 0; tap < 9; ++tap) {
        uint label = sLabel[sharedIndex(c + tapOffset(tap))];
        if (label < 2u) seen |= 1u << label;
    }
    if (seen != 3u) return -1.0;
    // The sweep's own gate, penumbrae under kMaxFitWidth pixels for the occluder distance of
    // the pixel's window, is at least as wide for the nearest blocked ray of the tile's window
    // (the width grows with that distance): where even that one is too wide, no sweep.
    if (penumbraPixels(layer, P.xyz, gNearestHit) >= kMaxFitWidth) return -1.0;
    return -2.0;
}

// The item's light over its tile: this frame's rays loaded, each pixel prepared, the points
// computed where some pixel needs the sweep, then the sweep, a subgroup per pixel; the fit
// blended into the filtered value at the pixel. Called in uniform control flow (the barriers).
void fitLight(uint layer) {
    loadWindow(layer);
    if (windowSeen() != 3u) return;  // uniform: nothing to fit (the list holds a superset)
    // The first kPixels invocations are the tile's pixels.
    if (gl_LocalInvocationIndex < kPixels) {
        ivec2 local = ivec2(int(gl_LocalInvocationIndex) % VOLTEX_DENOISE_TILE, int(gl_LocalInvocationIndex) / VOLTEX_DENOISE_TILE);
        ivec2 px = gTile * VOLTEX_DENOISE_TILE + local;
        ivec3 id = ivec3(px, int(layer));
        if (insideViewport(px) && sPosition[sharedIndex(local + kMaxRadius)].w != 0.0) {
            float history = texelFetch(stageAux, id, 0).w;
            float weight = clamp(1.0 - (history - 1.0) / kFitFrames, 0.0, 1.0);
            float fit = weight > 0.0 ? prepareFit(layer, local + kMaxRadius) : -1.0;
            if (fit == -2.0) {
                uint k = atomicAdd(sCandidates, 1u);
                sCandidate[k] = gl_LocalInvocationIndex;
                sCandidateWeight[k] = weight;
            } else if (fit >= 0.0) {
                float value = imageLoad(filtered, id).x;
                imageStore(filtered, id, vec4(mix(value, fit, weight), 0.0, 0.0, 0.0));
            }
        }
    }
    barrier();
    if (sCandidates == 0u) return;  // uniform
    loadPoints(layer);
    const bool previous = previousRaysValid(layer);
    const uint candidates = sCandidates, slots = min(gl_NumSubgroups, kSweepSlots);
    if (gl_SubgroupID >= slots) return;  // uniform per subgroup
    for (uint k = gl_SubgroupID; k < candidates; k += slots) {  // uniform per subgroup
        uint pixel = sCandidate[k];
        float fit = fitPixel(layer, pixel, previous, gl_SubgroupID);
        if (fit >= 0.0 && subgroupElect()) {
            ivec2 local = ivec2(int(pixel) % VOLTEX_DENOISE_TILE, int(pixel) / VOLTEX_DENOISE_TILE);
            ivec3 id = ivec3(gTile * VOLTEX_DENOISE_TILE + local, int(layer));
            float value = imageLoad(filtered, id).x;
            imageStore(filtered, id, vec4(mix(value, fit, sCandidateWeight[k]), 0.0, 0.0, 0.0));
        }
    }
}

void main() {
    uint item = gl_WorkGroupID.y * kRowGroups + gl_WorkGroupID.x;
    if (item >= fitList.header.dispatch.w) return;  // uniform: the last row's tail
    uint code = fitList.items[item];
    uint tile = code & VOLTEX_EDGE_FIT_TILE_MASK;
    gTile = ivec2(tile % viewportTilesX(), tile / viewportTilesX());
    fitLight(code >> VOLTEX_EDGE_FIT_LAYER_SHIFT);
}
