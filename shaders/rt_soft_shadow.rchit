#version 460
#extension GL_EXT_ray_tracing : require
// The soft shadow ray's first hit: its distance (the penumbra estimate's input).
layout(location = 0) rayPayloadInEXT float payloadHitT;
void main() { payloadHitT = gl_HitTEXT; }
