// GPU memory objects: Buffer and Image with their memory, move-only.
//
// One VkDeviceMemory per resource keeps this simple and is fine at our object counts: a scene
// is packed into a handful of big buffers (all meshes share one vertex and one index buffer).
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "gpu/gpu_context.h"

namespace voltex {

class Buffer {
public:
    Buffer() = default;
    // Host-visible buffers are persistently mapped (data()).
    Buffer(const GpuContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
           VkMemoryPropertyFlags memory, const char* name);

    VkBuffer get() const { return buffer_; }
    operator VkBuffer() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    VkDeviceAddress address() const { return address_; }  // 0 without SHADER_DEVICE_ADDRESS usage
    void* data() const { return mapped_; }
    explicit operator bool() const { return bool(buffer_); }

    template <typename T>
    void write(const T& value, VkDeviceSize offset = 0) {
        memcpy(static_cast<char*>(mapped_) + offset, &value, sizeof(T));
    }

private:
    UniqueBuffer buffer_;
    UniqueMemory memory_;
    VkDeviceSize size_ = 0;
    VkDeviceAddress address_ = 0;
    void* mapped_ = nullptr;
};

// Device-local buffer filled through a staging copy.
Buffer createDeviceBuffer(const GpuContext& ctx, const void* data, VkDeviceSize size,
                          VkBufferUsageFlags usage, const char* name);

template <typename T>
Buffer createDeviceBuffer(const GpuContext& ctx, std::span<const T> data, VkBufferUsageFlags usage,
                          const char* name) {
    return createDeviceBuffer(ctx, data.data(), data.size_bytes(), usage, name);
}

struct ImageDesc {
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    uint32_t width = 1, height = 1;
    uint32_t mipLevels = 1;
    uint32_t layers = 1;  // 6 for cubemaps
    bool cube = false;
    VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT;
    const char* name = "image";
};

class Image {
public:
    Image() = default;
    Image(const GpuContext& ctx, const ImageDesc& desc);

    VkImage get() const { return image_; }
    operator VkImage() const { return image_; }
    VkImageView view() const { return view_; }
    // A view of one mip (all layers), for writing prefiltered mips as storage images.
    VkImageView mipView(uint32_t mip) const { return mipViews_.empty() ? view_.get() : mipViews_[mip].get(); }
    VkFormat format() const { return desc_.format; }
    uint32_t width() const { return desc_.width; }
    uint32_t height() const { return desc_.height; }
    VkExtent2D extent() const { return {desc_.width, desc_.height}; }
    const ImageDesc& desc() const { return desc_; }
    VkImageAspectFlags aspect() const;
    explicit operator bool() const { return bool(image_); }

private:
    ImageDesc desc_;
    UniqueImage image_;
    UniqueMemory memory_;
    UniqueImageView view_;
    std::vector<UniqueImageView> mipViews_;
};

// Rounds v up to a multiple of a (alignments of scratch buffers and binding tables).
constexpr VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

bool isDepthFormat(VkFormat format);
uint32_t formatBytesPerPixel(VkFormat format);

// Layout transition for every mip and layer, with synchronization2 stage/access masks.
void transitionImage(VkCommandBuffer cmd, const Image& image, VkImageLayout from, VkImageLayout to,
                     VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                     VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

// A global memory barrier (buffers, acceleration structures).
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);

// Uploads tightly packed pixels into mip 0 / layer 0 and leaves the image in
// SHADER_READ_ONLY_OPTIMAL.
void uploadImage(const GpuContext& ctx, const Image& image, const void* pixels, size_t bytes);

// Copies mip 0 / layer 0 (colour or depth aspect) back to the host, tightly packed. The image
// must be in `layout`; it is returned to that layout.
std::vector<uint8_t> readbackImage(const GpuContext& ctx, const Image& image, VkImageLayout layout);

}  // namespace voltex
