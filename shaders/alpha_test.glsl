// Alpha-tested shadows (issue 11, docs/rt_shadows.md): the ONE definition of "does this
// surface point stop a shadow ray", shared by the ray-query candidate loop (rt_shadow.comp,
// rt_soft_shadow.comp), the any-hit shader of the pipeline variants (rt_alpha.rahit) and the
// shadow map's discard (shadow_map_alpha.frag). The CPU reference re-implements the same rule
// from the specs (src/reference/alpha_coverage.h).
//
// A surface stops a ray where   baseColorFactor.a * baseColorTexture.a * COLOR_0.a >= cutoff
// (glTF: vertex colour multiplies base colour, alpha included), cutoff = MaterialGpu::params.w
// (MASK: alphaCutoff; BLEND: 0.5, shadows by thresholded coverage). The texture is read at
// level 0 (textureLod(..., 0.0)): shadow rays have no footprint to pick a mip from, and level
// 0 is what the reference can reproduce exactly.
//
// The includer defines VOLTEX_ALPHA_SCENE_SET (the set number of GpuScene's scene set in its
// pipeline layout) and, for the ray-query helpers, VOLTEX_ALPHA_RAY_QUERY after declaring
// `accelerationStructureEXT tlas`.
#extension GL_EXT_nonuniform_qualifier : require
#include "shared/material.h"

layout(std430, set = VOLTEX_ALPHA_SCENE_SET, binding = VOLTEX_BINDING_SCENE_MATERIALS) readonly buffer Materials {
    MaterialGpu materials[];
};
layout(std430, set = VOLTEX_ALPHA_SCENE_SET, binding = VOLTEX_BINDING_SCENE_INSTANCES) readonly buffer AlphaSceneInstances {
    InstanceGpu alphaInstances[];
};
layout(std430, set = VOLTEX_ALPHA_SCENE_SET, binding = VOLTEX_BINDING_SCENE_GEOMETRY) readonly buffer AlphaSceneVertices {
    float alphaVertices[];  // voltex::Vertex: position xyz, normal xyz, uv (8 floats)
};
layout(std430, set = VOLTEX_ALPHA_SCENE_SET, binding = VOLTEX_BINDING_SCENE_TRIANGLES) readonly buffer AlphaSceneIndices {
    uint alphaIndices[];
};
layout(std430, set = VOLTEX_ALPHA_SCENE_SET, binding = VOLTEX_BINDING_SCENE_ATTRIBUTES) readonly buffer AlphaSceneAttributes {
    float alphaAttributes[];  // voltex::VertexAttributes: tangent xyzw, uv1, colour (4 x unorm16)
};
layout(set = VOLTEX_ALPHA_SCENE_SET, binding = VOLTEX_BINDING_SCENE_TEXTURES) uniform sampler2D sceneTextures[];

// The slot's texCoord set and KHR_texture_transform: the G-buffer's own code.
#include "material_sampling.glsl"

// The material's alpha at texture coordinates uv0 (TEXCOORD_0) and uv1 (TEXCOORD_1) with
// the interpolated COLOR_0 alpha (1 where the mesh has none). Level 0 of the texture.
float materialAlpha(uint material, vec2 uv0, vec2 uv1, float vertexAlpha) {
    float alpha = materials[material].baseColorFactor.a * vertexAlpha;
    if (materialHasTexture(material, VOLTEX_SLOT_BASE_COLOR)) {
        vec2 st = materialUv(material, VOLTEX_SLOT_BASE_COLOR, uv0, uv1);
        uint texture = materialTextureIndex(material, VOLTEX_SLOT_BASE_COLOR);
        alpha *= textureLod(sceneTextures[nonuniformEXT(texture)], st, 0.0).a;
    }
    return alpha;
}

float materialShadowCutoff(uint material) { return materials[material].params.w; }

bool materialBlocks(uint material, vec2 uv0, vec2 uv1, float vertexAlpha) {
    return materialAlpha(material, uv0, uv1, vertexAlpha) >= materialShadowCutoff(material);
}

// TEXCOORD_1 and COLOR_0 alpha of scene vertex v (an index into the whole vertex buffer).
vec2 alphaVertexUv1(uint v) { return vec2(alphaAttributes[8u * v + 4u], alphaAttributes[8u * v + 5u]); }
float alphaVertexColorAlpha(uint v) { return unpackUnorm2x16(floatBitsToUint(alphaAttributes[8u * v + 7u])).y; }

// Whether a ray's hit on triangle `primitive` (the BLAS's primitive index) of scene instance
// `instance` (the TLAS custom index) at barycentrics `bary` (weights of corners 1 and 2) stops
// the ray. Texture coordinates and vertex alpha are interpolated in the triangle.
bool alphaHitBlocks(uint instance, uint primitive, vec2 bary) {
    uint first = alphaInstances[instance].firstIndex + 3u * primitive;
    uint offset = alphaInstances[instance].vertexOffset;
    uint material = alphaInstances[instance].material;
    bool colors = (alphaInstances[instance].flags & VOLTEX_INSTANCE_HAS_COLORS) != 0u;
    vec3 w = vec3(1.0 - bary.x - bary.y, bary.x, bary.y);
    vec2 uv0 = vec2(0.0), uv1 = vec2(0.0);
    float vertexAlpha = colors ? 0.0 : 1.0;
    for (uint k = 0u; k < 3u; ++k) {
        uint v = alphaIndices[first + k] + offset;
        uv0 += w[k] * vec2(alphaVertices[8u * v + 6u], alphaVertices[8u * v + 7u]);
        uv1 += w[k] * alphaVertexUv1(v);
        if (colors) vertexAlpha += w[k] * alphaVertexColorAlpha(v);
    }
    return materialBlocks(material, uv0, uv1, vertexAlpha);
}

#ifdef VOLTEX_ALPHA_RAY_QUERY
// A shadow ray through `tlas` that ends at the first hit that stops it (TerminateOnFirstHit):
// opaque geometry commits its hits itself; a candidate on alpha-tested (non-opaque) geometry
// is confirmed only where alphaHitBlocks says so. hitT is the stopping hit's distance.
bool traceShadowRayQuery(vec3 origin, vec3 direction, float tMax, out float hitT) {
    rayQueryEXT rq;
    rayQueryInitializeEXT(rq, tlas, gl_RayFlagsTerminateOnFirstHitEXT, 0xFF, origin, 0.0, direction, tMax);
    while (rayQueryProceedEXT(rq)) {
        if (rayQueryGetIntersectionTypeEXT(rq, false) == gl_RayQueryCandidateIntersectionTriangleEXT &&
            alphaHitBlocks(uint(rayQueryGetIntersectionInstanceCustomIndexEXT(rq, false)),
                           uint(rayQueryGetIntersectionPrimitiveIndexEXT(rq, false)),
                           rayQueryGetIntersectionBarycentricsEXT(rq, false)))
            rayQueryConfirmIntersectionEXT(rq);
    }
    bool hit = rayQueryGetIntersectionTypeEXT(rq, true) != gl_RayQueryCommittedIntersectionNoneEXT;
    hitT = hit ? rayQueryGetIntersectionTEXT(rq, true) : 0.0;
    return hit;
}
#endif
