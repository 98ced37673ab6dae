#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
#extension GL_EXT_ray_query : require
// The transparent pass, ray-query variant: view rays and shadow rays from one compute shader.
#define VOLTEX_ALPHA_RAY_QUERY
#include "transparent_common.glsl"

layout(local_size_x = VOLTEX_SCREEN_WORKGROUP, local_size_y = VOLTEX_SCREEN_WORKGROUP) in;

bool traceLayer(vec3 origin, vec3 dir, float tMin, float tMax, out LayerHit hit) {
    // Opaque flag: every blended triangle is a candidate layer, whatever its alpha (the
    // shadow rays' alpha test is for shadows only; coverage is composited here).
    rayQueryEXT rq;
    rayQueryInitializeEXT(rq, tlas, gl_RayFlagsOpaqueEXT, VOLTEX_RT_MASK_BLEND, origin, tMin, dir, tMax);
    while (rayQueryProceedEXT(rq)) {
    }
    if (rayQueryGetIntersectionTypeEXT(rq, true) == gl_RayQueryCommittedIntersectionNoneEXT) return false;
    hit.t = rayQueryGetIntersectionTEXT(rq, true);
    hit.bary = rayQueryGetIntersectionBarycentricsEXT(rq, true);
    hit.instance = uint(rayQueryGetIntersectionInstanceCustomIndexEXT(rq, true));
    hit.primitive = uint(rayQueryGetIntersectionPrimitiveIndexEXT(rq, true));
    hit.objectToWorld = rayQueryGetIntersectionObjectToWorldEXT(rq, true);
    return true;
}

bool traceOccluded(vec3 origin, vec3 dir, float tMax, out float hitT) {
    return traceShadowRayQuery(origin, dir, tMax, hitT);
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(frame.viewport.x) || px.y >= int(frame.viewport.y)) return;
    compositeTransparent(px);
}
