#include "renderer/ibl.h"

#include "gpu/vk_check.h"

namespace voltex {

namespace {
Image makeConstantCube(const GpuContext& ctx, const char* name) {
    Image image(ctx, {VK_FORMAT_R16G16B16A16_SFLOAT, 1, 1, 1, 6, true,
                      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, name});
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        transitionImage(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                        VK_ACCESS_2_TRANSFER_WRITE_BIT);
        VkClearColorValue black{};
        VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 6};
        vkCmdClearColorImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &range);
        transitionImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                        VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                        VK_ACCESS_2_SHADER_READ_BIT);
    });
    return image;
}
}  // namespace

Ibl::Ibl(const GpuContext& ctx, const IblOptions& options) {
    if (options.enabled)
        throw UserError("image-based lighting is not implemented yet (use --ibl off)", 2);
    irradiance_ = makeConstantCube(ctx, "irradiance placeholder");
    prefiltered_ = makeConstantCube(ctx, "prefiltered placeholder");
    brdfLut_ = Image(ctx, {VK_FORMAT_R16G16_SFLOAT, 1, 1, 1, 1, false,
                           VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                           "brdf lut placeholder"});
    const uint16_t zero[2] = {0, 0};
    uploadImage(ctx, brdfLut_, zero, sizeof zero);
    sampler_ = createSampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, false, 16.0f);
}

}  // namespace voltex
