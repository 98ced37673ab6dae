// The transparent pass (renderer/transparent_pass.h, docs/materials.md), shared by both RT
// variants: per pixel, the blended surfaces in front of the opaque one, nearest first, each
// shaded like the deferred lighting pass shades the G-buffer and shadowed by the soft shadow
// pass's rays, composited front to back over the lit image. A variant defines traceLayer()
// and traceOccluded() and includes this file (the ray-query one after defining
// VOLTEX_ALPHA_RAY_QUERY).
#include "shared/bindings.h"
#include "shared/frame.h"
#include "shared/shadow_lights.h"
#include "shared/transparent.h"
#include "transparent_hit.glsl"

layout(std140, set = VOLTEX_SET_TRANSPARENT_DATA, binding = VOLTEX_BINDING_TRANSPARENT_FRAME) uniform FrameBlock {
    FrameUniform frame;
};
layout(std140, set = VOLTEX_SET_TRANSPARENT_DATA, binding = VOLTEX_BINDING_TRANSPARENT_LIGHTS) uniform ShadowLightsBlock {
    ShadowLightsUniform shadowLights;
};
layout(set = VOLTEX_SET_TRANSPARENT_DATA, binding = VOLTEX_BINDING_TRANSPARENT_TLAS) uniform accelerationStructureEXT tlas;
layout(set = VOLTEX_SET_TRANSPARENT_DATA, binding = VOLTEX_BINDING_TRANSPARENT_POSITION) uniform texture2D gPosition;
layout(set = VOLTEX_SET_TRANSPARENT_DATA, binding = VOLTEX_BINDING_TRANSPARENT_HDR, rgba16f) uniform image2D hdr;
layout(std430, set = VOLTEX_SET_TRANSPARENT_DATA, binding = VOLTEX_BINDING_TRANSPARENT_STATS) buffer StatsBlock {
    TransparentStats stats;
};
layout(set = VOLTEX_SET_TRANSPARENT_AMBIENT, binding = VOLTEX_BINDING_TRANSPARENT_IRRADIANCE) uniform samplerCube t_irradiance;
layout(set = VOLTEX_SET_TRANSPARENT_AMBIENT, binding = VOLTEX_BINDING_TRANSPARENT_PREFILTERED) uniform samplerCube t_prefiltered;
layout(set = VOLTEX_SET_TRANSPARENT_AMBIENT, binding = VOLTEX_BINDING_TRANSPARENT_BRDF_LUT) uniform sampler2D t_brdf_lut;

#define VOLTEX_ALPHA_SCENE_SET VOLTEX_SET_RT_SCENE
#include "alpha_test.glsl"
#include "lighting_common.glsl"
#include "shadow_sampling.glsl"
#include "surface_normals.glsl"

// The nearest blended triangle along origin + t dir with t in [tMin, tMax], if any.
bool traceLayer(vec3 origin, vec3 dir, float tMin, float tMax, out LayerHit hit);

// The view ray through a point of the image (pixel units, top-left origin): it starts on the
// near plane, as the rasteriser clips, and works for perspective and orthographic cameras.
void viewRayThrough(vec2 pixel, out vec3 origin, out vec3 dir) {
    vec2 ndc = pixel * frame.viewport.zw * 2.0 - 1.0;
    vec4 a = frame.invViewProj * vec4(ndc, 0.0, 1.0);
    vec4 b = frame.invViewProj * vec4(ndc, 1.0, 1.0);
    origin = a.xyz / a.w;
    dir = normalize(b.xyz / b.w - origin);
}

