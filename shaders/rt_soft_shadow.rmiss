#version 460
#extension GL_EXT_ray_tracing : require
// The soft shadow ray reached the light: no hit.
layout(location = 0) rayPayloadInEXT float payloadHitT;
void main() { payloadHitT = -1.0; }
