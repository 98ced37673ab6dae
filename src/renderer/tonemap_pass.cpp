#include "renderer/tonemap_pass.h"

#include "shaders/shared/bindings.h"
#include "shaders/shared/exposure.h"

namespace voltex {

TonemapPass::TonemapPass(const GpuContext& ctx, uint32_t width, uint32_t height) : ctx_(ctx) {
    resize(width, height);
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_TONEMAP_HDR, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                                  {VOLTEX_BINDING_TONEMAP_UNIFORM, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, cs},
                                  {VOLTEX_BINDING_TONEMAP_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs},
                                  {VOLTEX_BINDING_TONEMAP_EXPOSURE, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs}},
                                 "tonemap");
    layout_ = createPipelineLayout(ctx, {setLayout_}, sizeof(gpu::TonemapPush), cs);
    pipeline_ = createComputePipeline(ctx, layout_, "tonemap.comp");
}

void TonemapPass::resize(uint32_t width, uint32_t height) {
    width_ = width;
    height_ = height;
    ctx_.retire(std::move(output_));
    output_ = Image(ctx_, {VK_FORMAT_R8G8B8A8_UNORM, width, height, 1, 1, false,
                           VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           "tonemapped"});
}

void TonemapPass::setInputs(const Image& hdr, const PerFrameUniform& frameUniform, const Buffer& exposure) {
    hdr_ = &hdr;
    exposure_ = &exposure;
    frameUniform_ = &frameUniform;
    ctx_.retire(std::move(pool_));
    pool_ = DescriptorPool(ctx_, 1);
    set_ = pool_.allocate(setLayout_);
    DescriptorWriter()
        .image(VOLTEX_BINDING_TONEMAP_HDR, hdr.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)
        .perFrame(VOLTEX_BINDING_TONEMAP_UNIFORM, frameUniform)
        .image(VOLTEX_BINDING_TONEMAP_OUTPUT, output_.view(), VK_IMAGE_LAYOUT_GENERAL,
               VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .buffer(VOLTEX_BINDING_TONEMAP_EXPOSURE, *exposure_, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
        .update(ctx_.device(), set_);
}

void TonemapPass::record(CommandRecorder& rec) const {
    using namespace access;
    if (autoExposure_)
        rec.require({read(*hdr_, sampledRead(kCompute)), read(*exposure_, bufferRead(kCompute)),
                     write(output_, storageWrite(kCompute), true)});
    else
        rec.require({read(*hdr_, sampledRead(kCompute)), write(output_, storageWrite(kCompute), true)});
    gpu::TonemapPush pc{};
    pc.exposure = {manualScale_, autoExposure_ ? 1.0f : 0.0f, 0.0f, 0.0f};
    const uint32_t offset = frameUniform_->offset(rec.frame());
    vkCmdBindPipeline(rec, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(rec, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 1, &offset);
    vkCmdPushConstants(rec, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
    const uint32_t wg = VOLTEX_SCREEN_WORKGROUP;
    vkCmdDispatch(rec, (width_ + wg - 1) / wg, (height_ + wg - 1) / wg, 1);
}

}  // namespace voltex
