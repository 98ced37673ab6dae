// SSGI (pass 2, renderer/ssgi_pass.cpp): binding numbers and push constants of its four
// compute shaders, which share one descriptor-set layout (set 0 below):
//
//   ssgi_prepare.comp   G-buffer -> half-res position, normal and first-bounce radiance
//   ssgi_trace.comp     half-res visibility-bitmask march -> raw (indirect, AO), noisy
//   ssgi_denoise.comp   depth/normal-aware 5-tap blur, once along x and once along y
//   ssgi_upsample.comp  depth/normal-aware 2x2 upsample -> the full-res RGBA16F output
//
// The output, sampled by the lighting pass at set 2 binding 6: rgb = indirect diffuse
// irradiance / pi from on-screen surfaces (the same "cosine-weighted mean radiance" units as
// the IBL irradiance cube, so lighting multiplies it by the diffuse albedo), a = ambient
// occlusion, the cosine-weighted visible fraction of the hemisphere (1 = open).
#ifndef VOLTEX_SSGI_H
#define VOLTEX_SSGI_H
#include "interop.h"

#define VOLTEX_SSGI_WORKGROUP 8  // 8x8 threads
#define VOLTEX_SSGI_SECTORS 32   // visibility bitmask: one bit per sector of a slice

// ---- Set 0 of every SSGI shader (each uses a subset; all are always written).
#define VOLTEX_BINDING_SSGI_FRAME 0             // FrameUniform
#define VOLTEX_BINDING_SSGI_GBUFFER_POSITION 1  // texture2D RGBA32F, w = coverage
#define VOLTEX_BINDING_SSGI_GBUFFER_NORMAL 2    // texture2D, geometric normal (camera-facing)
#define VOLTEX_BINDING_SSGI_GBUFFER_SHADING 3   // texture2D, shading normal
#define VOLTEX_BINDING_SSGI_GBUFFER_ALBEDO 4    // texture2D, sRGB albedo (linear on read)
#define VOLTEX_BINDING_SSGI_GBUFFER_MATERIAL 5  // texture2D, x metallic
#define VOLTEX_BINDING_SSGI_POSITION 6          // image2D rgba32f, trace-res world pos, w = coverage
#define VOLTEX_BINDING_SSGI_NORMAL 7            // image2D rgba16f, trace-res geometric normal
#define VOLTEX_BINDING_SSGI_RADIANCE 8          // image2D rgba16f, trace-res outgoing radiance
#define VOLTEX_BINDING_SSGI_SOURCE 9            // image2D rgba16f, what this dispatch filters
#define VOLTEX_BINDING_SSGI_TARGET 10           // image2D rgba16f, what this dispatch writes
#define VOLTEX_BINDING_SSGI_LIGHTS 11           // ShadowLightsUniform: the first bounce's point and spot lights

VOLTEX_BEGIN_NAMESPACE

struct SsgiPushConstants {
    vec4 params;   // x radius / scene radius, y thickness / radius,
                   // z largest screen radius / trace height, w unused
    uvec4 config;  // x slices, y steps per side, z denoise axis (0 = x, 1 = y),
                   // w trace-resolution divisor (1 or 2)
};
VOLTEX_ASSERT_SIZE(SsgiPushConstants, 32);

VOLTEX_END_NAMESPACE
#endif
