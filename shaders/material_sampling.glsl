// Sampling a material's texture slots (shared/material.h) -- the one place that applies a
// slot's texCoord set and KHR_texture_transform, for the G-buffer and for shadow rays that
// test alpha. Needs, declared by the includer: the scene set's `materials[]` and
// `sceneTextures[]` (with GL_EXT_nonuniform_qualifier). Materials are passed by index, which
// reads only the fields used. (A whole-struct copy, OpCopyLogical, compiles cleanly since the
// shader build gives glslang its Vulkan 1.3 target: cmake/compile_shader.cmake.)
#ifndef VOLTEX_MATERIAL_SAMPLING_GLSL
#define VOLTEX_MATERIAL_SAMPLING_GLSL

bool materialHasTexture(uint m, uint slot) {
    return (materials[m].textures2.y & VOLTEX_MATERIAL_HAS_TEXTURE(slot)) != 0u;
}

uint materialTextureIndex(uint m, uint slot) {
    return slot < 4u ? materials[m].textures[slot] : materials[m].textures2.x;
}

// The uv a slot samples at, from the surface's two uv sets.
vec2 materialUv(uint m, uint slot, vec2 uv0, vec2 uv1) {
    const vec3 uv = vec3((materials[m].textures2.y & VOLTEX_MATERIAL_TEXCOORD1(slot)) != 0u ? uv1 : uv0, 1.0);
    return vec2(dot(materials[m].uvTransform[2u * slot].xyz, uv), dot(materials[m].uvTransform[2u * slot + 1u].xyz, uv));
}

// A slot's texel with explicit screen-space derivatives, for shaders without them (ray hits):
// the uv sets at the pixel and at its right and lower neighbours' rays, on the same triangle
// plane. The slot's transform applies to all three, so a rotated or scaled texture filters as
// the rasteriser's implicit derivatives would.
vec4 materialSampleGrad(uint m, uint slot, vec2 uv0, vec2 uv1, vec2 uv0x, vec2 uv1x, vec2 uv0y, vec2 uv1y) {
    const vec2 st = materialUv(m, slot, uv0, uv1);
    const vec2 dx = materialUv(m, slot, uv0x, uv1x) - st, dy = materialUv(m, slot, uv0y, uv1y) - st;
    return textureGrad(sceneTextures[nonuniformEXT(materialTextureIndex(m, slot))], st, dx, dy);
}

#endif
