#version 460
#extension GL_GOOGLE_include_directive : require
// FXAA 3.11 (Lottes 2009, the "quality" variant: 12 search steps), as a compute pass over the
// tonemapped image: luma from the sRGB-encoded colour (perceptual, as FXAA expects), an edge
// test against the local contrast, the edge's orientation from a 3x3 Sobel-like sum, a search
// along the edge for its two ends, and a blend across it by the pixel's distance to the
// nearer end; sub-pixel aliasing is softened by the 3x3 low-pass contrast. Writes every pixel.
#include "shared/exposure.h"

layout(local_size_x = VOLTEX_FXAA_WORKGROUP, local_size_y = VOLTEX_FXAA_WORKGROUP) in;
layout(set = 0, binding = VOLTEX_BINDING_FXAA_INPUT) uniform sampler2D ldr;
layout(set = 0, binding = VOLTEX_BINDING_FXAA_OUTPUT, rgba8) uniform writeonly image2D outFinal;
layout(push_constant) uniform Push {
    FxaaPush pc;
};

const float EDGE_THRESHOLD_MIN = 0.0312;
const float EDGE_THRESHOLD_MAX = 0.125;
const float SUBPIXEL_QUALITY = 0.75;
const int ITERATIONS = 12;
const float QUALITY[12] = float[](1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0);

float luma(vec3 c) { return dot(c, vec3(0.299, 0.587, 0.114)); }
float lumaAt(vec2 uv) { return luma(textureLod(ldr, uv, 0.0).rgb); }
float lumaOff(ivec2 px, ivec2 o) {
    ivec2 size = ivec2(pc.size.xy);
    return luma(texelFetch(ldr, clamp(px + o, ivec2(0), size - 1), 0).rgb);
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (px.x >= int(pc.size.x) || px.y >= int(pc.size.y)) return;
    vec2 rcp = pc.size.zw;
    vec2 uv = (vec2(px) + 0.5) * rcp;
    vec4 center = texelFetch(ldr, px, 0);
    float lumaC = luma(center.rgb);
    float lumaD = lumaOff(px, ivec2(0, -1)), lumaU = lumaOff(px, ivec2(0, 1));
    float lumaL = lumaOff(px, ivec2(-1, 0)), lumaR = lumaOff(px, ivec2(1, 0));
    float lumaMin = min(lumaC, min(min(lumaD, lumaU), min(lumaL, lumaR)));
    float lumaMax = max(lumaC, max(max(lumaD, lumaU), max(lumaL, lumaR)));
    float range = lumaMax - lumaMin;
    if (range < max(EDGE_THRESHOLD_MIN, lumaMax * EDGE_THRESHOLD_MAX)) {
        imageStore(outFinal, px, vec4(center.rgb, 1.0));
        return;
    }
    float lumaDL = lumaOff(px, ivec2(-1, -1)), lumaUR = lumaOff(px, ivec2(1, 1));
    float lumaUL = lumaOff(px, ivec2(-1, 1)), lumaDR = lumaOff(px, ivec2(1, -1));
    float lumaDU = lumaD + lumaU, lumaLR = lumaL + lumaR;
    float leftCorners = lumaDL + lumaUL, downCorners = lumaDL + lumaDR;
    float rightCorners = lumaDR + lumaUR, upCorners = lumaUR + lumaUL;
    float edgeH = abs(-2.0 * lumaL + leftCorners) + abs(-2.0 * lumaC + lumaDU) * 2.0 + abs(-2.0 * lumaR + rightCorners);
    float edgeV = abs(-2.0 * lumaU + upCorners) + abs(-2.0 * lumaC + lumaLR) * 2.0 + abs(-2.0 * lumaD + downCorners);
    bool horizontal = edgeH >= edgeV;

    float luma1 = horizontal ? lumaD : lumaL;
    float luma2 = horizontal ? lumaU : lumaR;
    float gradient1 = luma1 - lumaC, gradient2 = luma2 - lumaC;
    bool steepest1 = abs(gradient1) >= abs(gradient2);
    float gradientScaled = 0.25 * max(abs(gradient1), abs(gradient2));
    float stepLength = horizontal ? rcp.y : rcp.x;
    float localAverage;
    if (steepest1) {
        stepLength = -stepLength;
        localAverage = 0.5 * (luma1 + lumaC);
    } else {
        localAverage = 0.5 * (luma2 + lumaC);
    }
    vec2 edgeUv = uv;
    if (horizontal) edgeUv.y += stepLength * 0.5;
    else edgeUv.x += stepLength * 0.5;

    vec2 offset = horizontal ? vec2(rcp.x, 0.0) : vec2(0.0, rcp.y);
    vec2 uv1 = edgeUv - offset, uv2 = edgeUv + offset;
    float end1 = lumaAt(uv1) - localAverage, end2 = lumaAt(uv2) - localAverage;
    bool reached1 = abs(end1) >= gradientScaled, reached2 = abs(end2) >= gradientScaled;
    if (!reached1) uv1 -= offset;
    if (!reached2) uv2 += offset;
    for (int i = 2; i < ITERATIONS && !(reached1 && reached2); ++i) {
        if (!reached1) end1 = lumaAt(uv1) - localAverage;
        if (!reached2) end2 = lumaAt(uv2) - localAverage;
        reached1 = abs(end1) >= gradientScaled;
        reached2 = abs(end2) >= gradientScaled;
        if (!reached1) uv1 -= offset * QUALITY[i];
        if (!reached2) uv2 += offset * QUALITY[i];
    }
    float distance1 = horizontal ? uv.x - uv1.x : uv.y - uv1.y;
    float distance2 = horizontal ? uv2.x - uv.x : uv2.y - uv.y;
    bool direction1 = distance1 < distance2;
    float distanceFinal = min(distance1, distance2);
    float thickness = distance1 + distance2;
    float pixelOffset = -distanceFinal / thickness + 0.5;
    bool centerSmaller = lumaC < localAverage;
    bool correct = ((direction1 ? end1 : end2) < 0.0) != centerSmaller;
    float finalOffset = correct ? pixelOffset : 0.0;

    float lumaAverage = (1.0 / 12.0) * (2.0 * (lumaDU + lumaLR) + leftCorners + rightCorners);
    float sub1 = clamp(abs(lumaAverage - lumaC) / range, 0.0, 1.0);
    float sub2 = (-2.0 * sub1 + 3.0) * sub1 * sub1;
    finalOffset = max(finalOffset, sub2 * sub2 * SUBPIXEL_QUALITY);

    vec2 finalUv = uv;
    if (horizontal) finalUv.y += finalOffset * stepLength;
    else finalUv.x += finalOffset * stepLength;
    imageStore(outFinal, px, vec4(textureLod(ldr, finalUv, 0.0).rgb, 1.0));
}
