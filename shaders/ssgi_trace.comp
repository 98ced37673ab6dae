#version 460
#extension GL_GOOGLE_include_directive : require
// SSGI 2/4, trace: screen-space indirect diffuse and AO with a visibility bitmask
// (Therrien, Levesque and Gilet 2023, "Screen Space Indirect Lighting with Visibility
// Bitmask"), on the GTAO slice parametrisation (Jimenez et al. 2016).
//
// For each of a few screen-space directions ("slices"), the half disc of directions around
// the view vector in the plane of that slice is cut into 32 sectors of EQUAL
// cosine-weighted solid angle about the projected normal (GTAO's slice integral as the
// measure). Marching the slice both ways, every on-screen sample within the world radius
// occludes the sectors between its front face and its front face pushed back by a
// thickness; sectors it newly covers receive its first-bounce radiance. So
//   AO       = weighted mean over slices of the uncovered fraction,
//   indirect = weighted mean over slices of sum(newly covered fraction * radiance),
// with each slice weighted by its share of the hemisphere (|projected normal| * its total
// measure), which makes an open plane exactly 1 and the estimate the cosine-weighted mean.
// The slice rotation and step offset come from a 4x4 pattern that ssgi_denoise.comp removes.
#include "ssgi_common.glsl"

layout(set = 0, binding = VOLTEX_BINDING_SSGI_POSITION, rgba32f) uniform readonly image2D tPosition;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_NORMAL, rgba16f) uniform readonly image2D tNormal;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_RADIANCE, rgba16f) uniform readonly image2D tRadiance;
layout(set = 0, binding = VOLTEX_BINDING_SSGI_TARGET, rgba16f) uniform writeonly image2D target;

vec2 size;

// The slice's projected normal at angle n from V: its cos and sin, and the slice measure
// below and in total.
struct Slice {
    float n, cosN, sinN, lo, hi, measureLo, measureTotal;
};

// GTAO's slice integral from 0 to h of cos(x - n) |sin x| dx (the |sin| is the polar
// Jacobian about the view vector); the formula holds on both sides of 0.
float sliceIntegral(float h, float cos2h, float sin2h, Slice sl) {
    float cos2hMinusN = cos2h * sl.cosN + sin2h * sl.sinN;
    return 0.25 * (sl.cosN - cos2hMinusN + 2.0 * h * sl.sinN);
}

float wrapAngle(float a) { return a > PI ? a - 2.0 * PI : (a < -PI ? a + 2.0 * PI : a); }

// The angle from the projected normal of a direction (x along V, y along T) in the slice.
float angleFromNormal(float x, float y, Slice sl) { return wrapAngle(atan(y, x) - sl.n); }

// Where a direction at angle d from the normal falls in [0, 1], the cumulative slice
// measure from the tangent plane on the -T side; below the tangent plane clamps to 0 or 1.
float sectorCoordinate(float d, float x, float y, Slice sl) {
    if (d >= 0.5 * PI) return 1.0;
    if (d <= -0.5 * PI) return 0.0;
    float h = sl.n + d;
    float r2 = max(x * x + y * y, 1e-30);
    float cos2h = (x * x - y * y) / r2, sin2h = 2.0 * x * y / r2;
    float g = sliceIntegral(h, cos2h, sin2h, sl);
    return (h < 0.0 ? sl.measureLo - g : sl.measureLo + g) / sl.measureTotal;
}

uint sectorBits(float lo, float hi) {
    uint start = uint(clamp(round(lo * VOLTEX_SSGI_SECTORS), 0.0, float(VOLTEX_SSGI_SECTORS)));
    uint end = uint(clamp(round(hi * VOLTEX_SSGI_SECTORS), 0.0, float(VOLTEX_SSGI_SECTORS)));
    uint count = end - start;
    if (count == 0u) return 0u;
    if (count >= 32u) return 0xFFFFFFFFu;
    return ((1u << count) - 1u) << start;
}

