// GPU memory objects: Buffer and Image with their memory, move-only.
//
// One VkDeviceMemory per resource keeps this simple and is fine at our object counts: a scene
// is packed into a handful of big buffers (all meshes share one vertex and one index buffer).
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "gpu/gpu_context.h"

namespace voltex {

class Buffer {
public:
    Buffer() = default;
    Buffer(Buffer&&) noexcept = default;
    // Replacing a live buffer destroys the old one in member order (object, then memory).
    Buffer& operator=(Buffer&& other) noexcept {
        if (this != &other) {
            std::destroy_at(this);
            std::construct_at(this, std::move(other));
        }
        return *this;
    }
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

    // What the GPU last did with it (resource_state.h); mutable: tracking, not contents.
    ResourceState& state() const { return state_; }

private:
    mutable ResourceState state_;
    // Memory first: members are destroyed in reverse, so the buffer goes before the memory
    // bound to it (freeing bound memory first is what the best-practices layer reports).
    UniqueMemory memory_;
    UniqueBuffer buffer_;
    VkDeviceSize size_ = 0;
    VkDeviceAddress address_ = 0;
    void* mapped_ = nullptr;
};

// Frames the CPU may record ahead of the GPU (FrameRing): frame N+1 is recorded while frame
// N runs. Two is the usual latency/throughput balance.
inline constexpr uint32_t kFramesInFlight = 2;

// A host-visible, host-coherent buffer with one slice per frame in flight, bound as a
// dynamic descriptor over one slice and offset per frame (DescriptorWriter::perFrame). Slices
// are `alignment` apart (the device's minimum dynamic offset alignment for the usage).
class PerFrameSlices {
public:
    uint32_t offset(uint32_t frame) const { return uint32_t(stride_ * frame); }
    VkDeviceSize range() const { return size_; }
    const Buffer& buffer() const { return buffer_; }
    explicit operator bool() const { return bool(buffer_); }

protected:
    PerFrameSlices() = default;
    PerFrameSlices(const GpuContext& ctx, VkDeviceSize size, uint32_t frames, VkDeviceSize alignment,
                   VkBufferUsageFlags usage, const char* name);
    // Frame f's slice, for a value of `bytes` bytes (which must fit: a logic error otherwise).
    char* slice(uint32_t frame, size_t bytes, const char* what);

private:
    Buffer buffer_;
    VkDeviceSize size_ = 0, stride_ = 0;
};

// Bound as UNIFORM_BUFFER_DYNAMIC: the host writes frame f's slice while the GPU may still
// be reading the other frame's.
class PerFrameUniform : public PerFrameSlices {
public:
    PerFrameUniform() = default;
    PerFrameUniform(const GpuContext& ctx, VkDeviceSize size, uint32_t frames, const char* name);

    template <typename T>
    void write(uint32_t frame, const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        memcpy(slice(frame, sizeof(T), "PerFrameUniform"), &value, sizeof(T));
    }
};

// Bound as STORAGE_BUFFER_DYNAMIC: frame f's shaders write (count into) slice f, and the host
// reads it back once that frame has completed -- FrameRing::begin() of the slot's next frame,
// or after waitIdle() -- then zeroes it for the next. The frame must end with a barrier to the
// host (access::kHostRead): a fence wait alone does not make the device's writes visible to it.
class PerFrameReadback : public PerFrameSlices {
public:
    PerFrameReadback() = default;
    PerFrameReadback(const GpuContext& ctx, VkDeviceSize size, uint32_t frames, const char* name);

    // The slice's contents, then zeroed. Only for a frame that is not in flight.
    template <typename T>
    T take(uint32_t frame) {
        static_assert(std::is_trivially_copyable_v<T>);
        char* data = slice(frame, sizeof(T), "PerFrameReadback");
        T value;
        memcpy(&value, data, sizeof(T));
        memset(data, 0, size_t(range()));
        return value;
    }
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
    bool array = false;  // a 2D_ARRAY view even with one layer (shaders that index layers)
};

class Image {
public:
    Image() = default;
    Image(Image&&) noexcept = default;
    // Replacing a live image destroys the old one in member order (object, then memory).
    Image& operator=(Image&& other) noexcept {
        if (this != &other) {
            std::destroy_at(this);
            std::construct_at(this, std::move(other));
        }
        return *this;
    }
    Image(const GpuContext& ctx, const ImageDesc& desc);

    VkImage get() const { return image_; }
    operator VkImage() const { return image_; }
    VkImageView view() const { return view_; }
    // A view of one mip (all layers), for writing prefiltered mips as storage images.
    VkImageView mipView(uint32_t mip) const { return mipViews_.empty() ? view_.get() : mipViews_[mip].get(); }
    VkFormat format() const { return desc_.format; }
    uint32_t width() const { return desc_.width; }
    uint32_t height() const { return desc_.height; }
    uint32_t mipLevels() const { return desc_.mipLevels; }
    uint32_t layers() const { return desc_.layers; }
    VkExtent2D extent() const { return {desc_.width, desc_.height}; }
    VkImageAspectFlags aspect() const;
    explicit operator bool() const { return bool(image_); }
    ResourceState& state() const { return state_; }  // layout and last use (resource_state.h)

private:
    mutable ResourceState state_;
    ImageDesc desc_;
    UniqueMemory memory_;  // destroyed last: views, then the image, then its memory
    UniqueImage image_;
    UniqueImageView view_;
    std::vector<UniqueImageView> mipViews_;
};

// Rounds v up to a multiple of a (alignments of scratch buffers and binding tables).
constexpr VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

bool isDepthFormat(VkFormat format);
uint32_t formatBytesPerPixel(VkFormat format);

// Uploads tightly packed pixels into mip 0 / layer 0, ready to be sampled from any shader.
void uploadImage(const GpuContext& ctx, const Image& image, const void* pixels, size_t bytes);

// The number of mips down to 1x1 for an image of this size.
uint32_t fullMipCount(uint32_t width, uint32_t height);

// Uploads mip 0 like uploadImage, then fills every further mip on the GPU, each a linear
// (box) 2x2 reduction of the one above (vkCmdBlitImage; sRGB formats filter in linear space).
// The image needs TRANSFER_DST usage and a format that blits with linear
// filtering (every RGBA8 format on every desktop driver); a format that cannot is a UserError.
void uploadImageWithMips(const GpuContext& ctx, const Image& image, const void* pixels, size_t bytes);

// Copies mip 0 of one layer (colour or depth aspect) back to the host, tightly packed, after
// whatever was submitted before (the image's tracked state says what to wait for).
std::vector<uint8_t> readbackImage(const GpuContext& ctx, const Image& image, uint32_t layer = 0);

}  // namespace voltex
