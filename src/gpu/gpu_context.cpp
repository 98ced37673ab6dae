#include "gpu/gpu_context.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "gpu/vk_check.h"

namespace voltex {

RtDispatch vkx;

void destroyAccelerationStructure(VkDevice device, VkAccelerationStructureKHR as,
                                  const VkAllocationCallbacks* allocator) {
    vkx.destroyAccelerationStructure(device, as, allocator);
}

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

bool hasExtension(const std::vector<VkExtensionProperties>& list, const char* name) {
    return std::any_of(list.begin(), list.end(),
                       [&](const VkExtensionProperties& e) { return !strcmp(e.extensionName, name); });
}

// discrete > integrated > virtual > CPU, as a newcomer with a laptop expects.
int deviceTypeRank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
        default: return 0;
    }
}

std::string formatDriver(const VkPhysicalDeviceDriverProperties& d,
                         const VkPhysicalDeviceProperties& p) {
    std::string s = d.driverName;
    if (d.driverInfo[0]) s += std::string(" ") + d.driverInfo;
    if (p.vendorID == 0x10DE) {  // NVIDIA packs the version as 10.8.8.6 bits
        uint32_t v = p.driverVersion;
        char buf[64];
        snprintf(buf, sizeof buf, " (%u.%u.%u)", v >> 22, (v >> 14) & 0xff, (v >> 6) & 0xff);
        s += buf;
    }
    return s;
}

}  // namespace

uint32_t parseFeatureMask(const std::string& list) {
    uint32_t mask = 0;
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
        item = lower(item);
        if (item.empty() || item == "none") continue;
        if (item == "rayquery") mask |= kFeatureRayQuery;
        else if (item == "pipeline") mask |= kFeatureRayTracingPipeline;
        else if (item == "accel" || item == "rt")
            mask |= kFeatureAccelerationStructure | kFeatureRayQuery | kFeatureRayTracingPipeline;
        else
            throw UserError("unknown feature '" + item +
                                "' in feature mask (expected rayquery, pipeline, accel or none)",
                            2);
    }
    return mask;
}

VKAPI_ATTR VkBool32 VKAPI_CALL GpuContext::debugCallback(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<GpuContext*>(user);
    // Count what the validation layer says about our API use; loader chatter is not ours.
    if (!(type & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT)) return VK_FALSE;
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        self->counters_.errors++;
        fprintf(stderr, "[validation error] %s\n", data->pMessage);
    } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        self->counters_.warnings++;
        fprintf(stderr, "[validation warning] %s\n", data->pMessage);
    }
    return VK_FALSE;
}

