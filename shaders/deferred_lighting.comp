#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Pass 4, deferred lighting: Cook-Torrance GGX for the sun and the point and spot lights
// (KHR_lights_punctual attenuation), IBL split-sum and SSGI for the ambient. The sun's shadow
// factor comes from the RT mask (bindings 7/8 of set 2, as the spec), PCF (PCSS-softened for
// a sized sun) over the shadow map, or -- soft shadows -- the denoised visibility of every
// light (binding 9, a layer per light of binding 10's list). Writes HDR colour and, separately,
// light 0's shadow factor (the dump's shadow.png, so the dump shows what lighting applied).
// A compute shader, not a full-screen fragment pass: one thread per pixel is all it needs,
// and on compute-first GPUs (NVIDIA H100: few graphics-capable TPCs) fragment throughput,
// not memory, bounded the full-screen version (docs/benchmarks.md).
#include "shared/bindings.h"
#include "shared/frame.h"
#include "shared/shadow_map.h"
#include "shared/shadow_lights.h"
#include "sky.glsl"

layout(local_size_x = VOLTEX_SCREEN_WORKGROUP, local_size_y = VOLTEX_SCREEN_WORKGROUP) in;
layout(set = VOLTEX_SET_LIGHTING_OUTPUT, binding = VOLTEX_BINDING_LIGHTING_HDR, rgba16f) uniform writeonly image2D outHdr;
layout(set = VOLTEX_SET_LIGHTING_OUTPUT, binding = VOLTEX_BINDING_LIGHTING_SHADOW, r8) uniform writeonly image2D outShadowFactor;

layout(std140, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_FRAME_UNIFORM) uniform FrameBlock {
    FrameUniform frame;
};

layout(set = VOLTEX_SET_GBUFFER, binding = VOLTEX_BINDING_GBUFFER_POSITION) uniform texture2D gPosition;
layout(set = VOLTEX_SET_GBUFFER, binding = VOLTEX_BINDING_GBUFFER_NORMAL) uniform texture2D gNormal;
layout(set = VOLTEX_SET_GBUFFER, binding = VOLTEX_BINDING_GBUFFER_SHADING_NORMAL) uniform texture2D gShadingNormal;
layout(set = VOLTEX_SET_GBUFFER, binding = VOLTEX_BINDING_GBUFFER_ALBEDO) uniform texture2D gAlbedo;
layout(set = VOLTEX_SET_GBUFFER, binding = VOLTEX_BINDING_GBUFFER_MATERIAL) uniform texture2D gMaterial;
layout(set = VOLTEX_SET_GBUFFER, binding = VOLTEX_BINDING_GBUFFER_EMISSIVE) uniform texture2D gEmissive;

layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_SHADOW_MAP) uniform texture2D t_shadow;
layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_SHADOW_SAMPLER) uniform samplerShadow s_shadow;
layout(std140, set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_SHADOW_UNIFORM) uniform ShadowBlock {
    ShadowUniform shadow;
};
layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_IRRADIANCE) uniform samplerCube t_irradiance;
layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_PREFILTERED) uniform samplerCube t_prefiltered;
layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_BRDF_LUT) uniform sampler2D t_brdf_lut;
layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_SSGI) uniform sampler2D t_ssgi;
layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_RT_SHADOW) uniform texture2D t_rt_shadow;
layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_RT_SHADOW_SAMPLER) uniform sampler s_rt_shadow;
layout(set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_VISIBILITY) uniform texture2DArray t_visibility;
layout(std140, set = VOLTEX_SET_LIGHTING, binding = VOLTEX_BINDING_SHADOW_LIGHTS) uniform ShadowLightsBlock {
    ShadowLightsUniform shadowLights;
};

#include "lighting_common.glsl"

float pcfShadow(vec3 worldPos, vec3 ng) {
    // Normal offset (scaled to a shadow-map texel in world units) plus the slope-scaled
    // raster bias of the shadow-map pass: together they keep lit faces acne-free.
    vec4 clip = shadow.lightViewProj * vec4(worldPos + ng * shadow.params.z, 1.0);
    vec3 ndc = clip.xyz / clip.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) return 1.0;
    float ref = ndc.z - shadow.params.w;
    int r = int(shadow.params.y);
    float sum = 0.0;
    for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x)
            sum += textureLod(sampler2DShadow(t_shadow, s_shadow),
                              vec3(uv + vec2(x, y) * shadow.params.x, ref), 0.0);
    return sum / float((2 * r + 1) * (2 * r + 1));
}

