// A transparent pass view ray's hit on a blended triangle, as both RT variants report it
// (the ray query's committed intersection; the pipeline's closest-hit payload).
#ifndef VOLTEX_TRANSPARENT_HIT_GLSL
#define VOLTEX_TRANSPARENT_HIT_GLSL
struct LayerHit {
    float t;               // along the unit view direction; < 0: no hit (the miss shader)
    vec2 bary;             // barycentric weights of corners 1 and 2
    uint instance;         // scene instance: the TLAS custom index, InstanceGpu[]'s index
    uint primitive;        // triangle of the instance's mesh
    mat4x3 objectToWorld;  // the instance's transform
};
#endif
