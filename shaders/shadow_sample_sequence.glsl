// The shadow rays' directions (docs/soft_shadows.md): the sample sequence, the cone /
// spherical-cap sampling and what a pixel sees of a light. Shared by the rays
// (shadow_sampling.glsl) and the denoiser's edge fit (shadow_edge_fit.comp), which recomputes
// the direction each pixel's ray took this frame. The includer declares the `shadowLights`
// block.
#ifndef VOLTEX_SHADOW_SAMPLE_SEQUENCE_GLSL
#define VOLTEX_SHADOW_SAMPLE_SEQUENCE_GLSL

// Unbounded, as the hard pass: the sun is infinitely far away.
const float kSunRayTMax = 3.0e38;
const float kTwoPi = 6.28318530718;

// A per-pixel 2D offset with blue-noise-like structure, so that the 1-sample-per-pixel
// neighbours the spatial denoiser averages cover the light's disc evenly: every aligned 2x2
// block of pixels holds one offset per quadrant of [0,1)^2, every aligned 4x4 and 8x8 block a
// (0,4,2)- and (0,6,2)-net, from the 2D Sobol' (0,2)-sequence indexed in Bayer order (the
// lowest index bits pick the position inside a 2x2 block). A random digital shift per 8x8
// tile (XOR, which keeps the net property) breaks the period. (An interleaved-gradient-noise
// pair, used before, put the two coordinates on one line: its neighbours sampled a curve
// through the disc, not the disc.)
// A bijective integer hash with restartHash(0) = 0 (no additive constant).
uint restartHash(uint h) {
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}
uint hashTile(uvec2 t) { return restartHash(t.x * 0x8da6b343u ^ t.y * 0xd8163841u ^ 0x9e3779b9u); }

// Point i of the 2D Sobol' (0,2)-sequence as 32-bit fixed point: dimension 1 is the
// van der Corput radical inverse, dimension 2 has direction numbers v1 = 2^31,
// v(k+1) = v(k) ^ (v(k) >> 1).
uvec2 sobol2(uint i) {
    uint second = 0u;
    uint v = 0x80000000u;
    for (uint j = i; j != 0u; j >>= 1u, v ^= v >> 1u)
        if ((j & 1u) != 0u) second ^= v;
    return uvec2(bitfieldReverse(i), second);
}
uvec2 pixelOffsetBits(ivec2 px) {
    uvec2 p = uvec2(px);
    uint index = 0u;
    for (uint k = 0u; k < 3u; ++k) {
        uint x = (p.x >> k) & 1u, y = (p.y >> k) & 1u;
        index |= ((x ^ y) | (y << 1u)) << (2u * k);
    }
    uvec2 tile = p >> 3u;
    uvec2 shift = uvec2(hashTile(tile), hashTile(tile + uvec2(0x5bd1e995u, 0x1b873593u)));
    return sobol2(index) ^ shift;
}

// Owen scrambling by hashing (Burley 2020, "Practical Hash-based Owen Scrambling"): a
// bijection of [0,1) in 32-bit fixed point in which each bit is flipped by a hash of the
// bits above it, so it maps every elementary interval onto one of the same size -- a
// scrambled (t,m,2)-net is still one -- and, unlike an XOR shift, it is not linear.
uint owenScramble(uint x, uint seed) {
    x = bitfieldReverse(x);
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16u) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return bitfieldReverse(x);
}

// Sample `index` (frame * samples per frame + k, the frame counted from the light's last
// history restart) at pixel px: the frame's point of the temporal sequence, digitally shifted
// (XOR) by the pixel's offset. The temporal sequence is the Sobol' (0,2)-sequence,
// Owen-scrambled, in Gray-code order:
//   - a history's first 2^m samples (1, 2, 4, 8, 16, 32 still frames; Gray code permutes
//     every aligned block of 2^m indices within itself) form a (0,m,2)-net, one sample in
//     every 1/2^m of the light in each of the net's partitions, and an XOR shift keeps that.
//     With a still view the 16-frame error is that noise, not bias (docs/soft_shadows.md),
//     and at 16 samples the net's error over a penumbra (a straight edge through the disc) is
//     12% below the R2 sequence's used before (0.043 against 0.049 RMS, a Monte Carlo test
//     over random edges). Only an aligned block is a net: 16 frames from an arbitrary index
//     read 0.060 in the same test. Hence the index counts from the light's history restart
//     (ShadowLight.params.y), not the frame counter: a light that changed at frame 7 starts
//     its net at its own frame 0. (A history is at most 32 frames, then a running mean with
//     weight 1/32: there a sliding window of this sequence does a little worse than R2's,
//     0.0225 against 0.0204 at frame 100 in the same test, both far below the noise that
//     matters; at 48 frames the renderer still read 6-9% below R2.)
//   - in Gray-code order consecutive indices differ in one bit, so consecutive samples differ
//     by one Sobol' direction number, whose second coordinate always has its top bit: any two
//     consecutive frames sample opposite halves of the light. Under motion a pixel's short
//     history is a sliding window, not an aligned block; in natural order the 0.53 deg sun's
//     16-frame orbit read 0.205 (six frame offsets, RMS) against R2's 0.186, in Gray order
//     0.175;
//   - the scramble keeps neighbours' samples apart: unscrambled, sobol2(f) ^ sobol2(index) =
//     sobol2(f ^ index) (the sequence is linear over XOR), and the 16 pixels of a 4x4 block
//     would trace the same 16 directions over 16 frames.
// Within one frame every pixel shifts the same point, so the offsets' spatial stratification
// (every 2x2 block one sample per quadrant) holds in every frame.
uvec2 scrambledSobol2(uint i) {
    uvec2 t = sobol2(i);
    return uvec2(owenScramble(t.x, 0x68bc21ebu), owenScramble(t.y, 0x02e5be93u));
}
// `index` counts from the light's last history restart (so a history's first 2^m frames are
// a net wherever the frame counter stood); `shift` (XOR: the nets stay nets) differs per
// restart, so a light that changes every frame does not trace one fixed pattern.
vec2 shadowSample(ivec2 px, uint index, uvec2 shift) {
    // XOR-shifted so that frame 0 samples (0.5, 0.5) ^ offset, as R2 did: a digital shift
    // keeps every net above, and a single frame's samples stay as they were.
    uvec2 t = scrambledSobol2(index ^ (index >> 1u)) ^ scrambledSobol2(0u) ^ uvec2(0x80000000u);
    uvec2 bits = t ^ pixelOffsetBits(px) ^ shift;
    return vec2(bits >> 8u) * (1.0 / 16777216.0);  // 24 bits: exact in a float, below 1
}

