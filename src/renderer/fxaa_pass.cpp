#include "renderer/fxaa_pass.h"

#include "shaders/shared/exposure.h"

namespace voltex {

FxaaPass::FxaaPass(const GpuContext& ctx, uint32_t width, uint32_t height) : ctx_(ctx) {
    resize(width, height);
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    sampler_ = createSampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_FXAA_INPUT, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, cs},
                                  {VOLTEX_BINDING_FXAA_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs}},
                                 "fxaa");
    layout_ = createPipelineLayout(ctx, {setLayout_}, sizeof(gpu::FxaaPush), cs);
    pipeline_ = createComputePipeline(ctx, layout_, "fxaa.comp");
}

void FxaaPass::resize(uint32_t width, uint32_t height) {
    width_ = width;
    height_ = height;
    ctx_.retire(std::move(output_));
    output_ = Image(ctx_, {VK_FORMAT_R8G8B8A8_UNORM, width, height, 1, 1, false,
                           VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "anti-aliased"});
}

void FxaaPass::setInputs(const Image& ldr) {
    ldr_ = &ldr;
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 1);
    set_ = pool_.allocate(setLayout_);
    DescriptorWriter()
        .image(VOLTEX_BINDING_FXAA_INPUT, ldr.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, sampler_.get())
        .image(VOLTEX_BINDING_FXAA_OUTPUT, output_.view(), VK_IMAGE_LAYOUT_GENERAL, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .update(ctx_.device(), set_);
}

void FxaaPass::record(CommandRecorder& rec) const {
    using namespace access;
    rec.require({read(*ldr_, sampledRead(kCompute)), write(output_, storageWrite(kCompute), true)});
    gpu::FxaaPush pc{};
    pc.size = {float(width_), float(height_), 1.0f / width_, 1.0f / height_};
    vkCmdBindPipeline(rec, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(rec, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    vkCmdPushConstants(rec, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
    const uint32_t wg = VOLTEX_FXAA_WORKGROUP;
    vkCmdDispatch(rec, (width_ + wg - 1) / wg, (height_ + wg - 1) / wg, 1);
}

}  // namespace voltex
