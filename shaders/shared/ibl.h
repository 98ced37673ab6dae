// Image-based lighting precompute (renderer/ibl.cpp): sizes, binding numbers and the push
// constants of the compute shaders that build, once at load, what the lighting pass samples
// at set 2 bindings 3-5 (bindings.h):
//
//   ibl_environment.comp  equirect EXR / procedural sky / constant -> environment cube mip 0
//   ibl_downsample.comp   environment mip m-1 -> m, solid-angle weighted 2x2 (energy kept)
//   ibl_irradiance.comp   environment -> irradiance cube (cosine convolution, Riemann sum)
//   ibl_prefilter.comp    environment -> GGX-prefiltered cube, one mip per roughness step
//   ibl_brdf_lut.comp     split-sum BRDF LUT (Karis 2013), written as packed halves
#ifndef VOLTEX_IBL_H
#define VOLTEX_IBL_H
#include "interop.h"

// ---- Sizes. Face sizes are powers of two; every mip chain goes down to 1 texel (the
// environment) or to 4 texels (the prefiltered cube, where mip = roughness * (mips - 1)).
#define VOLTEX_IBL_ENVIRONMENT_SIZE 256     // = a 1024x512 equirect's 90 degrees, texel for texel
#define VOLTEX_IBL_ENVIRONMENT_MIPS 9       // 256 .. 1
#define VOLTEX_IBL_IRRADIANCE_SIZE 32
#define VOLTEX_IBL_IRRADIANCE_SOURCE_MIP 4  // the irradiance sum runs over this 16x16 mip
#define VOLTEX_IBL_PREFILTERED_SIZE 256     // mip 0 = roughness 0 = the environment itself
#define VOLTEX_IBL_PREFILTERED_MIPS 7       // 256 .. 4; roughness step 1/6
#define VOLTEX_IBL_BRDF_LUT_SIZE 128        // u = N.V, v = roughness, texel centres
#define VOLTEX_IBL_BRDF_LUT_SAMPLES 1024
#define VOLTEX_IBL_WORKGROUP 8              // 8x8 threads, z = cube face

// ---- Environment sources (IblPushConstants.config.x of ibl_environment.comp).
#define VOLTEX_IBL_SOURCE_EQUIRECT 0  // HDR equirect at VOLTEX_BINDING_IBL_SOURCE
#define VOLTEX_IBL_SOURCE_SKY 1       // proceduralSky(dir) of sky.glsl
#define VOLTEX_IBL_SOURCE_CONSTANT 2  // IblPushConstants.color everywhere

// ---- Set 0 of every IBL compute pipeline: one source, one target.
#define VOLTEX_BINDING_IBL_SOURCE 0  // sampler2D equirect | samplerCube env | imageCube env mip
#define VOLTEX_BINDING_IBL_TARGET 1  // imageCube rgba16f (one mip) | uint[] (BRDF LUT)

VOLTEX_BEGIN_NAMESPACE

struct IblPushConstants {
    vec4 color;    // environment: constant radiance (SOURCE_CONSTANT)
    vec4 params;   // prefilter: x roughness, y solid angle of one environment mip-0 texel
                   // irradiance: x source mip (lod)
    uvec4 config;  // x source kind (environment) | sample count (prefilter, LUT)
                   // y target face size in texels
                   // z source face size in texels (downsample, irradiance)
};
VOLTEX_ASSERT_SIZE(IblPushConstants, 48);

VOLTEX_END_NAMESPACE
#endif
