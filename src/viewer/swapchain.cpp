#include "viewer/swapchain.h"

#include <algorithm>

#include "common/errors.h"
#include "gpu/vk_check.h"

namespace voltex {

namespace {

UniqueSemaphore makeSemaphore(VkDevice device) {
    VkSemaphoreCreateInfo ci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore s;
    VK_CHECK(vkCreateSemaphore(device, &ci, nullptr, &s));
    return UniqueSemaphore(device, s);
}

}  // namespace

Swapchain::Swapchain(const GpuContext& ctx, VkSurfaceKHR surface) : ctx_(ctx), surface_(surface) {
    VkBool32 supported = VK_FALSE;
    VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physicalDevice(), ctx.queueFamily(), surface, &supported));
    if (!supported)
        throw UserError(ctx.deviceName() + ": its graphics queue cannot present to this window");

    // The tonemapped image holds sRGB-ENCODED values in a UNORM format, and ImGui's colours
    // are sRGB values too: both go to a UNORM swapchain image unchanged, and the sRGB colour
    // space tells the display how to read them. An *_SRGB swapchain format would encode them
    // a second time.
    uint32_t count = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physicalDevice(), surface, &count, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(count);
    vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physicalDevice(), surface, &count, formats.data());
    for (VkFormat want : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_A8B8G8R8_UNORM_PACK32}) {
        for (const VkSurfaceFormatKHR& f : formats)
            if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
                format_ = f.format;
                colorSpace_ = f.colorSpace;
            }
        if (format_ != VK_FORMAT_UNDEFINED) break;
    }
    if (format_ == VK_FORMAT_UNDEFINED)
        throw UserError(ctx.deviceName() + ": the window offers no 8-bit UNORM sRGB-colour-space format");
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), format_, &fp);
    if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT))
        throw UserError(ctx.deviceName() + ": the window's image format cannot be a blit destination");

    // The UI pass: draws over the blitted frame (LOAD), in COLOR_ATTACHMENT_OPTIMAL from start
    // to end; the transitions in and out are declared uses, not render-pass layouts.
    VkAttachmentDescription att{};
    att.format = format_;
    att.samples = VK_SAMPLE_COUNT_1_BIT;
    att.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    att.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    att.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    att.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    att.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    att.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 1;
    rp.pAttachments = &att;
    rp.subpassCount = 1;
    rp.pSubpasses = &sub;
    VK_CHECK(vkCreateRenderPass(ctx.device(), &rp, nullptr, &renderPass_));

    for (uint32_t i = 0; i < kFramesInFlight; ++i) acquired_.push_back(makeSemaphore(ctx.device()));
}

Swapchain::~Swapchain() {
    vkDeviceWaitIdle(ctx_.device());  // presents included
    destroyImages();
    if (swapchain_) vkDestroySwapchainKHR(ctx_.device(), swapchain_, nullptr);
    vkDestroyRenderPass(ctx_.device(), renderPass_, nullptr);
}

void Swapchain::destroyImages() {
    for (VkFramebuffer fb : framebuffers_) vkDestroyFramebuffer(ctx_.device(), fb, nullptr);
    framebuffers_.clear();
    views_.clear();
    images_.clear();
    readyToPresent_.clear();
}

