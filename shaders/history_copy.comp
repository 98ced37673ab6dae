#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// History: last frame's shadow factor, and its surface (position and packed geometric normal,
// history_surface.glsl), copied before this frame overwrites them (the denoiser reprojects
// against them). A compute copy, not vkCmdCopyImage: on the H100 the transfer path took 1.03 ms
// at 1080p for the 50 MB these images then were, more than the whole denoiser
// (docs/benchmarks.md, run 5); a dispatch runs at memory speed.
#include "shared/bindings.h"
#include "history_surface.glsl"

layout(local_size_x = VOLTEX_SCREEN_WORKGROUP, local_size_y = VOLTEX_SCREEN_WORKGROUP) in;
layout(set = 0, binding = VOLTEX_BINDING_HISTORY_SHADOW_IN) uniform texture2D shadowIn;
layout(set = 0, binding = VOLTEX_BINDING_HISTORY_POSITION_IN) uniform texture2D positionIn;
layout(set = 0, binding = VOLTEX_BINDING_HISTORY_NORMAL_IN) uniform texture2D normalIn;
layout(set = 0, binding = VOLTEX_BINDING_HISTORY_SHADOW_OUT, r8) uniform writeonly image2D shadowOut;
layout(set = 0, binding = VOLTEX_BINDING_HISTORY_SURFACE_OUT, rgba32f) uniform writeonly image2D surfaceOut;

void main() {
    const ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, textureSize(positionIn, 0)))) return;
    imageStore(shadowOut, px, texelFetch(shadowIn, px, 0));
    vec4 position = texelFetch(positionIn, px, 0);
    float normal = position.w != 0.0 ? packHistoryNormal(normalize(texelFetch(normalIn, px, 0).xyz)) : 0.0;
    imageStore(surfaceOut, px, vec4(position.xyz, normal));
}
