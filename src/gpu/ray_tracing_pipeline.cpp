#include "gpu/ray_tracing_pipeline.h"

#include <cstring>
#include <string>

#include "gpu/pipelines.h"
#include "gpu/vk_check.h"

namespace voltex {

VisibilityRayPipeline::VisibilityRayPipeline(const GpuContext& ctx, VkPipelineLayout layout,
                                             std::string_view raygen, std::string_view miss,
                                             const char* name, std::string_view closestHit,
                                             std::string_view anyHit) {
    UniqueShaderModule rgen = createShaderModule(ctx, raygen);
    UniqueShaderModule rmiss = createShaderModule(ctx, miss);
    UniqueShaderModule rchit = closestHit.empty() ? UniqueShaderModule() : createShaderModule(ctx, closestHit);
    UniqueShaderModule rahit = anyHit.empty() ? UniqueShaderModule() : createShaderModule(ctx, anyHit);
    VkPipelineShaderStageCreateInfo stages[4];
    uint32_t stageCount = 0;
    auto addStage = [&](VkShaderStageFlagBits stage, VkShaderModule module) {
        stages[stageCount] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, stage, module, "main",
                              nullptr};
        return stageCount++;
    };
    addStage(VK_SHADER_STAGE_RAYGEN_BIT_KHR, rgen);
    addStage(VK_SHADER_STAGE_MISS_BIT_KHR, rmiss);
    VkRayTracingShaderGroupCreateInfoKHR groups[3];
    for (auto& g : groups) {
        g = {VK_STRUCTURE_TYPE_RAY_TRACING_SHADER_GROUP_CREATE_INFO_KHR};
        g.generalShader = g.closestHitShader = g.anyHitShader = g.intersectionShader =
            VK_SHADER_UNUSED_KHR;
    }
    groups[0].type = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
    groups[0].generalShader = 0;
    groups[1].type = VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR;
    groups[1].generalShader = 1;
    groups[2].type = VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR;
    if (rchit) groups[2].closestHitShader = addStage(VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, rchit);
    if (rahit) groups[2].anyHitShader = addStage(VK_SHADER_STAGE_ANY_HIT_BIT_KHR, rahit);

    VkRayTracingPipelineCreateInfoKHR ci{VK_STRUCTURE_TYPE_RAY_TRACING_PIPELINE_CREATE_INFO_KHR};
    ci.stageCount = stageCount;
    ci.pStages = stages;
    ci.groupCount = 3;
    ci.pGroups = groups;
    ci.maxPipelineRayRecursionDepth = 1;
    ci.layout = layout;
    VkPipeline raw;
    VK_CHECK(ctx.rt().createRayTracingPipelines(ctx.device(), VK_NULL_HANDLE, VK_NULL_HANDLE, 1, &ci,
                                           nullptr, &raw));
    pipeline_ = UniquePipeline(ctx.device(), raw);
    ctx.setName(raw, VK_OBJECT_TYPE_PIPELINE, name);
    traceRays_ = ctx.rt().cmdTraceRays;

    const auto& p = ctx.rtPipelineProperties();
    const VkDeviceSize handleSize = p.shaderGroupHandleSize;
    const VkDeviceSize stride = alignUp(handleSize, p.shaderGroupHandleAlignment);
    const VkDeviceSize region = alignUp(stride, p.shaderGroupBaseAlignment);
    std::vector<uint8_t> handles(handleSize * 3);
    VK_CHECK(ctx.rt().getRayTracingShaderGroupHandles(ctx.device(), pipeline_, 0, 3, handles.size(),
                                                 handles.data()));
    sbt_ = Buffer(ctx, region * 3 + p.shaderGroupBaseAlignment,
                  VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT,
                  VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                  (std::string(name) + " sbt").c_str());
    // Buffer addresses need not meet the base alignment: place the table inside the buffer.
    VkDeviceAddress base = alignUp(sbt_.address(), p.shaderGroupBaseAlignment);
    auto* bytes = static_cast<uint8_t*>(sbt_.data()) + (base - sbt_.address());
    for (int g = 0; g < 3; ++g) memcpy(bytes + g * region, handles.data() + g * handleSize, handleSize);
    raygen_ = {base, region, region};  // the raygen region's size must equal its stride
    miss_ = {base + region, stride, stride};
    hit_ = {base + 2 * region, stride, stride};
}

void VisibilityRayPipeline::traceRays(VkCommandBuffer cmd, uint32_t width, uint32_t height) const {
    traceRays_(cmd, &raygen_, &miss_, &hit_, &callable_, width, height, 1);
}

}  // namespace voltex
