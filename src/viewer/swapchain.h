// The window's swapchain, its per-image framebuffers for the UI render pass, and the
// semaphores that order acquire -> frame -> present.
//
// Swapchain images are not Image objects (the presentation engine owns them), so each is an
// ExternalImage (gpu/resource_state.h): the viewer declares its uses -- blit destination,
// colour attachment, present -- and the barriers are derived like every other resource's.
// The one thing no declaration can say is that the presentation engine hands an image back:
// acquire() sets the image's state to "written by the acquire-semaphore wait, in
// kAcquireStage, contents undefined", so the first use's barrier (a discard) chains after
// that wait (its srcStageMask is the wait's stage), which is the synchronisation the spec asks
// for. The last declared use, access::kPresent, is the transition to PRESENT_SRC.
//
// Semaphores: one "acquired" semaphore per frame in flight (free again once that frame's
// submission completed, which the viewer waits for before reusing the slot), and one
// "ready to present" semaphore per swapchain image (free again when the image is acquired
// again: a per-frame one could still be waited on by a present the CPU cannot observe).
#pragma once

#include <optional>
#include <vector>

#include "gpu/gpu_context.h"
#include "gpu/resources.h"

namespace voltex {

namespace access {
// The stage of the first use of an acquired image, which waits for the acquire semaphore.
constexpr VkPipelineStageFlags2 kAcquireStage = VK_PIPELINE_STAGE_2_BLIT_BIT;
constexpr Access kBlitRead{VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                           VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
constexpr Access kBlitWrite{VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
// A render pass with loadOp LOAD reads and writes its colour attachment.
constexpr Access kColorAttachmentLoadWrite{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                           VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT |
                                               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                           VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
// Handing the image to the presentation engine: a layout transition; the present waits for
// the submission's signal semaphore, which covers every command.
constexpr Access kPresent{VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR};
}  // namespace access

class Swapchain {
public:
    // `surface` stays the caller's (destroyed after this).
    Swapchain(const GpuContext& ctx, VkSurfaceKHR surface);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // (Re)creates the swapchain for a framebuffer of `size` pixels (clamped to what the
    // surface allows). Waits for the device first: the old images may still be in use.
    void recreate(VkExtent2D size, bool vsync);

    struct Acquired {
        uint32_t index;
        const ExternalImage* image;
        VkFramebuffer framebuffer;
        VkSemaphore acquired;      // the submission waits for it in access::kAcquireStage
        VkSemaphore readyToPresent;  // the submission signals it; present() waits for it
        bool suboptimal;
    };
    // Acquires the next image for frame-in-flight `slot`; nullopt when the swapchain is out
    // of date (recreate, then try again next frame).
    std::optional<Acquired> acquire(uint32_t slot);
    // False when the swapchain must be recreated (out of date or suboptimal).
    bool present(const Acquired& image);

    VkFormat format() const { return format_; }
    VkExtent2D extent() const { return extent_; }
    VkRenderPass renderPass() const { return renderPass_; }
    VkPresentModeKHR presentMode() const { return presentMode_; }
    uint32_t imageCount() const { return uint32_t(images_.size()); }
    uint32_t minImageCount() const { return minImageCount_; }
    bool vsync() const { return vsync_; }
    // Whether the images can be copied from (screenshots of what the window shows).
    bool canReadBack() const { return readBack_; }

private:
    void destroyImages();

    const GpuContext& ctx_;
    VkSurfaceKHR surface_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkColorSpaceKHR colorSpace_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    VkExtent2D extent_{0, 0};
    VkPresentModeKHR presentMode_ = VK_PRESENT_MODE_FIFO_KHR;
    uint32_t minImageCount_ = 2;
    bool vsync_ = true;
    bool readBack_ = false;
    VkRenderPass renderPass_ = VK_NULL_HANDLE;
    std::vector<ExternalImage> images_;
    std::vector<UniqueImageView> views_;
    std::vector<VkFramebuffer> framebuffers_;
    std::vector<UniqueSemaphore> readyToPresent_;   // per image
    std::vector<UniqueSemaphore> acquired_;         // per frame in flight
};

}  // namespace voltex
