// Shading shared by every pass that lights a surface: the deferred lighting pass (opaque
// surfaces, from the G-buffer) and the transparent pass (blended surfaces, from ray hits).
// One BRDF, one light attenuation and one ambient model, so a blended surface lit in front of
// an opaque one of the same material matches it. The includer declares `frame` (FrameUniform),
// `shadowLights` (ShadowLightsUniform) and the IBL textures t_irradiance, t_prefiltered and
// t_brdf_lut.
#ifndef VOLTEX_LIGHTING_COMMON_GLSL
#define VOLTEX_LIGHTING_COMMON_GLSL

const float PI = 3.14159265358979;

float distributionGGX(float NdotH, float a) {
    float a2 = a * a;
    float d = NdotH * NdotH * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

float geometrySmith(float NdotV, float NdotL, float roughness) {
    float k = (roughness + 1.0) * (roughness + 1.0) / 8.0;  // direct-light remapping
    return (NdotV / (NdotV * (1.0 - k) + k)) * (NdotL / (NdotL * (1.0 - k) + k));
}

vec3 fresnelSchlick(float cosTheta, vec3 F0) {
    return F0 + (1.0 - F0) * pow(clamp(1.0 - cosTheta, 0.0, 1.0), 5.0);
}

vec3 fresnelSchlickRoughness(float cosTheta, vec3 F0, float roughness) {
    return F0 + (max(vec3(1.0 - roughness), F0) - F0) * pow(clamp(1.0 - cosTheta, 0.0, 1.0), 5.0);
}

// Cook-Torrance GGX plus Lambert for one light direction L, times N.L: multiply by the
// light's radiance (and shadow) to get its contribution.
vec3 brdfTimesCosine(vec3 N, vec3 V, vec3 L, vec3 albedo, float metallic, float roughness, vec3 F0) {
    float NdotV = max(dot(N, V), 1e-4);
    float NdotL = max(dot(N, L), 0.0);
    vec3 H = normalize(V + L);
    float NdotH = max(dot(N, H), 0.0);
    vec3 F = fresnelSchlick(max(dot(H, V), 0.0), F0);
    float D = distributionGGX(NdotH, roughness * roughness);
    float G = geometrySmith(NdotV, NdotL, roughness);
    vec3 specular = D * G * F / max(4.0 * NdotV * NdotL, 1e-4);
    vec3 kd = (1.0 - F) * (1.0 - metallic);
    return (kd * albedo / PI + specular) * NdotL;
}

#include "local_lights.glsl"

// Ambient light before occlusion: a diffuse part, a specular part, and the diffuse response
// that SSGI's indirect light is multiplied by (so both see the same energy split).
void ambientLight(vec3 N, vec3 V, vec3 albedo, float metallic, float roughness, vec3 F0,
                  out vec3 ambientDiffuse, out vec3 ambientSpecular, out vec3 diffuseResponse) {
    float NdotV = max(dot(N, V), 1e-4);
    if (frame.options.z != 0u) {
        // Split-sum IBL (Karis 2013) with Fdez-Aguera's (2019) multiple-scattering
        // compensation. FssEss = Fr A + B from the LUT is the single-scattered specular
        // albedo; FmsEms is the energy single-scattering GGX loses, returned as
        // diffuse-like light; the diffuse lobe gets only what the specular lobes leave.
        // The plain split sum, kd = (1 - F) beside F A + B, misses a white furnace by up to
        // 3% at roughness 1 and by up to 20% at grazing angles on smooth dielectrics
        // (tests/gpu/test_ibl.cpp); this sums to exactly 1 for a white dielectric or metal
        // under a uniform environment, at any roughness and N.V.
        vec2 brdf = textureLod(t_brdf_lut, vec2(NdotV, roughness), 0.0).rg;
        vec3 Fr = fresnelSchlickRoughness(NdotV, F0, roughness);
        vec3 FssEss = Fr * brdf.x + brdf.y;
        float Ems = 1.0 - (brdf.x + brdf.y);
        vec3 Favg = F0 + (1.0 - F0) / 21.0;
        vec3 FmsEms = Ems * FssEss * Favg / (1.0 - Favg * Ems);
        diffuseResponse = albedo * (1.0 - metallic) * (1.0 - FssEss - FmsEms);
        vec3 R = reflect(-V, N);
        float maxMip = float(textureQueryLevels(t_prefiltered) - 1);  // mip = roughness * maxMip
        vec3 prefiltered = textureLod(t_prefiltered, R, roughness * maxMip).rgb;
        vec3 irradiance = textureLod(t_irradiance, N, 0.0).rgb;  // E / pi
        ambientDiffuse = (diffuseResponse + FmsEms) * irradiance * frame.ambient.w;
        ambientSpecular = FssEss * prefiltered * frame.ambient.w;
    } else {
        diffuseResponse = albedo * (1.0 - metallic);
        ambientDiffuse = frame.ambient.rgb * albedo * (1.0 - metallic);
        ambientSpecular = frame.ambient.rgb * F0 * 0.5;
    }
}

#endif
