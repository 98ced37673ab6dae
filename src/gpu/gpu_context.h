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
#include <memory>
#include <string>
#include <vector>

#include "gpu/handles.h"
#include "gpu/resource_state.h"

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
    // Limits to pretend are lower than the device's (0 = the device's own), as maskedFeatures
    // pretends features away: tests reach a limit's check, or a path only a huge scene takes
    // (a 2D skinning grid), with a small scene. Staying within a lower limit is always valid.
    struct LimitCaps {
        uint32_t maxStorageBufferRange = 0;
        uint32_t maxComputeWorkGroupCountX = 0;  // maxComputeWorkGroupCount[0]
        uint64_t maxPrimitiveCount = 0;          // acceleration structures
        uint64_t maxInstanceCount = 0;
        uint32_t maxComputeSharedMemorySize = 0;
        // Not a limit but a set: when non-zero, compute shaders have only these of the device's
        // subgroup operations (VkSubgroupFeatureFlagBits).
        uint32_t computeSubgroupOperations = 0;
    } limitCaps;
    // Presentation (the viewer): extra instance extensions (VK_KHR_surface and the window
    // system's, as glfwGetRequiredInstanceExtensions names them) and, with `presentation`,
    // the device extension VK_KHR_swapchain. Nothing is requested unless asked for.
    std::vector<std::string> instanceExtensions;
    bool presentation = false;
};

// Binary semaphores one submission waits for and signals (swapchain acquire and present);
// every submission signals the timeline as well.
struct SubmitSemaphores {
    VkSemaphore wait = VK_NULL_HANDLE;
    VkPipelineStageFlags2 waitStages = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;  // what waits for it
    VkSemaphore signal = VK_NULL_HANDLE;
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

// Extension entry points of one device, loaded once it exists (the loader does not export
// them). Each GpuContext has its own: pointers from vkGetDeviceProcAddr belong to that device.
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

// Owns a VkInstance / VkDevice / debug messenger so that a constructor that throws half-way
// still destroys what it made.
struct InstanceOwner {
    VkInstance handle = VK_NULL_HANDLE;
    InstanceOwner() = default;
    InstanceOwner(const InstanceOwner&) = delete;
    InstanceOwner& operator=(const InstanceOwner&) = delete;
    ~InstanceOwner();
};
struct MessengerOwner {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT handle = VK_NULL_HANDLE;
    MessengerOwner() = default;
    MessengerOwner(const MessengerOwner&) = delete;
    MessengerOwner& operator=(const MessengerOwner&) = delete;
    ~MessengerOwner();
};
struct DeviceOwner {
    VkDevice handle = VK_NULL_HANDLE;
    DeviceOwner() = default;
    DeviceOwner(const DeviceOwner&) = delete;
    DeviceOwner& operator=(const DeviceOwner&) = delete;
    ~DeviceOwner();
};

class GpuContext {
public:
    explicit GpuContext(const GpuContextOptions& options = {});
    ~GpuContext();
    GpuContext(const GpuContext&) = delete;
    GpuContext& operator=(const GpuContext&) = delete;

    VkInstance instance() const { return instance_.handle; }
    VkPhysicalDevice physicalDevice() const { return physical_; }
    VkDevice device() const { return device_.handle; }
    uint32_t queueFamily() const { return queueFamily_; }
    // The one queue, for what must name it (ImGui's Vulkan backend); submit through submit().
    VkQueue queue() const { return queue_; }

