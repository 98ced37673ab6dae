#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#extension GL_EXT_control_flow_attributes : require
// Denoiser stage 1: temporal accumulation, and the tiles' classification (SIGMA's idea).
// Input: this frame's raw (visibility, mean hit distance) per light; aux: last frame's
// accumulation. Outputs per light: (visibility, hit distance * occlusion, occlusion, history
// length), running means over up to kMaxHistory frames; and per 8x8 tile (one workgroup)
// whether it holds a penumbra (both lit and shadowed pixels) and the widest penumbra its
// pixels imply, for the spatial stages. A pixel's history is reused only when its surface was
// visible at the reprojected pixel last frame (same plane, same facing) and its light did not
// change; else it starts again from this frame -- no ghosting, at the price of noise for a
// few frames.
//
// One invocation serves a pixel for every light (a loop over the layers): the G-buffer, last
// frame's G-buffer and the reprojection's surface tests are read and done once per pixel, not
// once per light, and the tiles are classified from the values just computed rather than
// read back by a stage of their own. With 32 lights those per-light G-buffer reads were most
// of the denoiser's memory traffic.
#include "shadow_denoise_common.glsl"
#include "shared/edge_fit.h"

layout(local_size_x = VOLTEX_DENOISE_TILE, local_size_y = VOLTEX_DENOISE_TILE) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rgba16f) uniform writeonly image2DArray accumulation;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_SIDE_OUTPUT, rg16f) uniform writeonly image2DArray tiles;

// With the edge fit on (RenderSettings::edgeFit: this shader's second pipeline), this stage also
// keeps this frame's ray labels for the fit's next frame (2 bits per light, 16 lights a texel)
// and lists the tiles the fit must look at (edge_fit.h), from what it reads anyway: per light,
// bit 0 a lit ray within the tile and 1 pixel around it (every 3x3 the fit needs both labels
// in), bit 1 a blocked one, bit 2 a pixel of the tile within the fit's frames.
layout(constant_id = 0) const bool kEdgeFit = false;
layout(constant_id = 1) const uint kRowGroups = VOLTEX_EDGE_FIT_ROW_GROUPS;
// Whether lightHistory() may take every tap as within a light's reach by reachMargin() (off only
// in tests, which hold it to the image of every tap tested: RenderSettings::temporalReachShortcut).
layout(constant_id = 2) const bool kReachShortcut = true;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_LABELS, r32ui) uniform writeonly uimage2DArray labels;
layout(std430, set = 0, binding = VOLTEX_BINDING_DENOISE_FIT_LIST) buffer EdgeFitList {
    EdgeFitListHeader header;
    uint items[];
} fitList;
shared uint sFitFlags[VOLTEX_MAX_SHADOW_LIGHTS];

void appendFitItem(uint layer) {
    uint i = atomicAdd(fitList.header.dispatch.w, 1u);
    fitList.items[i] = (gl_WorkGroupID.y * viewportTilesX() + gl_WorkGroupID.x) | (layer << VOLTEX_EDGE_FIT_LAYER_SHIFT);
    atomicMax(fitList.header.dispatch.x, min(i + 1u, kRowGroups));
    atomicMax(fitList.header.dispatch.y, i / kRowGroups + 1u);
}

const float kMaxHistory = 32.0;
const float kMinMovingHistory = 4.0;
// Keys' cubic convolution weights of the taps at -1, 0, 1, 2 for a sample t in [0, 1) past
// tap 0: a = -0.5 is Catmull-Rom; a = kSharpA (lightHistory()) is the sharper one of image
// resamplers such as OpenCV's bicubic.
float keys(float x, float a) {
    x = abs(x);
    return x <= 1.0 ? ((a + 2.0) * x - (a + 3.0)) * x * x + 1.0
                    : x < 2.0 ? ((a * x - 5.0 * a) * x + 8.0 * a) * x - 4.0 * a : 0.0;
}
vec4 cubicWeights(float t, float a) { return vec4(keys(t + 1.0, a), keys(t, a), keys(1.0 - t, a), keys(2.0 - t, a)); }
const float kSharpA = -0.75;

