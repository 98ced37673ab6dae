// Shadow rays toward the lights of ShadowLightsUniform (docs/soft_shadows.md): the sample
// sequence, the cone / spherical-cap sampling, the reachability test and one light's
// visibility from a surface point. Shared by the soft shadow pass (both RT variants) and the
// transparent pass, so every surface that traces shadows traces the same rays. The includer
// declares the `shadowLights` block and defines traceOccluded().
#ifndef VOLTEX_SHADOW_SAMPLING_GLSL
#define VOLTEX_SHADOW_SAMPLING_GLSL
#include "ray_offset.glsl"

// Unbounded, as the hard pass: the sun is infinitely far away.
const float kSunRayTMax = 3.0e38;
const float kTwoPi = 6.28318530718;

// True if a ray from origin along dir hits anything before tMax; hitT is where (any hit).
bool traceOccluded(vec3 origin, vec3 dir, float tMax, out float hitT);

// A per-pixel 2D offset with blue-noise-like structure, so that the 1-sample-per-pixel
// neighbours the spatial denoiser averages cover the light's disc evenly: every aligned 2x2
// block of pixels holds one offset per quadrant of [0,1)^2, every aligned 4x4 and 8x8 block a
// (0,4,2)- and (0,6,2)-net, from the 2D Sobol' (0,2)-sequence indexed in Bayer order (the
// lowest index bits pick the position inside a 2x2 block). A random digital shift per 8x8
// tile (XOR, which keeps the net property) breaks the period. (An interleaved-gradient-noise
// pair, used before, put the two coordinates on one line: its neighbours sampled a curve
// through the disc, not the disc.)
uint hashTile(uvec2 t) {
    uint h = t.x * 0x8da6b343u ^ t.y * 0xd8163841u ^ 0x9e3779b9u;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}
vec2 pixelOffset(ivec2 px) {
    uvec2 p = uvec2(px);
    uint index = 0u;
    for (uint k = 0u; k < 3u; ++k) {
        uint x = (p.x >> k) & 1u, y = (p.y >> k) & 1u;
        index |= ((x ^ y) | (y << 1u)) << (2u * k);
    }
    // Sobol' dimension 2: direction numbers v1 = 2^31, v(k+1) = v(k) ^ (v(k) >> 1).
    uint second = 0u;
    uint v = 0x80000000u;
    for (uint i = index; i != 0u; i >>= 1u, v ^= v >> 1u)
        if ((i & 1u) != 0u) second ^= v;
    uvec2 tile = p >> 3u;
    uvec2 shift = uvec2(hashTile(tile), hashTile(tile + uvec2(0x5bd1e995u, 0x1b873593u)));
    uvec2 bits = uvec2(bitfieldReverse(index), second) ^ shift;
    return vec2(bits >> 8u) * (1.0 / 16777216.0);  // 24 bits: exact in a float, below 1
}

// Sample k of frame f: the R2 sequence (Roberts 2018, the plastic number) advanced once per
// sample, Cranley-Patterson rotated by the pixel's offset. Low-discrepancy over frames at each
// pixel, and over neighbouring pixels within a frame.
vec2 shadowSample(ivec2 px, uint index) {
    const vec2 alpha = vec2(0.7548776662466927, 0.5698402909980532);
    return fract(vec2(0.5) + alpha * float(index & 0xFFFFu) + pixelOffset(px));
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

// False when the light cannot reach the point at all: out of range, outside the spot's outer
// cone (seen from the light's centre) or wholly below the surface's horizon. Those pixels get
// visibility 0 without a ray -- the light cannot light them.
// (Lights are read from the block by index, never copied whole: a std140 struct copied into
// a local becomes OpCopyLogical, which this glslang cannot validate.)
#define light shadowLights.lights[index]
bool viewLight(uint index, vec3 P, vec3 n, out LightView v) {
    v.sun = light.params.x == VOLTEX_LIGHT_DIRECTIONAL;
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

// The ray length to the sampled point on the light's sphere (the nearer intersection).
float rayTMax(LightView v, vec3 dir) {
    if (v.sun) return kSunRayTMax;
    if (v.radius == 0.0 || v.distance <= v.radius) return v.distance;
    float b = v.distance * dot(v.axis, dir);
    float c = v.distance * v.distance - v.radius * v.radius;
    return b - sqrt(max(0.0, b * b - c));
}

// Visibility of light `layer` from pixel px: the unoccluded fraction of the samples, and the
// mean hit distance of the occluded ones (0 if none), which the denoiser turns into a
// penumbra width.
vec2 lightVisibility(ivec2 px, uint layer, vec3 P, vec3 n) {
    LightView v;
    if (!viewLight(layer, P, n, v)) return vec2(0.0);
    // A sized light's samples include directions that graze the surface (a low sun, a light
    // straddling the horizon); whether such a ray clears the neighbouring faces of a curved
    // surface depends on how high above the surface it starts, well beyond float error. Those
    // rays start at least 1e-4 of the scene's radius up, the offset of the Embree reference
    // this is measured against (src/reference/embree_reference.cpp, shadowRayOffset): with
    // only the 256-ULP offset, a 40 m terrain (0.6 mm against the reference's 2.8 mm) read
    // ~0.02 darker in its penumbrae. A point or hard light keeps the hard mask's origin
    // exactly (SoftShadowPath.HardSunIsTheHardMaskBitForBit).
    vec3 origin = v.cosMax < 1.0 ? P + n * max(rayOriginOffset(P), shadowLights.rays.x) : offsetRayOrigin(P, n);
    uint samples = shadowLights.counts.y;
    // A point (or the hard sun) has one direction: one ray, whatever --shadow-rays says.
    if (v.cosMax == 1.0) samples = 1u;
    float visible = 0.0, hitSum = 0.0, hits = 0.0;
    for (uint k = 0u; k < samples; ++k) {
        vec3 dir = v.axis;
        if (v.cosMax < 1.0) dir = sampleCone(v.axis, v.cosMax, shadowSample(px, shadowLights.counts.z * samples + k));
        if (dot(n, dir) <= 0.0) continue;  // below the horizon: occluded by the surface itself
        float hitT;
        if (traceOccluded(origin, dir, rayTMax(v, dir), hitT)) {
            hitSum += hitT;
            hits += 1.0;
        } else {
            visible += 1.0;
        }
    }
    return vec2(visible / float(samples), hits > 0.0 ? hitSum / hits : 0.0);
}

#endif
