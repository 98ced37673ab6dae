#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Pass 5, tonemap: exposure (manual, or exposure.comp's automatic one: shared/exposure.h),
// ACES (Narkowicz fit) and sRGB encoding into an RGBA8 UNORM image. Debug views pass through
// unchanged, unexposed, so their values can be read off the PNG. Compute, like lighting, for
// the same reason.
#include "shared/bindings.h"
#include "shared/frame.h"
#include "shared/exposure.h"

layout(local_size_x = VOLTEX_SCREEN_WORKGROUP, local_size_y = VOLTEX_SCREEN_WORKGROUP) in;
layout(set = 0, binding = VOLTEX_BINDING_TONEMAP_OUTPUT, rgba8) uniform writeonly image2D outLdr;
layout(set = 0, binding = VOLTEX_BINDING_TONEMAP_HDR) uniform texture2D hdr;
layout(std140, set = 0, binding = VOLTEX_BINDING_TONEMAP_UNIFORM) uniform FrameBlock {
    FrameUniform frame;
};
layout(std430, set = 0, binding = VOLTEX_BINDING_TONEMAP_EXPOSURE) readonly buffer Exposure {
    ExposureResult meter;
};
layout(push_constant) uniform Push {
    TonemapPush pc;
};

vec3 aces(vec3 x) {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgbEncode(vec3 c) {
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(frame.viewport.x) || px.y >= int(frame.viewport.y)) return;
    vec3 c = texelFetch(hdr, px, 0).rgb;
    if (frame.options.y == VOLTEX_VIEW_FINAL) {
        float scale = pc.exposure.y != 0.0 ? meter.scale : pc.exposure.x;
        c = srgbEncode(aces(c * scale));
    }
    else c = clamp(c, 0.0, 1.0);
    imageStore(outLdr, px, vec4(c, 1.0));
}
