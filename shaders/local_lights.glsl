// How the point and spot lights of ShadowLightsUniform fall off, shared by every pass that
// lights a surface with them (lighting_common.glsl) and by SSGI's first bounce
// (ssgi_prepare.comp), so that light bounces off a surface as it lands there. The includer
// declares `shadowLights` (ShadowLightsUniform).
#ifndef VOLTEX_LOCAL_LIGHTS_GLSL
#define VOLTEX_LOCAL_LIGHTS_GLSL
#include "shared/shadow_lights.h"

// KHR_lights_punctual's attenuation of point or spot light `i` of the light list at P (the
// recommended window, smooth to zero at the range, over d^2; the spot's cone), and the unit
// direction from P toward it. Read by index: a whole std140 struct copy is OpCopyLogical.
float localLightAttenuation(uint i, vec3 P, out vec3 Ll) {
#define light shadowLights.lights[i]
    vec3 toLight = light.positionRadius.xyz - P;
    float d2 = max(dot(toLight, toLight), 1e-8);
    Ll = toLight * inversesqrt(d2);
    float range = light.colorRange.w;
    float window = range > 0.0 ? clamp(1.0 - pow(d2 / (range * range), 2.0), 0.0, 1.0) : 1.0;
    float attenuation = window / d2;
    if (light.params.x == VOLTEX_LIGHT_SPOT) {
        float cosOuter = uintBitsToFloat(light.params.z), cosInner = uintBitsToFloat(light.params.w);
        float t = clamp((dot(light.directionAngle.xyz, -Ll) - cosOuter) / max(1e-3, cosInner - cosOuter), 0.0, 1.0);
        attenuation *= t * t;
    }
    return attenuation;
#undef light
}

#endif
