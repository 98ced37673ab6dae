// Every descriptor set and binding number of every pass, defined once. The C++ set-layout
// code and the GLSL `layout(set = ..., binding = ...)` declarations both use these names.
#ifndef VOLTEX_BINDINGS_H
#define VOLTEX_BINDINGS_H

// ---- Set 0 of the raster passes: per-frame data and the packed scene geometry.
#define VOLTEX_SET_FRAME 0
#define VOLTEX_BINDING_FRAME_UNIFORM 0   // FrameUniform
#define VOLTEX_BINDING_SCENE_VERTICES 1  // Vertex[] as floats (G-buffer: geometric normals)
#define VOLTEX_BINDING_SCENE_INDICES 2   // uint[]
#define VOLTEX_BINDING_SCENE_PREV_VERTICES 3  // Vertex[] as floats: last frame's (motion vectors)
#define VOLTEX_BINDING_SCENE_PREV_MODELS 4    // mat4[]: last frame's instance transforms, per frame slice

// ---- G-buffer pass set 1: the scene set (materials, geometry, bindless textures), whose
// bindings shared/material.h defines.
#define VOLTEX_SET_SCENE 1

// ---- G-buffer targets (colour attachment index = location in gbuffer.frag).
#define VOLTEX_GBUFFER_POSITION 0        // RGBA32F: world position, w = 1 where covered
#define VOLTEX_GBUFFER_NORMAL 1          // RGBA16F: geometric normal (shadow rays), camera-facing
#define VOLTEX_GBUFFER_SHADING_NORMAL 2  // RGBA16F: interpolated normal (lighting)
#define VOLTEX_GBUFFER_ALBEDO 3          // RGBA8 sRGB: base colour (times COLOR_0)
#define VOLTEX_GBUFFER_MATERIAL 4        // RGBA8: x metallic, y roughness, z occlusion (1 = open)
#define VOLTEX_GBUFFER_MOTION 5          // RG16F: pixels from here to where the surface was last frame
#define VOLTEX_GBUFFER_EMISSIVE 6        // RGBA16F: rgb emitted radiance (factor * strength * texture)
#define VOLTEX_GBUFFER_COUNT 7

// ---- Lighting pass set 1: the G-buffer as sampled images (texelFetch, no sampler).
#define VOLTEX_SET_GBUFFER 1
#define VOLTEX_BINDING_GBUFFER_POSITION 0
#define VOLTEX_BINDING_GBUFFER_NORMAL 1
#define VOLTEX_BINDING_GBUFFER_SHADING_NORMAL 2
#define VOLTEX_BINDING_GBUFFER_ALBEDO 3
#define VOLTEX_BINDING_GBUFFER_MATERIAL 4
#define VOLTEX_BINDING_GBUFFER_EMISSIVE 5

// ---- Lighting pass set 2 ("group 2" of the spec): shadow + IBL + SSGI in 0-6, RT in 7-8.
#define VOLTEX_SET_LIGHTING 2
#define VOLTEX_BINDING_SHADOW_MAP 0        // texture2D, D32 shadow map
#define VOLTEX_BINDING_SHADOW_SAMPLER 1    // comparison sampler (PCF)
#define VOLTEX_BINDING_SHADOW_UNIFORM 2    // ShadowUniform
#define VOLTEX_BINDING_IRRADIANCE 3        // samplerCube, diffuse irradiance
#define VOLTEX_BINDING_PREFILTERED 4       // samplerCube, GGX-prefiltered radiance, mip = roughness
#define VOLTEX_BINDING_BRDF_LUT 5          // sampler2D, split-sum (scale, bias)
#define VOLTEX_BINDING_SSGI 6              // sampler2D, rgb indirect diffuse, a ambient occlusion
#define VOLTEX_BINDING_RT_SHADOW 7         // texture2D, R8 mask from the RT shadow pass
#define VOLTEX_BINDING_RT_SHADOW_SAMPLER 8 // filtering sampler
#define VOLTEX_BINDING_VISIBILITY 9        // texture2DArray rg16f: denoised visibility per light (soft mode)
#define VOLTEX_BINDING_SHADOW_LIGHTS 10    // ShadowLightsUniform

// ---- Lighting pass set 3: its outputs, as storage images (a compute pass).
#define VOLTEX_SET_LIGHTING_OUTPUT 3
#define VOLTEX_BINDING_LIGHTING_HDR 0      // image2D rgba16f: HDR colour
#define VOLTEX_BINDING_LIGHTING_SHADOW 1   // image2D r8: the shadow factor applied

// Full-screen compute passes (lighting, tonemap) run 8x8 threads per workgroup.
#define VOLTEX_SCREEN_WORKGROUP 8

