// The shadowed lights of a frame (docs/soft_shadows.md), read by the soft RT shadow pass, the
// shadow denoiser and the lighting pass. One slice per frame in flight (std140).
//
// Layer i of the visibility arrays belongs to lights[i]: the sun first when the scene has
// one, then the point and spot lights -- the order of the dump's `lights` array.
#ifndef VOLTEX_SHADOW_LIGHTS_H
#define VOLTEX_SHADOW_LIGHTS_H
#include "interop.h"

#define VOLTEX_LIGHT_DIRECTIONAL 0u
#define VOLTEX_LIGHT_POINT 1u
#define VOLTEX_LIGHT_SPOT 2u

// ShadowLight.params.y: flags in bits 0-7, and above them (VOLTEX_LIGHT_FRAMES_SHIFT) the frames
// since the light's history last restarted (0 on the frame it restarts, mod 2^24): the index of
// the frame's point in the shadow sample sequence (shaders/shadow_sampling.glsl).
#define VOLTEX_LIGHT_FLAG_RESET_HISTORY 1u  // the light moved or changed: no temporal reuse
// The light emits nothing (colour or intensity 0: a lamp switched off, a placeholder): no pixel
// traces it (viewLight() and withinReach() are false), its layer is 0 and the dump calls it
// unshadowed. Turning on or off restarts its history (sameLight()).
#define VOLTEX_LIGHT_FLAG_DARK 2u
#define VOLTEX_LIGHT_FLAGS_MASK 0xFFu
#define VOLTEX_LIGHT_FRAMES_SHIFT 8u

// At least 32 shadowed local lights (issue 10), plus the sun; 4 KiB of uniform data.
#define VOLTEX_MAX_SHADOW_LIGHTS 64

VOLTEX_BEGIN_NAMESPACE

struct ShadowLight {
    vec4 positionRadius;  // xyz world position (point, spot); w sphere radius (0 = hard)
    vec4 directionAngle;  // xyz the direction light travels (sun, spot axis), unit;
                          // w the sun's cone half-angle, radians (0 = hard)
    vec4 colorRange;      // rgb colour * intensity; w range (0 = infinite)
    uvec4 params;         // x VOLTEX_LIGHT_*, y flags and frames since restart (above),
                          // z floatBitsToUint(cos outer),
                          // w floatBitsToUint(cos inner)
};
VOLTEX_ASSERT_SIZE(ShadowLight, 64);

struct ShadowLightsUniform {
    uvec4 counts;    // x lights (= visibility layers), y samples per light per pixel,
                     // z frame index (the sample sequence), w 1 if lights[0] is the sun
    uvec4 viewport;  // x width, y height
    vec4 camera;     // xyz eye (world), w tan(yfov / 2) / (height / 2): world size of a pixel
                     // at unit distance
    vec4 rays;       // x the least origin offset of a sized light's rays (world units: 1e-4 of the
                     // scene's bounding radius, as the Embree reference offsets); y 1 when last
                     // frame's rays met this frame's geometry (nothing moved or deformed, and
                     // the denoiser has last frame's data: the edge fit may use its rays), else
                     // 0; zw unused
    ShadowLight lights[VOLTEX_MAX_SHADOW_LIGHTS];
};
VOLTEX_ASSERT_SIZE(ShadowLightsUniform, 64 + 64 * VOLTEX_MAX_SHADOW_LIGHTS);

VOLTEX_END_NAMESPACE
#endif
