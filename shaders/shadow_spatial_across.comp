#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Denoiser stage 4, the spatial filter's second half: across the shadow's edge. Input: stage
// 3's (visibility filtered along the edge, footprint across it, edge normal in screen space).
// A Gaussian along the edge's normal, as wide as stage 3 chose (a fraction of the penumbra's
// width); a tap rounded to a pixel off that line is displaced along the edge, where
// visibility hardly changes, so it is not down-weighted. Geometry weights as in stage 3. One
// workgroup per tile; tiles with no penumbra near them were written by stage 3.
#include "shadow_spatial_common.glsl"

layout(local_size_x = VOLTEX_DENOISE_TILE, local_size_y = VOLTEX_DENOISE_TILE) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rg16f) uniform writeonly image2DArray filtered;

void main() {
    ivec3 id = ivec3(gl_GlobalInvocationID);
    if (uint(id.z) >= shadowLights.counts.x) return;  // uniform per workgroup
    // Stage 3 wrote tiles with no penumbra near them to the output already.
    if (hardLight(uint(id.z)) || widestNearbyPenumbra(uint(id.z)) < 0.0) return;  // uniform too
    if (!insideViewport(id.xy)) return;
    vec4 center = texelFetch(stageInput, id, 0);
    float value = center.x;
    if (center.y >= 0.5) {
        vec3 P = texelFetch(gPosition, id.xy, 0).xyz;
        vec3 n = normalize(texelFetch(gNormal, id.xy, 0).xyz);
        value = filterLine(id, P, n, normalize(center.zw), center.y, 1.0e6, straddlesHorizon(uint(id.z), P, n), 0.0);
    }
    imageStore(filtered, id, vec4(value, 0.0, 0.0, 0.0));
}
