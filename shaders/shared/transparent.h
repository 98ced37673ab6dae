// The transparent pass (renderer/transparent_pass.h, docs/materials.md): glTF BLEND surfaces,
// traced per pixel front to back over the lit deferred image, each lit with the deferred
// pass's BRDF and ambient and shadowed by its own shadow rays.
#ifndef VOLTEX_TRANSPARENT_H
#define VOLTEX_TRANSPARENT_H
#include "interop.h"

// TLAS instance masks (RtAccel): the transparent pass's view rays see only blended instances;
// shadow rays (mask 0xFF) see everything.
#define VOLTEX_RT_MASK_SOLID 0x01u  // opaque and alpha-masked materials
#define VOLTEX_RT_MASK_BLEND 0x02u  // alphaMode BLEND

// Set 0: the pass's own inputs and its output; set 1 the ambient light; set 2 GpuScene's scene
// set, at the number the shadow passes use (VOLTEX_SET_RT_SCENE), so rt_alpha.rahit serves
// this pipeline's shadow rays too.
#define VOLTEX_SET_TRANSPARENT_DATA 0
#define VOLTEX_BINDING_TRANSPARENT_FRAME 0        // FrameUniform (per frame)
#define VOLTEX_BINDING_TRANSPARENT_LIGHTS 1       // ShadowLightsUniform (per frame)
#define VOLTEX_BINDING_TRANSPARENT_TLAS 2         // accelerationStructureEXT
#define VOLTEX_BINDING_TRANSPARENT_POSITION 3     // texture2D: G-buffer position (the opaque surface's depth)
#define VOLTEX_BINDING_TRANSPARENT_HDR 4          // image2D rgba16f: the lit image, composited in place
#define VOLTEX_BINDING_TRANSPARENT_STATS 5        // buffer TransparentStats (per frame slice, read back)
#define VOLTEX_SET_TRANSPARENT_AMBIENT 1
#define VOLTEX_BINDING_TRANSPARENT_IRRADIANCE 0   // samplerCube (Ibl)
#define VOLTEX_BINDING_TRANSPARENT_PREFILTERED 1  // samplerCube
#define VOLTEX_BINDING_TRANSPARENT_BRDF_LUT 2     // sampler2D

// Blended layers composited per pixel, nearest first; what lies behind the last one is
// reached only through it (its transmittance is applied to the opaque image). Hits that are
// not drawn (a single-sided layer's back, zero coverage) do not count toward it, but a view
// ray stops after VOLTEX_TRANSPARENT_MAX_HITS blended hits of either kind. A pixel where a
// blended surface lies beyond either limit is counted in TransparentStats, and the demo and
// the viewer say how many there were: a layer a file asks for is drawn or reported.
#define VOLTEX_TRANSPARENT_MAX_LAYERS 8
#define VOLTEX_TRANSPARENT_MAX_HITS 32

// A blended layer's shadow rays per sized light per frame (at most), and per layer pixel over
// all of them (shared among the sized lights that reach it): it has no denoiser, so it traces
// the light's average itself (transparent_common.glsl, layerShadowSamples).
#define VOLTEX_TRANSPARENT_SHADOW_RAYS 16u
#define VOLTEX_TRANSPARENT_SHADOW_RAY_BUDGET 64u

VOLTEX_BEGIN_NAMESPACE

// What one frame's transparent pass counted, read back by the host once the frame completes
// (PerFrameReadback). The host zeroes a slice before the frame that uses it.
struct TransparentStats {
    uint droppedPixels;  // pixels with a blended surface behind the last layer they composite
    uint reserved0, reserved1, reserved2;
};
VOLTEX_ASSERT_SIZE(TransparentStats, 16);

VOLTEX_END_NAMESPACE

#endif
