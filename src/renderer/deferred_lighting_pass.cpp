#include "renderer/deferred_lighting_pass.h"

#include "shaders/shared/bindings.h"

namespace voltex {

namespace {
constexpr VkImageUsageFlags kOutUsage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                        VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
}

DeferredLightingPass::DeferredLightingPass(const GpuContext& ctx, uint32_t width, uint32_t height)
    : ctx_(ctx) {
    resize(width, height);
    // Linear, as the spec's "filtering" sampler; sampled at texel centres it returns the
    // texel exactly, so the mask reaches lighting unblurred.
    rtSampler_ = createSampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);

    const VkShaderStageFlags fs = VK_SHADER_STAGE_COMPUTE_BIT;
    const VkDescriptorType img = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
    const VkDescriptorType cis = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    const VkDescriptorType perFrame = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
    frameLayout_ = createSetLayout(ctx, {{VOLTEX_BINDING_FRAME_UNIFORM, perFrame, fs}}, "lighting frame");
    gbufferLayout_ = createSetLayout(ctx,
                                     {{VOLTEX_BINDING_GBUFFER_POSITION, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_NORMAL, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_SHADING_NORMAL, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_ALBEDO, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_MATERIAL, img, fs},
                                      {VOLTEX_BINDING_GBUFFER_EMISSIVE, img, fs}},
                                     "lighting gbuffer");
    lightingLayout_ = createSetLayout(
        ctx,
        {{VOLTEX_BINDING_SHADOW_MAP, img, fs},
         {VOLTEX_BINDING_SHADOW_SAMPLER, VK_DESCRIPTOR_TYPE_SAMPLER, fs},
         {VOLTEX_BINDING_SHADOW_UNIFORM, perFrame, fs},
         {VOLTEX_BINDING_IRRADIANCE, cis, fs},
         {VOLTEX_BINDING_PREFILTERED, cis, fs},
         {VOLTEX_BINDING_BRDF_LUT, cis, fs},
         {VOLTEX_BINDING_SSGI, cis, fs},
         {VOLTEX_BINDING_RT_SHADOW, img, fs},
         {VOLTEX_BINDING_RT_SHADOW_SAMPLER, VK_DESCRIPTOR_TYPE_SAMPLER, fs},
         {VOLTEX_BINDING_VISIBILITY, img, fs},
         {VOLTEX_BINDING_SHADOW_LIGHTS, perFrame, fs}},
        "lighting group 2");
    outputLayout_ = createSetLayout(ctx,
                                    {{VOLTEX_BINDING_LIGHTING_HDR, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, fs},
                                     {VOLTEX_BINDING_LIGHTING_SHADOW, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, fs}},
                                    "lighting output");
    layout_ = createPipelineLayout(ctx, {frameLayout_, gbufferLayout_, lightingLayout_, outputLayout_});
    pipeline_ = createComputePipeline(ctx, layout_, "deferred_lighting.comp");
}

void DeferredLightingPass::resize(uint32_t width, uint32_t height) {
    width_ = width;
    height_ = height;
    ctx_.retire(std::move(hdr_));
    ctx_.retire(std::move(shadowFactor_));
    hdr_ = Image(ctx_, {VK_FORMAT_R16G16B16A16_SFLOAT, width, height, 1, 1, false, kOutUsage, "hdr"});
    shadowFactor_ = Image(ctx_, {VK_FORMAT_R8_UNORM, width, height, 1, 1, false, kOutUsage, "applied shadow factor"});
}

void DeferredLightingPass::setInputs(const Inputs& in) {
    in_ = in;
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 4);
    sets_[0] = pool_.allocate(frameLayout_);
    sets_[1] = pool_.allocate(gbufferLayout_);
    sets_[2] = pool_.allocate(lightingLayout_);
    sets_[3] = pool_.allocate(outputLayout_);
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const VkDescriptorType cis = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    DescriptorWriter().perFrame(VOLTEX_BINDING_FRAME_UNIFORM, *in.frameUniform).update(ctx_.device(), sets_[0]);
    DescriptorWriter()
        .image(VOLTEX_BINDING_GBUFFER_POSITION, in.gbuffer->position.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_NORMAL, in.gbuffer->normal.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_SHADING_NORMAL, in.gbuffer->shadingNormal.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_ALBEDO, in.gbuffer->albedo.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_MATERIAL, in.gbuffer->material.view(), ro)
        .image(VOLTEX_BINDING_GBUFFER_EMISSIVE, in.gbuffer->emissive.view(), ro)
        .update(ctx_.device(), sets_[1]);
    DescriptorWriter()
        .image(VOLTEX_BINDING_SHADOW_MAP, in.shadowMap->view(), ro)
        .sampler(VOLTEX_BINDING_SHADOW_SAMPLER, in.shadowSampler)
        .perFrame(VOLTEX_BINDING_SHADOW_UNIFORM, *in.shadowUniform)
        .image(VOLTEX_BINDING_IRRADIANCE, in.irradiance->view(), ro, cis, in.iblSampler)
        .image(VOLTEX_BINDING_PREFILTERED, in.prefiltered->view(), ro, cis, in.iblSampler)
        .image(VOLTEX_BINDING_BRDF_LUT, in.brdfLut->view(), ro, cis, in.iblSampler)
        .image(VOLTEX_BINDING_SSGI, in.ssgi->view(), ro, cis, in.ssgiSampler)
        .image(VOLTEX_BINDING_RT_SHADOW, in.rtShadow->view(), ro)
        .sampler(VOLTEX_BINDING_RT_SHADOW_SAMPLER, rtSampler_)
        .image(VOLTEX_BINDING_VISIBILITY, in.visibility->view(), ro)
        .perFrame(VOLTEX_BINDING_SHADOW_LIGHTS, *in.shadowLights)
        .update(ctx_.device(), sets_[2]);
    DescriptorWriter()
        .image(VOLTEX_BINDING_LIGHTING_HDR, hdr_.view(), VK_IMAGE_LAYOUT_GENERAL, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .image(VOLTEX_BINDING_LIGHTING_SHADOW, shadowFactor_.view(), VK_IMAGE_LAYOUT_GENERAL,
               VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .update(ctx_.device(), sets_[3]);
}

void DeferredLightingPass::record(CommandRecorder& rec) const {
    using namespace access;
    const Access sampled = sampledRead(kCompute);
    const GBuffer& g = *in_.gbuffer;
    rec.require({read(g.position, sampled), read(g.normal, sampled), read(g.shadingNormal, sampled),
                 read(g.albedo, sampled), read(g.material, sampled), read(g.emissive, sampled), read(*in_.shadowMap, sampled),
                 read(*in_.irradiance, sampled), read(*in_.prefiltered, sampled), read(*in_.brdfLut, sampled),
                 read(*in_.ssgi, sampled), read(*in_.rtShadow, sampled), read(*in_.visibility, sampled),
                 write(hdr_, storageWrite(kCompute), true), write(shadowFactor_, storageWrite(kCompute), true)});
    // Dynamic offsets in set-then-binding order: the frame uniform (set 0), then set 2's shadow
    // uniform (binding 2) and light list (binding 10).
    const uint32_t offsets[3] = {in_.frameUniform->offset(rec.frame()), in_.shadowUniform->offset(rec.frame()),
                                 in_.shadowLights->offset(rec.frame())};
    vkCmdBindPipeline(rec, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(rec, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 4, sets_, 3, offsets);
    const uint32_t wg = VOLTEX_SCREEN_WORKGROUP;
    vkCmdDispatch(rec, (width_ + wg - 1) / wg, (height_ + wg - 1) / wg, 1);
}

}  // namespace voltex
