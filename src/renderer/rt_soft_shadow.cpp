#include "renderer/rt_soft_shadow.h"

#include "shaders/shared/bindings.h"

namespace voltex {

RtSoftShadowPass::RtSoftShadowPass(const GpuContext& ctx, RtShadowVariant variant, VkDescriptorSetLayout sceneSetLayout)
    : ctx_(ctx), variant_(variant) {
    const bool rq = variant == RtShadowVariant::RayQuery;
    stage_ = rq ? VK_SHADER_STAGE_COMPUTE_BIT : VK_SHADER_STAGE_RAYGEN_BIT_KHR;
    bindPoint_ = rq ? VK_PIPELINE_BIND_POINT_COMPUTE : VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR;
    gbufferLayout_ = createRtGBufferLayout(ctx, stage_, "soft shadow gbuffer");
    dataLayout_ = createSetLayout(ctx,
                                  {{VOLTEX_BINDING_SOFT_TLAS, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, stage_},
                                   {VOLTEX_BINDING_SOFT_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, stage_},
                                   {VOLTEX_BINDING_SOFT_LIGHTS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, stage_}},
                                  "soft shadow data");
    layout_ = createPipelineLayout(ctx, {gbufferLayout_, dataLayout_, sceneSetLayout});
    if (rq)
        pipeline_ = createComputePipeline(ctx, layout_, "rt_soft_shadow.comp");
    else
        rtPipeline_ = VisibilityRayPipeline(ctx, layout_, "rt_soft_shadow.rgen", "rt_soft_shadow.rmiss",
                                            "soft shadow pipeline", "rt_soft_shadow.rchit", "rt_alpha.rahit");
}

void RtSoftShadowPass::setInputs(const GBuffer& g, const RtAccel& accel, const PerFrameUniform& lights,
                                 uint32_t layers) {
    gbuffer_ = &g;
    accel_ = &accel;
    lights_ = &lights;
    layers_ = std::max(layers, 1u);
    ctx_.retire(std::move(raw_));
    raw_ = Image(ctx_, {VK_FORMAT_R16G16_SFLOAT, g.width, g.height, 1, layers_, false,
                        VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                        "raw soft visibility", true});
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 2);
    sets_[0] = pool_.allocate(gbufferLayout_);
    sets_[1] = pool_.allocate(dataLayout_);
    writeRtGBufferSet(ctx_.device(), sets_[0], g);
    DescriptorWriter()
        .accelerationStructure(VOLTEX_BINDING_SOFT_TLAS, accel.tlas())
        .image(VOLTEX_BINDING_SOFT_OUTPUT, raw_.view(), VK_IMAGE_LAYOUT_GENERAL, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .perFrame(VOLTEX_BINDING_SOFT_LIGHTS, lights)
        .update(ctx_.device(), sets_[1]);
}

void RtSoftShadowPass::record(CommandRecorder& rec) const {
    using namespace access;
    const VkPipelineStageFlags2 stage = variant_ == RtShadowVariant::RayQuery ? kCompute : kRayTracing;
    std::vector<ResourceUse> uses{read(gbuffer_->position, sampledRead(stage)), read(gbuffer_->normal, sampledRead(stage)),
                                  read(accel_->tlasBuffer(), accelRead(stage)), write(raw_, storageWrite(stage), true)};
    accel_->scene().declareSceneSetReads(uses, stage);
    rec.require(uses);
    const uint32_t offset = lights_->offset(rec.frame());
    vkCmdBindPipeline(rec, bindPoint_, rtPipeline_ ? rtPipeline_.pipeline() : pipeline_.get());
    const VkDescriptorSet sets[3] = {sets_[0], sets_[1], accel_->scene().sceneSet()};
    vkCmdBindDescriptorSets(rec, bindPoint_, layout_, 0, 3, sets, 1, &offset);
    if (variant_ == RtShadowVariant::RayQuery) {
        const uint32_t g = VOLTEX_RT_SHADOW_WORKGROUP;
        vkCmdDispatch(rec, (gbuffer_->width + g - 1) / g, (gbuffer_->height + g - 1) / g, 1);
    } else {
        rtPipeline_.traceRays(rec, gbuffer_->width, gbuffer_->height);
    }
}

}  // namespace voltex