GpuContext::GpuContext(const GpuContextOptions& options) : validation_(options.validation) {
    masked_ = options.maskedFeatures;
    if (const char* env = std::getenv("VOLTEX_MASK_FEATURES")) masked_ |= parseFeatureMask(env);
    // Without acceleration structures neither RT path can work.
    if (masked_ & kFeatureAccelerationStructure)
        masked_ |= kFeatureRayQuery | kFeatureRayTracingPipeline;

    // ---- instance
    uint32_t count = 0;
    vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> instanceExts(count);
    vkEnumerateInstanceExtensionProperties(nullptr, &count, instanceExts.data());
    debugUtils_ = hasExtension(instanceExts, VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

    std::vector<const char*> layers;
    if (validation_) {
        vkEnumerateInstanceLayerProperties(&count, nullptr);
        std::vector<VkLayerProperties> available(count);
        vkEnumerateInstanceLayerProperties(&count, available.data());
        bool found = std::any_of(available.begin(), available.end(), [](auto& l) {
            return !strcmp(l.layerName, "VK_LAYER_KHRONOS_validation");
        });
        if (!found)
            throw UserError(
                "validation was requested but VK_LAYER_KHRONOS_validation is not installed "
                "(Debian package vulkan-validationlayers)");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        if (!debugUtils_)
            throw UserError("validation needs VK_EXT_debug_utils, which this loader lacks");
    }
    std::vector<const char*> instanceExtNames;
    if (debugUtils_) instanceExtNames.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

    uint32_t loaderVersion = VK_API_VERSION_1_0;
    vkEnumerateInstanceVersion(&loaderVersion);
    if (loaderVersion < VK_API_VERSION_1_3)
        throw UserError("the Vulkan loader is older than 1.3; Voltex needs Vulkan 1.3");

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "voltex";
    app.pEngineName = "voltex";
    app.apiVersion = VK_API_VERSION_1_3;

    VkDebugUtilsMessengerCreateInfoEXT messengerInfo{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messengerInfo.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                    VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messengerInfo.pfnUserCallback = &GpuContext::debugCallback;
    messengerInfo.pUserData = this;

    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = uint32_t(layers.size());
    ici.ppEnabledLayerNames = layers.data();
    ici.enabledExtensionCount = uint32_t(instanceExtNames.size());
    ici.ppEnabledExtensionNames = instanceExtNames.data();
    if (validation_) ici.pNext = &messengerInfo;  // also catches vkCreateInstance itself
    VkResult r = vkCreateInstance(&ici, nullptr, &instance_);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw UserError("no Vulkan driver is installed (on Debian: mesa-vulkan-drivers)");
    VK_CHECK(r);

    if (validation_) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        VK_CHECK(create(instance_, &messengerInfo, nullptr, &messenger_));
    }

    // ---- physical device
    vkEnumeratePhysicalDevices(instance_, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance_, &count, devices.data());
    if (devices.empty()) throw UserError("no Vulkan device found");

    std::string names;
    int bestRank = -1;
    for (VkPhysicalDevice pd : devices) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(pd, &p);
        names += std::string(names.empty() ? "" : ", ") + p.deviceName;
        if (!options.gpuFilter.empty() &&
            lower(p.deviceName).find(lower(options.gpuFilter)) == std::string::npos)
            continue;
        if (p.apiVersion < VK_API_VERSION_1_3) continue;
        int rank = deviceTypeRank(p.deviceType);
        if (rank > bestRank) {
            bestRank = rank;
            physical_ = pd;
        }
    }
    if (!physical_) {
        if (!options.gpuFilter.empty())
            throw UserError("no Vulkan 1.3 device matches --gpu '" + options.gpuFilter +
                            "' (available: " + names + ")");
        throw UserError("no Vulkan 1.3 device found (available: " + names + ")");
    }

    // ---- properties and supported features. Extension structs are chained only when the
    // device has the extension, as the spec requires of pNext chains.
    vkEnumerateDeviceExtensionProperties(physical_, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> deviceExts(count);
    vkEnumerateDeviceExtensionProperties(physical_, nullptr, &count, deviceExts.data());
    const bool hasAs = hasExtension(deviceExts, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME) &&
                       hasExtension(deviceExts, VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME);
    const bool hasRq = hasExtension(deviceExts, VK_KHR_RAY_QUERY_EXTENSION_NAME);
    const bool hasRtp = hasExtension(deviceExts, VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME);

    VkPhysicalDeviceDriverProperties driverProps{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    rtPipelineProps_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR;
    accelProps_.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR;
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props2.pNext = &driverProps;
    void** ptail = &driverProps.pNext;
    if (hasRtp) {
        *ptail = &rtPipelineProps_;
        ptail = &rtPipelineProps_.pNext;
    }
    if (hasAs) *ptail = &accelProps_;
    vkGetPhysicalDeviceProperties2(physical_, &props2);
    properties_ = props2.properties;
    rtPipelineProps_.pNext = nullptr;
    accelProps_.pNext = nullptr;
    driverInfo_ = formatDriver(driverProps, properties_);

    VkPhysicalDeviceAccelerationStructureFeaturesKHR asF{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
    VkPhysicalDeviceRayQueryFeaturesKHR rqF{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
    VkPhysicalDeviceRayTracingPipelineFeaturesKHR rtpF{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    v12.pNext = &v13;
    void** ftail = &v13.pNext;
    if (hasAs) {
        *ftail = &asF;
        ftail = &asF.pNext;
    }
    if (hasRq) {
        *ftail = &rqF;
        ftail = &rqF.pNext;
    }
    if (hasRtp) *ftail = &rtpF;
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f2.pNext = &v12;
    vkGetPhysicalDeviceFeatures2(physical_, &f2);

    if (!f2.features.geometryShader)
        throw UserError(std::string(properties_.deviceName) +
                        " lacks the geometryShader feature (gl_PrimitiveID in fragment shaders)");
    if (!v13.dynamicRendering || !v13.synchronization2)
        throw UserError(std::string(properties_.deviceName) +
                        " lacks dynamic rendering or synchronization2, which Voltex needs");

    supported_.bufferDeviceAddress = v12.bufferDeviceAddress;
    supported_.accelerationStructure = hasAs && asF.accelerationStructure && v12.bufferDeviceAddress;
    supported_.rayQuery = supported_.accelerationStructure && hasRq && rqF.rayQuery;
    supported_.rayTracingPipeline = supported_.accelerationStructure && hasRtp && rtpF.rayTracingPipeline;

    features_ = supported_;
    if (masked_ & kFeatureRayQuery) features_.rayQuery = false;
    if (masked_ & kFeatureRayTracingPipeline) features_.rayTracingPipeline = false;
    if (masked_ & kFeatureAccelerationStructure) features_.accelerationStructure = false;
    // An acceleration structure nobody can trace is not worth building.
    if (!features_.rayQuery && !features_.rayTracingPipeline) features_.accelerationStructure = false;

    // ---- queue
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, families.data());
    queueFamily_ = UINT32_MAX;
    for (uint32_t i = 0; i < count; ++i) {
        VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & need) == need) {
            queueFamily_ = i;
            break;
        }
    }
    if (queueFamily_ == UINT32_MAX)
        throw UserError(std::string(properties_.deviceName) + " has no graphics+compute queue");

    // ---- device: enable exactly what we use, chaining RT structs only when obtained
    std::vector<const char*> exts;
    VkPhysicalDeviceVulkan12Features e12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features e13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceAccelerationStructureFeaturesKHR eAs{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
    VkPhysicalDeviceRayQueryFeaturesKHR eRq{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR};
    VkPhysicalDeviceRayTracingPipelineFeaturesKHR eRtp{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR};
    e13.dynamicRendering = VK_TRUE;
    e13.synchronization2 = VK_TRUE;
    e12.bufferDeviceAddress = features_.bufferDeviceAddress;
    e12.scalarBlockLayout = v12.scalarBlockLayout;
    e12.hostQueryReset = v12.hostQueryReset;
    e12.pNext = &e13;
    void** tail = &e13.pNext;
    if (features_.accelerationStructure) {
        exts.push_back(VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME);
        exts.push_back(VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME);
        eAs.accelerationStructure = VK_TRUE;
        *tail = &eAs;
        tail = &eAs.pNext;
    }
    if (features_.rayQuery) {
        exts.push_back(VK_KHR_RAY_QUERY_EXTENSION_NAME);
        eRq.rayQuery = VK_TRUE;
        *tail = &eRq;
        tail = &eRq.pNext;
    }
    if (features_.rayTracingPipeline) {
        exts.push_back(VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME);
        eRtp.rayTracingPipeline = VK_TRUE;
        *tail = &eRtp;
        tail = &eRtp.pNext;
    }
    VkPhysicalDeviceFeatures2 enabled{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    // gl_PrimitiveID in the G-buffer fragment shader (geometric normals) needs geometryShader.
    enabled.features.geometryShader = VK_TRUE;
    enabled.features.shaderInt64 = f2.features.shaderInt64;
    enabled.features.depthBiasClamp = f2.features.depthBiasClamp;
    enabled.pNext = &e12;

    float priority = 1.0f;
    VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qci.queueFamilyIndex = queueFamily_;
    qci.queueCount = 1;
    qci.pQueuePriorities = &priority;
    VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    dci.pNext = &enabled;
    dci.queueCreateInfoCount = 1;
    dci.pQueueCreateInfos = &qci;
    dci.enabledExtensionCount = uint32_t(exts.size());
    dci.ppEnabledExtensionNames = exts.data();
    VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &device_));
    vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);

    auto load = [&](auto& fn, const char* name) {
        fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(
            vkGetDeviceProcAddr(device_, name));
    };
    vkx = {};
    if (features_.accelerationStructure) {
        load(vkx.createAccelerationStructure, "vkCreateAccelerationStructureKHR");
        load(vkx.destroyAccelerationStructure, "vkDestroyAccelerationStructureKHR");
        load(vkx.getAccelerationStructureBuildSizes, "vkGetAccelerationStructureBuildSizesKHR");
        load(vkx.cmdBuildAccelerationStructures, "vkCmdBuildAccelerationStructuresKHR");
        load(vkx.getAccelerationStructureDeviceAddress, "vkGetAccelerationStructureDeviceAddressKHR");
        load(vkx.cmdWriteAccelerationStructuresProperties,
             "vkCmdWriteAccelerationStructuresPropertiesKHR");
        load(vkx.cmdCopyAccelerationStructure, "vkCmdCopyAccelerationStructureKHR");
    }
    if (features_.rayTracingPipeline) {
        load(vkx.createRayTracingPipelines, "vkCreateRayTracingPipelinesKHR");
        load(vkx.getRayTracingShaderGroupHandles, "vkGetRayTracingShaderGroupHandlesKHR");
        load(vkx.cmdTraceRays, "vkCmdTraceRaysKHR");
    }
    if (debugUtils_) {
        vkx.cmdBeginDebugLabel = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(instance_, "vkCmdBeginDebugUtilsLabelEXT"));
        vkx.cmdEndDebugLabel = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(instance_, "vkCmdEndDebugUtilsLabelEXT"));
        vkx.setObjectName = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
            vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
    }

    VkCommandPoolCreateInfo cpi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cpi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cpi.queueFamilyIndex = queueFamily_;
    VK_CHECK(vkCreateCommandPool(device_, &cpi, nullptr, &commandPool_));
}

