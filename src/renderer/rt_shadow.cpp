#include "renderer/rt_shadow.h"

#include "gpu/vk_check.h"
#include "shaders/shared/bindings.h"
#include "shaders/shared/rt_shadow.h"

namespace voltex {

RtShadowResources::RtShadowResources(const GpuContext& ctx, uint32_t w, uint32_t h) {
    resize(ctx, w, h);
}

void RtShadowResources::resize(const GpuContext& ctx, uint32_t w, uint32_t h) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), VK_FORMAT_R8_UNORM, &fp);
    if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT))
        throw UserError(ctx.deviceName() + " cannot write R8_UNORM storage images, which the RT shadow mask needs");
    width = w;
    height = h;
    ctx.retire(std::move(shadow_texture));
    shadow_texture = Image(ctx, {VK_FORMAT_R8_UNORM, w, h, 1, 1, false,
                                 VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                     VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                                 "rt shadow mask"});
    if (!uniform_buffer.buffer())
        uniform_buffer = PerFrameUniform(ctx, sizeof(gpu::RtShadowUniform), kFramesInFlight, "rt shadow uniform");
}

UniqueDescriptorSetLayout createRtGBufferLayout(const GpuContext& ctx, VkShaderStageFlags stage, const char* name) {
    return createSetLayout(ctx,
                           {{VOLTEX_BINDING_RT_POSITION, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, stage},
                            {VOLTEX_BINDING_RT_NORMAL, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, stage}},
                           name);
}

void writeRtGBufferSet(VkDevice device, VkDescriptorSet set, const GBuffer& g) {
    const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    DescriptorWriter()
        .image(VOLTEX_BINDING_RT_POSITION, g.position.view(), ro)
        .image(VOLTEX_BINDING_RT_NORMAL, g.normal.view(), ro)
        .update(device, set);
}

RtShadowPass::RtShadowPass(const GpuContext& ctx, RtShadowVariant variant, VkDescriptorSetLayout sceneSetLayout)
    : ctx_(ctx), variant_(variant) {
    const GpuFeatures& f = ctx.features();
    if (variant == RtShadowVariant::RayQuery && !f.rayQuery)
        throw UserError(ctx.deviceName() + " has no ray queries (VK_KHR_ray_query)", 2);
    if (variant == RtShadowVariant::Pipeline && !f.rayTracingPipeline)
        throw UserError(ctx.deviceName() + " has no ray-tracing pipelines (VK_KHR_ray_tracing_pipeline)", 2);
    stage_ = variant == RtShadowVariant::RayQuery ? VK_SHADER_STAGE_COMPUTE_BIT : VK_SHADER_STAGE_RAYGEN_BIT_KHR;
    bindPoint_ = variant == RtShadowVariant::RayQuery ? VK_PIPELINE_BIND_POINT_COMPUTE
                                                      : VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR;

    gbufferLayout_ = createRtGBufferLayout(ctx, stage_, "rt shadow gbuffer");
    dataLayout_ = createSetLayout(ctx,
                                  {{VOLTEX_BINDING_RT_TLAS, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, stage_},
                                   {VOLTEX_BINDING_RT_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, stage_},
                                   {VOLTEX_BINDING_RT_UNIFORM, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, stage_}},
                                  "rt shadow data");
    layout_ = createPipelineLayout(ctx, {gbufferLayout_, dataLayout_, sceneSetLayout});
    if (variant == RtShadowVariant::RayQuery)
        pipeline_ = createComputePipeline(ctx, layout_, "rt_shadow.comp");
    else  // one hit group for all geometry: its any-hit shader runs only on non-opaque geometry
        rtPipeline_ = VisibilityRayPipeline(ctx, layout_, "rt_shadow.rgen", "rt_shadow.rmiss",
                                            "rt shadow pipeline", {}, "rt_alpha.rahit");
}

void RtShadowPass::setInputs(const GBuffer& g, const RtAccel& accel, const RtShadowResources& r) {
    gbuffer_ = &g;
    accel_ = &accel;
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 2);
    sets_[0] = pool_.allocate(gbufferLayout_);
    sets_[1] = pool_.allocate(dataLayout_);
    writeRtGBufferSet(ctx_.device(), sets_[0], g);
    DescriptorWriter()
        .accelerationStructure(VOLTEX_BINDING_RT_TLAS, accel.tlas())
        .image(VOLTEX_BINDING_RT_OUTPUT, r.shadow_view(), VK_IMAGE_LAYOUT_GENERAL, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .perFrame(VOLTEX_BINDING_RT_UNIFORM, r.uniform_buffer)
        .update(ctx_.device(), sets_[1]);
}

void RtShadowPass::record(CommandRecorder& rec, RtShadowResources& r, const glm::vec3& lightDirection) const {
    gpu::RtShadowUniform u{};
    u.light_direction = glm::normalize(lightDirection);
    u.width = r.width;
    u.height = r.height;
    r.uniform_buffer.write(rec.frame(), u);

    using namespace access;
    const VkPipelineStageFlags2 stage = variant_ == RtShadowVariant::RayQuery ? kCompute : kRayTracing;
    std::vector<ResourceUse> uses{read(gbuffer_->position, sampledRead(stage)),
                                  read(gbuffer_->normal, sampledRead(stage)),
                                  read(accel_->tlasBuffer(), accelRead(stage)),
                                  write(r.shadow_texture, storageWrite(stage), true)};
    accel_->scene().declareSceneSetReads(uses, stage);
    rec.require(uses);
    const uint32_t offset = r.uniform_buffer.offset(rec.frame());
    vkCmdBindPipeline(rec, bindPoint_, rtPipeline_ ? rtPipeline_.pipeline() : pipeline_.get());
    const VkDescriptorSet sets[3] = {sets_[0], sets_[1], accel_->scene().sceneSet()};
    vkCmdBindDescriptorSets(rec, bindPoint_, layout_, 0, 3, sets, 1, &offset);
    if (variant_ == RtShadowVariant::RayQuery) {
        const uint32_t g = VOLTEX_RT_SHADOW_WORKGROUP;
        vkCmdDispatch(rec, (r.width + g - 1) / g, (r.height + g - 1) / g, 1);
    } else {
        rtPipeline_.traceRays(rec, r.width, r.height);
    }
}

}  // namespace voltex
