// ShadowMapPass (pass 1b): depth of every instance seen from the sun, for PCF.
//
// Inputs : GpuScene, light direction.
// Outputs: shadow map D32F (resolution², default 2048), redrawn whole each frame, and the
//          per-frame ShadowUniform (light view-projection fitted to the scene's bounding
//          sphere, PCF and bias parameters) that the lighting pass reads.
// The orthographic frustum is fitted to the whole scene's bounds: simple and stable, at the
// price of resolution on big scenes (that is the PCF path's known weakness RT fixes).
// Instances of alpha-tested materials are drawn by a second pipeline whose fragment shader
// discards where the alpha is below the cutoff (shadow_map_alpha.frag: the RT passes' test,
// alpha_test.glsl, through GpuScene's scene set at set 1), so PCF's fence has holes too.
#pragma once

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "renderer/gpu_scene.h"

namespace voltex {

class ShadowMapPass {
public:
    ShadowMapPass(const GpuContext& ctx, const GpuScene& scene, uint32_t resolution = 2048);

    // Writes frame `frame`'s uniform slice for this light (every frame: lighting reads it in
    // every mode); record() draws the map with it.
    void setLight(uint32_t frame, const glm::vec3& lightDirection);
    void record(CommandRecorder& rec) const;

    const Image& shadowMap() const { return map_; }
    const PerFrameUniform& uniformBuffer() const { return uniform_; }
    VkSampler comparisonSampler() const { return sampler_; }

private:
    const GpuContext& ctx_;
    const GpuScene& scene_;
    uint32_t resolution_;
    Image map_;
    PerFrameUniform uniform_;
    UniqueSampler sampler_;
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    UniquePipeline alphaPipeline_;  // alpha-tested instances (only when the scene has some)
    DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace voltex
