// Shared by both RT shadow variants (ray-query compute and ray-tracing pipeline): the
// spec's group 0 / group 1 bindings minus the TLAS, the background test and the ray setup.
#include "shared/bindings.h"
#include "shared/rt_shadow.h"

layout(set = VOLTEX_SET_RT_GBUFFER, binding = VOLTEX_BINDING_RT_POSITION) uniform texture2D gPosition;
layout(set = VOLTEX_SET_RT_GBUFFER, binding = VOLTEX_BINDING_RT_NORMAL) uniform texture2D gNormal;
layout(set = VOLTEX_SET_RT_DATA, binding = VOLTEX_BINDING_RT_OUTPUT, r8) uniform writeonly image2D rtShadowOut;
layout(std140, set = VOLTEX_SET_RT_DATA, binding = VOLTEX_BINDING_RT_UNIFORM) uniform RtShadowBlock {
    RtShadowUniform u;
};

// Effectively unbounded: a directional light is infinitely far away (the spec's 1000 would
// miss occluders in a kilometre-sized scene).
const float kRayTMax = 3.0e38;

#include "ray_offset.glsl"

struct ShadowRay {
    vec3 origin;
    vec3 direction;
};

// Decides whether pixel `px` needs a ray. When it does not, `mask` holds its final value:
// background (coverage bit in position.w is 0) is lit, and a surface whose geometric normal
// faces away from the sun is occluded without tracing (it cannot receive direct light, and a
// ray from it would only graze its own mesh).
bool rtShadowSetup(ivec2 px, out ShadowRay ray, out float mask) {
    ray.origin = vec3(0.0);
    ray.direction = vec3(0.0, 1.0, 0.0);
    mask = 1.0;
    vec4 position = texelFetch(gPosition, px, 0);
    if (position.w == 0.0) return false;
    vec3 n = normalize(texelFetch(gNormal, px, 0).xyz);
    vec3 toLight = -normalize(u.light_direction);
    if (dot(n, toLight) <= 0.0) {
        mask = 0.0;
        return false;
    }
    ray.origin = offsetRayOrigin(position.xyz, n);
    ray.direction = toLight;
    return true;
}