// Barycentric weights (corners 1, 2) of where the ray o + t d meets the plane of the triangle
// w0 + (e1, e2): the neighbouring pixels' rays give the uv derivatives a fragment shader gets
// for free. A ray parallel to the plane keeps the pixel's own weights (no derivative).
vec2 planeBarycentrics(vec3 w0, vec3 e1, vec3 e2, vec3 o, vec3 d, vec2 fallback) {
    vec3 n = cross(e1, e2);
    float dn = dot(d, n);
    if (abs(dn) <= 1e-20 * dot(n, n)) return fallback;
    vec3 v = o + d * (dot(w0 - o, n) / dn) - w0;
    float d00 = dot(e1, e1), d01 = dot(e1, e2), d11 = dot(e2, e2), d20 = dot(v, e1), d21 = dot(v, e2);
    float denom = d00 * d11 - d01 * d01;
    return denom > 0.0 ? vec2(d11 * d20 - d01 * d21, d00 * d21 - d01 * d20) / denom : fallback;
}

// The scene's vertex data (alpha_test.glsl declares the buffers).
vec3 vertexPosition(uint v) { return vec3(alphaVertices[8u * v], alphaVertices[8u * v + 1u], alphaVertices[8u * v + 2u]); }
vec3 vertexNormal(uint v) { return vec3(alphaVertices[8u * v + 3u], alphaVertices[8u * v + 4u], alphaVertices[8u * v + 5u]); }
vec2 vertexUv0(uint v) { return vec2(alphaVertices[8u * v + 6u], alphaVertices[8u * v + 7u]); }
vec4 vertexTangent(uint v) {
    return vec4(alphaAttributes[8u * v], alphaAttributes[8u * v + 1u], alphaAttributes[8u * v + 2u], alphaAttributes[8u * v + 3u]);
}
vec4 vertexColor(uint v) {
    return vec4(unpackUnorm2x16(floatBitsToUint(alphaAttributes[8u * v + 6u])),
                unpackUnorm2x16(floatBitsToUint(alphaAttributes[8u * v + 7u])));
}

mat3 cofactor(mat3 m) { return mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1])); }

// A blended layer's surface, as gbuffer.frag would have written it.
struct LayerSurface {
    bool seen;      // false: the back of a single-sided material (the rasteriser culls it)
    vec3 P;
    vec3 ng;        // geometric normal, toward the viewer (shadow rays leave along it)
    vec3 ns;        // shading normal, normal-mapped
    vec4 baseColor; // a: coverage
    float metallic, roughness, occlusion;
    vec3 emissive;
};