// Where this pixel's surface was last frame, the same for every light: the 4x4 taps around
// its reprojected position (1 tap in a still view) and which of them show this very surface
// -- on its plane (the tolerance grows with distance: reprojection lands within a pixel of
// it) with a similar normal. Last frame's accumulation is resampled over those taps,
// Catmull-Rom weighted as TAA resolves do: a bilinear resample blurs the history a little
// every frame, which under a slow orbit smears thin shadows within a few frames, and
// nearest-pixel reuse drifts (a history that moves less than half a pixel per frame never
// moves).
const int kMaxTaps = 16;
struct Reprojection {
    ivec2 base;  // the tap at (-1, -1) of the 4x4; when still, the one tap
    vec2 f;           // the reprojected position past the 4x4's tap (0, 0): its weights' input
    bool still;       // a whole-pixel motion (none, nearly always): one tap, no resampling
    float moving;     // 0 still .. 1 moving a quarter pixel per frame or more
    uint surfaceTaps;  // bit i: tap i shows this surface
    float reach;      // the distance from this pixel's surface point to the farthest of those taps
};
// The taps' own last-frame positions are not held through the loop over the lights. This
// stage's time follows its registers closely (NVIDIA: 64 invocations a workgroup, so the
// registers set the workgroups per SM), and 16 positions a pixel were most of them: held as
// half floats they cost 80 registers, now 56; on the H100 the still sun's stage went 0.115 ->
// 0.090 ms and 32 orbiting lights' 1.88 -> 1.31 ms (docs/benchmarks.md run 37; 117 registers
// had taken the sun to 0.221, run 33). Per light, lightHistory() needs to know only which taps
// lie on this side of the light's range or cone cut. Where the cut is farther from the pixel's
// surface point than the farthest tap (reachMargin(); nearly everywhere) every tap does; only
// near the cut are the taps' positions fetched again and tested one by one, at full precision.
// reproject() fetches the 4x4's last-frame surfaces a row at a time, unconditionally (at the
// viewport's edge clamped into it, and then not used): fetches behind a per-tap branch were
// waited for one after another. On the H100 (run 40) that took the orbiting sun's stage 0.184
// -> 0.150 ms at the same 56 registers. The same for each light's accumulation taps in
// lightHistory() cost registers (64 and 72) and the still 32 lights 0.79 -> 0.86 ms: not done.
ivec2 tapTexel(ivec2 q) { return clamp(q, ivec2(0), ivec2(shadowLights.viewport.xy) - 1); }

// Whether prev, last frame's surface at a tap inside the viewport, shows the surface at P.
bool lastSurface(vec4 prev, vec3 P, vec3 n, float tolerance) {
    return prev.w != 0.0 && abs(dot(n, P - prev.xyz)) < tolerance && dot(n, unpackHistoryNormal(prev.w)) > 0.9;
}

Reprojection reproject(ivec2 px, vec3 P, vec3 n) {
    Reprojection r;
    vec2 motion = texelFetch(gMotion, px, 0).xy;
    r.moving = clamp(length(motion) * 4.0, 0.0, 1.0);
    vec2 prevPos = vec2(px) + motion;  // in texel-centre coordinates
    r.base = ivec2(floor(prevPos));
    vec2 f = prevPos - vec2(r.base);
    r.still = f == vec2(0.0);
    r.f = f;
    vec4 wx = cubicWeights(f.x, -0.5), wy = cubicWeights(f.y, -0.5);
    r.surfaceTaps = 0u;
    r.reach = 0.0;
    const float tolerance = 2.0 * pixelFootprint(P) + 1e-4 * length(P - shadowLights.camera.xyz);
    if (r.still) {
        vec4 prev = texelFetch(gPrevSurface, tapTexel(r.base), 0);
        if (insideViewport(r.base) && lastSurface(prev, P, n, tolerance)) {
            r.surfaceTaps = 1u;
            r.reach = length(prev.xyz - P);
        }
        return r;
    }
    for (int y = 0; y < 4; ++y) {
        vec4 prev[4];
        [[unroll]] for (int x = 0; x < 4; ++x) prev[x] = texelFetch(gPrevSurface, tapTexel(r.base + ivec2(x - 1, y - 1)), 0);
        [[unroll]] for (int x = 0; x < 4; ++x)
            if (wx[x] * wy[y] != 0.0 && insideViewport(r.base + ivec2(x - 1, y - 1)) && lastSurface(prev[x], P, n, tolerance)) {
                r.surfaceTaps |= 1u << uint(4 * y + x);
                r.reach = max(r.reach, length(prev[x].xyz - P));
            }
    }
    return r;
}

