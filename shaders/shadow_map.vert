#version 460
#extension GL_GOOGLE_include_directive : require
// Pass 1b, shadow map: depth only, from the sun.
#include "shared/shadow_map.h"

layout(location = 0) in vec3 inPosition;
layout(std140, set = 0, binding = 0) uniform ShadowBlock { ShadowUniform shadow; };
layout(push_constant) uniform PushBlock { ShadowDrawPushConstants draw; };

void main() {
    gl_Position = shadow.lightViewProj * (draw.model * vec4(inPosition, 1.0));
}
