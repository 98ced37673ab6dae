#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Denoiser stage 1, temporal accumulation. Input: this frame's raw (visibility, mean hit
// distance) per light; aux: last frame's accumulation. Output per light: (visibility,
// hit distance * occlusion, occlusion, history length), running means over up to
// kMaxHistory frames. A pixel's history is reused only when its surface was visible at the
// reprojected pixel last frame (same plane, same facing) and its light did not change; else
// it starts again from this frame -- no ghosting, at the price of noise for a few frames.
#include "shadow_denoise_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rgba16f) uniform writeonly image2DArray accumulation;

const float kMaxHistory = 32.0;

bool historyUsable(ivec2 px, vec3 P, vec3 n, out ivec2 prev) {
    vec2 motion = texelFetch(gMotion, px, 0).xy;
    prev = ivec2(floor(vec2(px) + 0.5 + motion));
    if (!insideViewport(prev)) return false;
    vec4 prevP = texelFetch(gPrevPosition, prev, 0);
    if (prevP.w == 0.0) return false;
    vec3 prevN = normalize(texelFetch(gPrevNormal, prev, 0).xyz);
    // The tolerance grows with distance: reprojection lands within a pixel of the surface.
    float tolerance = 2.0 * pixelFootprint(P) + 1e-4 * length(P - shadowLights.camera.xyz);
    return abs(dot(n, P - prevP.xyz)) < tolerance && dot(n, prevN) > 0.9;
}

void main() {
    ivec3 id = ivec3(gl_GlobalInvocationID);
    if (!insideViewport(id.xy) || uint(id.z) >= shadowLights.counts.x) return;
    vec2 raw = texelFetch(stageInput, id, 0).xy;
    float occlusion = 1.0 - raw.x;
    vec4 current = vec4(raw.x, raw.y * occlusion, occlusion, 1.0);
    vec4 position = texelFetch(gPosition, id.xy, 0);
    // Background and hard lights (deterministic rays) need no history.
    if (position.w == 0.0 || hardLight(id.z)) {
        imageStore(accumulation, id, current);
        return;
    }
    vec3 n = normalize(texelFetch(gNormal, id.xy, 0).xyz);
    ivec2 prev;
    bool reuse = (shadowLights.lights[id.z].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY) == 0u && historyUsable(id.xy, position.xyz, n, prev);
    if (reuse) {
        vec4 history = texelFetch(stageAux, ivec3(prev, id.z), 0);
        float length = min(history.w + 1.0, kMaxHistory);
        current = vec4(mix(history.xyz, current.xyz, 1.0 / length), length);
    }
    imageStore(accumulation, id, current);
}