LayerSurface layerSurface(LayerHit h, vec3 o, vec3 d, vec3 ox, vec3 dx, vec3 oy, vec3 dy) {
    LayerSurface s;
    uint first = alphaInstances[h.instance].firstIndex + 3u * h.primitive;
    uint offset = alphaInstances[h.instance].vertexOffset;
    const uint mat = alphaInstances[h.instance].material;
    bool colors = (alphaInstances[h.instance].flags & VOLTEX_INSTANCE_HAS_COLORS) != 0u;
    uint v[3] = uint[3](alphaIndices[first] + offset, alphaIndices[first + 1u] + offset, alphaIndices[first + 2u] + offset);
    mat3 M = mat3(h.objectToWorld);
    mat3 C = cofactor(M);
    vec3 w0 = h.objectToWorld * vec4(vertexPosition(v[0]), 1.0);
    vec3 w1 = h.objectToWorld * vec4(vertexPosition(v[1]), 1.0);
    vec3 w2 = h.objectToWorld * vec4(vertexPosition(v[2]), 1.0);
    vec3 e1 = w1 - w0, e2 = w2 - w0;

    // The file's front face (counter-clockwise in object space): the world triangle's own
    // winding, reversed by a mirroring transform (cross(M a, M b) = cofactor(M) (a x b)).
    vec3 faceNormal = cross(e1, e2);
    vec3 front = determinant(M) < 0.0 ? -faceNormal : faceNormal;
    bool doubleSided = (materials[mat].textures2.y & VOLTEX_MATERIAL_DOUBLE_SIDED) != 0u;
    // No early return for a culled face here: the caller skips it, and returning before the
    // material is fetched measured slower on the H100 on scenes without one (run 15:
    // stacked_blend 4.92 -> 5.31 ms, alpha_blend 0.362 -> 0.372 ms; docs/benchmarks.md).
    s.seen = doubleSided || dot(front, d) < 0.0;

    vec3 wc = vec3(1.0 - h.bary.x - h.bary.y, h.bary);
    vec2 bx = planeBarycentrics(w0, e1, e2, ox, dx, h.bary), by = planeBarycentrics(w0, e1, e2, oy, dy, h.bary);
    vec3 wx = vec3(1.0 - bx.x - bx.y, bx), wy = vec3(1.0 - by.x - by.y, by);
    vec2 uv0 = vec2(0.0), uv1 = vec2(0.0), uv0x = vec2(0.0), uv1x = vec2(0.0), uv0y = vec2(0.0), uv1y = vec2(0.0);
    vec3 nrm = vec3(0.0);
    vec4 tangent = vec4(0.0), color = colors ? vec4(0.0) : vec4(1.0);
    for (uint k = 0u; k < 3u; ++k) {
        vec2 a0 = vertexUv0(v[k]), a1 = alphaVertexUv1(v[k]);
        uv0 += wc[k] * a0;
        uv1 += wc[k] * a1;
        uv0x += wx[k] * a0;
        uv1x += wx[k] * a1;
        uv0y += wy[k] * a0;
        uv1y += wy[k] * a1;
        nrm += wc[k] * vertexNormal(v[k]);
        tangent += wc[k] * vertexTangent(v[k]);
        if (colors) color += wc[k] * vertexColor(v[k]);
    }

#define material materials[mat]
#define SAMPLE(slot) materialSampleGrad(mat, slot, uv0, uv1, uv0x, uv1x, uv0y, uv1y)
    s.baseColor = material.baseColorFactor * color;
    if (materialHasTexture(mat, VOLTEX_SLOT_BASE_COLOR)) s.baseColor *= SAMPLE(VOLTEX_SLOT_BASE_COLOR);

    // Normals as gbuffer.frag makes them: the face normal turned toward the viewer, then
    // surface_normals.glsl.
    s.P = h.objectToWorld * vec4(wc[0] * vertexPosition(v[0]) + wc[1] * vertexPosition(v[1]) + wc[2] * vertexPosition(v[2]), 1.0);
    vec3 toViewer = VOLTEX_TOWARDS_VIEWER(frame, s.P);
    s.ng = length(faceNormal) > 0.0 ? normalize(faceNormal) : normalize(toViewer);
    if (dot(s.ng, toViewer) < 0.0) s.ng = -s.ng;
    vec4 t = vec4(M * tangent.xyz, tangent.w * sign(determinant(M)));
    const bool mapped = materialHasTexture(mat, VOLTEX_SLOT_NORMAL);
    const vec3 tn = mapped ? SAMPLE(VOLTEX_SLOT_NORMAL).xyz * 2.0 - 1.0 : vec3(0.0, 0.0, 1.0);
    s.ns = surfaceShadingNormal(s.ng, C * nrm, t, mapped, tn, material.emissive.w);

    s.metallic = material.params.x;
    s.roughness = material.params.y;
    if (materialHasTexture(mat, VOLTEX_SLOT_METALLIC_ROUGHNESS)) {
        vec4 mr = SAMPLE(VOLTEX_SLOT_METALLIC_ROUGHNESS);
        s.roughness *= mr.g;
        s.metallic *= mr.b;
    }
    s.occlusion = 1.0;
    if (materialHasTexture(mat, VOLTEX_SLOT_OCCLUSION))
        s.occlusion = 1.0 + material.params.z * (SAMPLE(VOLTEX_SLOT_OCCLUSION).r - 1.0);
    s.emissive = material.emissive.rgb;
    if (materialHasTexture(mat, VOLTEX_SLOT_EMISSIVE)) s.emissive *= SAMPLE(VOLTEX_SLOT_EMISSIVE).rgb;
#undef SAMPLE
#undef material
    return s;
}

