#include "gpu/gpu_timer.h"

#include "gpu/vk_check.h"

namespace voltex {

GpuTimer::GpuTimer(const GpuContext& ctx, uint32_t maxScopes) : ctx_(ctx), maxScopes_(maxScopes) {
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice(), &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice(), &count, families.data());
    available_ = families[ctx.queueFamily()].timestampValidBits > 0 &&
                 ctx.properties().limits.timestampPeriod > 0;
    periodNs_ = ctx.properties().limits.timestampPeriod;
    VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    ci.queryCount = maxScopes * 2;
    VkQueryPool raw;
    VK_CHECK(vkCreateQueryPool(ctx.device(), &ci, nullptr, &raw));
    pool_ = UniqueQueryPool(ctx.device(), raw);
}

void GpuTimer::begin(VkCommandBuffer cmd) {
    vkCmdResetQueryPool(cmd, pool_, 0, maxScopes_ * 2);
    names_.clear();
    next_ = 0;
}

void GpuTimer::scope(VkCommandBuffer cmd, const char* name) {
    if (names_.size() >= maxScopes_) throw std::logic_error("GpuTimer: too many scopes");
    names_.emplace_back(name);
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, next_++);
    ctx_.beginLabel(cmd, name);
}

void GpuTimer::end(VkCommandBuffer cmd) {
    ctx_.endLabel(cmd);
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, next_++);
}

std::vector<std::pair<std::string, double>> GpuTimer::results() const {
    std::vector<std::pair<std::string, double>> out;
    if (next_ == 0) return out;
    std::vector<uint64_t> ticks(next_);
    VK_CHECK(vkGetQueryPoolResults(ctx_.device(), pool_, 0, next_, ticks.size() * 8, ticks.data(),
                                   8, VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (size_t i = 0; i < names_.size(); ++i) {
        double ms = available_ ? double(ticks[2 * i + 1] - ticks[2 * i]) * periodNs_ * 1e-6 : 0.0;
        out.emplace_back(names_[i], ms);
    }
    return out;
}

}  // namespace voltex
