// GBufferPass (pass 1): rasterises every instance into the G-buffer.
//
// Inputs : GpuScene (packed geometry and the scene set: materials, bindless textures), the
//          per-frame FrameUniform (viewProj, camera).
// Outputs: GBuffer, every target written whole each frame (previous contents discarded):
//   position       RGBA32F  world xyz, w = 1 where a surface was drawn (the coverage bit)
//   normal         RGBA16F  geometric (face) normal, camera-facing, for shadow rays
//   shadingNormal  RGBA16F  interpolated vertex normal, normal-mapped, for lighting
//   albedo         RGBA8 sRGB base colour x COLOR_0
//   material       RGBA8    x metallic, y roughness, z occlusion
//   motion         RG16F    pixels to where the surface was last frame (camera, instance and
//                           deformation motion)
//   emissive       RGBA16F  rgb emitted radiance
//   depth          D32F
// Opaque materials draw with a pipeline that never discards (early depth), alpha-masked ones
// with one that does, and blended ones -- unless the transparent pass draws them
// (renderer/transparent_pass.h, wherever rays are traced) -- as stochastic coverage
// (gbuffer.frag); single-sided
// materials cull their back faces (dynamic cull mode, the front face following mirroring).
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "renderer/gpu_scene.h"

namespace voltex {

struct GBuffer {
    GBuffer(const GpuContext& ctx, uint32_t width, uint32_t height);
    uint32_t width, height;
    Image position, normal, shadingNormal, albedo, material, motion, emissive, depth;
};

class GBufferPass {
public:
    // `drawBlended`: draw alpha-blended materials too (as stochastic coverage); false where the
    // transparent pass composites them over the lit image instead.
    GBufferPass(const GpuContext& ctx, const GpuScene& scene, const PerFrameUniform& frameUniform,
                bool drawBlended = true);
    void record(CommandRecorder& rec, const GBuffer& gbuffer) const;

private:
    const GpuContext& ctx_;
    const GpuScene& scene_;
    const PerFrameUniform& frameUniform_;
    bool drawBlended_;
    UniqueDescriptorSetLayout frameLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipelines_[3];  // by AlphaMode: opaque, mask, blend
    DescriptorPool pool_;
    VkDescriptorSet frameSet_ = VK_NULL_HANDLE;
};

}  // namespace voltex
