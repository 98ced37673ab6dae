#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Denoiser stage 1, temporal accumulation. Input: this frame's raw (visibility, mean hit
// distance) per light; aux: last frame's accumulation. Output per light: (visibility,
// hit distance * occlusion, occlusion, history length), running means over up to
// kMaxHistory frames. A pixel's history is reused only when its surface was visible at the
// reprojected pixel last frame (same plane, same facing) and its light did not change; else
// it starts again from this frame -- no ghosting, at the price of noise for a few frames.
#include "shadow_denoise_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rgba16f) uniform writeonly image2DArray accumulation;

const float kMaxHistory = 32.0;
const float kMinMovingHistory = 4.0;

// Whether last frame's surface at pixel q is this pixel's surface: on its plane (the
// tolerance grows with distance: reprojection lands within a pixel of it) with a similar normal,
// and on this side of the light's range or spot cone -- that cut is as sharp as a geometric
// edge (0 by rule beyond it), and resampling across it darkens the lit side under motion.
bool sameSurface(ivec2 q, vec3 P, vec3 n, uint layer) {
    if (!insideViewport(q)) return false;
    vec4 prevP = texelFetch(gPrevPosition, q, 0);
    if (prevP.w == 0.0 || !withinReach(layer, prevP.xyz)) return false;
    vec3 prevN = normalize(texelFetch(gPrevNormal, q, 0).xyz);
    float tolerance = 2.0 * pixelFootprint(P) + 1e-4 * length(P - shadowLights.camera.xyz);
    return abs(dot(n, P - prevP.xyz)) < tolerance && dot(n, prevN) > 0.9;
}

// Catmull-Rom weights of the taps at -1, 0, 1, 2 for a sample t in [0, 1) past tap 0.
vec4 catmullRom(float t) {
    return vec4(t * (-0.5 + t * (1.0 - 0.5 * t)), 1.0 + t * t * (-2.5 + 1.5 * t), t * (0.5 + t * (2.0 - 1.5 * t)),
                t * t * (-0.5 + 0.5 * t));
}

// Last frame's accumulation where this pixel's surface was, resampled over the 4x4 taps
// around it that pass sameSurface(), Catmull-Rom weighted as TAA resolves do: a bilinear
// resample blurs the history a little every frame, which under a slow orbit smears thin
// shadows within a few frames, and nearest-pixel reuse drifts (a history that moves less than
// half a pixel per frame never moves). False when too little of it is usable.
bool reprojectHistory(ivec2 px, vec3 P, vec3 n, uint layer, out vec4 history, out float moving) {
    vec2 motion = texelFetch(gMotion, px, 0).xy;
    moving = clamp(length(motion) * 4.0, 0.0, 1.0);
    vec2 prevPos = vec2(px) + motion;  // in texel-centre coordinates
    ivec2 base = ivec2(floor(prevPos));
    vec2 f = prevPos - vec2(base);
    if (f == vec2(0.0)) {  // a still view: the same pixel, no resampling at all
        if (!sameSurface(px, P, n, layer)) return false;
        history = texelFetch(stageAux, ivec3(px, int(layer)), 0);
        return true;
    }
    vec4 wx = catmullRom(f.x), wy = catmullRom(f.y);
    history = vec4(0.0);
    float weights = 0.0, coverage = 0.0;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            ivec2 q = base + ivec2(x - 1, y - 1);
            float w = wx[x] * wy[y];
            if (w == 0.0 || !sameSurface(q, P, n, layer)) continue;
            history += w * texelFetch(stageAux, ivec3(q, int(layer)), 0);
            weights += w;
            if (x >= 1 && x <= 2 && y >= 1 && y <= 2) coverage += abs(w);
        }
    if (coverage < 0.25 || weights < 0.25) return false;
    history /= weights;
    history.xyz = clamp(history.xyz, vec3(0.0), vec3(1.0e4, 1.0e4, 1.0));
    history.x = min(history.x, 1.0);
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

