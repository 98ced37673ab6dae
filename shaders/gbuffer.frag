#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_nonuniform_qualifier : require
// Pass 1, G-buffer: the glTF metallic-roughness material, complete (base colour x COLOR_0,
// metallic-roughness, normal, occlusion and emissive textures, each through its texCoord set
// and KHR_texture_transform), written as position, geometric and shading normals, albedo,
// material, motion and emission.
//
// The geometric normal comes from the triangle itself (fetched by gl_PrimitiveID from the
// packed scene buffers), not from interpolated vertex normals: shadow rays must leave the
// surface the acceleration structure holds, or smooth low-poly terrain self-shadows at
// grazing sun angles. Both normals are turned to face the camera, so single-sided and
// mirrored geometry behave (a back face seen through a double-sided material is lit as
// glTF says: its normal, normal map included, reversed).
#include "shared/bindings.h"
#include "shared/frame.h"
#include "shared/material.h"

// 0: opaque (no discard: early depth stays on); 1: alpha mask, discard below alphaCutoff;
// 2: alpha blend, drawn as stochastic coverage (a per-pixel threshold hashed from the pixel)
// -- the deferred path's stand-in for a sorted forward pass, see docs/materials.md.
layout(constant_id = 0) const uint kAlphaMode = 0u;

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
layout(location = 3) in vec4 inClip;
layout(location = 4) in vec4 inPrevClip;
layout(location = 5) in vec4 inTangent;
layout(location = 6) in vec2 inUv1;
layout(location = 7) in vec4 inColor;

layout(std140, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_FRAME_UNIFORM) uniform FrameBlock {
    FrameUniform frame;
};
layout(std430, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_SCENE_VERTICES) readonly buffer Vertices {
    float vertexData[];  // voltex::Vertex: position xyz, normal xyz, uv (8 floats)
};
layout(std430, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_SCENE_INDICES) readonly buffer Indices {
    uint indexData[];
};
layout(std430, set = VOLTEX_SET_SCENE, binding = VOLTEX_BINDING_SCENE_MATERIALS) readonly buffer Materials {
    MaterialGpu materials[];
};
layout(set = VOLTEX_SET_SCENE, binding = VOLTEX_BINDING_SCENE_TEXTURES) uniform sampler2D sceneTextures[];
layout(push_constant) uniform PushBlock { DrawPushConstants draw; };

#include "material_sampling.glsl"
#include "surface_normals.glsl"

layout(location = VOLTEX_GBUFFER_POSITION) out vec4 outPosition;
layout(location = VOLTEX_GBUFFER_NORMAL) out vec4 outGeometricNormal;
layout(location = VOLTEX_GBUFFER_SHADING_NORMAL) out vec4 outShadingNormal;
layout(location = VOLTEX_GBUFFER_ALBEDO) out vec4 outAlbedo;
layout(location = VOLTEX_GBUFFER_MATERIAL) out vec4 outMaterial;
layout(location = VOLTEX_GBUFFER_MOTION) out vec2 outMotion;
layout(location = VOLTEX_GBUFFER_EMISSIVE) out vec4 outEmissive;

vec3 objectPosition(uint corner) {
    uint v = indexData[draw.geometry.x + 3u * uint(gl_PrimitiveID) + corner] + draw.geometry.y;
    return vec3(vertexData[8u * v], vertexData[8u * v + 1u], vertexData[8u * v + 2u]);
}

vec4 sampleSlot(uint m, uint slot) {
    return texture(sceneTextures[nonuniformEXT(materialTextureIndex(m, slot))], materialUv(m, slot, inUv, inUv1));
}

// Interleaved gradient noise (Jimenez 2014): a per-pixel threshold in [0, 1) for stochastic
// coverage, varying across neighbours so that FXAA/TAA-free images still read as translucent.
float coverageThreshold() {
    return fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
}

void main() {
    const uint mat = draw.geometry.w;
#define material materials[mat]
    vec4 albedo = material.baseColorFactor * inColor;
    if (materialHasTexture(mat, VOLTEX_SLOT_BASE_COLOR)) albedo *= sampleSlot(mat, VOLTEX_SLOT_BASE_COLOR);
    if (kAlphaMode == 1u && albedo.a < material.params.w) discard;
    if (kAlphaMode == 2u && albedo.a <= coverageThreshold()) discard;

    vec3 p0 = objectPosition(0u), p1 = objectPosition(1u), p2 = objectPosition(2u);
    mat3 m = mat3(draw.model);
    mat3 cof = mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    vec3 faceNormal = cof * cross(p1 - p0, p2 - p0);
    vec3 toCamera = VOLTEX_TOWARDS_VIEWER(frame, inWorldPos);
    vec3 ng = length(faceNormal) > 0.0 ? normalize(faceNormal) : normalize(toCamera);
    if (dot(ng, toCamera) < 0.0) ng = -ng;

    const bool mapped = materialHasTexture(mat, VOLTEX_SLOT_NORMAL);
    // Sampled outside any per-fragment branch: implicit derivatives need uniform control flow.
    const vec3 tn = mapped ? sampleSlot(mat, VOLTEX_SLOT_NORMAL).xyz * 2.0 - 1.0 : vec3(0.0, 0.0, 1.0);
    const vec3 ns = surfaceShadingNormal(ng, inNormal, inTangent, mapped, tn, material.emissive.w);

    float metallic = material.params.x, roughness = material.params.y;
    if (materialHasTexture(mat, VOLTEX_SLOT_METALLIC_ROUGHNESS)) {
        const vec4 mr = sampleSlot(mat, VOLTEX_SLOT_METALLIC_ROUGHNESS);
        roughness *= mr.g;
        metallic *= mr.b;
    }
    float occlusion = 1.0;
    if (materialHasTexture(mat, VOLTEX_SLOT_OCCLUSION))
        occlusion = 1.0 + material.params.z * (sampleSlot(mat, VOLTEX_SLOT_OCCLUSION).r - 1.0);
    vec3 emissive = material.emissive.rgb;
    if (materialHasTexture(mat, VOLTEX_SLOT_EMISSIVE)) emissive *= sampleSlot(mat, VOLTEX_SLOT_EMISSIVE).rgb;

    outPosition = vec4(inWorldPos, 1.0);  // w = coverage: the background test of later passes
    outGeometricNormal = vec4(ng, 0.0);
    outShadingNormal = vec4(ns, 0.0);
    outAlbedo = vec4(albedo.rgb, 1.0);
    outMaterial = vec4(metallic, roughness, occlusion, 1.0);
    outEmissive = vec4(emissive, 0.0);
    // Screen-space motion in pixels, previous minus current (add it to find last frame's pixel).
    const vec2 ndc = inClip.xy / inClip.w, prevNdc = inPrevClip.xy / inPrevClip.w;
    outMotion = (prevNdc - ndc) * 0.5 * frame.viewport.xy;
}