    const GpuFeatures& features() const { return features_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const VkPhysicalDeviceRayTracingPipelinePropertiesKHR& rtPipelineProperties() const {
        return rtPipelineProps_;
    }
    const VkPhysicalDeviceAccelerationStructurePropertiesKHR& accelProperties() const {
        return accelProps_;
    }
    // Subgroups in compute shaders: the smallest and largest size a pipeline may get, and the
    // operations (VkSubgroupFeatureFlagBits) compute shaders have.
    struct Subgroups {
        uint32_t minSize = 0, maxSize = 0;
        VkSubgroupFeatureFlags computeOperations = 0;
    };
    const Subgroups& subgroups() const { return subgroups_; }
    std::string deviceName() const { return properties_.deviceName; }
    std::string driverInfo() const { return driverInfo_; }  // e.g. "NVIDIA 580.95.05"
    VkDriverId driverId() const { return driverId_; }
    bool validationEnabled() const { return validation_; }
    // Why a feature is absent: "not supported by the device" or "masked off".
    std::string featureReport() const;

    const ValidationCounters& validationCounters() const { return counters_; }
    const RtDispatch& rt() const { return rt_; }

    // A memory type with all of `flags` among `typeBits`. Throws UserError naming the
    // properties when the device has none (a capability gap, not an out-of-memory).
    uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const;

    // ---- submissions. Everything goes to one queue in recording order (the barrier model of
    // resource_state.h relies on it). Each submission signals the next value of one timeline
    // semaphore, its serial; waiting for a serial is the fence of that submission.
    uint64_t submit(VkCommandBuffer cmd, const SubmitSemaphores& binary = {}) const;
    // vkQueuePresentKHR on the same queue (needs options.presentation); returns its result.
    VkResult present(const VkPresentInfoKHR& info) const;
    void wait(uint64_t serial) const;
    void waitIdle() const { wait(lastSubmitted_); }
    // Records with `record`, submits and waits. For loads, builds and readbacks.
    void submitAndWait(const std::function<void(CommandRecorder&)>& record) const;

    // Deferred destruction: `object` (a Buffer, an Image, a descriptor pool...) may still be
    // used by submitted work, so it is destroyed once every submission made so far has
    // completed, not now.
    template <typename T>
    void retire(T&& object) const {
        if (completed_ >= lastSubmitted_) {  // nothing in flight: destroyed right here
            [[maybe_unused]] std::decay_t<T> destroyed(std::move(object));
            return;
        }
        garbage_.push_back({lastSubmitted_, std::make_unique<Retired<std::decay_t<T>>>(std::move(object))});
    }
    size_t retiredCount() const { return garbage_.size(); }  // for tests

    template <typename T>
    void setName(T handle, VkObjectType type, const char* name) const {
        setObjectName(reinterpret_cast<uint64_t>(handle), type, name);
    }
    void beginLabel(VkCommandBuffer cmd, const char* name) const;
    void endLabel(VkCommandBuffer cmd) const;

private:
    struct RetiredBase {
        virtual ~RetiredBase() = default;
    };
    template <typename T>
    struct Retired : RetiredBase {
        explicit Retired(T&& o) : object(std::move(o)) {}
        T object;
    };
    struct Garbage {
        uint64_t serial;
        std::unique_ptr<RetiredBase> object;
    };
    void collectGarbage() const;
    void setObjectName(uint64_t handle, VkObjectType type, const char* name) const;
    static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(
        VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
        const VkDebugUtilsMessengerCallbackDataEXT*, void*);

    // Declaration order is destruction order reversed: the device's children go first.
    InstanceOwner instance_;
    MessengerOwner messenger_;
    DeviceOwner device_;
    UniqueCommandPool commandPool_;
    UniqueSemaphore timeline_;
    mutable uint64_t lastSubmitted_ = 0;
    mutable uint64_t completed_ = 0;
    mutable std::vector<Garbage> garbage_;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queueFamily_ = 0;
    RtDispatch rt_;
    bool validation_ = false;
    bool debugUtils_ = false;
    uint32_t masked_ = 0;
    GpuFeatures features_;
    GpuFeatures supported_;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceRayTracingPipelinePropertiesKHR rtPipelineProps_{};
    VkPhysicalDeviceAccelerationStructurePropertiesKHR accelProps_{};
    Subgroups subgroups_;
    std::string driverInfo_;
    VkDriverId driverId_{};
    ValidationCounters counters_;
};

}  // namespace voltex
