#version 460
#extension GL_GOOGLE_include_directive : require
// SSGI 1/4, prepare: one G-buffer texel per trace-resolution texel (the top-left one of its
// block, so the upsample knows exactly where each sample sits) -> world position, geometric
// normal and the radiance this surface sends back out as the first bounce.
//
// The first bounce is a direct-only estimate, albedo (1 - metallic) E / pi with E the sun's
// and every point and spot light's irradiance (KHR attenuation, as lighting has it), WITHOUT
// shadows: SSGI runs before the shadow passes (see ssgi_pass.h for why).
#include "ssgi_common.glsl"
#include "shared/shadow_lights.h"

layout(std140, set = 0, binding = VOLTEX_BINDING_SSGI_LIGHTS) uniform ShadowLightsBlock {
    ShadowLightsUniform shadowLights;
};
#include "local_lights.glsl"

layout(set = 0, binding = VOLTEX_BINDING_SSGI_GBUFFER_POSITION) uniform texture2D gPosition;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_GBUFFER_NORMAL) uniform texture2D gNormal;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_GBUFFER_SHADING) uniform texture2D gShadingNormal;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_GBUFFER_ALBEDO) uniform texture2D gAlbedo;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_GBUFFER_MATERIAL) uniform texture2D gMaterial;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_POSITION, rgba32f) uniform writeonly image2D outPosition;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_NORMAL, rgba16f) uniform writeonly image2D outNormal;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_RADIANCE, rgba16f) uniform writeonly image2D outRadiance;

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(q, imageSize(outPosition)))) return;
    ivec2 src = min(q * int(pc.config.w), textureSize(gPosition, 0) - 1);
    vec4 position = texelFetch(gPosition, src, 0);
    if (position.w == 0.0) {  // background
        imageStore(outPosition, q, vec4(0.0));
        imageStore(outNormal, q, vec4(0.0));
        imageStore(outRadiance, q, vec4(0.0));
        return;
    }
    vec3 ng = normalize(texelFetch(gNormal, src, 0).xyz);
    vec3 ns = normalize(texelFetch(gShadingNormal, src, 0).xyz);
    vec3 albedo = texelFetch(gAlbedo, src, 0).rgb * (1.0 - texelFetch(gMaterial, src, 0).x);
    vec3 L = -normalize(frame.lightDir.xyz);
    // A face turned away from the sun is unlit whatever its shading normal says (the
    // lighting pass applies the same rule); so from a point or spot light.
    float NdotL = dot(ng, L) > 0.0 ? max(dot(ns, L), 0.0) : 0.0;
    vec3 irradiance = frame.lightColor.rgb * NdotL;
    // The light list starts with the sun where it has one (counts.w): the point and spot
    // lights follow.
    for (uint i = shadowLights.counts.w != 0u ? 1u : 0u; i < shadowLights.counts.x; ++i) {
        vec3 Ll;
        float attenuation = localLightAttenuation(i, position.xyz, Ll);
        if (attenuation <= 0.0 || dot(ng, Ll) <= 0.0) continue;
        irradiance += shadowLights.lights[i].colorRange.rgb * (attenuation * max(dot(ns, Ll), 0.0));
    }
    vec3 radiance = albedo * irradiance / PI;
    imageStore(outPosition, q, vec4(position.xyz, 1.0));
    imageStore(outNormal, q, vec4(ng, 0.0));
    imageStore(outRadiance, q, vec4(radiance, 0.0));
}
