#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_samplerless_texture_functions : require
// Automatic exposure (shared/exposure.h): the geometric mean luminance of the lit HDR image
// over a grid of at most VOLTEX_EXPOSURE_MAX_SAMPLES pixels, in two dispatches of this shader:
//   stage 0: one workgroup per 16x16 block of grid points sums their log2 luminance into
//            partials[block] (a fixed tree reduction in shared memory);
//   stage 1: one workgroup sums the partials (each thread a fixed subset, then the same tree)
//            and writes the EV100 and the scale tonemap applies.
// Every sum has a fixed order, so a frame's exposure is the same bits on a given device.
#include "shared/exposure.h"

layout(local_size_x = VOLTEX_EXPOSURE_WORKGROUP) in;
layout(set = 0, binding = VOLTEX_BINDING_EXPOSURE_HDR) uniform texture2D hdr;
layout(std430, set = 0, binding = VOLTEX_BINDING_EXPOSURE_RESULT) buffer Result {
    ExposureResult result;
    float partials[];
};
layout(push_constant) uniform Push {
    ExposurePush pc;
};

shared float partial[VOLTEX_EXPOSURE_WORKGROUP];

float reduce(uint t, float value) {
    partial[t] = value;
    barrier();
    for (uint s = VOLTEX_EXPOSURE_WORKGROUP / 2u; s > 0u; s >>= 1u) {
        if (t < s) partial[t] += partial[t + s];
        barrier();
    }
    return partial[0];
}

void main() {
    uint t = gl_LocalInvocationID.x;
    uint step = pc.size.z;
    uint cols = (pc.size.x + step - 1u) / step, rows = (pc.size.y + step - 1u) / step;
    uint blocksX = (cols + 15u) / 16u, blocks = blocksX * ((rows + 15u) / 16u);
    if (pc.size.w == 0u) {
        uint block = gl_WorkGroupID.x;
        uvec2 g = uvec2(block % blocksX, block / blocksX) * 16u + uvec2(t % 16u, t / 16u);
        float value = 0.0;
        if (g.x < cols && g.y < rows) {
            // Grid cell centres (step/2 in), so a 1-pixel-wide feature is not always missed.
            ivec2 px = ivec2(min(g * step + step / 2u, pc.size.xy - 1u));
            vec3 c = texelFetch(hdr, px, 0).rgb;
            float nits = max(dot(c, vec3(0.2126, 0.7152, 0.0722)), 0.0) * VOLTEX_NITS_PER_UNIT;
            value = log2(max(nits, 1e-3));
        }
        float sum = reduce(t, value);
        if (t == 0u) partials[block] = sum;
        return;
    }
    float sum = 0.0;
    for (uint i = t; i < blocks; i += VOLTEX_EXPOSURE_WORKGROUP) sum += partials[i];
    sum = reduce(t, sum);
    if (t == 0u) {
        uint count = cols * rows;
        float avgLog2 = sum / float(max(count, 1u));
        // EV100 = log2(Lavg * S / K), S = 100, K = 12.5.
        float ev = clamp(avgLog2 + log2(100.0 / 12.5), VOLTEX_EXPOSURE_MIN_EV100, VOLTEX_EXPOSURE_MAX_EV100);
        result.averageLog2Nits = avgLog2;
        result.ev100 = ev;
        result.scale = VOLTEX_NITS_PER_UNIT / (1.2 * exp2(ev));
        result.samples = count;
    }
}
