#include "gpu/pipelines.h"

#include "gpu/shaders.h"
#include "gpu/vk_check.h"

namespace voltex {

UniqueDescriptorSetLayout createSetLayout(const GpuContext& ctx,
                                          std::span<const DescriptorBinding> bindings,
                                          const char* name) {
    std::vector<VkDescriptorSetLayoutBinding> list;
    std::vector<VkDescriptorBindingFlags> flags;
    bool anyFlags = false;
    for (const DescriptorBinding& b : bindings) {
        list.push_back({b.binding, b.type, b.count, b.stages, nullptr});
        flags.push_back(b.variableCount ? VK_DESCRIPTOR_BINDING_PARTIALLY_BOUND_BIT |
                                              VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT
                                        : 0);
        anyFlags |= b.variableCount;
    }
    VkDescriptorSetLayoutBindingFlagsCreateInfo flagInfo{
        VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO};
    flagInfo.bindingCount = uint32_t(flags.size());
    flagInfo.pBindingFlags = flags.data();
    VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    if (anyFlags) ci.pNext = &flagInfo;
    ci.bindingCount = uint32_t(list.size());
    ci.pBindings = list.data();
    VkDescriptorSetLayout raw;
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &ci, nullptr, &raw));
    ctx.setName(raw, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, name);
    return {ctx.device(), raw};
}

DescriptorPool::DescriptorPool(const GpuContext& ctx, uint32_t maxSets, uint32_t textureArray)
    : device_(ctx.device()) {
    // Generous per-type counts: a pass has at most a dozen bindings per set.
    std::vector<VkDescriptorPoolSize> sizes = {
        {VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 16 * maxSets},
        {VK_DESCRIPTOR_TYPE_SAMPLER, 8 * maxSets},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16 * maxSets + textureArray},
        {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 8 * maxSets},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 8 * maxSets},
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC, 4 * maxSets},
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 8 * maxSets},
        {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, 2 * maxSets},
    };
    if (ctx.features().accelerationStructure)
        sizes.push_back({VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 2 * maxSets});
    VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    ci.maxSets = maxSets;
    ci.poolSizeCount = uint32_t(sizes.size());
    ci.pPoolSizes = sizes.data();
    VkDescriptorPool raw;
    VK_CHECK(vkCreateDescriptorPool(device_, &ci, nullptr, &raw));
    pool_ = UniqueDescriptorPool(device_, raw);
}

VkDescriptorSet DescriptorPool::allocate(VkDescriptorSetLayout layout, uint32_t variableCount) const {
    VkDescriptorSetVariableDescriptorCountAllocateInfo vc{
        VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_ALLOCATE_INFO};
    vc.descriptorSetCount = 1;
    vc.pDescriptorCounts = &variableCount;
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    if (variableCount) ai.pNext = &vc;
    ai.descriptorPool = pool_;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout;
    VkDescriptorSet set;
    VK_CHECK(vkAllocateDescriptorSets(device_, &ai, &set));
    return set;
}

DescriptorWriter& DescriptorWriter::image(uint32_t binding, VkImageView view, VkImageLayout layout,
                                          VkDescriptorType type, VkSampler sampler) {
    pending_.push_back({binding, type, images_.size()});
    images_.push_back({sampler, view, layout});
    return *this;
}

DescriptorWriter& DescriptorWriter::sampler(uint32_t binding, VkSampler sampler) {
    pending_.push_back({binding, VK_DESCRIPTOR_TYPE_SAMPLER, images_.size()});
    images_.push_back({sampler, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_UNDEFINED});
    return *this;
}

DescriptorWriter& DescriptorWriter::imageArray(uint32_t binding, std::span<const VkImageView> views,
                                               std::span<const VkSampler> samplers, VkImageLayout layout) {
    if (views.empty()) return *this;
    pending_.push_back({binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, images_.size(), uint32_t(views.size())});
    for (size_t i = 0; i < views.size(); ++i) images_.push_back({samplers[i], views[i], layout});
    return *this;
}

DescriptorWriter& DescriptorWriter::buffer(uint32_t binding, VkBuffer buffer, VkDescriptorType type,
                                           VkDeviceSize size) {
    pending_.push_back({binding, type, buffers_.size()});
    buffers_.push_back({buffer, 0, size});
    return *this;
}

