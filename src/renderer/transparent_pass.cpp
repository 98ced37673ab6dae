#include "renderer/transparent_pass.h"

#include "shaders/shared/bindings.h"
#include "shaders/shared/transparent.h"

namespace voltex {

TransparentPass::TransparentPass(const GpuContext& ctx, RtShadowVariant variant, VkDescriptorSetLayout sceneSetLayout)
    : ctx_(ctx), variant_(variant), stats_(ctx, sizeof(gpu::TransparentStats), kFramesInFlight, "transparent stats") {
    const bool rq = variant == RtShadowVariant::RayQuery;
    const VkShaderStageFlags stage = rq ? VK_SHADER_STAGE_COMPUTE_BIT : VK_SHADER_STAGE_RAYGEN_BIT_KHR;
    bindPoint_ = rq ? VK_PIPELINE_BIND_POINT_COMPUTE : VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR;
    const VkDescriptorType perFrame = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC;
    const VkDescriptorType cis = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    dataLayout_ = createSetLayout(ctx,
                                  {{VOLTEX_BINDING_TRANSPARENT_FRAME, perFrame, stage},
                                   {VOLTEX_BINDING_TRANSPARENT_LIGHTS, perFrame, stage},
                                   {VOLTEX_BINDING_TRANSPARENT_TLAS, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, stage},
                                   {VOLTEX_BINDING_TRANSPARENT_POSITION, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, stage},
                                   {VOLTEX_BINDING_TRANSPARENT_HDR, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, stage},
                                   {VOLTEX_BINDING_TRANSPARENT_STATS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, stage}},
                                  "transparent data");
    ambientLayout_ = createSetLayout(ctx,
                                     {{VOLTEX_BINDING_TRANSPARENT_IRRADIANCE, cis, stage},
                                      {VOLTEX_BINDING_TRANSPARENT_PREFILTERED, cis, stage},
                                      {VOLTEX_BINDING_TRANSPARENT_BRDF_LUT, cis, stage}},
                                     "transparent ambient");
    static_assert(VOLTEX_SET_TRANSPARENT_DATA == 0 && VOLTEX_SET_TRANSPARENT_AMBIENT == 1 && VOLTEX_SET_RT_SCENE == 2);
    layout_ = createPipelineLayout(ctx, {dataLayout_, ambientLayout_, sceneSetLayout});
    if (rq)
        pipeline_ = createComputePipeline(ctx, layout_, "transparent.comp");
    else
        rtPipeline_ = VisibilityRayPipeline(ctx, layout_, "transparent.rgen", "transparent.rmiss", "transparent pipeline",
                                            "transparent.rchit", "rt_alpha.rahit");
}

void TransparentPass::setInputs(const Inputs& in) {
    in_ = in;
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 2);
    sets_[0] = pool_.allocate(dataLayout_);
    sets_[1] = pool_.allocate(ambientLayout_);
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    const VkDescriptorType cis = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    DescriptorWriter()
        .perFrame(VOLTEX_BINDING_TRANSPARENT_FRAME, *in.frameUniform)
        .perFrame(VOLTEX_BINDING_TRANSPARENT_LIGHTS, *in.shadowLights)
        .accelerationStructure(VOLTEX_BINDING_TRANSPARENT_TLAS, in.accel->tlas())
        .image(VOLTEX_BINDING_TRANSPARENT_POSITION, in.gbuffer->position.view(), ro)
        .image(VOLTEX_BINDING_TRANSPARENT_HDR, in.hdr->view(), VK_IMAGE_LAYOUT_GENERAL, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .perFrame(VOLTEX_BINDING_TRANSPARENT_STATS, stats_)
        .update(ctx_.device(), sets_[0]);
    const Ibl& ibl = *in.ibl;
    DescriptorWriter()
        .image(VOLTEX_BINDING_TRANSPARENT_IRRADIANCE, ibl.irradianceImage().view(), ro, cis, ibl.sampler())
        .image(VOLTEX_BINDING_TRANSPARENT_PREFILTERED, ibl.prefilteredImage().view(), ro, cis, ibl.sampler())
        .image(VOLTEX_BINDING_TRANSPARENT_BRDF_LUT, ibl.brdfLutImage().view(), ro, cis, ibl.sampler())
        .update(ctx_.device(), sets_[1]);
}

void TransparentPass::record(CommandRecorder& rec) const {
    using namespace access;
    const VkPipelineStageFlags2 stage = variant_ == RtShadowVariant::RayQuery ? kCompute : kRayTracing;
    const Ibl& ibl = *in_.ibl;
    // The lit image is read and written in place, each pixel by its own invocation.
    std::vector<ResourceUse> uses{read(in_.gbuffer->position, sampledRead(stage)),
                                  read(in_.accel->tlasBuffer(), accelRead(stage)),
                                  read(ibl.irradianceImage(), sampledRead(stage)),
                                  read(ibl.prefilteredImage(), sampledRead(stage)),
                                  read(ibl.brdfLutImage(), sampledRead(stage)),
                                  write(*in_.hdr, storageReadWrite(stage)),
                                  write(stats_.buffer(), bufferReadWrite(stage))};
    in_.accel->scene().declareSceneSetReads(uses, stage);
    rec.require(uses);
    // Dynamic offsets in binding order: the frame uniform, the light list, the stats slice.
    const uint32_t offsets[3] = {in_.frameUniform->offset(rec.frame()), in_.shadowLights->offset(rec.frame()),
                                 stats_.offset(rec.frame())};
    vkCmdBindPipeline(rec, bindPoint_, rtPipeline_ ? rtPipeline_.pipeline() : pipeline_.get());
    const VkDescriptorSet sets[3] = {sets_[0], sets_[1], in_.accel->scene().sceneSet()};
    vkCmdBindDescriptorSets(rec, bindPoint_, layout_, 0, 3, sets, 3, offsets);
    const uint32_t w = in_.gbuffer->width, h = in_.gbuffer->height;
    if (variant_ == RtShadowVariant::RayQuery) {
        const uint32_t g = VOLTEX_SCREEN_WORKGROUP;
        vkCmdDispatch(rec, (w + g - 1) / g, (h + g - 1) / g, 1);
    } else {
        rtPipeline_.traceRays(rec, w, h);
    }
    // The count is read by the host after the frame's fence (takeDroppedPixels).
    rec.require({read(stats_.buffer(), kHostRead)});
}

uint32_t TransparentPass::takeDroppedPixels(uint32_t frame) {
    return stats_.take<gpu::TransparentStats>(frame).droppedPixels;
}

std::string droppedBlendedLayersWarning(uint32_t pixels) {
    if (pixels == 0) return {};
    return "transparent: " + std::to_string(pixels) + (pixels == 1 ? " pixel has" : " pixels have") +
           " blended surfaces behind the " + std::to_string(VOLTEX_TRANSPARENT_MAX_LAYERS) +
           " layers (or " + std::to_string(VOLTEX_TRANSPARENT_MAX_HITS) +
           " blended hits) a pixel composites; those surfaces are not drawn";
}

}  // namespace voltex
