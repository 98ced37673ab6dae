// Declared resource use and the barriers derived from it.
//
// A pass never writes a barrier. Before its commands it states what it is about to do to
// each resource -- `rec.require({write(hdr, access::storageWrite(kCompute)), read(gbuffer.albedo,
// access::sampledRead(kCompute))})` -- and CommandRecorder::require turns that into the
// smallest set of image and buffer barriers, from the state each resource carries:
// its layout, its last write (stages and accesses), and the reads since then.
//
// State lives in the resource (Image::state(), Buffer::state()), as NVRHI's "permanent"
// resource states do: it moves with the object, needs no lookup table that could outlive
// the handle, and is shared by every command buffer. That is valid because Voltex records
// and submits on ONE queue in submission order (GpuContext::submit), so the state after
// one command buffer is the state before the next; frames in flight, uploads, readbacks,
// acceleration-structure builds and the IBL precompute all go through here.
//
// Granularity is the whole resource (all mips and layers): the IBL writes mip by mip with a
// barrier between dispatches, which is what it needs anyway.
#pragma once

#include <initializer_list>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

namespace voltex {

class Image;
class Buffer;

// One kind of use: in which pipeline stages, with which accesses, in which image layout.
struct Access {
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 access = VK_ACCESS_2_NONE;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;  // images only
};

// What a resource went through last. Default: never used (contents undefined).
struct ResourceState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    // The last write (a layout transition counts as one) ...
    VkPipelineStageFlags2 writeStages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 writeAccess = VK_ACCESS_2_NONE;
    // ... and the reads since it: later writes must wait for them (write-after-read), and
    // reads already made visible to these stages/accesses need no further barrier.
    VkPipelineStageFlags2 readStages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 readAccess = VK_ACCESS_2_NONE;
};

bool writesMemory(VkAccessFlags2 access);

// The synchronisation one use needs on top of `state`, and the state after it. Pure, so the
// rules are unit-tested without a GPU. `discard`: the use overwrites every texel and the old
// contents do not matter (the image may go UNDEFINED -> layout).
struct BarrierPlan {
    bool needed = false;
    VkPipelineStageFlags2 srcStages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 srcAccess = VK_ACCESS_2_NONE;
    VkPipelineStageFlags2 dstStages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 dstAccess = VK_ACCESS_2_NONE;
    VkImageLayout oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImageLayout newLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    ResourceState after;
};
BarrierPlan planBarrier(const ResourceState& state, const Access& use, bool isImage, bool discard);

// An image Voltex does not own -- a swapchain image -- tracked like an Image, so that its
// uses are declared and its barriers derived like any other's. Its owner sets `state` when
// the presentation engine hands the image back (viewer/swapchain.h says how).
struct ExternalImage {
    VkImage image = VK_NULL_HANDLE;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
    mutable ResourceState state;
};

// One declared use of an image or a buffer.
struct ResourceUse {
    const Image* image = nullptr;
    const Buffer* buffer = nullptr;
    Access access;
    bool discard = false;
    const ExternalImage* external = nullptr;
};

inline ResourceUse read(const Image& image, const Access& a) { return {&image, nullptr, a, false}; }
inline ResourceUse read(const Buffer& buffer, const Access& a) { return {nullptr, &buffer, a, false}; }
// `discard` = the pass overwrites the whole image and does not need what was there.
inline ResourceUse write(const Image& image, const Access& a, bool discard = false) {
    return {&image, nullptr, a, discard};
}
inline ResourceUse write(const Buffer& buffer, const Access& a) { return {nullptr, &buffer, a, false}; }
inline ResourceUse read(const ExternalImage& image, const Access& a) { return {nullptr, nullptr, a, false, &image}; }
inline ResourceUse write(const ExternalImage& image, const Access& a, bool discard = false) {
    return {nullptr, nullptr, a, discard, &image};
}

