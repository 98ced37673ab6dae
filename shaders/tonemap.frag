#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Pass 5, tonemap: ACES (Narkowicz fit) and sRGB encoding into an RGBA8 UNORM image. Debug
// views pass through unchanged so their values can be read off the PNG.
#include "shared/bindings.h"
#include "shared/frame.h"

layout(location = 0) in vec2 inUv;
layout(location = 0) out vec4 outColor;
layout(set = 0, binding = VOLTEX_BINDING_TONEMAP_HDR) uniform texture2D hdr;
layout(std140, set = 0, binding = VOLTEX_BINDING_TONEMAP_UNIFORM) uniform FrameBlock {
    FrameUniform frame;
};

vec3 aces(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgbEncode(vec3 c) {
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

void main() {
    vec3 c = texelFetch(hdr, ivec2(gl_FragCoord.xy), 0).rgb;
    if (frame.options.y == VOLTEX_VIEW_FINAL) c = srgbEncode(aces(c));
    else c = clamp(c, 0.0, 1.0);
    outColor = vec4(c, 1.0);
}
