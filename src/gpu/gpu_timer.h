// GpuTimer: GPU timestamps around named scopes within one command buffer.
//
// scope(cmd, "rt_shadow") ... end(cmd) pairs; after the submission completed, results()
// gives milliseconds per scope in recording order. Reset is recorded at the start of each
// frame (begin()), so one timer serves every frame of a benchmark.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gpu/gpu_context.h"

namespace voltex {

class GpuTimer {
public:
    GpuTimer(const GpuContext& ctx, uint32_t maxScopes = 32);

    bool available() const { return available_; }
    void begin(VkCommandBuffer cmd);  // resets the pool
    void scope(VkCommandBuffer cmd, const char* name);
    void end(VkCommandBuffer cmd);
    // Waits for the queries; pairs of (scope name, milliseconds).
    std::vector<std::pair<std::string, double>> results() const;

private:
    const GpuContext& ctx_;
    UniqueQueryPool pool_;
    uint32_t maxScopes_;
    bool available_ = false;
    double periodNs_ = 1.0;
    std::vector<std::string> names_;
    uint32_t next_ = 0;
};

}  // namespace voltex