// The common uses. Stages are parameters where a use can happen in several (a ray-query
// compute shader and a raygen shader read the G-buffer alike).
namespace access {
constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkPipelineStageFlags2 kRayTracing = VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR;
constexpr VkPipelineStageFlags2 kFragment = VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
constexpr VkPipelineStageFlags2 kVertex = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT;
constexpr VkPipelineStageFlags2 kAccelBuild = VK_PIPELINE_STAGE_2_ACCELERATION_STRUCTURE_BUILD_BIT_KHR;

constexpr Access sampledRead(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
}
constexpr Access storageRead(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_GENERAL};
}
constexpr Access storageWrite(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL};
}
constexpr Access storageReadWrite(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
            VK_IMAGE_LAYOUT_GENERAL};
}
// A texture whose consumers are not known when it is made (uploads, IBL results): sampled
// from any stage, so each later sampledRead() is already covered and costs nothing.
// (ALL_COMMANDS, because the shader stages a device has depend on its features.)
constexpr Access kAnyShaderSampledRead = sampledRead(VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
constexpr Access kColorAttachmentWrite{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                       VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                       VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
constexpr Access kDepthAttachmentWrite{
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
    VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL};
constexpr Access kTransferRead{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                               VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
constexpr Access kTransferWrite{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
constexpr Access kHostRead{VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT};
// vkCmdUpdateBuffer / vkCmdFillBuffer (clear commands; ALL_TRANSFER covers the stage either way).
constexpr Access kBufferUpdate{VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT};
// Storage buffers read by shaders (the G-buffer's triangle fetch).
constexpr Access bufferRead(VkPipelineStageFlags2 stages) { return {stages, VK_ACCESS_2_SHADER_STORAGE_READ_BIT}; }
constexpr Access bufferWrite(VkPipelineStageFlags2 stages) { return {stages, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT}; }
// A buffer that is both an indirect dispatch's arguments and read by the shader it launches.
constexpr Access indirectAndBufferRead(VkPipelineStageFlags2 stages) {
    return {VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | stages,
            VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT};
}
// Atomics on a storage buffer (counters).
constexpr Access bufferReadWrite(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
}
// Acceleration structures are tracked through their storage buffers.
constexpr Access kAccelBuildWrite{kAccelBuild, VK_ACCESS_2_ACCELERATION_STRUCTURE_WRITE_BIT_KHR};
constexpr Access kAccelBuildRead{kAccelBuild, VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR};
constexpr Access kAccelBuildScratch{kAccelBuild, VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR |
                                                     VK_ACCESS_2_ACCELERATION_STRUCTURE_WRITE_BIT_KHR};
// Vertex, index and instance buffers that a build reads.
constexpr Access kAccelBuildInput{kAccelBuild, VK_ACCESS_2_SHADER_READ_BIT};
constexpr Access accelRead(VkPipelineStageFlags2 stages) {
    return {stages, VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR};
}
}  // namespace access

// A command buffer being recorded, with the one place where declared uses become barriers.
class CommandRecorder {
public:
    // `frame` = the frame-in-flight slot this command buffer belongs to (per-frame uniform
    // slices are bound by it); 0 outside the frame loop.
    explicit CommandRecorder(VkCommandBuffer cmd, uint32_t frame = 0) : cmd_(cmd), frame_(frame) {}

    VkCommandBuffer cmd() const { return cmd_; }
    operator VkCommandBuffer() const { return cmd_; }
    uint32_t frame() const { return frame_; }

    // Emits (at most one vkCmdPipelineBarrier2 with) the barriers these uses need and
    // records them as the resources' new states.
    void require(std::span<const ResourceUse> uses);
    void require(std::initializer_list<ResourceUse> uses) { require(std::span(uses.begin(), uses.size())); }


private:
    VkCommandBuffer cmd_;
    uint32_t frame_;
    std::vector<VkImageMemoryBarrier2> images_;
    std::vector<VkBufferMemoryBarrier2> buffers_;
};

}  // namespace voltex