DescriptorWriter& DescriptorWriter::accelerationStructure(uint32_t binding,
                                                          VkAccelerationStructureKHR as) {
    pending_.push_back({binding, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, accels_.size()});
    accels_.push_back(as);
    return *this;
}

void DescriptorWriter::update(VkDevice device, VkDescriptorSet set) {
    // Info structs are referenced by pointer, so build them only once all vectors are final.
    std::vector<VkWriteDescriptorSetAccelerationStructureKHR> asInfos(accels_.size());
    std::vector<VkWriteDescriptorSet> writes;
    for (const Pending& p : pending_) {
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = p.binding;
        w.descriptorCount = p.count;
        w.descriptorType = p.type;
        switch (p.type) {
            case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
            case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER:
            case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC:
            case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC:
                w.pBufferInfo = &buffers_[p.info];
                break;
            case VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR: {
                auto& info = asInfos[p.info];
                info = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
                info.accelerationStructureCount = 1;
                info.pAccelerationStructures = &accels_[p.info];
                w.pNext = &info;
                break;
            }
            default:
                w.pImageInfo = &images_[p.info];
        }
        writes.push_back(w);
    }
    vkUpdateDescriptorSets(device, uint32_t(writes.size()), writes.data(), 0, nullptr);
    pending_.clear();
    images_.clear();
    buffers_.clear();
    accels_.clear();
}

UniqueShaderModule createShaderModule(const GpuContext& ctx, std::string_view shaderName) {
    std::span<const uint32_t> code = shaderCode(shaderName);
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = code.size_bytes();
    ci.pCode = code.data();
    VkShaderModule raw;
    VK_CHECK(vkCreateShaderModule(ctx.device(), &ci, nullptr, &raw));
    return {ctx.device(), raw};
}

UniquePipelineLayout createPipelineLayout(const GpuContext& ctx,
                                          std::initializer_list<VkDescriptorSetLayout> sets,
                                          uint32_t pushConstantBytes, VkShaderStageFlags pushStages) {
    std::vector<VkDescriptorSetLayout> list(sets);
    VkPushConstantRange range{pushStages, 0, pushConstantBytes};
    VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    ci.setLayoutCount = uint32_t(list.size());
    ci.pSetLayouts = list.data();
    ci.pushConstantRangeCount = pushConstantBytes ? 1 : 0;
    ci.pPushConstantRanges = &range;
    VkPipelineLayout raw;
    VK_CHECK(vkCreatePipelineLayout(ctx.device(), &ci, nullptr, &raw));
    return {ctx.device(), raw};
}

namespace {
// Entries for specialization constants 0, 1, ... of 32 bits each, in order.
std::vector<VkSpecializationMapEntry> constantEntries(size_t count) {
    std::vector<VkSpecializationMapEntry> entries;
    for (uint32_t i = 0; i < count; ++i) entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
    return entries;
}
}  // namespace

UniquePipeline createComputePipeline(const GpuContext& ctx, VkPipelineLayout layout,
                                     std::string_view shaderName, std::span<const uint32_t> constants) {
    UniqueShaderModule module = createShaderModule(ctx, shaderName);
    const std::vector<VkSpecializationMapEntry> entries = constantEntries(constants.size());
    const VkSpecializationInfo specialization{uint32_t(entries.size()), entries.data(), constants.size_bytes(),
                                              constants.data()};
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module;
    ci.stage.pName = "main";
    if (!constants.empty()) ci.stage.pSpecializationInfo = &specialization;
    ci.layout = layout;
    VkPipeline raw;
    VK_CHECK(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &raw));
    ctx.setName(raw, VK_OBJECT_TYPE_PIPELINE, std::string(shaderName).c_str());
    return {ctx.device(), raw};
}

