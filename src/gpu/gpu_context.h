// GpuContext: instance, physical device choice, device with OPTIONAL ray-tracing features,
// one graphics+compute queue, and the debug messenger that counts validation messages.
//
// Ray tracing is requested only where the device has it (the spec's "optional features
// parameter"); what was obtained is reported in `features`. Features can be masked off
// (options.maskedFeatures, or VOLTEX_MASK_FEATURES=rayquery,pipeline,accel) to simulate a
// pipeline-only or non-RT device on a driver that has everything, such as lavapipe.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "gpu/handles.h"

namespace voltex {

enum FeatureBits : uint32_t {
    kFeatureAccelerationStructure = 1u << 0,
    kFeatureRayQuery = 1u << 1,
    kFeatureRayTracingPipeline = 1u << 2,
};

// Parses "rayquery,pipeline,accel" (any order, "none" or empty = 0). Throws UserError (exit 2).
uint32_t parseFeatureMask(const std::string& list);

struct GpuContextOptions {
    bool validation = false;     // enable VK_LAYER_KHRONOS_validation (always on in tests)
    std::string gpuFilter;       // case-insensitive substring of the device name; empty = best
    uint32_t maskedFeatures = 0; // FeatureBits to pretend the device lacks
};

struct GpuFeatures {
    bool accelerationStructure = false;
    bool rayQuery = false;
    bool rayTracingPipeline = false;
    bool bufferDeviceAddress = false;
};

struct ValidationCounters {
    uint32_t errors = 0;
    uint32_t warnings = 0;
    uint32_t total() const { return errors + warnings; }
};

// Extension entry points, loaded once the device exists (the loader does not export them).
struct RtDispatch {
    PFN_vkCreateAccelerationStructureKHR createAccelerationStructure = nullptr;
    PFN_vkDestroyAccelerationStructureKHR destroyAccelerationStructure = nullptr;
    PFN_vkGetAccelerationStructureBuildSizesKHR getAccelerationStructureBuildSizes = nullptr;
    PFN_vkCmdBuildAccelerationStructuresKHR cmdBuildAccelerationStructures = nullptr;
    PFN_vkGetAccelerationStructureDeviceAddressKHR getAccelerationStructureDeviceAddress = nullptr;
    PFN_vkCmdWriteAccelerationStructuresPropertiesKHR cmdWriteAccelerationStructuresProperties =
        nullptr;
    PFN_vkCmdCopyAccelerationStructureKHR cmdCopyAccelerationStructure = nullptr;
    PFN_vkCreateRayTracingPipelinesKHR createRayTracingPipelines = nullptr;
    PFN_vkGetRayTracingShaderGroupHandlesKHR getRayTracingShaderGroupHandles = nullptr;
    PFN_vkCmdTraceRaysKHR cmdTraceRays = nullptr;
    PFN_vkCmdBeginDebugUtilsLabelEXT cmdBeginDebugLabel = nullptr;
    PFN_vkCmdEndDebugUtilsLabelEXT cmdEndDebugLabel = nullptr;
    PFN_vkSetDebugUtilsObjectNameEXT setObjectName = nullptr;
};
extern RtDispatch vkx;  // one device per process; see GpuContext

class GpuContext {
public:
    explicit GpuContext(const GpuContextOptions& options = {});
    ~GpuContext();
    GpuContext(const GpuContext&) = delete;
    GpuContext& operator=(const GpuContext&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physicalDevice() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    uint32_t queueFamily() const { return queueFamily_; }

    const GpuFeatures& features() const { return features_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const VkPhysicalDeviceRayTracingPipelinePropertiesKHR& rtPipelineProperties() const {
        return rtPipelineProps_;
    }
    const VkPhysicalDeviceAccelerationStructurePropertiesKHR& accelProperties() const {
        return accelProps_;
    }
    std::string deviceName() const { return properties_.deviceName; }
    std::string driverInfo() const { return driverInfo_; }  // e.g. "NVIDIA 580.95.05"
    bool validationEnabled() const { return validation_; }
    // Why a feature is absent: "not supported by the device" or "masked off".
    std::string featureReport() const;

    const ValidationCounters& validationCounters() const { return counters_; }

    uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const;

    // Records with `record`, submits to the queue and waits. For loads, builds and readback.
    void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;

    template <typename T>
    void setName(T handle, VkObjectType type, const char* name) const {
        setObjectName(reinterpret_cast<uint64_t>(handle), type, name);
    }
    void beginLabel(VkCommandBuffer cmd, const char* name) const;
    void endLabel(VkCommandBuffer cmd) const;

private:
    void setObjectName(uint64_t handle, VkObjectType type, const char* name) const;
    static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(
        VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
        const VkDebugUtilsMessengerCallbackDataEXT*, void*);

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queueFamily_ = 0;
    VkCommandPool commandPool_ = VK_NULL_HANDLE;
    bool validation_ = false;
    bool debugUtils_ = false;
    uint32_t masked_ = 0;
    GpuFeatures features_;
    GpuFeatures supported_;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceRayTracingPipelinePropertiesKHR rtPipelineProps_{};
    VkPhysicalDeviceAccelerationStructurePropertiesKHR accelProps_{};
    std::string driverInfo_;
    ValidationCounters counters_;
};

}  // namespace voltex
