// The RT shadow pass's uniform, exactly as the spec lays it out (32 bytes).
#ifndef VOLTEX_RT_SHADOW_UNIFORM_H
#define VOLTEX_RT_SHADOW_UNIFORM_H
#include "interop.h"

VOLTEX_BEGIN_NAMESPACE

struct RtShadowUniform {
    vec3 light_direction;  // the direction light travels; rays go toward -light_direction
    float _pad0;
    uint width;
    uint height;
    uvec2 _pad1;  // the spec's [u32; 2]; uvec2 because std140 would stride a uint[2] at 16 bytes
};
VOLTEX_ASSERT_SIZE(RtShadowUniform, 32);
VOLTEX_ASSERT_OFFSET(RtShadowUniform, light_direction, 0);
VOLTEX_ASSERT_OFFSET(RtShadowUniform, width, 16);
VOLTEX_ASSERT_OFFSET(RtShadowUniform, height, 20);

VOLTEX_END_NAMESPACE
#endif
