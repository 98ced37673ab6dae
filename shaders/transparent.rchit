#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_ray_tracing : require
// The transparent pass's view ray met its nearest blended triangle: report where.
#include "transparent_hit.glsl"

layout(location = 0) rayPayloadInEXT LayerHit payload;
hitAttributeEXT vec2 hitBarycentrics;

void main() {
    payload.t = gl_HitTEXT;
    payload.bary = hitBarycentrics;
    payload.instance = uint(gl_InstanceCustomIndexEXT);
    payload.primitive = uint(gl_PrimitiveID);
    payload.objectToWorld = gl_ObjectToWorldEXT;
}