// ---- RT shadow pass (compute or ray-tracing pipeline), the spec's two groups.
#define VOLTEX_SET_RT_GBUFFER 0
#define VOLTEX_BINDING_RT_POSITION 0       // texture2D, G-buffer world position
#define VOLTEX_BINDING_RT_NORMAL 1         // texture2D, G-buffer geometric normal
#define VOLTEX_SET_RT_DATA 1
#define VOLTEX_BINDING_RT_TLAS 0           // accelerationStructureEXT
#define VOLTEX_BINDING_RT_OUTPUT 1         // image2D r8, writeonly
#define VOLTEX_BINDING_RT_UNIFORM 2        // RtShadowUniform
// Set 2 of both RT shadow passes (hard and soft, both variants): GpuScene's scene set
// (shared/material.h), read where a ray hits an alpha-tested material (alpha_test.glsl).
#define VOLTEX_SET_RT_SCENE 2

#define VOLTEX_RT_SHADOW_WORKGROUP 8       // 8x8 threads, as the spec

// ---- Soft RT shadow pass (every light, sized): set 0 is the RT G-buffer set above.
#define VOLTEX_SET_SOFT_DATA 1
#define VOLTEX_BINDING_SOFT_TLAS 0         // accelerationStructureEXT
#define VOLTEX_BINDING_SOFT_OUTPUT 1       // image2DArray rg16f: visibility, mean hit distance; a layer per light
#define VOLTEX_BINDING_SOFT_LIGHTS 2       // ShadowLightsUniform

// ---- Shadow denoiser (temporal with tiles, spatial x2, edge fit): one set layout for its four
// stages.
#define VOLTEX_BINDING_DENOISE_LIGHTS 0         // ShadowLightsUniform
#define VOLTEX_BINDING_DENOISE_POSITION 1       // texture2D, G-buffer world position
#define VOLTEX_BINDING_DENOISE_NORMAL 2         // texture2D, G-buffer geometric normal
#define VOLTEX_BINDING_DENOISE_MOTION 3         // texture2D, G-buffer motion (pixels)
#define VOLTEX_BINDING_DENOISE_PREV_SURFACE 4  // texture2D, last frame's surface (history_surface.glsl)
#define VOLTEX_BINDING_DENOISE_INPUT 6          // texture2DArray: the stage's input
#define VOLTEX_BINDING_DENOISE_AUX 7            // texture2DArray: temporal: last accumulation; spatial: tiles
#define VOLTEX_BINDING_DENOISE_OUTPUT 8         // image2DArray: the stage's output
#define VOLTEX_BINDING_DENOISE_SIDE_OUTPUT 9    // image2DArray (RG16F): temporal: the tiles; along: the denoised
                                                //   visibility of tiles with no penumbra near them
#define VOLTEX_BINDING_DENOISE_PREV_LABELS 10   // utexture2DArray (R32UI): last frame's ray labels (edge fit)
#define VOLTEX_BINDING_DENOISE_LABELS 11        // uimage2DArray (R32UI): this frame's ray labels (temporal,
                                                //   with the edge fit on)
#define VOLTEX_BINDING_DENOISE_FIT_LIST 12      // EdgeFitListHeader + uint items[] (edge_fit.h): temporal
                                                //   appends, the edge fit reads
// The ray labels: 2 bits per light (0 blocked, 1 lit, 2 no ray), light l in layer l / 16 at
// bit 2 (l % 16); a texel of all "no ray" is VOLTEX_DENOISE_LABELS_NONE.
#define VOLTEX_DENOISE_LABELS_PER_TEXEL 16
#define VOLTEX_DENOISE_LABELS_NONE 0xAAAAAAAAu
#define VOLTEX_DENOISE_TILE 8                   // tile side in pixels (a workgroup of the temporal and spatial stages)

// ---- History copy set 0 (the frame before, for temporal filters): this frame's images
// sampled, the history's as storage images.
#define VOLTEX_BINDING_HISTORY_SHADOW_IN 0     // texture2D r8: the shadow factor lighting applied
#define VOLTEX_BINDING_HISTORY_POSITION_IN 1   // texture2D rgba32f: G-buffer position
#define VOLTEX_BINDING_HISTORY_NORMAL_IN 2     // texture2D rgba16f: G-buffer geometric normal
#define VOLTEX_BINDING_HISTORY_SHADOW_OUT 3    // image2D r8
#define VOLTEX_BINDING_HISTORY_SURFACE_OUT 4  // image2D rgba32f: position, packed normal (history_surface.glsl)

// ---- Tonemap set 0.
#define VOLTEX_BINDING_TONEMAP_HDR 0       // texture2D, lighting output
#define VOLTEX_BINDING_TONEMAP_UNIFORM 1   // FrameUniform
#define VOLTEX_BINDING_TONEMAP_OUTPUT 2    // image2D rgba8: display-ready colour

#endif