// Last frame's accumulation of this light where this pixel's surface was, over the taps that
// show the surface and lie on this side of the light's range or spot cone -- that cut is as
// sharp as a geometric edge (0 by rule beyond it), and resampling across it darkens the lit
// side under motion. False when too little of it is usable.
bool lightHistory(Reprojection r, uint layer, vec3 P, out vec4 history, out float sharp) {
    history = vec4(0.0);
    sharp = 0.0;
    // Every tap lies within the light's reach (P does: accumulate()), or each is tested.
    const bool reachAll = kReachShortcut && reachMargin(layer, P) > r.reach;
    if (r.still) {
        if ((r.surfaceTaps & 1u) == 0u ||
            !(reachAll || withinReach(layer, texelFetch(gPrevSurface, r.base, 0).xyz))) return false;
        history = texelFetch(stageAux, ivec3(r.base, int(layer)), 0);
        sharp = history.x;
        return true;
    }
    float weights = 0.0, coverage = 0.0, sharpWeights = 0.0;
    // Recomputed per light rather than held (above).
    const vec4 wx = cubicWeights(r.f.x, -0.5), wy = cubicWeights(r.f.y, -0.5);
    const vec4 sx = cubicWeights(r.f.x, kSharpA), sy = cubicWeights(r.f.y, kSharpA);
    for (int i = 0; i < kMaxTaps; ++i) {
        if ((r.surfaceTaps & (1u << uint(i))) == 0u) continue;
        int x = i % 4, y = i / 4;
        ivec2 q = r.base + ivec2(x - 1, y - 1);
        if (!reachAll && !withinReach(layer, texelFetch(gPrevSurface, q, 0).xyz)) continue;
        float w = wx[x] * wy[y];
        vec4 tap = texelFetch(stageAux, ivec3(q, int(layer)), 0);
        history += w * tap;
        weights += w;
        float ws = sx[x] * sy[y];
        sharp += ws * tap.x;
        sharpWeights += ws;
        if (x >= 1 && x <= 2 && y >= 1 && y <= 2) coverage += abs(w);
    }
    if (coverage < 0.25 || weights < 0.25) return false;
    history /= weights;
    history.xyz = clamp(history.xyz, vec3(0.0), vec3(1.0e4, 1.0e4, 1.0));
    history.x = min(history.x, 1.0);
    sharp = sharpWeights > 0.25 ? clamp(sharp / sharpWeights, 0.0, 1.0) : history.x;
    return true;
}

// How many frames the history may hold while the view moves. Catmull-Rom resampling is exact
// for smooth signals but loses detail near the pixel grid's limit every frame (a shadow
// feature of period 4 px loses ~12% of its contrast at a half-pixel phase, one of period 8 px
// ~1%), and that loss builds up over the history's length. The feature size here is the
// penumbra's width in pixels, from the history's mean hit distance (face-on: an upper bound):
// a wide penumbra keeps a long, quiet history under motion, a thin one (1-2 px, where a short
// history's noise covers few pixels anyway) a short one. Without any occluded sample nearby
// there is no shadow edge to soften.
float movingHistoryLength(uint layer, vec3 P, vec4 history) {
    if (history.z < 1.0e-3) return kMaxHistory;
    float width = penumbraPixels(layer, P, history.y / history.z);
    return clamp(width * width * width / 3.0, kMinMovingHistory, kMaxHistory);
}