// Shadow rays per sized light for a layer at P. An opaque surface's one ray per light per frame
// is accumulated and filtered by the denoiser; a blended layer has no history to accumulate
// into (nothing says where it was last frame, and several may cover a pixel), so one ray would
// show on it as binary noise that changes every frame. It traces the light's average itself
// instead: VOLTEX_TRANSPARENT_SHADOW_RAY_BUDGET rays shared among the sized lights that reach
// it, at most VOLTEX_TRANSPARENT_SHADOW_RAYS each (16 consecutive indices of the sample
// sequence: a net, well stratified over the light), never fewer than --shadow-rays. A point
// light or the hard sun keeps its one exact ray. They are traced only in a penumbra
// (layerLightVisibility).
uint layerShadowSamples(vec3 P, vec3 n) {
    uint sized = 0u;
    for (uint i = 0u; i < shadowLights.counts.x; ++i) {
        LightView v;
        if (viewLight(i, P, n, v) && v.cosMax < 1.0) ++sized;
    }
    uint share = sized > 0u ? VOLTEX_TRANSPARENT_SHADOW_RAY_BUDGET / sized : 0u;
    return max(shadowLights.counts.y, min(share, VOLTEX_TRANSPARENT_SHADOW_RAYS));
}

// Light `layer`'s visibility from a layer at P: its average over layerShadowSamples() rays
// where the light may be partly hidden, else 0 or 1 from five probe rays. Only a penumbra
// needs the average, and most of a layer lies outside any: the rays to the light's centre and
// to four points of its rim (the cone's edge, a quarter turn apart) decide. If they all agree
// the whole light is taken as seen (or hidden) alike; that misses an occluder's edge that cuts
// the light no deeper than 0.29 of its radius between two rim points (at most ~10% of it) and
// an occluder thinner than the probes' spacing. 16 rays everywhere cost the H100 0.6 ms more
// on a card over a third of a 1080p image (docs/benchmarks.md, run 12a).
// `samples`: layerShadowSamples(P, n), or 0 until a light first needs it (computed here then:
// most layer pixels lie in no penumbra and never do).
float layerLightVisibility(ivec2 px, uint layer, vec3 P, vec3 n, inout uint samples) {
    LightView v;
    if (!viewLight(layer, P, n, v)) return 0.0;
    if (v.cosMax == 1.0) return lightVisibility(px, layer, P, n, 1u).x;
    vec3 origin = shadowRayOrigin(v, P, n);
    float seen = 0.0;
    for (uint k = 0u; k < 5u; ++k) {
        vec3 dir = k == 0u ? v.axis : sampleCone(v.axis, v.cosMax, vec2(1.0, 0.25 * float(k - 1u)));
        float hitT;
        if (dot(n, dir) > 0.0 && !traceOccluded(origin, dir, rayTMax(v, dir), hitT)) seen += 1.0;
    }
    if (seen == 0.0 || seen == 5.0) return seen / 5.0;
    if (samples == 0u) samples = layerShadowSamples(P, n);
    return lightVisibility(px, layer, P, n, samples).x;
}

