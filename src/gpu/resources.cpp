#include "gpu/resources.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "common/errors.h"
#include "gpu/vk_check.h"

namespace voltex {

namespace {
// Allocation failures are the one Vulkan error a user causes (a huge --width, a huge scene):
// say what did not fit, in one sentence, instead of naming the call.
void checkAllocation(VkResult r, const char* what, VkDeviceSize bytes, const char* call,
                     const char* file, int line) {
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY)
        throw UserError("not enough GPU memory for " + std::string(what) + " (" +
                        std::to_string(bytes >> 20) + " MiB, " + vkResultName(r) + ")");
    if (r != VK_SUCCESS) throwVulkanError(r, call, file, line);
}
#define VOLTEX_CHECK_ALLOC(call, what, bytes) checkAllocation((call), what, bytes, #call, __FILE__, __LINE__)
}  // namespace

Buffer::Buffer(const GpuContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
               VkMemoryPropertyFlags memory, const char* name)
    : size_(size) {
    VkDevice dev = ctx.device();
    if (!ctx.features().bufferDeviceAddress) usage &= ~VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bi.size = size > 0 ? size : 4;
    bi.usage = usage;
    VkBuffer raw;
    VOLTEX_CHECK_ALLOC(vkCreateBuffer(dev, &bi, nullptr, &raw), name, bi.size);
    buffer_ = UniqueBuffer(dev, raw);
    ctx.setName(raw, VK_OBJECT_TYPE_BUFFER, name);

    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(dev, raw, &req);
    VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
    flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    if (usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT) ai.pNext = &flags;
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = ctx.findMemoryType(req.memoryTypeBits, memory);
    VkDeviceMemory mem;
    VOLTEX_CHECK_ALLOC(vkAllocateMemory(dev, &ai, nullptr, &mem), name, req.size);
    memory_ = UniqueMemory(dev, mem);
    VOLTEX_CHECK_ALLOC(vkBindBufferMemory(dev, raw, mem, 0), name, req.size);
    if (memory & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
        VK_CHECK(vkMapMemory(dev, mem, 0, VK_WHOLE_SIZE, 0, &mapped_));
    if (usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT) {
        VkBufferDeviceAddressInfo info{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
        info.buffer = raw;
        address_ = vkGetBufferDeviceAddress(dev, &info);
    }
}

PerFrameSlices::PerFrameSlices(const GpuContext& ctx, VkDeviceSize size, uint32_t frames, VkDeviceSize alignment,
                               VkBufferUsageFlags usage, const char* name)
    : size_(size), stride_(alignUp(size, alignment)) {
    buffer_ = Buffer(ctx, stride_ * frames, usage,
                     VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, name);
    memset(buffer_.data(), 0, size_t(stride_ * frames));
}

char* PerFrameSlices::slice(uint32_t frame, size_t bytes, const char* what) {
    if (bytes > size_) throw std::logic_error(std::string(what) + ": value larger than its slice");
    return static_cast<char*>(buffer_.data()) + stride_ * frame;
}

PerFrameUniform::PerFrameUniform(const GpuContext& ctx, VkDeviceSize size, uint32_t frames, const char* name)
    : PerFrameSlices(ctx, size, frames, ctx.properties().limits.minUniformBufferOffsetAlignment,
                     VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, name) {}

PerFrameReadback::PerFrameReadback(const GpuContext& ctx, VkDeviceSize size, uint32_t frames, const char* name)
    : PerFrameSlices(ctx, size, frames, ctx.properties().limits.minStorageBufferOffsetAlignment,
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, name) {}

Buffer createDeviceBuffer(const GpuContext& ctx, const void* data, VkDeviceSize size,
                          VkBufferUsageFlags usage, const char* name) {
    Buffer buffer(ctx, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                  VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, name);
    if (size == 0) return buffer;
    Buffer staging(ctx, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                   VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                   "staging");
    memcpy(staging.data(), data, size);
    ctx.submitAndWait([&](CommandRecorder& rec) {
        rec.require({write(buffer, {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT})});
        VkBufferCopy region{0, 0, size};
        vkCmdCopyBuffer(rec, staging, buffer, 1, &region);
    });
    return buffer;
}

bool isDepthFormat(VkFormat format) {
    return format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM ||
           format == VK_FORMAT_D24_UNORM_S8_UINT || format == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

uint32_t formatBytesPerPixel(VkFormat format) {
    switch (format) {
        case VK_FORMAT_R8_UNORM: return 1;
        case VK_FORMAT_R8G8_UNORM: return 2;
        case VK_FORMAT_R16_SFLOAT: return 2;
        case VK_FORMAT_R8G8B8A8_UNORM:
        case VK_FORMAT_R8G8B8A8_SRGB:
        case VK_FORMAT_B8G8R8A8_UNORM:
        case VK_FORMAT_B8G8R8A8_SRGB:
        case VK_FORMAT_R32_SFLOAT:
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_R16G16_SFLOAT:
        case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
            return 4;
        case VK_FORMAT_R16G16B16A16_SFLOAT:
        case VK_FORMAT_R32G32_SFLOAT:
            return 8;
        case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
        default: throw std::logic_error("formatBytesPerPixel: unhandled format");
    }
}

VkImageAspectFlags Image::aspect() const {
    return isDepthFormat(desc_.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

Image::Image(const GpuContext& ctx, const ImageDesc& desc) : desc_(desc) {
    VkDevice dev = ctx.device();
    VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ii.flags = desc.cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
    ii.imageType = VK_IMAGE_TYPE_2D;
    ii.format = desc.format;
    ii.extent = {desc.width, desc.height, 1};
    ii.mipLevels = desc.mipLevels;
    ii.arrayLayers = desc.layers;
    ii.samples = VK_SAMPLE_COUNT_1_BIT;
    ii.tiling = VK_IMAGE_TILING_OPTIMAL;
    ii.usage = desc.usage;
    ii.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImage raw;
    VOLTEX_CHECK_ALLOC(vkCreateImage(dev, &ii, nullptr, &raw), desc.name,
                       VkDeviceSize(desc.width) * desc.height * 16);
    image_ = UniqueImage(dev, raw);
    ctx.setName(raw, VK_OBJECT_TYPE_IMAGE, desc.name);

    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(dev, raw, &req);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    ai.allocationSize = req.size;
    ai.memoryTypeIndex = ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VkDeviceMemory mem;
    VOLTEX_CHECK_ALLOC(vkAllocateMemory(dev, &ai, nullptr, &mem), desc.name, req.size);
    memory_ = UniqueMemory(dev, mem);
    VOLTEX_CHECK_ALLOC(vkBindImageMemory(dev, raw, mem, 0), desc.name, req.size);

    auto makeView = [&](uint32_t baseMip, uint32_t mipCount) {
        VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        vi.image = raw;
        vi.viewType = desc.cube ? VK_IMAGE_VIEW_TYPE_CUBE
                                : (desc.layers > 1 || desc.array ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D);
        vi.format = desc.format;
        vi.subresourceRange = {aspect(), baseMip, mipCount, 0, desc.layers};
        VkImageView view;
        VK_CHECK(vkCreateImageView(dev, &vi, nullptr, &view));
        return UniqueImageView(dev, view);
    };
    view_ = makeView(0, desc.mipLevels);
    if (desc.mipLevels > 1)
        for (uint32_t m = 0; m < desc.mipLevels; ++m) mipViews_.push_back(makeView(m, 1));
}

void uploadImage(const GpuContext& ctx, const Image& image, const void* pixels, size_t bytes) {
    Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                   VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                   "image staging");
    memcpy(staging.data(), pixels, bytes);
    ctx.submitAndWait([&](CommandRecorder& rec) {
        rec.require({write(image, access::kTransferWrite, true)});
        VkBufferImageCopy region{};
        region.imageSubresource = {image.aspect(), 0, 0, 1};
        region.imageExtent = {image.width(), image.height(), 1};
        vkCmdCopyBufferToImage(rec, staging, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        // Its consumers are not known here: leave it readable by any shader.
        rec.require({read(image, access::kAnyShaderSampledRead)});
    });
}

uint32_t fullMipCount(uint32_t width, uint32_t height) {
    uint32_t levels = 1;
    for (uint32_t side = std::max(width, height); side > 1; side /= 2) ++levels;
    return levels;
}

void uploadImageWithMips(const GpuContext& ctx, const Image& image, const void* pixels, size_t bytes) {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), image.format(), &fp);
    constexpr VkFormatFeatureFlags kNeed = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                           VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    if (image.mipLevels() > 1 && (fp.optimalTilingFeatures & kNeed) != kNeed)
        throw UserError(ctx.deviceName() + " cannot generate mipmaps for texture format " +
                        std::to_string(int(image.format())) + " (no linear blit)");
    Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                   VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                   "texture staging");
    memcpy(staging.data(), pixels, bytes);
    // Each level is reduced into a scratch image of its own, then all are copied into the
    // texture's mips. State is tracked per image (resource_state.h), so a blit from mip m-1 to
    // mip m of ONE image would need two layouts at once; separate images keep every blit and
    // copy in its optimal layout and every barrier derived. The scratch lives for the upload.
    constexpr VkImageUsageFlags kScratch =
        VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;  // (every Image has a view)
    std::vector<Image> levels;
    uint32_t w = image.width(), h = image.height();
    for (uint32_t m = 0; m < image.mipLevels(); ++m) {
        levels.emplace_back(ctx, ImageDesc{image.format(), w, h, 1, 1, false, kScratch, "mip scratch"});
        w = std::max(w / 2, 1u);
        h = std::max(h / 2, 1u);
    }
    ctx.submitAndWait([&](CommandRecorder& rec) {
        rec.require({write(levels[0], access::kTransferWrite, true)});
        VkBufferImageCopy region{};
        region.imageSubresource = {image.aspect(), 0, 0, 1};
        region.imageExtent = {image.width(), image.height(), 1};
        vkCmdCopyBufferToImage(rec, staging, levels[0], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        constexpr Access kBlitRead{VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                                   VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
        constexpr Access kBlitWrite{VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
        for (size_t m = 1; m < levels.size(); ++m) {
            const Image& src = levels[m - 1];
            const Image& dst = levels[m];
            rec.require({read(src, kBlitRead), write(dst, kBlitWrite, true)});
            VkImageBlit b{};
            b.srcSubresource = {image.aspect(), 0, 0, 1};
            b.srcOffsets[1] = {int32_t(src.width()), int32_t(src.height()), 1};
            b.dstSubresource = {image.aspect(), 0, 0, 1};
            b.dstOffsets[1] = {int32_t(dst.width()), int32_t(dst.height()), 1};
            vkCmdBlitImage(rec, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           1, &b, VK_FILTER_LINEAR);
        }
        std::vector<ResourceUse> uses{write(image, access::kTransferWrite, true)};
        for (const Image& level : levels) uses.push_back(read(level, access::kTransferRead));
        rec.require(uses);
        for (uint32_t m = 0; m < levels.size(); ++m) {
            VkImageCopy copy{};
            copy.srcSubresource = {image.aspect(), 0, 0, 1};
            copy.dstSubresource = {image.aspect(), m, 0, 1};
            copy.extent = {levels[m].width(), levels[m].height(), 1};
            vkCmdCopyImage(rec, levels[m], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, image,
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
        }
        rec.require({read(image, access::kAnyShaderSampledRead)});
    });
}

std::vector<uint8_t> readbackImage(const GpuContext& ctx, const Image& image, uint32_t layer) {
    if (layer >= image.layers())
        throw std::out_of_range("readbackImage: layer " + std::to_string(layer) + " of an image of " +
                                std::to_string(image.layers()));
    size_t bytes = size_t(image.width()) * image.height() * formatBytesPerPixel(image.format());
    Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                   VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                   "readback");
    ctx.submitAndWait([&](CommandRecorder& rec) {
        rec.require({read(image, access::kTransferRead),
                     write(staging, {VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT})});
        VkBufferImageCopy region{};
        region.imageSubresource = {image.aspect(), 0, layer, 1};
        region.imageExtent = {image.width(), image.height(), 1};
        vkCmdCopyImageToBuffer(rec, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging, 1, &region);
        rec.require({read(staging, access::kHostRead)});
    });
    std::vector<uint8_t> out(bytes);
    memcpy(out.data(), staging.data(), bytes);
    return out;
}

}  // namespace voltex
