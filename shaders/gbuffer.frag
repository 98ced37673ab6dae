#version 460
#extension GL_GOOGLE_include_directive : require
// Pass 1, G-buffer: writes position, geometric and shading normals, albedo and material.
//
// The geometric normal comes from the triangle itself (fetched by gl_PrimitiveID from the
// packed scene buffers), not from interpolated vertex normals: shadow rays must leave the
// surface the acceleration structure holds, or smooth low-poly terrain self-shadows at
// grazing sun angles. Both normals are turned to face the camera, so single-sided and
// mirrored geometry behave.
#include "shared/bindings.h"
#include "shared/frame.h"

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
layout(location = 3) in vec4 inClip;
layout(location = 4) in vec4 inPrevClip;

layout(std140, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_FRAME_UNIFORM) uniform FrameBlock {
    FrameUniform frame;
};
layout(std430, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_SCENE_VERTICES) readonly buffer Vertices {
    float vertexData[];  // voltex::Vertex: position xyz, normal xyz, uv (8 floats)
};
layout(std430, set = VOLTEX_SET_FRAME, binding = VOLTEX_BINDING_SCENE_INDICES) readonly buffer Indices {
    uint indexData[];
};
layout(set = VOLTEX_SET_MATERIAL, binding = VOLTEX_BINDING_BASE_COLOR_TEXTURE) uniform sampler2D baseColorTexture;
layout(push_constant) uniform PushBlock { DrawPushConstants draw; };

layout(location = VOLTEX_GBUFFER_POSITION) out vec4 outPosition;
layout(location = VOLTEX_GBUFFER_NORMAL) out vec4 outGeometricNormal;
layout(location = VOLTEX_GBUFFER_SHADING_NORMAL) out vec4 outShadingNormal;
layout(location = VOLTEX_GBUFFER_ALBEDO) out vec4 outAlbedo;
layout(location = VOLTEX_GBUFFER_MATERIAL) out vec4 outMaterial;
layout(location = VOLTEX_GBUFFER_MOTION) out vec2 outMotion;

vec3 objectPosition(uint corner) {
    uint v = indexData[draw.geometry.x + 3u * uint(gl_PrimitiveID) + corner] + draw.geometry.y;
    return vec3(vertexData[8u * v], vertexData[8u * v + 1u], vertexData[8u * v + 2u]);
}

void main() {
    vec3 p0 = objectPosition(0u), p1 = objectPosition(1u), p2 = objectPosition(2u);
    mat3 m = mat3(draw.model);
    mat3 cof = mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    vec3 faceNormal = cof * cross(p1 - p0, p2 - p0);
    vec3 toCamera = frame.cameraPos.xyz - inWorldPos;
    vec3 ng = length(faceNormal) > 0.0 ? normalize(faceNormal) : normalize(toCamera);
    if (dot(ng, toCamera) < 0.0) ng = -ng;
    vec3 ns = length(inNormal) > 0.0 ? normalize(inNormal) : ng;
    if (dot(ns, ng) < 0.0) ns = -ns;

    vec4 albedo = draw.baseColor;
    if (draw.material.z > 0.5) albedo *= texture(baseColorTexture, inUv);

    outPosition = vec4(inWorldPos, 1.0);  // w = coverage: the background test of later passes
    outGeometricNormal = vec4(ng, 0.0);
    outShadingNormal = vec4(ns, 0.0);
    outAlbedo = vec4(albedo.rgb, 1.0);
    outMaterial = vec4(draw.material.x, draw.material.y, 0.0, 1.0);
    // Screen-space motion in pixels, previous minus current (add it to find last frame's pixel).
    const vec2 ndc = inClip.xy / inClip.w, prevNdc = inPrevClip.xy / inPrevClip.w;
    outMotion = (prevNdc - ndc) * 0.5 * frame.viewport.xy;
}