// The history's visibility against this frame's 5x5 range of raw samples [lo, hi] (below),
// and the most frames it may then count for. Where that range is uniform (all 25 rays
// blocked, or none) the history must agree, so that drift and disocclusions the surface test
// missed cannot leak light or shadow. But a uniform window is also what a penumbra's end
// shows by chance: 25 rays all blocked are still 5% likely where 11% of the light is visible
// (1 - 0.05^(1/25) = 0.113; the window also reaches past the pixel into the umbra), and
// clamping every such frame to exactly 0 or 1 threw away the pixel's accumulated partial
// value again and again at both ends of every penumbra (a bias, and a history lost). So with
// a still view the history may stay up to that slack outside the range, but then counts for
// at most kSlackHistory frames: where the shadow truly came or went (an animated occluder
// over a still receiver) the rest (<= 0.113) fades by a quarter a frame, not a 32nd. (Static
// figures were the same with a cap of 4 or 8 frames, or none.) While the view moves the
// resampled history drifts and may come from a missed disocclusion: there the window's range
// is exact, as before.
const float kSlackHistory = 4.0;
vec2 clampHistory(float history, float lo, float hi, float moving) {
    float slack = 0.113 * (1.0 - moving);
    float clamped = clamp(history, max(lo - slack, 0.0), min(hi + slack, 1.0));
    bool outside = history < lo || history > hi;
    return vec2(clamped, outside && slack > 0.0 ? kSlackHistory : kMaxHistory);
}

// This frame's raw visibility of one light over the workgroup's 8x8 pixels and a 2-pixel
// halo, for the 5x5 clamp below: 144 fetches per 64 pixels instead of 25 per pixel (the
// clamp's window was most of this pass's texture traffic). Outside the viewport it holds the
// nearest edge pixel's value.
const int kClampRadius = 2;
const int kClampSide = VOLTEX_DENOISE_TILE + 2 * kClampRadius;
shared float sRaw[kClampSide][kClampSide];

void loadRawWindow(uint layer) {
    ivec2 origin = ivec2(gl_WorkGroupID.xy) * VOLTEX_DENOISE_TILE - kClampRadius;
    for (uint i = gl_LocalInvocationIndex; i < uint(kClampSide * kClampSide); i += gl_WorkGroupSize.x * gl_WorkGroupSize.y) {
        ivec2 local = ivec2(int(i) % kClampSide, int(i) / kClampSide);
        ivec2 q = clamp(origin + local, ivec2(0), ivec2(shadowLights.viewport.xy) - 1);
        float v = texelFetch(stageInput, ivec3(q, int(layer)), 0).x;
        sRaw[local.y][local.x] = v;
        // The fit's pixels hold both labels in their 3x3: the tile and 1 pixel around it.
        bool nearTile = all(greaterThanEqual(local, ivec2(kClampRadius - 1))) && all(lessThan(local, ivec2(kClampSide - kClampRadius + 1)));
        if (kEdgeFit && nearTile) atomicOr(sFitFlags[layer], v > 0.5 ? 1u : 2u);
    }
}

// This frame's own sample as an accumulation of one frame: (visibility, hit distance *
// occlusion, occlusion, 1).
vec4 currentFrame(vec2 raw) { return vec4(raw.x, raw.y * (1.0 - raw.x), 1.0 - raw.x, 1.0); }