// This frame's raw visibility over the workgroup's 8x8 pixels and a 2-pixel halo, for the 5x5
// clamp below: 144 fetches per 64 pixels instead of 25 per pixel (the clamp's window was most
// of this pass's texture traffic). Outside the viewport it holds the nearest edge pixel's value.
const int kClampRadius = 2;
const int kClampSide = 8 + 2 * kClampRadius;
shared float sRaw[kClampSide][kClampSide];

void loadRawWindow(uint layer) {
    ivec2 origin = ivec2(gl_WorkGroupID.xy) * 8 - kClampRadius;
    for (uint i = gl_LocalInvocationIndex; i < uint(kClampSide * kClampSide); i += 64u) {
        ivec2 local = ivec2(int(i) % kClampSide, int(i) / kClampSide);
        ivec2 q = clamp(origin + local, ivec2(0), ivec2(shadowLights.viewport.xy) - 1);
        sRaw[local.y][local.x] = texelFetch(stageInput, ivec3(q, int(layer)), 0).x;
    }
}

void main() {
    ivec3 id = ivec3(gl_GlobalInvocationID);
    if (uint(id.z) >= shadowLights.counts.x) return;  // uniform per workgroup
    bool hard = hardLight(id.z);                        // uniform too
    if (!hard) {
        loadRawWindow(uint(id.z));
        barrier();
    }
    if (!insideViewport(id.xy)) return;
    vec2 raw = texelFetch(stageInput, id, 0).xy;
    float occlusion = 1.0 - raw.x;
    vec4 current = vec4(raw.x, raw.y * occlusion, occlusion, 1.0);
    vec4 position = texelFetch(gPosition, id.xy, 0);
    // Background and hard lights (deterministic rays) need no history.
    if (position.w == 0.0 || hard) {
        imageStore(accumulation, id, current);
        return;
    }
    // Nor does a pixel beyond a local light's range or outside its spot cone: the soft pass
    // gave it 0 by rule, without a ray, and the spatial stages skip it. (With 32 local lights
    // in a room many pixel-light pairs are such.) It keeps a history length of 1: a neighbour
    // that reprojects onto it across the cut must not believe 0 is a long-converged value --
    // claiming the full length there left false shadow inside a moving spot's cone.
    if (!withinReach(uint(id.z), position.xyz)) {
        imageStore(accumulation, id, current);
        return;
    }
    vec3 n = normalize(texelFetch(gNormal, id.xy, 0).xyz);
    vec4 history;
    float moving;
    bool reuse = (shadowLights.lights[id.z].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY) == 0u &&
                 reprojectHistory(id.xy, position.xyz, n, uint(id.z), history, moving);
    if (reuse) {
        float maxHistory = moving == 0.0 ? kMaxHistory
                                         : mix(kMaxHistory, movingHistoryLength(uint(id.z), position.xyz, history), moving);
        // Where this frame's 5x5 neighbourhood is uniform -- all rays blocked (an umbra) or
        // none (lit) -- the history must agree: resampling drift and disocclusions the surface
        // test missed cannot leak light or shadow there. Inside a penumbra (both seen) it is
        // left alone; 5x5 rather than 3x3, so that a penumbra's dark end, whose few lit rays a
        // small window often misses, is not clamped to black.
        float lo = raw.x, hi = raw.x;
        ivec2 c = ivec2(gl_LocalInvocationID.xy) + kClampRadius;
        for (int y = -kClampRadius; y <= kClampRadius; ++y)
            for (int x = -kClampRadius; x <= kClampRadius; ++x) {
                float v = sRaw[c.y + y][c.x + x];
                lo = min(lo, v);
                hi = max(hi, v);
            }
        vec2 clamped = clampHistory(history.x, lo, hi, moving);
        history.x = clamped.x;
        maxHistory = min(maxHistory, clamped.y);
        float length = min(floor(history.w + 0.5) + 1.0, maxHistory);
        current = vec4(mix(history.xyz, current.xyz, 1.0 / length), length);
    }
    imageStore(accumulation, id, current);
}
