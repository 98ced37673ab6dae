#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_ray_tracing : require
// The transparent pass: a view ray found no (further) blended layer, or a shadow ray reached
// its light.
#include "transparent_hit.glsl"

layout(location = 0) rayPayloadInEXT LayerHit payload;

void main() { payload.t = -1.0; }
