// Helpers shared by the IBL precompute shaders: cube-face addressing, texel solid angles and
// GGX importance sampling. GGX uses alpha = roughness^2, as deferred_lighting.comp does.
#ifndef VOLTEX_IBL_COMMON_GLSL
#define VOLTEX_IBL_COMMON_GLSL

const float PI = 3.14159265358979;

// World direction through face coordinates st in [-1, 1]^2 of cube face `face`, inverting
// the Vulkan face selection table (+X, -X, +Y, -Y, +Z, -Z; s right, t down), so a
// textureLod(cube, cubeDirection(f, st)) lands exactly where imageStore(cube, (x, y, f))
// wrote. Not normalised.
vec3 cubeDirection(uint face, vec2 st) {
    switch (face) {
        case 0u: return vec3(1.0, -st.y, -st.x);
        case 1u: return vec3(-1.0, -st.y, st.x);
        case 2u: return vec3(st.x, 1.0, st.y);
        case 3u: return vec3(st.x, -1.0, -st.y);
        case 4u: return vec3(st.x, -st.y, 1.0);
        default: return vec3(-st.x, -st.y, -1.0);
    }
}

// Centre of texel xy of a size x size face, in face coordinates.
vec2 texelCentre(uvec2 xy, uint size) { return (vec2(xy) + 0.5) / float(size) * 2.0 - 1.0; }

// Solid angle of texel xy of a size x size face: the area integral of (1 + s^2 + t^2)^-3/2
// over the texel, in closed form (A(s, t) = atan(s t / sqrt(1 + s^2 + t^2))). The six faces'
// texels sum to 4 pi exactly.
float areaElement(float s, float t) { return atan(s * t, sqrt(s * s + t * t + 1.0)); }
float texelSolidAngle(uvec2 xy, uint size) {
    float inv = 2.0 / float(size);
    float s0 = float(xy.x) * inv - 1.0, t0 = float(xy.y) * inv - 1.0;
    float s1 = s0 + inv, t1 = t0 + inv;
    return areaElement(s0, t0) - areaElement(s0, t1) - areaElement(s1, t0) + areaElement(s1, t1);
}

float radicalInverseVdC(uint bits) {
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return float(bits) * 2.3283064365386963e-10;
}

vec2 hammersley(uint i, uint n) { return vec2(float(i) / float(n), radicalInverseVdC(i)); }

// A half vector distributed as D(h) (n.h) about +z (Karis 2013, "Real Shading in UE4").
vec3 sampleGGXLocal(vec2 xi, float alpha) {
    float phi = 2.0 * PI * xi.x;
    float cosTheta = sqrt((1.0 - xi.y) / (1.0 + (alpha * alpha - 1.0) * xi.y));
    float sinTheta = sqrt(max(1.0 - cosTheta * cosTheta, 0.0));
    return vec3(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta);
}

// The same about n, through an arbitrary tangent frame.
vec3 importanceSampleGGX(vec2 xi, float alpha, vec3 n) {
    vec3 h = sampleGGXLocal(xi, alpha);
    vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    vec3 tx = normalize(cross(up, n));
    vec3 ty = cross(n, tx);
    return tx * h.x + ty * h.y + n * h.z;
}

float distributionGGX(float NdotH, float alpha) {
    float a2 = alpha * alpha;
    float d = NdotH * NdotH * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

#endif
