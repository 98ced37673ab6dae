#version 460
#extension GL_EXT_ray_tracing : require
// The shadow ray reached the sky: lit.
layout(location = 0) rayPayloadInEXT float visibility;
void main() { visibility = 1.0; }
