// The soft-shadow denoiser's bindings and shared helpers (three stages: shadow_temporal,
// shadow_spatial_along, shadow_spatial_across). After NVIDIA NRD's SIGMA: temporal
// accumulation with reprojection and disocclusion tests, tiles that classify where a penumbra
// is and how wide it can be, and a spatial filter whose footprint follows that penumbra width.
#include "shared/bindings.h"
#include "shared/shadow_lights.h"
#include "history_surface.glsl"

layout(std140, set = 0, binding = VOLTEX_BINDING_DENOISE_LIGHTS) uniform ShadowLightsBlock {
    ShadowLightsUniform shadowLights;
};
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_POSITION) uniform texture2D gPosition;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_NORMAL) uniform texture2D gNormal;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_MOTION) uniform texture2D gMotion;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_PREV_SURFACE) uniform texture2D gPrevSurface;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_INPUT) uniform texture2DArray stageInput;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_AUX) uniform texture2DArray stageAux;

bool insideViewport(ivec2 px) {
    return px.x >= 0 && px.y >= 0 && px.x < int(shadowLights.viewport.x) && px.y < int(shadowLights.viewport.y);
}

// A pixel's ray label (the edge fit's, docs/soft_shadows.md) from its raw sample: 1 lit, 0
// blocked (a traced ray that met something has a hit distance), 2 no ray (background, beyond
// the light's reach, or below the horizon: those the soft pass counts 0 without tracing).
uint rayLabel(vec4 P, vec2 raw) { return P.w == 0.0 ? 2u : raw.x > 0.5 ? 1u : raw.y > 0.0 ? 0u : 2u; }

// Tiles (VOLTEX_DENOISE_TILE wide) per row of the viewport.
uint viewportTilesX() { return (uint(shadowLights.viewport.x) + VOLTEX_DENOISE_TILE - 1u) / VOLTEX_DENOISE_TILE; }

// World size of a pixel at P (perspective: grows with the distance to the camera).
float pixelFootprint(vec3 P) { return length(P - shadowLights.camera.xyz) * shadowLights.camera.w; }

// Lights are read from the block by index, never copied whole: a std140 struct copied into
// a local becomes OpCopyLogical, which this glslang cannot validate.
#define light shadowLights.lights[index]
bool hardLight(uint index) {
    return light.params.x == VOLTEX_LIGHT_DIRECTIONAL ? light.directionAngle.w == 0.0 : light.positionRadius.w == 0.0;
}

// False where a local light's range or spot cone ends before P: there visibility is 0 by
// rule, not by occlusion, and the spatial filter must not blur that cut into the lit side.
// False everywhere for a dark light (no ray traced it: nothing to denoise).
bool withinReach(uint index, vec3 P) {
    if ((light.params.y & VOLTEX_LIGHT_FLAG_DARK) != 0u) return false;
    if (light.params.x == VOLTEX_LIGHT_DIRECTIONAL) return true;
    vec3 fromLight = P - light.positionRadius.xyz;
    float d = length(fromLight);
    if (light.colorRange.w > 0.0 && d >= light.colorRange.w) return false;
    return light.params.x != VOLTEX_LIGHT_SPOT || dot(fromLight / d, light.directionAngle.xyz) >= uintBitsToFloat(light.params.z);
}

// A lower bound on how far any point Q may lie from P and share P's side of the light's range
// and spot-cone cuts (positive inside its reach): each cut is the zero set of a function whose
// gradient is at most 1 (range - |Q - L|) or 1 + |cos| (the cone: dot(Q - L, axis) - cos |Q - L|)
// long, so its value at P over that bound is a distance no point nearer crosses. Less what float
// rounding of withinReach()'s own test may move a cut by (a few ulps of the coordinates, the
// distance and the range), so that a point the bound admits the test admits too: in a scene far
// from the origin an ulp of a coordinate outgrows a few pixels' footprint.
float reachMargin(uint index, vec3 P) {
    if (light.params.x == VOLTEX_LIGHT_DIRECTIONAL) return 3.4e38;
    vec3 fromLight = P - light.positionRadius.xyz;
    float d = length(fromLight);
    float margin = light.colorRange.w > 0.0 ? light.colorRange.w - d : 3.4e38;
    if (light.params.x == VOLTEX_LIGHT_SPOT) {
        float cosOuter = uintBitsToFloat(light.params.z);
        margin = min(margin, (dot(fromLight, light.directionAngle.xyz) - cosOuter * d) / (1.0 + abs(cosOuter)));
    }
    return margin - 1e-5 * (length(P) + length(light.positionRadius.xyz) + d + light.colorRange.w);
}

// Penumbra width in world units at P for an occluder meanHit away (toward the light): the
// light's angular size seen past the occluder. Sun: hit * 2 tan(half-angle); sphere light at
// distance D: 2 r hit / (D - hit), similar triangles.
float penumbraWorld(uint index, vec3 P, float meanHit) {
    if (light.params.x == VOLTEX_LIGHT_DIRECTIONAL) return meanHit * 2.0 * tan(light.directionAngle.w);
    float D = length(light.positionRadius.xyz - P);
    return 2.0 * light.positionRadius.w * meanHit / max(D - meanHit, 1e-3 * D);
}

// The same in pixels, for a pixel footprint seen face-on (an upper bound: a surface seen at a
// grazing angle shows it narrower in one direction).
float penumbraPixels(uint index, vec3 P, float meanHit) {
    return penumbraWorld(index, P, meanHit) / max(pixelFootprint(P), 1e-12);
}

// Whether the light's cone of directions (sun) or visible cap (sphere) straddles the horizon
// of the surface at P: part of the light is below it, so visibility there is partial without
// any occluder, constant over a flat face and changing wherever the normal does.
bool straddlesHorizon(uint index, vec3 P, vec3 n) {
    vec3 axis;
    float sinMax;
    if (light.params.x == VOLTEX_LIGHT_DIRECTIONAL) {
        axis = -normalize(light.directionAngle.xyz);
        sinMax = sin(light.directionAngle.w);
    } else {
        vec3 toLight = light.positionRadius.xyz - P;
        float d = length(toLight);
        axis = toLight / d;
        sinMax = d > light.positionRadius.w ? light.positionRadius.w / d : 1.0;
    }
    return abs(dot(n, axis)) < sinMax;
}
#undef light