// PCSS (Fernando 2005) for a sun of cone half-angle `halfAngle`: the average blocker depth
// over a search region sets the filter width, so the PCF fallback's penumbra widens with the
// distance to the occluder like the RT path's instead of staying one kernel wide. The map is
// orthographic: world sizes convert to map units through the rows of lightViewProj.
//
// Both the search and the filter compare each tap against the receiver's own plane at that tap
// (receiver-plane depth bias, Isidoro 2006), not against the pixel's depth: their taps reach
// dozens of texels, and across that a floor the sun lights at a slant changes depth by far more
// than the constant bias, so its own light-ward texels counted as blockers -- the lit floor
// beside a shadow darkened in a dither of rings, and its penumbra came out about 1.6 times too
// wide (the contact scene at 5 degrees against the converged reference: tests/gpu/test_soft_shadows.cpp).
float pcssShadow(vec3 worldPos, vec3 ng, float halfAngle) {
    vec4 clip = shadow.lightViewProj * vec4(worldPos + ng * shadow.params.z, 1.0);
    vec3 ndc = clip.xyz / clip.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) return 1.0;
    mat4 m = shadow.lightViewProj;
    vec3 rowX = vec3(m[0][0], m[1][0], m[2][0]), rowY = vec3(m[0][1], m[1][1], m[2][1]);
    vec3 rowZ = vec3(m[0][2], m[1][2], m[2][2]);
    float uvPerWorld = 0.5 * length(rowX);
    float depthPerWorld = length(rowZ);
    // The receiver plane's depth slope per unit of uv, from its normal in the map's axes (a
    // surface nearly edge-on to the light: capped, it is almost unlit anyway).
    vec3 nl = vec3(dot(ng, normalize(rowX)), dot(ng, normalize(rowY)), dot(ng, normalize(rowZ)));
    float nz = nl.z < 0.0 ? min(nl.z, -0.05) : max(nl.z, 0.05);
    vec2 slope = -nl.xy / nz * depthPerWorld / vec2(uvPerWorld, 0.5 * length(rowY));
    float ref = ndc.z - shadow.params.w;
    float spread = 2.0 * tan(halfAngle);  // penumbra width per unit of occluder distance
    float texel = shadow.params.x;
    ivec2 size = textureSize(t_shadow, 0);
    // Blockers can be anywhere between the receiver and the light: search the region the
    // widest possible penumbra covers, capped at 32 texels.
    float searchUv = clamp(ref / depthPerWorld * spread * uvPerWorld, texel, 32.0 * texel);
    float blockerSum = 0.0, blockers = 0.0;
    for (int y = -3; y <= 3; ++y)
        for (int x = -3; x <= 3; ++x) {
            vec2 offset = vec2(x, y) * (searchUv / 3.0);
            float d = texelFetch(t_shadow, clamp(ivec2((uv + offset) * vec2(size)), ivec2(0), size - 1), 0).r;
            float plane = ref + dot(slope, offset);
            if (d < plane) {
                blockerSum += plane - d;  // the blocker's distance above the receiver, in depth
                blockers += 1.0;
            }
        }
    if (blockers == 0.0) return 1.0;
    float occluderDistance = blockerSum / blockers / depthPerWorld;
    float filterUv = max(0.5 * occluderDistance * spread * uvPerWorld, texel);
    float sum = 0.0;
    for (int y = -3; y <= 3; ++y)
        for (int x = -3; x <= 3; ++x) {
            vec2 offset = vec2(x, y) * (filterUv / 3.0);
            sum += textureLod(sampler2DShadow(t_shadow, s_shadow), vec3(uv + offset, ref + dot(slope, offset)), 0.0);
        }
    return sum / 49.0;
}

