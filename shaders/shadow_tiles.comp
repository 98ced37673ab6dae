#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Denoiser stage 2, tile classification (SIGMA's idea): one workgroup per 8x8 tile per light
// finds whether the tile holds a penumbra (both lit and shadowed samples) and the widest
// penumbra any of its pixels implies. The spatial filter skips tiles that are wholly lit or
// wholly in umbra -- they stay exactly 1 or 0: no leaks, no false shadow -- and sizes its
// footprint from the neighbouring tiles, so a lit pixel at a penumbra's outer edge (whose
// own rays all missed) is filtered too.
#include "shadow_denoise_common.glsl"

layout(local_size_x = VOLTEX_DENOISE_TILE, local_size_y = VOLTEX_DENOISE_TILE) in;
layout(set = 0, binding = VOLTEX_BINDING_DENOISE_OUTPUT, rg16f) uniform writeonly image2DArray tiles;

// The widest radius as float bits: radii are >= 0, whose bits order as the floats do, so one
// atomicMax per pixel replaces a reduction tree (six barriers) in shared memory.
shared uint tileRadiusBits;
shared uint tileLit, tileShadowed;

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    uint layer = gl_WorkGroupID.z;
    uint t = gl_LocalInvocationIndex;
    if (t == 0u) {
        tileLit = 0u;
        tileShadowed = 0u;
        tileRadiusBits = 0u;
    }
    barrier();
    float radius = 0.0;
    if (insideViewport(px) && texelFetch(gPosition, px, 0).w != 0.0) {
        vec4 acc = texelFetch(stageInput, ivec3(px, int(layer)), 0);
        if (acc.x > 0.001) atomicOr(tileLit, 1u);
        if (acc.x < 0.999) atomicOr(tileShadowed, 1u);
        if (acc.z > 0.001 && !hardLight(layer))
            radius = penumbraPixels(layer, texelFetch(gPosition, px, 0).xyz, acc.y / acc.z);
    }
    if (radius > 0.0) atomicMax(tileRadiusBits, floatBitsToUint(radius));
    barrier();
    if (t == 0u) {
        float mixed = tileLit != 0u && tileShadowed != 0u ? 1.0 : 0.0;
        imageStore(tiles, ivec3(gl_WorkGroupID.xy, int(layer)), vec4(uintBitsToFloat(tileRadiusBits), mixed, 0.0, 0.0));
    }
}