const uint kBayer4[16] = uint[](0u, 8u, 2u, 10u, 12u, 4u, 14u, 6u, 3u, 11u, 1u, 9u, 15u, 7u, 13u, 5u);

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    ivec2 isize = imageSize(target);
    if (any(greaterThanEqual(q, isize))) return;
    size = vec2(isize);
    vec4 p4 = imageLoad(tPosition, q);
    if (p4.w == 0.0) {
        imageStore(target, q, vec4(0.0, 0.0, 0.0, 1.0));
        return;
    }
    vec3 P = p4.xyz;
    vec3 N = normalize(imageLoad(tNormal, q).xyz);
    vec3 V = normalize(VOLTEX_TOWARDS_VIEWER(frame, P));
    float radius = pc.params.x * frame.sceneScale.x;
    float thickness = pc.params.y * radius;
    float maxRadiusPx = pc.params.z * size.y;
    uint slices = pc.config.x, steps = pc.config.y;

    uint pattern = kBayer4[(q.y & 3) * 4 + (q.x & 3)];
    float sliceJitter = (float(pattern) + 0.5) / 16.0;
    float stepJitter = fract(float(pattern) * 0.618034 + 0.5);

    vec4 clipP = frame.viewProj * vec4(P, 1.0);
    vec2 origin = (clipP.xy / clipP.w * 0.5 + 0.5) * size;

    vec3 indirect = vec3(0.0);
    float visible = 0.0, weightSum = 0.0;
    for (uint s = 0u; s < slices; ++s) {
        float phi = PI * (float(s) + sliceJitter) / float(slices);
        vec2 dir = vec2(cos(phi), sin(phi));
        // T: the world direction of this screen direction at P's depth, made orthogonal to
        // V. The slice plane, spanned by V and T, holds every sample of this slice.
        vec4 c1 = vec4((clipP.xy / clipP.w + dir * 2.0 / size) * clipP.w, clipP.zw);
        vec4 w1 = frame.invViewProj * c1;
        vec3 T = w1.xyz / w1.w - P;
        T = normalize(T - V * dot(T, V));
        vec3 axis = cross(V, T);
        vec3 projN = N - axis * dot(N, axis);
        float projLength = length(projN);
        if (projLength < 1e-4) continue;  // slice edge-on to the normal: no measure
        Slice sl;
        sl.n = clamp(atan(dot(projN, T), dot(projN, V)), -0.5 * PI, 0.5 * PI);
        sl.cosN = cos(sl.n);
        sl.sinN = sin(sl.n);
        sl.lo = sl.n - 0.5 * PI;
        sl.hi = sl.n + 0.5 * PI;
        // At the tangent plane h = n -+ pi/2, so 2h - n = n -+ pi: cos(2h - n) = -cos n.
        sl.measureLo = 0.25 * (2.0 * sl.cosN + 2.0 * sl.lo * sl.sinN);
        sl.measureTotal = sl.measureLo + 0.25 * (2.0 * sl.cosN + 2.0 * sl.hi * sl.sinN);

        vec4 clipE = frame.viewProj * vec4(P + T * radius, 1.0);
        float radiusPx = clipE.w > 0.0 ? distance((clipE.xy / clipE.w * 0.5 + 0.5) * size, origin) : maxRadiusPx;
        radiusPx = min(radiusPx, maxRadiusPx);

        uint mask = 0u;
        vec3 sliceIndirect = vec3(0.0);
        if (radiusPx >= 1.0) {
            for (int side = -1; side <= 1; side += 2) {
                for (uint j = 0u; j < steps; ++j) {
                    float t = (float(j) + stepJitter) / float(steps);
                    vec2 at = origin + dir * (float(side) * mix(1.0, radiusPx, t * t));
                    ivec2 sp = ivec2(floor(at));
                    if (any(lessThan(sp, ivec2(0))) || any(greaterThanEqual(sp, isize))) break;
                    if (sp == q) continue;
                    vec4 s4 = imageLoad(tPosition, sp);
                    if (s4.w == 0.0) continue;  // sky: open
                    vec3 delta = s4.xyz - P;
                    float dist = length(delta);
                    if (dist > radius || dist < 1e-6 * radius) continue;
                    vec3 back = delta - normalize(frame.cameraPos.xyz - s4.xyz) * thickness;
                    // The sample spans the arc from its front to its back, continuously: the
                    // back's angle is taken relative to the front's (the span is under pi),
                    // so an arc leaving the hemisphere clamps at the end it left by.
                    float xf = dot(delta, V), yf = dot(delta, T), xb = dot(back, V), yb = dot(back, T);
                    float dFront = angleFromNormal(xf, yf, sl);
                    float dBack = dFront + wrapAngle(angleFromNormal(xb, yb, sl) - dFront);
                    float uFront = sectorCoordinate(dFront, xf, yf, sl);
                    float uBack = sectorCoordinate(dBack, xb, yb, sl);
                    uint bits = sectorBits(min(uFront, uBack), max(uFront, uBack));
                    uint fresh = bits & ~mask;
                    if (fresh == 0u) continue;
                    mask |= bits;
                    // Only the side the camera sees is in the G-buffer: it sends light to P
                    // only if it faces P.
                    vec3 ns = imageLoad(tNormal, sp).xyz;
                    float facing = smoothstep(-0.05, 0.05, dot(ns, -delta / dist));
                    sliceIndirect += imageLoad(tRadiance, sp).rgb *
                                     (facing * float(bitCount(fresh)) / float(VOLTEX_SSGI_SECTORS));
                }
            }
        }
        float w = projLength * sl.measureTotal;
        visible += w * (1.0 - float(bitCount(mask)) / float(VOLTEX_SSGI_SECTORS));
        indirect += w * sliceIndirect;
        weightSum += w;
    }
    vec4 result = weightSum > 0.0 ? vec4(indirect, visible) / weightSum : vec4(0.0, 0.0, 0.0, 1.0);
    imageStore(target, q, result);
}