// This frame's accumulation of one light at a pixel on a surface.
vec4 accumulate(uint layer, bool hard, vec3 P, Reprojection r, vec2 raw) {
    vec4 current = currentFrame(raw);
    // Hard lights (deterministic rays) need no history. Nor does a pixel beyond a local
    // light's range or outside its spot cone: the soft pass gave it 0 by rule, without a ray,
    // and the spatial stages skip it. (With 32 local lights in a room many pixel-light pairs
    // are such.) It keeps a history length of 1: a neighbour that reprojects onto it across
    // the cut must not believe 0 is a long-converged value -- claiming the full length there
    // left false shadow inside a moving spot's cone.
    // (main() has tested every light's reach for the tile already; keeping the pixel's bits in
    // a local array for this instead cost the H100 0.161 -> 0.188 ms with one light, run 12a:
    // the recomputation is cheaper.)
    if (hard || !withinReach(layer, P)) return current;
    vec4 history;
    float sharp;
    if ((shadowLights.lights[layer].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY) != 0u ||
        !lightHistory(r, layer, P, history, sharp))
        return current;
    float maxHistory = kMaxHistory;
    if (r.moving > 0.0) {
        float movingLength = movingHistoryLength(layer, P, history);
        maxHistory = mix(kMaxHistory, movingLength, r.moving);
        // Catmull-Rom loses part of a narrow shadow's contrast at every resample (above), and
        // over a short history that loss compounds into a lighter line and a darker border;
        // the sharper cubic gives more of it back (at a half-pixel phase a 1 px line keeps 0.59
        // per axis instead of 0.56, a period of 4 px 97% of its contrast instead of 88%). It is
        // used only for such a short history: its gain above 1 at middle frequencies (1.03 at
        // a period of 6 px) compounds too, into noise and ringing, over a wide penumbra's 32
        // frames (the contact shadow's orbit RMSE went 0.024 -> 0.033 with it everywhere).
        float narrow = 1.0 - smoothstep(kMinMovingHistory, 16.0, movingLength);
        history.x = mix(history.x, sharp, narrow * r.moving);
    }
    // Where this frame's 5x5 neighbourhood is uniform -- all rays blocked (an umbra) or none
    // (lit) -- the history must agree (within clampHistory()'s slack in a still view):
    // resampling drift and disocclusions the surface test missed cannot leak light or shadow
    // there. Inside a penumbra (both seen) it is left alone; 5x5 rather than 3x3, so that a
    // penumbra's dark end, whose few lit rays a small window often misses, is not clamped to
    // black.
    float lo = raw.x, hi = raw.x;
    ivec2 c = ivec2(gl_LocalInvocationID.xy) + kClampRadius;
    for (int y = -kClampRadius; y <= kClampRadius; ++y)
        for (int x = -kClampRadius; x <= kClampRadius; ++x) {
            float v = sRaw[c.y + y][c.x + x];
            lo = min(lo, v);
            hi = max(hi, v);
        }
    vec2 clamped = clampHistory(history.x, lo, hi, r.moving);
    history.x = clamped.x;
    maxHistory = min(maxHistory, clamped.y);
    float length = min(floor(history.w + 0.5) + 1.0, maxHistory);
    return vec4(mix(history.xyz, current.xyz, 1.0 / length), length);
}