vec3 viewRay(vec2 uv) {
    vec4 a = frame.invViewProj * vec4(uv * 2.0 - 1.0, 0.0, 1.0);
    vec4 b = frame.invViewProj * vec4(uv * 2.0 - 1.0, 1.0, 1.0);
    return normalize(b.xyz / b.w - a.xyz / a.w);
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(frame.viewport.x) || px.y >= int(frame.viewport.y)) return;
    vec2 uv = (vec2(px) + 0.5) * frame.viewport.zw;  // the pixel centre, as gl_FragCoord was
    uint viewMode = frame.options.y;
    vec4 position = texelFetch(gPosition, px, 0);

    if (position.w == 0.0) {  // background: coverage bit, never |position|
        vec3 dir = viewRay(uv);
        // With IBL the environment itself: prefiltered mip 0 is roughness 0.
        vec3 sky = frame.options.z != 0u ? textureLod(t_prefiltered, dir, 0.0).rgb * frame.ambient.w
                                         : proceduralSky(dir);
        imageStore(outHdr, px, vec4(viewMode == VOLTEX_VIEW_FINAL ? sky : vec3(0.0), 1.0));
        imageStore(outShadowFactor, px, vec4(1.0));
        return;
    }

    vec3 P = position.xyz;
    vec3 ng = normalize(texelFetch(gNormal, px, 0).xyz);
    vec3 N = normalize(texelFetch(gShadingNormal, px, 0).xyz);
    vec3 albedo = texelFetch(gAlbedo, px, 0).rgb;
    vec3 mro = texelFetch(gMaterial, px, 0).xyz;
    float metallic = mro.x;
    float roughness = clamp(mro.y, 0.04, 1.0);
    float materialAo = mro.z;  // the occlusion texture: scales indirect light only (glTF)
    vec3 V = normalize(VOLTEX_TOWARDS_VIEWER(frame, P));
    vec3 L = -normalize(frame.lightDir.xyz);

    // Shadow factor. A surface whose geometric normal faces away from the sun is unlit
    // whatever the occluders (the RT pass applies the same rule before tracing).
    float shadowFactor = 1.0;
    uint source = frame.options.x;
    bool sunListed = shadowLights.counts.w != 0u;
    if (source == VOLTEX_SHADOW_SOURCE_RT) {
        shadowFactor = textureLod(sampler2D(t_rt_shadow, s_rt_shadow), uv, 0.0).r;
    } else if (source == VOLTEX_SHADOW_SOURCE_SOFT) {
        shadowFactor = shadowLights.counts.x > 0u ? texelFetch(t_visibility, ivec3(px, 0), 0).r : 1.0;
    } else if (source == VOLTEX_SHADOW_SOURCE_PCF) {
        float halfAngle = sunListed ? shadowLights.lights[0].directionAngle.w : 0.0;
        shadowFactor = dot(ng, L) <= 0.0 ? 0.0 : halfAngle > 0.0 ? pcssShadow(P, ng, halfAngle) : pcfShadow(P, ng);
    }

    // SSGI: rgb indirect diffuse irradiance / pi, a ambient occlusion (1 = open).
    vec4 ssgi = frame.options.w != 0u ? textureLod(t_ssgi, uv, 0.0) : vec4(0.0, 0.0, 0.0, 1.0);
    float ssao = ssgi.a;
    float ao = ssao * materialAo;

    vec3 F0 = mix(vec3(0.04), albedo, metallic);
    float NdotV = max(dot(N, V), 1e-4);
    float sunShadow = sunListed || source != VOLTEX_SHADOW_SOURCE_SOFT ? shadowFactor : 1.0;
    vec3 direct = brdfTimesCosine(N, V, L, albedo, metallic, roughness, F0) * frame.lightColor.rgb * sunShadow;

    // Point and spot lights, after the sun in the list. Only the soft path shadows them; the
    // PCF fallback and the hard mask light them unshadowed (docs/soft_shadows.md).
    for (uint i = sunListed ? 1u : 0u; i < shadowLights.counts.x; ++i) {
#define light shadowLights.lights[i]  // by index: a whole std140 struct copy is OpCopyLogical
        vec3 Ll;
        float attenuation = localLightAttenuation(i, P, Ll);
        if (attenuation <= 0.0) continue;
        float visibility = source == VOLTEX_SHADOW_SOURCE_SOFT ? texelFetch(t_visibility, ivec3(px, i), 0).r : 1.0;
        direct += brdfTimesCosine(N, V, Ll, albedo, metallic, roughness, F0) * light.colorRange.rgb * attenuation *
                  visibility;
#undef light
    }

    // Ambient light: a diffuse part (occluded by AO), a specular part (occluded by the
    // specular occlusion derived from AO), and SSGI's indirect diffuse on top. The
    // diffuse response is shared with SSGI so both see the same energy split.
    vec3 ambientDiffuse, ambientSpecular, diffuseResponse;
    ambientLight(N, V, albedo, metallic, roughness, F0, ambientDiffuse, ambientSpecular, diffuseResponse);
    // Specular occlusion from AO (Lagarde and de Rousiers 2014); exactly 1 where ao = 1.
    float specularAo = clamp(pow(NdotV + ao, exp2(-16.0 * roughness - 1.0)) - 1.0 + ao, 0.0, 1.0);
    vec3 ambient = ambientDiffuse * ao + ambientSpecular * specularAo;
    vec3 color = direct + ambient + ssgi.rgb * diffuseResponse * materialAo + texelFetch(gEmissive, px, 0).rgb;

    switch (viewMode) {
        case VOLTEX_VIEW_ALBEDO: color = albedo; break;
        case VOLTEX_VIEW_NORMAL: color = N * 0.5 + 0.5; break;
        case VOLTEX_VIEW_POSITION: color = fract(P / max(frame.sceneScale.x * 0.25, 1e-6)); break;
        case VOLTEX_VIEW_DEPTH: color = vec3(clamp(length(frame.cameraPos.xyz - P) /
                                                   (4.0 * frame.sceneScale.x), 0.0, 1.0)); break;
        case VOLTEX_VIEW_SHADOW: color = vec3(shadowFactor); break;
        case VOLTEX_VIEW_SSGI: color = ssgi.rgb; break;
        case VOLTEX_VIEW_AO: color = vec3(ao); break;
        default: break;
    }
    imageStore(outHdr, px, vec4(color, 1.0));
    imageStore(outShadowFactor, px, vec4(shadowFactor));
}
