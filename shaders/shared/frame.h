// Per-frame uniforms shared by the raster passes, and the G-buffer draw push constants.
#ifndef VOLTEX_FRAME_H
#define VOLTEX_FRAME_H
#include "interop.h"

// FrameUniform.options.x: where the lighting pass takes the shadow factor from.
#define VOLTEX_SHADOW_SOURCE_NONE 0
#define VOLTEX_SHADOW_SOURCE_PCF 1
#define VOLTEX_SHADOW_SOURCE_RT 2
#define VOLTEX_SHADOW_SOURCE_SOFT 3  // denoised per-light visibility (binding 9), every light

// FrameUniform.options.y: which buffer the frame shows (deferred_demo --view).
#define VOLTEX_VIEW_FINAL 0
#define VOLTEX_VIEW_ALBEDO 1
#define VOLTEX_VIEW_NORMAL 2
#define VOLTEX_VIEW_POSITION 3
#define VOLTEX_VIEW_DEPTH 4
#define VOLTEX_VIEW_SHADOW 5
#define VOLTEX_VIEW_SSGI 6
#define VOLTEX_VIEW_AO 7

VOLTEX_BEGIN_NAMESPACE

struct FrameUniform {
    mat4 viewProj;
    mat4 invViewProj;
    vec4 cameraPos;    // xyz world
    vec4 lightDir;     // xyz: the direction light travels (unit)
    vec4 lightColor;   // rgb: sun colour * intensity
    vec4 ambient;      // rgb: constant ambient used when IBL is off; w: IBL intensity
    uvec4 options;     // x shadow source, y view mode, z IBL on, w SSGI on
    vec4 viewport;     // width, height, 1/width, 1/height
    vec4 sceneScale;   // x: scene radius (world units), for debug views and SSGI radii
    mat4 prevViewProj; // last frame's viewProj (motion vectors); the current one on frame 0
    vec4 viewDirection; // xyz: the unit direction the camera looks; w: 1 orthographic, 0 perspective
};
VOLTEX_ASSERT_SIZE(FrameUniform, 320);

#ifndef __cplusplus
// The direction from a surface point towards the viewer (not normalised for a perspective
// camera): the eye's position, or -- for an orthographic camera, whose rays are parallel --
// the view's own backward direction, the same for every pixel. A macro, not a function: a
// whole std140 struct passed by value is OpCopyLogical.
#define VOLTEX_TOWARDS_VIEWER(frame, p) \
    ((frame).viewDirection.w > 0.5 ? -(frame).viewDirection.xyz : (frame).cameraPos.xyz - (p))
#endif

// G-buffer draw: one per instance. 80 bytes, within the 128 every device guarantees.
struct DrawPushConstants {
    mat4 model;           // object -> world
    uvec4 geometry;       // x first index, y vertex offset (into the packed scene buffers),
                          // z this instance's entry in the previous-transform buffer,
                          // w its material (MaterialGpu index, shared/material.h)
};
VOLTEX_ASSERT_SIZE(DrawPushConstants, 80);

VOLTEX_END_NAMESPACE
#endif
