#include "gpu/resource_state.h"

#include "gpu/resources.h"

namespace voltex {

namespace {

constexpr VkAccessFlags2 kWriteAccess =
    VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT |
    VK_ACCESS_2_ACCELERATION_STRUCTURE_WRITE_BIT_KHR;

// Meta stage/access bits stand for sets of others; expand them so that "already visible to
// ALL_COMMANDS" covers a later COMPUTE_SHADER read.
VkPipelineStageFlags2 expandStages(VkPipelineStageFlags2 s) {
    if (s & VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT) return ~VkPipelineStageFlags2(0);
    return s;
}

VkAccessFlags2 expandAccess(VkAccessFlags2 a) {
    if (a & VK_ACCESS_2_MEMORY_READ_BIT) a |= ~kWriteAccess;
    if (a & VK_ACCESS_2_SHADER_READ_BIT)
        a |= VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
    return a;
}

}  // namespace

bool writesMemory(VkAccessFlags2 access) { return (access & kWriteAccess) != 0; }

BarrierPlan planBarrier(const ResourceState& state, const Access& use, bool isImage, bool discard) {
    BarrierPlan p;
    p.dstStages = use.stages;
    p.dstAccess = use.access;
    p.after = state;
    const bool transition = isImage && (discard || use.layout != state.layout);
    if (isImage) {
        p.oldLayout = discard ? VK_IMAGE_LAYOUT_UNDEFINED : state.layout;
        p.newLayout = use.layout;
    }

    if (transition || writesMemory(use.access)) {
        // A write (a layout transition is one) waits for every earlier access: the last write
        // (write-after-write, its memory made available) and the reads since (write-after-read,
        // an execution dependency is enough).
        p.srcStages = state.writeStages | state.readStages;
        p.srcAccess = state.writeAccess;
        p.needed = transition || p.srcStages != VK_PIPELINE_STAGE_2_NONE;
        p.after.layout = isImage ? use.layout : state.layout;
        p.after.writeStages = use.stages;
        p.after.writeAccess = use.access & kWriteAccess;
        // A pure transition to a read layout leaves the use itself visible.
        const bool readOnly = !writesMemory(use.access);
        p.after.readStages = readOnly ? use.stages : VK_PIPELINE_STAGE_2_NONE;
        p.after.readAccess = readOnly ? use.access : VK_ACCESS_2_NONE;
        return p;
    }

    // A read in the current layout: needs the last write made visible to it, unless nothing
    // wrote since the host did (host writes before a submission are visible to it) or an
    // earlier barrier already covered these stages and accesses.
    const bool covered = (expandStages(use.stages) & ~expandStages(state.readStages)) == 0 &&
                         (expandAccess(use.access) & ~expandAccess(state.readAccess)) == 0;
    if (state.writeStages != VK_PIPELINE_STAGE_2_NONE && !covered) {
        p.needed = true;
        p.srcStages = state.writeStages;
        p.srcAccess = state.writeAccess;
    }
    p.after.readStages |= use.stages;
    p.after.readAccess |= use.access;
    return p;
}

void CommandRecorder::require(std::span<const ResourceUse> uses) {
    images_.clear();
    buffers_.clear();
    for (const ResourceUse& u : uses) {
        const bool isImage = u.image || u.external;
        ResourceState& state = u.image ? u.image->state() : u.external ? u.external->state : u.buffer->state();
        const BarrierPlan p = planBarrier(state, u.access, isImage, u.discard);
        state = p.after;
        if (!p.needed) continue;
        // The fields image and buffer barriers share.
        auto scopes = [&](auto& b) {
            b.srcStageMask = p.srcStages;
            b.srcAccessMask = p.srcAccess;
            b.dstStageMask = p.dstStages;
            b.dstAccessMask = p.dstAccess;
            b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
            b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        };
        if (isImage) {
            VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
            scopes(b);
            b.oldLayout = p.oldLayout;
            b.newLayout = p.newLayout;
            b.image = u.image ? u.image->get() : u.external->image;
            b.subresourceRange = {u.image ? u.image->aspect() : u.external->aspect, 0, VK_REMAINING_MIP_LEVELS,
                                  0, VK_REMAINING_ARRAY_LAYERS};
            images_.push_back(b);
        } else {
            VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
            scopes(b);
            b.buffer = u.buffer->get();
            b.offset = 0;
            b.size = VK_WHOLE_SIZE;
            buffers_.push_back(b);
        }
    }
    if (images_.empty() && buffers_.empty()) return;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = uint32_t(images_.size());
    dep.pImageMemoryBarriers = images_.data();
    dep.bufferMemoryBarrierCount = uint32_t(buffers_.size());
    dep.pBufferMemoryBarriers = buffers_.data();
    vkCmdPipelineBarrier2(cmd_, &dep);
}

}  // namespace voltex
