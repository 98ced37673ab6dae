// The bare shadow-ray kernel of voltex_bench: the RT shadow pass's rays, precomputed once into
// a buffer, then traced with nothing else around them (no G-buffer reads, no offset logic), so
// the pass can be compared with the traversal alone. Shared by C++ and GLSL.
//
//   rt_bare_gen.comp  G-buffer -> one BareRay per pixel (dense), through rtShadowSetup() of
//                     rt_shadow_common.glsl: origins and directions exactly as the pass makes them
//   rt_bare.comp      ray-query variant: BareRay[i] -> hit[i] (no trace where origin.w = 0)
//   rt_bare.rgen      ray-tracing-pipeline variant (miss shader: rt_shadow.rmiss)
#ifndef VOLTEX_RT_BARE_H
#define VOLTEX_RT_BARE_H
#include "interop.h"

// ---- rt_bare_gen.comp: sets 0 and 1 are the RT shadow pass's (G-buffer; uniform at
// VOLTEX_BINDING_RT_UNIFORM), set 2 holds the dense ray output.
#define VOLTEX_SET_BARE_GEN 2
#define VOLTEX_BINDING_BARE_GEN_RAYS 0     // BareRay[width * height], writeonly

// ---- rt_bare.comp / rt_bare.rgen: set 0, and GpuScene's scene set at VOLTEX_SET_RT_SCENE (2)
// for the alpha test (set 1 is empty).
#define VOLTEX_SET_BARE 0
#define VOLTEX_BINDING_BARE_TLAS 0         // accelerationStructureEXT
#define VOLTEX_BINDING_BARE_RAYS 1         // BareRay[count], readonly
#define VOLTEX_BINDING_BARE_HITS 2         // uint[count], writeonly: 1 = occluded, 0 = lit

#define VOLTEX_RT_BARE_WORKGROUP 64        // threads per workgroup of rt_bare.comp (1D)
#define VOLTEX_RT_BARE_ROW_GROUPS 32768    // workgroups per dispatch row (x stays < 65535)

VOLTEX_BEGIN_NAMESPACE

// One shadow ray. origin.w = 1 where the pass traces a ray for this pixel, 0 where it does not
// (background, or a surface facing away from the sun); direction.w = tMax.
struct BareRay {
    vec4 origin;
    vec4 direction;
};
VOLTEX_ASSERT_SIZE(BareRay, 32);

struct BarePushConstants {
    uint rayCount;  // rays in the buffer; invocations past it return at once
};
VOLTEX_ASSERT_SIZE(BarePushConstants, 4);

VOLTEX_END_NAMESPACE
#endif
