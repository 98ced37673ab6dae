#include "renderer/deferred_lighting_pass.h"

#include "shaders/shared/bindings.h"

namespace voltex {

namespace {
constexpr VkImageUsageFlags kOutUsage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                        VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
}

DeferredLightingPass::DeferredLightingPass(const GpuContext& ctx, uint32_t width, uint32_t height)
    : ctx_(ctx), width_(width), height_(height) {
    hdr_ = Image(ctx, {VK_FORMAT_R16G16B16A16_SFLOAT, width, height, 1, 1, false, kOutUsage, "hdr"});
    shadowFactor_ = Image(ctx, {VK_FORMAT_R8_UNORM, width, height, 1, 1, false, kOutUsage,
                                "applied shadow factor"});
    // Linear, as the spec's "filtering" sampler; sampled at texel centres it returns the
    // texel exactly, so the mask reaches lighting unblurred.
    rtSampler_ = createSampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    const VkShaderStageFlags fs = VK_SHADER_STAGE_COMPUTE_BIT;
    const VkDescriptorType img = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
    const VkDescriptorType cis = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    frameLayout_ = createSetLayout(
        ctx, {{VOLTEX_BINDING_FRAME_UNIFORM, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, fs}}, "lighting frame");
    gbufferLayout_ = createSetLayout(ctx,
                                     {{VOLTEX_BINDING_GBUFFER_POSITION, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_NORMAL, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_SHADING_NORMAL, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_ALBEDO, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_MATERIAL, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_DEPTH, img, fs}},
                                     "lighting gbuffer");
    lightingLayout_ = createSetLayout(
        ctx,
        {{VOLTEX_BINDING_SHADOW_MAP, img, fs},
         {VOLTEX_BINDING_SHADOW_SAMPLER, VK_DESCRIPTOR_TYPE_SAMPLER, fs},
         {VOLTEX_BINDING_SHADOW_UNIFORM, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, fs},
         {VOLTEX_BINDING_IRRADIANCE, cis, fs},
         {VOLTEX_BINDING_PREFILTERED, cis, fs},
         {VOLTEX_BINDING_BRDF_LUT, cis, fs},
         {VOLTEX_BINDING_SSGI, cis, fs},
         {VOLTEX_BINDING_RT_SHADOW, img, fs},
         {VOLTEX_BINDING_RT_SHADOW_SAMPLER, VK_DESCRIPTOR_TYPE_SAMPLER, fs}},
        "lighting group 2");
    outputLayout_ = createSetLayout(ctx,
                                    {{VOLTEX_BINDING_LIGHTING_HDR, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, fs},
                                     {VOLTEX_BINDING_LIGHTING_SHADOW, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, fs}},
                                    "lighting output");
    layout_ = createPipelineLayout(ctx, {frameLayout_, gbufferLayout_, lightingLayout_, outputLayout_});
    pipeline_ = createComputePipeline(ctx, layout_, "deferred_lighting.comp");
    pool_ = DescriptorPool(ctx, 4);
    sets_[0] = pool_.allocate(frameLayout_);
    sets_[1] = pool_.allocate(gbufferLayout_);
    sets_[2] = pool_.allocate(lightingLayout_);
    sets_[3] = pool_.allocate(outputLayout_);
    DescriptorWriter()
        .image(VOLTEX_BINDING_LIGHTING_HDR, hdr_.view(), VK_IMAGE_LAYOUT_GENERAL, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .image(VOLTEX_BINDING_LIGHTING_SHADOW, shadowFactor_.view(), VK_IMAGE_LAYOUT_GENERAL,
               VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .update(ctx.device(), sets_[3]);
}

void DeferredLightingPass::setInputs(const Inputs& in) {
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const VkDescriptorType cis = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    DescriptorWriter()
        .buffer(VOLTEX_BINDING_FRAME_UNIFORM, *in.frameUniform, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
        .update(ctx_.device(), sets_[0]);
    DescriptorWriter()
        .image(VOLTEX_BINDING_GBUFFER_POSITION, in.gbuffer->position.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_NORMAL, in.gbuffer->normal.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_SHADING_NORMAL, in.gbuffer->shadingNormal.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_ALBEDO, in.gbuffer->albedo.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_MATERIAL, in.gbuffer->material.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_DEPTH, in.gbuffer->depth.view(), ro)
        .update(ctx_.device(), sets_[1]);
    DescriptorWriter()
        .image(VOLTEX_BINDING_SHADOW_MAP, in.shadowMap, ro)
        .sampler(VOLTEX_BINDING_SHADOW_SAMPLER, in.shadowSampler)
        .buffer(VOLTEX_BINDING_SHADOW_UNIFORM, *in.shadowUniform, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
        .image(VOLTEX_BINDING_IRRADIANCE, in.irradiance, ro, cis, in.iblSampler)
        .image(VOLTEX_BINDING_PREFILTERED, in.prefiltered, ro, cis, in.iblSampler)
        .image(VOLTEX_BINDING_BRDF_LUT, in.brdfLut, ro, cis, in.iblSampler)
        .image(VOLTEX_BINDING_SSGI, in.ssgi, ro, cis, in.ssgiSampler)
        .image(VOLTEX_BINDING_RT_SHADOW, in.rtShadow, ro)
        .sampler(VOLTEX_BINDING_RT_SHADOW_SAMPLER, rtSampler_)
        .update(ctx_.device(), sets_[2]);
}

void DeferredLightingPass::record(VkCommandBuffer cmd) const {
    const Image* targets[2] = {&hdr_, &shadowFactor_};
    for (const Image* t : targets)
        transitionImage(cmd, *t, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 4, sets_, 0, nullptr);
    const uint32_t g = VOLTEX_SCREEN_WORKGROUP;
    vkCmdDispatch(cmd, (width_ + g - 1) / g, (height_ + g - 1) / g, 1);
    for (const Image* t : targets)
        transitionImage(cmd, *t, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_READ_BIT);
}

}  // namespace voltex
