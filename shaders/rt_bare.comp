#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_ray_query : require
// voltex_bench's bare shadow-ray kernel, ray-query variant: read a ray, trace it with the RT
// shadow pass's flags, write one word. Nothing else, so its rays/s is the traversal's alone
// (and, on alpha-tested geometry, the alpha test's: the pass's own candidate loop).
#include "shared/bindings.h"
#include "shared/rt_bare.h"

layout(local_size_x = VOLTEX_RT_BARE_WORKGROUP) in;
layout(set = VOLTEX_SET_BARE, binding = VOLTEX_BINDING_BARE_TLAS) uniform accelerationStructureEXT tlas;
layout(std430, set = VOLTEX_SET_BARE, binding = VOLTEX_BINDING_BARE_RAYS) readonly buffer Rays {
    BareRay rays[];
};
layout(std430, set = VOLTEX_SET_BARE, binding = VOLTEX_BINDING_BARE_HITS) writeonly buffer Hits {
    uint hits[];
};
layout(push_constant) uniform Push {
    BarePushConstants pc;
};
#define VOLTEX_ALPHA_SCENE_SET VOLTEX_SET_RT_SCENE
#define VOLTEX_ALPHA_RAY_QUERY
#include "alpha_test.glsl"

void main() {
    // 2D grid of 1D workgroups: a 4K frame needs more than the 65535 groups one row may hold.
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint i = group * VOLTEX_RT_BARE_WORKGROUP + gl_LocalInvocationIndex;
    if (i >= pc.rayCount) return;
    // Member by member: a whole-struct copy becomes OpCopyLogical, which some tools reject.
    vec4 origin = rays[i].origin, direction = rays[i].direction;
    // A dense list (every pixel, as the pass sees them) carries pixels without a ray.
    if (origin.w == 0.0) {
        hits[i] = 0u;
        return;
    }
    float hitT;
    hits[i] = traceShadowRayQuery(origin.xyz, direction.xyz, direction.w, hitT) ? 1u : 0u;
}