// Per light, over the workgroup's tile: bit 0 some pixel lit, bit 1 some pixel shadowed; and
// the widest penumbra radius as float bits (radii are >= 0, whose bits order as the floats
// do, so one atomicMax per pixel replaces a reduction tree).
shared uint sTileFlags[VOLTEX_MAX_SHADOW_LIGHTS];
shared uint sTileRadiusBits[VOLTEX_MAX_SHADOW_LIGHTS];
// Bit l: some pixel of the tile lies within light l's reach. A tile no pixel of which the
// light can reach (beyond its range, outside its spot cone: most of the room's tiles for most
// of 32 lights) skips that light's raw window and its barriers; its pixels store this frame's
// 0 as accumulate() does for each of them.
shared uint sReached[(VOLTEX_MAX_SHADOW_LIGHTS + 31) / 32];

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    uint t = gl_LocalInvocationIndex;
    const uint groupSize = gl_WorkGroupSize.x * gl_WorkGroupSize.y;
    for (uint layer = t; layer < VOLTEX_MAX_SHADOW_LIGHTS; layer += groupSize) {
        sTileFlags[layer] = 0u;
        sTileRadiusBits[layer] = 0u;
        sFitFlags[layer] = 0u;
    }
    if (t < uint(sReached.length())) sReached[t] = 0u;
    bool inside = insideViewport(px);
    vec4 position = inside ? texelFetch(gPosition, px, 0) : vec4(0.0);
    bool surface = position.w != 0.0;  // background needs no history
    Reprojection r;
    r.surfaceTaps = 0u;
    if (surface) r = reproject(px, position.xyz, normalize(texelFetch(gNormal, px, 0).xyz));
    barrier();  // the tiles' counters are cleared
    if (surface)
        for (uint word = 0u; word * 32u < shadowLights.counts.x; ++word) {
            uint bits = 0u;
            for (uint b = 0u; b < 32u && word * 32u + b < shadowLights.counts.x; ++b)
                if (withinReach(word * 32u + b, position.xyz)) bits |= 1u << b;
            if (bits != 0u) atomicOr(sReached[word], bits);
        }
    barrier();

    // The loop and its barriers are uniform per workgroup (the light count, hardLight(),
    // sReached).
    // The fit reads one ray per pixel; with more the filtered mean is the better estimate.
    const bool fitRays = kEdgeFit && shadowLights.counts.y == 1u;
    uint labelWord = VOLTEX_DENOISE_LABELS_NONE;
    for (uint layer = 0u; layer < shadowLights.counts.x; ++layer) {
        bool hard = hardLight(layer);
        if (!hard && (sReached[layer >> 5u] & (1u << (layer & 31u))) != 0u) {
            barrier();  // the last light's window is no longer read
            loadRawWindow(layer);
            barrier();
        }
        if (inside) {
            vec2 raw = texelFetch(stageInput, ivec3(px, int(layer)), 0).xy;
            vec4 acc = surface ? accumulate(layer, hard, position.xyz, r, raw) : currentFrame(raw);
            imageStore(accumulation, ivec3(px, int(layer)), acc);
            if (surface) {
                // Classified as the spatial stages will read it: at the stored half precision.
                acc = vec4(unpackHalf2x16(packHalf2x16(acc.xy)), unpackHalf2x16(packHalf2x16(acc.zw)));
                uint flags = (acc.x > 0.001 ? 1u : 0u) | (acc.x < 0.999 ? 2u : 0u);
                if (flags != 0u) atomicOr(sTileFlags[layer], flags);
                if (acc.z > 0.001 && !hard) {
                    float radius = penumbraPixels(layer, position.xyz, acc.y / acc.z);
                    if (radius > 0.0) atomicMax(sTileRadiusBits[layer], floatBitsToUint(radius));
                }
            }
            uint label = fitRays && !hard ? rayLabel(position, raw) : 2u;
            uint shift = 2u * (layer % uint(VOLTEX_DENOISE_LABELS_PER_TEXEL));
            labelWord = (labelWord & ~(3u << shift)) | (label << shift);
            if (label < 2u && acc.w < VOLTEX_EDGE_FIT_FRAMES + 1.0) atomicOr(sFitFlags[layer], 4u);
        }
        if (kEdgeFit && ((layer + 1u) % uint(VOLTEX_DENOISE_LABELS_PER_TEXEL) == 0u || layer + 1u == shadowLights.counts.x)) {
            if (inside) imageStore(labels, ivec3(px, int(layer) / VOLTEX_DENOISE_LABELS_PER_TEXEL), uvec4(labelWord));
            labelWord = VOLTEX_DENOISE_LABELS_NONE;
        }
    }
    barrier();
    for (uint layer = t; layer < shadowLights.counts.x; layer += groupSize) {
        float mixed = sTileFlags[layer] == 3u ? 1.0 : 0.0;
        imageStore(tiles, ivec3(gl_WorkGroupID.xy, int(layer)), vec4(uintBitsToFloat(sTileRadiusBits[layer]), mixed, 0.0, 0.0));
        if (kEdgeFit && sFitFlags[layer] == 7u) appendFitItem(layer);
    }
}
