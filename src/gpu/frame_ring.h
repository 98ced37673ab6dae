// FrameRing: the frames in flight of continuous rendering.
//
// kFramesInFlight command buffers (each with its own pool and timestamp queries) are used in
// turn. begin() waits only for the frame that last used the slot -- the timeline serial of
// its submission -- not for the one just submitted, so the CPU records frame N+1 while the
// GPU runs frame N. Everything host-written per frame (uniform slices, TLAS instances) is
// indexed by CommandRecorder::frame(), and objects a frame in flight may still use are handed
// to GpuContext::retire() instead of being destroyed.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gpu/gpu_timer.h"
#include "gpu/resources.h"

namespace voltex {

class FrameRing {
public:
    using PassTimings = std::vector<std::pair<std::string, double>>;

    FrameRing(const GpuContext& ctx, uint32_t timerScopes);
    ~FrameRing();
    FrameRing(const FrameRing&) = delete;
    FrameRing& operator=(const FrameRing&) = delete;

    // Waits for the slot's previous frame, collects its timings, begins its command buffer.
    CommandRecorder begin();
    GpuTimer& timer() { return slots_[current_].timer; }
    // Ends and submits the frame begun last.
    void submit();
    // Ends the frame begun last without submitting it, if it is still open (its recording
    // threw): the next begin() reuses the slot. Does nothing after submit().
    void abandon() noexcept;
    // Waits for every frame in flight (their timings become available).
    void waitIdle();

    uint64_t framesSubmitted() const { return submitted_; }
    // Per-pass GPU times of the frames that completed since the last call, oldest first.
    std::vector<PassTimings> takeCompletedTimings();

private:
    struct Slot {
        explicit Slot(const GpuContext& ctx, uint32_t scopes) : timer(ctx, scopes) {}
        UniqueCommandPool pool;
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        GpuTimer timer;
        uint64_t serial = 0;  // timeline value of its last submission; 0 = none pending
    };
    void complete(Slot& slot);

    const GpuContext& ctx_;
    std::vector<Slot> slots_;
    uint32_t current_ = 0;
    uint64_t submitted_ = 0;
    bool recording_ = false;
    std::vector<PassTimings> completed_;
};

}  // namespace voltex
