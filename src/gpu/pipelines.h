// Descriptor and pipeline helpers: thin, explicit wrappers over the C API so that each pass
// reads as "these bindings, this shader, these attachments".
#pragma once

#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "gpu/gpu_context.h"
#include "gpu/resources.h"

namespace voltex {

struct DescriptorBinding {
    uint32_t binding;
    VkDescriptorType type;
    VkShaderStageFlags stages;
    // > 1: an array. With `variableCount` the binding must be the set's last: its size is then
    // chosen per set at allocation (up to `count`) and it may be partially bound (bindless).
    uint32_t count = 1;
    bool variableCount = false;
};

UniqueDescriptorSetLayout createSetLayout(const GpuContext& ctx,
                                          std::span<const DescriptorBinding> bindings,
                                          const char* name);
inline UniqueDescriptorSetLayout createSetLayout(const GpuContext& ctx,
                                                 std::initializer_list<DescriptorBinding> bindings,
                                                 const char* name) {
    return createSetLayout(ctx, std::span(bindings.begin(), bindings.size()), name);
}

// A pool for one pass's sets; sized for its few sets, never freed individually.
class DescriptorPool {
public:
    DescriptorPool() = default;
    // `textureArray`: room for that many more combined image samplers (a bindless array).
    DescriptorPool(const GpuContext& ctx, uint32_t maxSets, uint32_t textureArray = 0);
    // `variableCount`: the size of the layout's variable-count binding in this set.
    VkDescriptorSet allocate(VkDescriptorSetLayout layout, uint32_t variableCount = 0) const;

private:
    VkDevice device_ = VK_NULL_HANDLE;
    UniqueDescriptorPool pool_;
};

// Collects writes for one set and applies them in one vkUpdateDescriptorSets call.
class DescriptorWriter {
public:
    DescriptorWriter& image(uint32_t binding, VkImageView view, VkImageLayout layout,
                            VkDescriptorType type = VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE,
                            VkSampler sampler = VK_NULL_HANDLE);
    DescriptorWriter& sampler(uint32_t binding, VkSampler sampler);
    // Elements [0, n) of an array of combined image samplers, all in `layout`.
    DescriptorWriter& imageArray(uint32_t binding, std::span<const VkImageView> views,
                                 std::span<const VkSampler> samplers, VkImageLayout layout);
    DescriptorWriter& buffer(uint32_t binding, VkBuffer buffer, VkDescriptorType type,
                             VkDeviceSize size = VK_WHOLE_SIZE);
    DescriptorWriter& accelerationStructure(uint32_t binding, VkAccelerationStructureKHR as);
    // A per-frame uniform, as UNIFORM_BUFFER_DYNAMIC over one slice (bound with its offset).
    DescriptorWriter& perFrame(uint32_t binding, const PerFrameUniform& uniform) {
        return buffer(binding, uniform.buffer(), VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, uniform.range());
    }
    // A per-frame readback, as STORAGE_BUFFER_DYNAMIC over one slice (bound with its offset).
    DescriptorWriter& perFrame(uint32_t binding, const PerFrameReadback& readback) {
        return buffer(binding, readback.buffer(), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, readback.range());
    }
    void update(VkDevice device, VkDescriptorSet set);

private:
    struct Pending {
        uint32_t binding;
        VkDescriptorType type;
        size_t info;  // index into the matching info vector
        uint32_t count = 1;
    };
    std::vector<Pending> pending_;
    std::vector<VkDescriptorImageInfo> images_;
    std::vector<VkDescriptorBufferInfo> buffers_;
    std::vector<VkAccelerationStructureKHR> accels_;
};

UniqueShaderModule createShaderModule(const GpuContext& ctx, std::string_view shaderName);

UniquePipelineLayout createPipelineLayout(const GpuContext& ctx,
                                          std::initializer_list<VkDescriptorSetLayout> sets,
                                          uint32_t pushConstantBytes = 0,
                                          VkShaderStageFlags pushStages = VK_SHADER_STAGE_ALL);

// `constants`: specialization constants 0, 1, ... (32-bit each; a bool is 0 or 1).
UniquePipeline createComputePipeline(const GpuContext& ctx, VkPipelineLayout layout,
                                     std::string_view shaderName, std::span<const uint32_t> constants = {});

struct GraphicsPipelineDesc {
    std::string vertexShader;
    std::string fragmentShader;  // empty: depth-only
    std::vector<VkFormat> colorFormats;
    VkFormat depthFormat = VK_FORMAT_UNDEFINED;
    // Interleaved vertex buffers, binding i of stride vertexStrides[i] (the renderer's
    // setSceneVertexInput()); none = no vertex input. Only attributes the vertex shader reads
    // (the validation layer warns).
    std::vector<uint32_t> vertexStrides;
    std::vector<VkVertexInputAttributeDescription> vertexAttributes;
    VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
    // Cull mode and front face set per draw (vkCmdSetCullMode / vkCmdSetFrontFace): one
    // pipeline draws single- and double-sided materials, mirrored instances included.
    bool dynamicCulling = false;
    // Fragment-shader specialization constants, constant_id = index.
    std::vector<uint32_t> fragmentConstants;
    bool depthTest = false;
    bool depthWrite = false;
    bool depthBias = false;  // dynamic depth bias (shadow map)
};

UniquePipeline createGraphicsPipeline(const GpuContext& ctx, VkPipelineLayout layout,
                                      const GraphicsPipelineDesc& desc);

// Full-target viewport (depth 0..1) and scissor: the dynamic state every raster pass sets.
void setViewportAndScissor(VkCommandBuffer cmd, uint32_t width, uint32_t height);

// Samplers used across passes.
UniqueSampler createSampler(const GpuContext& ctx, VkFilter filter, VkSamplerAddressMode address,
                            bool compare = false, float maxLod = 0.0f);

}  // namespace voltex
