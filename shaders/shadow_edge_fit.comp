#version 460
#extension GL_GOOGLE_include_directive : require
// The edge fit (shadow_edge_fit.glsl) for devices whose subgroups have at least 32 invocations.
#define VOLTEX_EDGE_FIT_LANES 32u
#include "shadow_edge_fit.glsl"