UniquePipeline createGraphicsPipeline(const GpuContext& ctx, VkPipelineLayout layout,
                                      const GraphicsPipelineDesc& desc) {
    UniqueShaderModule vs = createShaderModule(ctx, desc.vertexShader);
    UniqueShaderModule fs;
    std::vector<VkPipelineShaderStageCreateInfo> stages;
    VkPipelineShaderStageCreateInfo stage{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    stage.stage = VK_SHADER_STAGE_VERTEX_BIT;
    stage.module = vs;
    stage.pName = "main";
    stages.push_back(stage);
    const std::vector<VkSpecializationMapEntry> constants = constantEntries(desc.fragmentConstants.size());
    VkSpecializationInfo specialization{uint32_t(constants.size()), constants.data(),
                                        desc.fragmentConstants.size() * sizeof(uint32_t),
                                        desc.fragmentConstants.data()};
    if (!desc.fragmentShader.empty()) {
        fs = createShaderModule(ctx, desc.fragmentShader);
        stage.stage = VK_SHADER_STAGE_FRAGMENT_BIT;
        stage.module = fs;
        if (!constants.empty()) stage.pSpecializationInfo = &specialization;
        stages.push_back(stage);
    }

    std::vector<VkVertexInputBindingDescription> vbindings;
    for (uint32_t i = 0; i < desc.vertexStrides.size(); ++i)
        vbindings.push_back({i, desc.vertexStrides[i], VK_VERTEX_INPUT_RATE_VERTEX});
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    if (!desc.vertexAttributes.empty()) {
        vi.vertexBindingDescriptionCount = uint32_t(vbindings.size());
        vi.pVertexBindingDescriptions = vbindings.data();
        vi.vertexAttributeDescriptionCount = uint32_t(desc.vertexAttributes.size());
        vi.pVertexAttributeDescriptions = desc.vertexAttributes.data();
    }
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = desc.cullMode;
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.depthBiasEnable = desc.depthBias;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = desc.depthTest;
    ds.depthWriteEnable = desc.depthWrite;
    ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    std::vector<VkPipelineColorBlendAttachmentState> blends(desc.colorFormats.size());
    for (auto& b : blends) b.colorWriteMask = 0xF;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = uint32_t(blends.size());
    cb.pAttachments = blends.data();
    std::vector<VkDynamicState> dynamic = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    if (desc.depthBias) dynamic.push_back(VK_DYNAMIC_STATE_DEPTH_BIAS);
    if (desc.dynamicCulling) {
        dynamic.push_back(VK_DYNAMIC_STATE_CULL_MODE);
        dynamic.push_back(VK_DYNAMIC_STATE_FRONT_FACE);
    }
    VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dyn.dynamicStateCount = uint32_t(dynamic.size());
    dyn.pDynamicStates = dynamic.data();
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = uint32_t(desc.colorFormats.size());
    rendering.pColorAttachmentFormats = desc.colorFormats.data();
    rendering.depthAttachmentFormat = desc.depthFormat;

    VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    ci.pNext = &rendering;
    ci.stageCount = uint32_t(stages.size());
    ci.pStages = stages.data();
    ci.pVertexInputState = &vi;
    ci.pInputAssemblyState = &ia;
    ci.pViewportState = &vp;
    ci.pRasterizationState = &rs;
    ci.pMultisampleState = &ms;
    ci.pDepthStencilState = &ds;
    ci.pColorBlendState = &cb;
    ci.pDynamicState = &dyn;
    ci.layout = layout;
    VkPipeline raw;
    VK_CHECK(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &raw));
    ctx.setName(raw, VK_OBJECT_TYPE_PIPELINE, desc.vertexShader.c_str());
    return {ctx.device(), raw};
}

void setViewportAndScissor(VkCommandBuffer cmd, uint32_t width, uint32_t height) {
    VkViewport vp{0, 0, float(width), float(height), 0, 1};
    VkRect2D sc{{0, 0}, {width, height}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
}

UniqueSampler createSampler(const GpuContext& ctx, VkFilter filter, VkSamplerAddressMode address,
                            bool compare, float maxLod) {
    VkSamplerCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    ci.magFilter = filter;
    ci.minFilter = filter;
    ci.mipmapMode = filter == VK_FILTER_LINEAR ? VK_SAMPLER_MIPMAP_MODE_LINEAR
                                               : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    ci.addressModeU = ci.addressModeV = ci.addressModeW = address;
    ci.compareEnable = compare;
    ci.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    ci.maxLod = maxLod;
    ci.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
    VkSampler raw;
    VK_CHECK(vkCreateSampler(ctx.device(), &ci, nullptr, &raw));
    return {ctx.device(), raw};
}

}  // namespace voltex
