#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Denoiser stage 4, the spatial filter's second half: across the shadow's edge. Input: stage
// 3's (visibility filtered along the edge, footprint across it, edge normal in screen space).
// A Gaussian along the edge's normal, as wide as stage 3 chose (a fraction of the penumbra's
// width); a tap rounded to a pixel off that line is displaced along the edge, where
// visibility hardly changes, so it is not down-weighted. Geometry weights as in stage 3. One
// workgroup per tile loops over every light (as stage 3); tiles with no penumbra near them
// were written by stage 3.
#include "shadow_spatial_common.glsl"

layout(local_size_x = VOLTEX_DENOISE_TILE, local_size_y = VOLTEX_DENOISE_TILE) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rg16f) uniform writeonly image2DArray filtered;

void main() {
    loadWidestNearbyPenumbrae();
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (!insideViewport(px)) return;  // no barrier follows
    for (uint layer = 0u; layer < shadowLights.counts.x; ++layer) {
        // Stage 3 wrote tiles with no penumbra near them to the output already.
        if (hardLight(layer) || widestNearbyPenumbra(layer) < 0.0) continue;  // uniform per workgroup
        ivec3 id = ivec3(px, int(layer));
        vec4 center = texelFetch(stageInput, id, 0);
        float value = center.x;
        if (center.y >= 0.5) {
            vec3 P = texelFetch(gPosition, px, 0).xyz;
            vec3 n = normalize(texelFetch(gNormal, px, 0).xyz);
            value = filterLine(id, P, n, normalize(center.zw), center.y, 1.0e6, straddlesHorizon(layer, P, n), 0.0);
        }
        imageStore(filtered, id, vec4(value, 0.0, 0.0, 0.0));
    }
}
