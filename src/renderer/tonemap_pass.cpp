#include "renderer/tonemap_pass.h"

#include "shaders/shared/bindings.h"

namespace voltex {

TonemapPass::TonemapPass(const GpuContext& ctx, uint32_t width, uint32_t height)
    : ctx_(ctx), width_(width), height_(height) {
    output_ = Image(ctx, {VK_FORMAT_R8G8B8A8_UNORM, width, height, 1, 1, false,
                          VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                          "tonemapped"});
    const VkShaderStageFlags fs = VK_SHADER_STAGE_FRAGMENT_BIT;
    setLayout_ = createSetLayout(ctx,
                                 {{VOLTEX_BINDING_TONEMAP_HDR, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, fs},
                                  {VOLTEX_BINDING_TONEMAP_UNIFORM, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, fs}},
                                 "tonemap");
    layout_ = createPipelineLayout(ctx, {setLayout_});
    GraphicsPipelineDesc desc;
    desc.vertexShader = "fullscreen.vert";
    desc.fragmentShader = "tonemap.frag";
    desc.colorFormats = {VK_FORMAT_R8G8B8A8_UNORM};
    pipeline_ = createGraphicsPipeline(ctx, layout_, desc);
    pool_ = DescriptorPool(ctx, 1);
    set_ = pool_.allocate(setLayout_);
}

void TonemapPass::setInputs(VkImageView hdr, const Buffer& frameUniform) {
    DescriptorWriter()
        .image(VOLTEX_BINDING_TONEMAP_HDR, hdr, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL)
        .buffer(VOLTEX_BINDING_TONEMAP_UNIFORM, frameUniform, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
        .update(ctx_.device(), set_);
}

void TonemapPass::record(VkCommandBuffer cmd) const {
    transitionImage(cmd, output_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = output_.view();
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {width_, height_}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &color;
    vkCmdBeginRendering(cmd, &ri);
    setViewportAndScissor(cmd, width_, height_);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set_, 0, nullptr);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
    transitionImage(cmd, output_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_READ_BIT);
}

}  // namespace voltex
