// Photometric units, exposure and the final image's post passes (docs/images.md).
//
// Units: lighting works in scaled photometric units. An HDR value of 1 is a radiance of
// VOLTEX_NITS_PER_UNIT cd/m^2; a light colour * intensity of 1 is an illuminance of that many
// lux (the sun, whose intensity is in lux as KHR_lights_punctual specifies; point and spot
// lights' candela / d^2). The scale keeps a 100 000 lux sun's highlights inside RGBA16F
// (a fixed pre-exposure, as Frostbite's).
//
// Exposure (Lagarde and de Rousiers 2014, "Moving Frostbite to PBR", sec. 5.1): EV100 is
// log2(N^2/t) at ISO 100; the saturation-based sensor model maps a luminance L (cd/m^2) to
// L / Lmax with Lmax = 1.2 * 2^EV100. Automatic exposure picks EV100 from the frame's average
// luminance Lavg (geometric mean of the lit HDR image) with the reflected-light meter's
// calibration constant K = 12.5: EV100 = log2(Lavg * 100 / 12.5).
#ifndef VOLTEX_EXPOSURE_H
#define VOLTEX_EXPOSURE_H
#include "interop.h"

#define VOLTEX_NITS_PER_UNIT 10000.0
#define VOLTEX_EXPOSURE_WORKGROUP 256          // 16x16 grid points per block; fixed-order sums
#define VOLTEX_EXPOSURE_MAX_SAMPLES 65536      // the meter reads a grid of at most this many pixels
#define VOLTEX_EXPOSURE_MIN_EV100 (-6.0)
#define VOLTEX_EXPOSURE_MAX_EV100 24.0
#define VOLTEX_FXAA_WORKGROUP 8

// ---- Exposure set 0 (exposure.comp) and the tonemap's extra binding.
#define VOLTEX_BINDING_EXPOSURE_HDR 0      // texture2D: lighting's HDR
#define VOLTEX_BINDING_EXPOSURE_RESULT 1   // buffer: ExposureResult, then one float per block
#define VOLTEX_BINDING_TONEMAP_EXPOSURE 3  // buffer ExposureResult (read by tonemap.comp)
// ---- FXAA set 0 (fxaa.comp).
#define VOLTEX_BINDING_FXAA_INPUT 0        // sampler2D: the tonemapped RGBA8 (sRGB-encoded values)
#define VOLTEX_BINDING_FXAA_OUTPUT 1       // image2D rgba8: the anti-aliased final image

VOLTEX_BEGIN_NAMESPACE

struct ExposureResult {
    float averageLog2Nits;  // log2 of the geometric mean luminance, cd/m^2
    float ev100;            // the exposure chosen (clamped to the EV range above)
    float scale;            // what tonemap multiplies HDR values by: NITS_PER_UNIT / (1.2 * 2^EV100)
    uint samples;           // pixels the meter read
};
VOLTEX_ASSERT_SIZE(ExposureResult, 16);

struct ExposurePush {
    uvec4 size;  // x width, y height, z grid step in pixels, w stage (0 blocks, 1 resolve)
};
VOLTEX_ASSERT_SIZE(ExposurePush, 16);

struct TonemapPush {
    vec4 exposure;  // x: manual scale (NITS_PER_UNIT / (1.2 * 2^EV100)), y: 1 = read ExposureResult instead
};
VOLTEX_ASSERT_SIZE(TonemapPush, 16);

struct FxaaPush {
    vec4 size;  // x width, y height, z 1/width, w 1/height
};
VOLTEX_ASSERT_SIZE(FxaaPush, 16);

VOLTEX_END_NAMESPACE
#endif