void Swapchain::recreate(VkExtent2D size, bool vsync) {
    VkDevice device = ctx_.device();
    // The old images, their views and the semaphores of their presents may still be in use;
    // device idle covers the queue's presents too.
    VK_CHECK(vkDeviceWaitIdle(device));
    VkSurfaceCapabilitiesKHR caps;
    VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physicalDevice(), surface_, &caps));
    if (caps.currentExtent.width != UINT32_MAX) {
        extent_ = caps.currentExtent;
    } else {
        extent_.width = std::clamp(size.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent_.height = std::clamp(size.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }

    uint32_t count = 0;
    vkGetPhysicalDeviceSurfacePresentModesKHR(ctx_.physicalDevice(), surface_, &count, nullptr);
    std::vector<VkPresentModeKHR> modes(count);
    vkGetPhysicalDeviceSurfacePresentModesKHR(ctx_.physicalDevice(), surface_, &count, modes.data());
    auto has = [&](VkPresentModeKHR m) { return std::find(modes.begin(), modes.end(), m) != modes.end(); };
    vsync_ = vsync;
    presentMode_ = VK_PRESENT_MODE_FIFO_KHR;  // always there: vsync on
    if (!vsync) {
        if (has(VK_PRESENT_MODE_MAILBOX_KHR)) presentMode_ = VK_PRESENT_MODE_MAILBOX_KHR;
        else if (has(VK_PRESENT_MODE_IMMEDIATE_KHR)) presentMode_ = VK_PRESENT_MODE_IMMEDIATE_KHR;
    }

    minImageCount_ = std::max(caps.minImageCount + 1, 3u);
    if (caps.maxImageCount) minImageCount_ = std::min(minImageCount_, caps.maxImageCount);
    VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        throw UserError(ctx_.deviceName() + ": the window's images cannot be blit destinations");
    readBack_ = caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    if (readBack_) usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = surface_;
    ci.minImageCount = minImageCount_;
    ci.imageFormat = format_;
    ci.imageColorSpace = colorSpace_;
    ci.imageExtent = extent_;
    ci.imageArrayLayers = 1;
    ci.imageUsage = usage;
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                          ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                          : caps.currentTransform;
    ci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                            ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                            : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
    ci.presentMode = presentMode_;
    ci.clipped = VK_TRUE;
    ci.oldSwapchain = swapchain_;
    VkSwapchainKHR fresh;
    VK_CHECK(vkCreateSwapchainKHR(device, &ci, nullptr, &fresh));
    destroyImages();
    if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
    swapchain_ = fresh;

    vkGetSwapchainImagesKHR(device, swapchain_, &count, nullptr);
    std::vector<VkImage> images(count);
    vkGetSwapchainImagesKHR(device, swapchain_, &count, images.data());
    images_.resize(count);
    for (uint32_t i = 0; i < count; ++i) {
        images_[i].image = images[i];
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = images[i];
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = format_;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view;
        VK_CHECK(vkCreateImageView(device, &vi, nullptr, &view));
        views_.emplace_back(device, view);
        VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fi.renderPass = renderPass_;
        fi.attachmentCount = 1;
        fi.pAttachments = &view;
        fi.width = extent_.width;
        fi.height = extent_.height;
        fi.layers = 1;
        VkFramebuffer fb;
        VK_CHECK(vkCreateFramebuffer(device, &fi, nullptr, &fb));
        framebuffers_.push_back(fb);
        readyToPresent_.push_back(makeSemaphore(device));
    }
}

std::optional<Swapchain::Acquired> Swapchain::acquire(uint32_t slot) {
    VkSemaphore sem = acquired_[slot];
    uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(ctx_.device(), swapchain_, UINT64_MAX, sem, VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return std::nullopt;  // the semaphore stays unsignalled
    if (r != VK_SUBOPTIMAL_KHR) VK_CHECK(r);
    // Handed back by the presentation engine: contents undefined, and "written" by the
    // acquire-semaphore wait, so the first declared use waits for that stage.
    ExternalImage& img = images_[index];
    img.state = ResourceState{};
    img.state.writeStages = access::kAcquireStage;
    return Acquired{index, &img, framebuffers_[index], sem, readyToPresent_[index], r == VK_SUBOPTIMAL_KHR};
}

bool Swapchain::present(const Acquired& a) {
    VkSemaphore wait = a.readyToPresent;
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &wait;
    pi.swapchainCount = 1;
    pi.pSwapchains = &swapchain_;
    pi.pImageIndices = &a.index;
    VkResult r = ctx_.present(pi);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) return false;
    VK_CHECK(r);
    return !a.suboptimal;
}

}  // namespace voltex
