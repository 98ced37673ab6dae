// Shadow rays toward the lights of ShadowLightsUniform (docs/soft_shadows.md): one light's
// visibility from a surface point, along the directions of shadow_sample_sequence.glsl.
// Shared by the soft shadow pass (both RT variants) and the transparent pass, so every
// surface that traces shadows traces the same rays. The includer declares the `shadowLights`
// block and defines traceOccluded().
#ifndef VOLTEX_SHADOW_SAMPLING_GLSL
#define VOLTEX_SHADOW_SAMPLING_GLSL
#include "ray_offset.glsl"
#include "shadow_sample_sequence.glsl"

// True if a ray from origin along dir hits anything before tMax; hitT is where (any hit).
bool traceOccluded(vec3 origin, vec3 dir, float tMax, out float hitT);

// The ray length to the sampled point on the light's sphere (the nearer intersection).
float rayTMax(LightView v, vec3 dir) {
    if (v.sun) return kSunRayTMax;
    if (v.radius == 0.0 || v.distance <= v.radius) return v.distance;
    float b = v.distance * dot(v.axis, dir);
    float c = v.distance * v.distance - v.radius * v.radius;
    return b - sqrt(max(0.0, b * b - c));
}

// A sized light's samples include directions that graze the surface (a low sun, a light
// straddling the horizon); whether such a ray clears the neighbouring faces of a curved
// surface depends on how high above the surface it starts, well beyond float error. Those
// rays start at least 1e-4 of the scene's radius up, the offset of the Embree reference
// this is measured against (src/reference/embree_reference.cpp, shadowRayOffset): with
// only the 256-ULP offset, a 40 m terrain (0.6 mm against the reference's 2.8 mm) read
// ~0.02 darker in its penumbrae. A point or hard light keeps the hard mask's origin
// exactly (SoftShadowPath.HardSunIsTheHardMaskBitForBit).
vec3 shadowRayOrigin(LightView v, vec3 P, vec3 n) {
    return v.cosMax < 1.0 ? P + n * max(rayOriginOffset(P), shadowLights.rays.x) : offsetRayOrigin(P, n);
}

// Visibility of light `layer` from pixel px over `samples` rays (a point light or the hard sun
// takes one): the unoccluded fraction, and the mean hit distance of the occluded ones (0 if
// none), which the denoiser turns into a penumbra width.
vec2 lightVisibility(ivec2 px, uint layer, vec3 P, vec3 n, uint samples) {
    LightView v;
    if (!viewLight(layer, P, n, v)) return vec2(0.0);
    vec3 origin = shadowRayOrigin(v, P, n);
    // A point (or the hard sun) has one direction: one ray, whatever --shadow-rays says.
    if (v.cosMax == 1.0) samples = 1u;
    float visible = 0.0, hitSum = 0.0, hits = 0.0;
    for (uint k = 0u; k < samples; ++k) {
        vec3 dir = v.cosMax < 1.0 ? sampleDirection(px, layer, v, k, samples, 0u) : v.axis;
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

// The soft pass's rays: --shadow-rays per light per pixel per frame, which the denoiser
// accumulates.
vec2 lightVisibility(ivec2 px, uint layer, vec3 P, vec3 n) {
    return lightVisibility(px, layer, P, n, shadowLights.counts.y);
}

#endif
