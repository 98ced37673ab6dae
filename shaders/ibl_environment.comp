#version 460
#extension GL_GOOGLE_include_directive : require
// IBL precompute 1: the environment's radiance into mip 0 of the environment cube.
//
// Equirect convention (the EXR's top row is +Y): u = 0.5 + atan(d.z, d.x) / 2pi,
// v = acos(d.y) / pi. Each cube texel averages a 2x2 grid of bilinear taps, which keeps the
// equirect's oversampled polar rows from aliasing into the cube.
#include "shared/ibl.h"
#include "ibl_common.glsl"
#include "sky.glsl"

layout(local_size_x = VOLTEX_IBL_WORKGROUP, local_size_y = VOLTEX_IBL_WORKGROUP) in;
layout(set = 0, binding = VOLTEX_BINDING_IBL_SOURCE) uniform sampler2D equirect;
layout(set = 0, binding = VOLTEX_BINDING_IBL_TARGET, rgba16f) uniform writeonly imageCube target;
layout(push_constant) uniform Push { IblPushConstants pc; };

vec3 equirectRadiance(vec3 d) {
    vec2 size = vec2(textureSize(equirect, 0));
    float u = 0.5 + atan(d.z, d.x) / (2.0 * PI);
    // Clamp v to the first/last texel centre: the sampler repeats (for the u seam) and must
    // not wrap a pole into the opposite one.
    float v = clamp(acos(clamp(d.y, -1.0, 1.0)) / PI, 0.5 / size.y, 1.0 - 0.5 / size.y);
    return textureLod(equirect, vec2(u, v), 0.0).rgb;
}

vec3 radiance(vec3 d) {
    switch (pc.config.x) {
        case VOLTEX_IBL_SOURCE_EQUIRECT: return equirectRadiance(d);
        case VOLTEX_IBL_SOURCE_SKY: return proceduralSky(d);
        default: return pc.color.rgb;
    }
}

void main() {
    uvec3 id = gl_GlobalInvocationID;
    uint size = pc.config.y;
    if (id.x >= size || id.y >= size) return;
    vec3 sum = vec3(0.0);
    for (uint j = 0u; j < 2u; ++j)
        for (uint i = 0u; i < 2u; ++i) {
            vec2 st = (vec2(id.xy) + (vec2(i, j) + 0.5) * 0.5) / float(size) * 2.0 - 1.0;
            sum += radiance(normalize(cubeDirection(id.z, st)));
        }
    imageStore(target, ivec3(id), vec4(sum * 0.25, 1.0));
}