// The layer's outgoing radiance, as deferred_lighting.comp computes it for an opaque surface
// of the same material -- except that its shadows are traced here, undenoised
// (layerShadowSamples), and there is no SSGI or SSAO for it.
vec3 shadeLayer(ivec2 px, LayerSurface s) {
    vec3 N = s.ns;
    vec3 V = normalize(VOLTEX_TOWARDS_VIEWER(frame, s.P));
    vec3 albedo = s.baseColor.rgb;
    float roughness = clamp(s.roughness, 0.04, 1.0);
    vec3 F0 = mix(vec3(0.04), albedo, s.metallic);
    bool sunListed = shadowLights.counts.w != 0u;
    uint samples = 0u;  // layerShadowSamples(), once a penumbra needs it
    float sunVisibility = sunListed ? layerLightVisibility(px, 0u, s.P, s.ng, samples) : 1.0;
    vec3 direct = brdfTimesCosine(N, V, -normalize(frame.lightDir.xyz), albedo, s.metallic, roughness, F0) *
                  frame.lightColor.rgb * sunVisibility;
    for (uint i = sunListed ? 1u : 0u; i < shadowLights.counts.x; ++i) {
        vec3 Ll;
        float attenuation = localLightAttenuation(i, s.P, Ll);
        if (attenuation <= 0.0) continue;
        float visibility = layerLightVisibility(px, i, s.P, s.ng, samples);
        direct += brdfTimesCosine(N, V, Ll, albedo, s.metallic, roughness, F0) * shadowLights.lights[i].colorRange.rgb *
                  attenuation * visibility;
    }
    vec3 ambientDiffuse, ambientSpecular, diffuseResponse;
    ambientLight(N, V, albedo, s.metallic, roughness, F0, ambientDiffuse, ambientSpecular, diffuseResponse);
    float NdotV = max(dot(N, V), 1e-4);
    float ao = s.occlusion;
    float specularAo = clamp(pow(NdotV + ao, exp2(-16.0 * roughness - 1.0)) - 1.0 + ao, 0.0, 1.0);
    return direct + ambientDiffuse * ao + ambientSpecular * specularAo + s.emissive;
}

// Pixel px: every blended layer between the near plane and the opaque surface (or the sky),
// nearest first, composited with the "over" operator (alpha = coverage, glTF BLEND).
void compositeTransparent(ivec2 px) {
    vec2 pixel = vec2(px) + 0.5;
    vec3 o, d, ox, dx, oy, dy;
    viewRayThrough(pixel, o, d);
    viewRayThrough(pixel + vec2(1.0, 0.0), ox, dx);
    viewRayThrough(pixel + vec2(0.0, 1.0), oy, dy);
    vec4 opaque = texelFetch(gPosition, px, 0);
    // Stop just short of the opaque surface: a blended decal on it stays in front.
    float tMax = opaque.w != 0.0 ? dot(opaque.xyz - o, d) : 3.0e38;
    vec3 sum = vec3(0.0);
    float transmittance = 1.0;
    float tMin = 0.0;
    uint drawn = 0u;
    bool dropped = false;  // a blended surface lies beyond what this pixel composites
    for (uint hits = 0u; tMin < tMax; ++hits) {
        LayerHit h;
        if (!traceLayer(o, d, tMin, tMax, h)) break;
        if (hits == VOLTEX_TRANSPARENT_MAX_HITS) {
            dropped = true;  // not looked at: it may be drawn or not, so it is counted
            break;
        }
        // Past this hit: far enough that the same triangle, or its neighbour across a shared
        // edge, is not found again at a few ulps' distance.
        tMin = h.t + max(h.t * 1e-5, 1e-9);
        LayerSurface s = layerSurface(h, o, d, ox, dx, oy, dy);
        float alpha = clamp(s.baseColor.a, 0.0, 1.0);
        // A single-sided layer's back and zero coverage are not drawn and take no layer.
        if (!s.seen || alpha <= 0.0) continue;
        if (drawn == VOLTEX_TRANSPARENT_MAX_LAYERS) {
            dropped = true;
            break;
        }
        ++drawn;
        sum += transmittance * alpha * shadeLayer(px, s);
        transmittance *= 1.0 - alpha;
        if (transmittance < 1.0 / 1024.0) {
            transmittance = 0.0;  // nothing behind shows: nothing is dropped
            break;
        }
    }
    if (dropped) atomicAdd(stats.droppedPixels, 1u);
    if (transmittance == 1.0) return;  // nothing blended in this pixel: leave it as it is
    vec4 behind = imageLoad(hdr, px);
    imageStore(hdr, px, vec4(sum + transmittance * behind.rgb, behind.a));
}