GpuContext::~GpuContext() {
    if (device_) {
        vkDeviceWaitIdle(device_);
        vkDestroyCommandPool(device_, commandPool_, nullptr);
        vkDestroyDevice(device_, nullptr);
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

std::string GpuContext::featureReport() const {
    auto one = [&](const char* name, bool have, bool supported) {
        return std::string(name) + "=" +
               (have ? "yes" : supported ? "masked" : "no");
    };
    return one("accel", features_.accelerationStructure, supported_.accelerationStructure) + " " +
           one("rayquery", features_.rayQuery, supported_.rayQuery) + " " +
           one("pipeline", features_.rayTracingPipeline, supported_.rayTracingPipeline);
}

uint32_t GpuContext::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags flags) const {
    VkPhysicalDeviceMemoryProperties mp;
    vkGetPhysicalDeviceMemoryProperties(physical_, &mp);
    for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & flags) == flags) return i;
    throw VulkanError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "no memory type with the requested properties");
}

void GpuContext::submitAndWait(const std::function<void(VkCommandBuffer)>& record) const {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = commandPool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cmd));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));

    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fenceRaw;
    VK_CHECK(vkCreateFence(device_, &fi, nullptr, &fenceRaw));
    UniqueFence fence(device_, fenceRaw);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    VK_CHECK(vkQueueSubmit(queue_, 1, &si, fence));
    VK_CHECK(vkWaitForFences(device_, 1, fence.ptr(), VK_TRUE, UINT64_MAX));
    vkFreeCommandBuffers(device_, commandPool_, 1, &cmd);
}

void GpuContext::setObjectName(uint64_t handle, VkObjectType type, const char* name) const {
    if (!vkx.setObjectName) return;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = name;
    vkx.setObjectName(device_, &info);
}

void GpuContext::beginLabel(VkCommandBuffer cmd, const char* name) const {
    if (!vkx.cmdBeginDebugLabel) return;
    VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
    label.pLabelName = name;
    vkx.cmdBeginDebugLabel(cmd, &label);
}

void GpuContext::endLabel(VkCommandBuffer cmd) const {
    if (vkx.cmdEndDebugLabel) vkx.cmdEndDebugLabel(cmd);
}

}  // namespace voltex