// A direction uniform in solid angle over the cone of half-angle acos(cosMax) around w.
vec3 sampleCone(vec3 w, float cosMax, vec2 u) {
    float cosT = 1.0 - u.x * (1.0 - cosMax);
    float sinT = sqrt(max(0.0, 1.0 - cosT * cosT));
    float phi = kTwoPi * u.y;
    // Orthonormal basis around w (Duff et al. 2017).
    float s = w.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + w.z);
    float b = w.x * w.y * a;
    vec3 t = vec3(1.0 + s * w.x * w.x * a, s * b, -s * w.x);
    vec3 bt = vec3(b, s + w.y * w.y * a, -w.y);
    return normalize(t * (cos(phi) * sinT) + bt * (sin(phi) * sinT) + w * cosT);
}

// What a pixel sees of one light before sampling it.
struct LightView {
    vec3 axis;      // unit, from the surface toward the light's centre
    float cosMax;   // the cone of directions that reach the light (1 = a point)
    float distance; // to the centre (local lights)
    float radius;   // sphere radius (local lights)
    bool sun;
};

// False when the light cannot reach the point at all: dark (VOLTEX_LIGHT_FLAG_DARK), out of
// range, outside the spot's outer cone (seen from the light's centre) or wholly below the
// surface's horizon. Those pixels get visibility 0 without a ray -- the light cannot light them.
// (Lights are read from the block by index, never copied whole: a std140 struct copied into
// a local becomes OpCopyLogical, which this glslang cannot validate.)
#define light shadowLights.lights[index]
bool viewLight(uint index, vec3 P, vec3 n, out LightView v) {
    v.sun = light.params.x == VOLTEX_LIGHT_DIRECTIONAL;
    if ((light.params.y & VOLTEX_LIGHT_FLAG_DARK) != 0u) return false;
    v.radius = light.positionRadius.w;
    if (v.sun) {
        v.axis = -normalize(light.directionAngle.xyz);
        v.cosMax = cos(light.directionAngle.w);
        v.distance = kSunRayTMax;
    } else {
        vec3 toLight = light.positionRadius.xyz - P;
        v.distance = length(toLight);
        if (light.colorRange.w > 0.0 && v.distance >= light.colorRange.w) return false;
        v.axis = toLight / v.distance;
        if (light.params.x == VOLTEX_LIGHT_SPOT &&
            dot(-v.axis, light.directionAngle.xyz) < uintBitsToFloat(light.params.z)) return false;
        float sinMax = v.distance > v.radius ? v.radius / v.distance : 1.0;
        v.cosMax = sqrt(max(0.0, 1.0 - sinMax * sinMax));
    }
    // The cone's widest direction still below the horizon: dot(n, axis) <= -sin(half-angle).
    float sinMax = sqrt(max(0.0, 1.0 - v.cosMax * v.cosMax));
    return dot(n, v.axis) > -sinMax;  // a point light: > 0, the hard pass's facing rule
}
#undef light

// Sample k of `samples` at pixel px toward a sized light seen as v, `framesBack` frames ago
// (0: this frame; the edge fit also recomputes last frame's): the frame counted from the
// light's last history restart, and a shift per restart (0 for the one at frame 0:
// restartHash(0) = 0, so a light unchanged since frame 0 samples as unshifted).
vec3 sampleDirection(ivec2 px, uint layer, LightView v, uint k, uint samples, uint framesBack) {
    uint since = shadowLights.lights[layer].params.y >> VOLTEX_LIGHT_FRAMES_SHIFT;
    uint restart = shadowLights.counts.z - since;
    uvec2 shift = uvec2(restartHash(restart), restartHash(restartHash(restart) ^ restart * 0x9e3779b9u));
    return sampleCone(v.axis, v.cosMax, shadowSample(px, (since - framesBack) * samples + k, shift));
}

#endif
