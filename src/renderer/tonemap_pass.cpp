#include "renderer/tonemap_pass.h"

#include "shaders/shared/bindings.h"

namespace voltex {

TonemapPass::TonemapPass(const GpuContext& ctx, uint32_t width, uint32_t height)
    : ctx_(ctx), width_(width), height_(height) {
    output_ = Image(ctx, {VK_FORMAT_R8G8B8A8_UNORM, width, height, 1, 1, false,
                          VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                          "tonemapped"});
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_TONEMAP_HDR, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, cs},
                                  {VOLTEX_BINDING_TONEMAP_UNIFORM, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
                                  {VOLTEX_BINDING_TONEMAP_OUTPUT, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, cs}},
                                 "tonemap");
    layout_ = createPipelineLayout(ctx, {setLayout_});
    pipeline_ = createComputePipeline(ctx, layout_, "tonemap.comp");
    pool_ = DescriptorPool(ctx, 1);
    set_ = pool_.allocate(setLayout_);
}

void TonemapPass::setInputs(VkImageView hdr, const Buffer& frameUniform) {
    DescriptorWriter()
        .image(VOLTEX_BINDING_TONEMAP_HDR, hdr, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)
        .buffer(VOLTEX_BINDING_TONEMAP_UNIFORM, frameUniform, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
        .image(VOLTEX_BINDING_TONEMAP_OUTPUT, output_.view(), VK_IMAGE_LAYOUT_GENERAL,
               VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)
        .update(ctx_.device(), set_);
}

void TonemapPass::record(VkCommandBuffer cmd) const {
    transitionImage(cmd, output_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
    const uint32_t g = VOLTEX_SCREEN_WORKGROUP;
    vkCmdDispatch(cmd, (width_ + g - 1) / g, (height_ + g - 1) / g, 1);
    transitionImage(cmd, output_, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
}

}  // namespace voltex
