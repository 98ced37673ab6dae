// Last frame's surface in one texel (History::surface, written by history_copy.comp): xyz its
// world position, w its geometric normal, octahedral, 12 bits a component, as an integer-valued
// float in [1, 2^24] (exact in a float's 24-bit significand), 0 where no surface was. The
// denoiser's reprojection tests 16 taps of it per pixel when the view moves; one fetch a tap
// instead of a position's and a normal's is a third of that stage's texture reads.
// (12 bits: within 0.06 degrees, against the 0.9 cosine -- 26 degrees -- and the edge fit's
// 0.99 -- 8 degrees -- that its tests allow.)
#ifndef VOLTEX_HISTORY_SURFACE_GLSL
#define VOLTEX_HISTORY_SURFACE_GLSL
#include "octahedral.glsl"

float packHistoryNormal(vec3 n) {
    uvec2 q = uvec2(round(clamp(octahedralEncode(n) * 0.5 + 0.5, 0.0, 1.0) * 4095.0));
    return float(1u + q.x + 4096u * q.y);
}

vec3 unpackHistoryNormal(float w) {
    uint bits = uint(w) - 1u;
    return octahedralDecode(vec2(bits & 4095u, bits >> 12u) / 4095.0 * 2.0 - 1.0);
}

#endif
