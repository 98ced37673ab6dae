#include "gpu/frame_ring.h"

#include "gpu/vk_check.h"

namespace voltex {

FrameRing::FrameRing(const GpuContext& ctx, uint32_t timerScopes) : ctx_(ctx) {
    slots_.reserve(kFramesInFlight);
    for (uint32_t i = 0; i < kFramesInFlight; ++i) {
        Slot& s = slots_.emplace_back(ctx, timerScopes);
        VkCommandPoolCreateInfo ci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        ci.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;  // reset whole, once per use
        ci.queueFamilyIndex = ctx.queueFamily();
        VkCommandPool pool;
        VK_CHECK(vkCreateCommandPool(ctx.device(), &ci, nullptr, &pool));
        s.pool = UniqueCommandPool(ctx.device(), pool);
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, &s.cmd));
    }
}

FrameRing::~FrameRing() {
    // The command buffers and query pools must outlive the frames that use them.
    ctx_.waitIdle();
}

void FrameRing::complete(Slot& slot) {
    if (slot.serial == 0) return;
    ctx_.wait(slot.serial);
    slot.serial = 0;
    completed_.push_back(slot.timer.results());
}

CommandRecorder FrameRing::begin() {
    if (recording_) throw std::logic_error("FrameRing::begin: the previous frame was not submitted");
    current_ = uint32_t(submitted_ % kFramesInFlight);
    Slot& s = slots_[current_];
    complete(s);
    VK_CHECK(vkResetCommandPool(ctx_.device(), s.pool, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(s.cmd, &bi));
    recording_ = true;
    return CommandRecorder(s.cmd, current_);
}

void FrameRing::submit() {
    Slot& s = slots_[current_];
    VK_CHECK(vkEndCommandBuffer(s.cmd));
    recording_ = false;
    s.serial = ctx_.submit(s.cmd);
    ++submitted_;
}

void FrameRing::abandon() noexcept {
    if (!recording_) return;
    // Its result does not matter: begin() resets the pool, which any state the buffer is in allows.
    (void)vkEndCommandBuffer(slots_[current_].cmd);
    recording_ = false;
}

void FrameRing::waitIdle() {
    // Oldest first, so completed_ stays in frame order.
    for (uint64_t i = 0; i < kFramesInFlight; ++i) complete(slots_[(submitted_ + i) % kFramesInFlight]);
}

std::vector<FrameRing::PassTimings> FrameRing::takeCompletedTimings() { return std::exchange(completed_, {}); }

}  // namespace voltex
