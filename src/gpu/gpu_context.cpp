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

InstanceOwner::~InstanceOwner() {
    if (handle) vkDestroyInstance(handle, nullptr);
}

MessengerOwner::~MessengerOwner() {
    if (!handle) return;
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance, handle, nullptr);
}

DeviceOwner::~DeviceOwner() {
    if (handle) vkDestroyDevice(handle, nullptr);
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
    // Count what the validation layer says about our API use (synchronization hazards and
    // performance warnings included); loader chatter is not ours.
    if (!(type & (VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT)))
        return VK_FALSE;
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
    for (const std::string& name : options.instanceExtensions) {
        if (!hasExtension(instanceExts, name.c_str()))
            throw UserError("the Vulkan loader lacks the instance extension " + name +
                            " (needed to present to a window)");
        instanceExtNames.push_back(name.c_str());
    }
    // Synchronization validation is on wherever validation is: a missing or wrong barrier is
    // the bug class the plain layer cannot see. VK_EXT_validation_features is the layer's own.
    if (validation_) {
        vkEnumerateInstanceExtensionProperties("VK_LAYER_KHRONOS_validation", &count, nullptr);
        std::vector<VkExtensionProperties> layerExts(count);
        vkEnumerateInstanceExtensionProperties("VK_LAYER_KHRONOS_validation", &count, layerExts.data());
        if (!hasExtension(layerExts, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME))
            throw UserError("the installed validation layer lacks VK_EXT_validation_features "
                            "(needed for synchronization validation)");
        instanceExtNames.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
    }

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
    const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT validationFeatures{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    validationFeatures.enabledValidationFeatureCount = 1;
    validationFeatures.pEnabledValidationFeatures = enables;
    validationFeatures.pNext = &messengerInfo;

    VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    ici.pApplicationInfo = &app;
    ici.enabledLayerCount = uint32_t(layers.size());
    ici.ppEnabledLayerNames = layers.data();
    ici.enabledExtensionCount = uint32_t(instanceExtNames.size());
    ici.ppEnabledExtensionNames = instanceExtNames.data();
    if (validation_) ici.pNext = &validationFeatures;  // the messenger also sees vkCreateInstance
    VkResult r = vkCreateInstance(&ici, nullptr, &instance_.handle);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw UserError("no Vulkan driver is installed (on Debian: mesa-vulkan-drivers)");
    VK_CHECK(r);

    if (validation_) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_.handle, "vkCreateDebugUtilsMessengerEXT"));
        messenger_.instance = instance_.handle;
        VK_CHECK(create(instance_.handle, &messengerInfo, nullptr, &messenger_.handle));
    }

    // ---- physical device
    vkEnumeratePhysicalDevices(instance_.handle, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance_.handle, &count, devices.data());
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
    if (hasAs) {
        *ptail = &accelProps_;
        ptail = &accelProps_.pNext;
    }
    VkPhysicalDeviceSubgroupProperties subgroupProps{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceSubgroupSizeControlProperties subgroupSizeProps{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_SIZE_CONTROL_PROPERTIES};
    subgroupProps.pNext = &subgroupSizeProps;
    *ptail = &subgroupProps;
    vkGetPhysicalDeviceProperties2(physical_, &props2);
    // Vulkan 1.3 (required above) has subgroup size control core: minSubgroupSize is set.
    subgroups_ = {subgroupSizeProps.minSubgroupSize, subgroupSizeProps.maxSubgroupSize,
                  (subgroupProps.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) ? subgroupProps.supportedOperations : 0u};
    properties_ = props2.properties;
    auto cap = [](auto& limit, auto lower) {
        if (lower != 0 && lower < limit) limit = lower;
    };
    cap(properties_.limits.maxStorageBufferRange, options.limitCaps.maxStorageBufferRange);
    cap(properties_.limits.maxComputeWorkGroupCount[0], options.limitCaps.maxComputeWorkGroupCountX);
    cap(accelProps_.maxPrimitiveCount, options.limitCaps.maxPrimitiveCount);
    cap(accelProps_.maxInstanceCount, options.limitCaps.maxInstanceCount);
    cap(properties_.limits.maxComputeSharedMemorySize, options.limitCaps.maxComputeSharedMemorySize);
    if (options.limitCaps.computeSubgroupOperations != 0)
        subgroups_.computeOperations &= options.limitCaps.computeSubgroupOperations;
    if (options.presentation && !hasExtension(deviceExts, VK_KHR_SWAPCHAIN_EXTENSION_NAME))
        throw UserError(std::string(properties_.deviceName) + " lacks VK_KHR_swapchain (cannot present to a window)");
    rtPipelineProps_.pNext = nullptr;
    accelProps_.pNext = nullptr;
    driverInfo_ = formatDriver(driverProps, properties_);
    driverId_ = driverProps.driverID;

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

    if (!v12.timelineSemaphore)
        throw UserError(std::string(properties_.deviceName) + " lacks timeline semaphores, which Voltex needs");
    // Materials sample one bindless texture array (renderer/gpu_scene.h): from the G-buffer,
    // and from shadow rays that test alpha wherever they land.
    if (!v12.runtimeDescriptorArray || !v12.descriptorBindingPartiallyBound ||
        !v12.descriptorBindingVariableDescriptorCount || !v12.shaderSampledImageArrayNonUniformIndexing)
        throw UserError(std::string(properties_.deviceName) +
                        " lacks descriptor indexing (runtime arrays of textures), which Voltex needs");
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
    if (options.presentation) exts.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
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
    e12.timelineSemaphore = VK_TRUE;
    e12.runtimeDescriptorArray = VK_TRUE;
    e12.descriptorBindingPartiallyBound = VK_TRUE;
    e12.descriptorBindingVariableDescriptorCount = VK_TRUE;
    e12.shaderSampledImageArrayNonUniformIndexing = VK_TRUE;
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
    VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &device_.handle));
    VkDevice device = device_.handle;
    vkGetDeviceQueue(device, queueFamily_, 0, &queue_);

    auto load = [&](auto& fn, const char* name) {
        fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(vkGetDeviceProcAddr(device, name));
    };
    RtDispatch& rt = rt_;
    if (features_.accelerationStructure) {
        load(rt.createAccelerationStructure, "vkCreateAccelerationStructureKHR");
        load(rt.destroyAccelerationStructure, "vkDestroyAccelerationStructureKHR");
        load(rt.getAccelerationStructureBuildSizes, "vkGetAccelerationStructureBuildSizesKHR");
        load(rt.cmdBuildAccelerationStructures, "vkCmdBuildAccelerationStructuresKHR");
        load(rt.getAccelerationStructureDeviceAddress, "vkGetAccelerationStructureDeviceAddressKHR");
        load(rt.cmdWriteAccelerationStructuresProperties,
             "vkCmdWriteAccelerationStructuresPropertiesKHR");
        load(rt.cmdCopyAccelerationStructure, "vkCmdCopyAccelerationStructureKHR");
    }
    if (features_.rayTracingPipeline) {
        load(rt.createRayTracingPipelines, "vkCreateRayTracingPipelinesKHR");
        load(rt.getRayTracingShaderGroupHandles, "vkGetRayTracingShaderGroupHandlesKHR");
        load(rt.cmdTraceRays, "vkCmdTraceRaysKHR");
    }
    if (debugUtils_) {
        rt.cmdBeginDebugLabel = reinterpret_cast<PFN_vkCmdBeginDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(instance_.handle, "vkCmdBeginDebugUtilsLabelEXT"));
        rt.cmdEndDebugLabel = reinterpret_cast<PFN_vkCmdEndDebugUtilsLabelEXT>(
            vkGetInstanceProcAddr(instance_.handle, "vkCmdEndDebugUtilsLabelEXT"));
        rt.setObjectName = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
            vkGetInstanceProcAddr(instance_.handle, "vkSetDebugUtilsObjectNameEXT"));
    }

    VkCommandPoolCreateInfo cpi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cpi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cpi.queueFamilyIndex = queueFamily_;
    VkCommandPool pool;
    VK_CHECK(vkCreateCommandPool(device, &cpi, nullptr, &pool));
    commandPool_ = UniqueCommandPool(device, pool);

    VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    type.initialValue = 0;
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    sci.pNext = &type;
    VkSemaphore timeline;
    VK_CHECK(vkCreateSemaphore(device, &sci, nullptr, &timeline));
    timeline_ = UniqueSemaphore(device, timeline);
    setName(timeline, VK_OBJECT_TYPE_SEMAPHORE, "submission timeline");
}

GpuContext::~GpuContext() {
    // Members destroy themselves in reverse order; first let the GPU finish and free what
    // was waiting for it, while the device still exists.
    if (device_.handle) vkDeviceWaitIdle(device_.handle);
    garbage_.clear();
}

uint64_t GpuContext::submit(VkCommandBuffer cmd, const SubmitSemaphores& binary) const {
    const uint64_t serial = lastSubmitted_ + 1;
    VkCommandBufferSubmitInfo cb{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cb.commandBuffer = cmd;
    VkSemaphoreSubmitInfo signal[2]{{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO},
                                    {VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO}};
    signal[0].semaphore = timeline_;
    signal[0].value = serial;
    signal[0].stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    signal[1].semaphore = binary.signal;
    signal[1].stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = binary.wait;
    wait.stageMask = binary.waitStages;
    VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    si.waitSemaphoreInfoCount = binary.wait ? 1 : 0;
    si.pWaitSemaphoreInfos = &wait;
    si.commandBufferInfoCount = 1;
    si.pCommandBufferInfos = &cb;
    si.signalSemaphoreInfoCount = binary.signal ? 2 : 1;
    si.pSignalSemaphoreInfos = signal;
    VK_CHECK(vkQueueSubmit2(queue_, 1, &si, VK_NULL_HANDLE));
    lastSubmitted_ = serial;
    collectGarbage();
    return serial;
}

VkResult GpuContext::present(const VkPresentInfoKHR& info) const { return vkQueuePresentKHR(queue_, &info); }

void GpuContext::wait(uint64_t serial) const {
    if (serial > completed_) {
        VkSemaphore sem = timeline_;
        VkSemaphoreWaitInfo wi{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
        wi.semaphoreCount = 1;
        wi.pSemaphores = &sem;
        wi.pValues = &serial;
        VK_CHECK(vkWaitSemaphores(device_.handle, &wi, UINT64_MAX));
    }
    collectGarbage();
}

void GpuContext::collectGarbage() const {
    VK_CHECK(vkGetSemaphoreCounterValue(device_.handle, timeline_, &completed_));
    std::erase_if(garbage_, [&](const Garbage& g) { return g.serial <= completed_; });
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
    std::string wanted;
    if (flags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) wanted += " device-local";
    if (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) wanted += " host-visible";
    if (flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) wanted += " host-coherent";
    throw UserError(std::string(properties_.deviceName) + " has no" + wanted +
                    " memory type for this resource (type bits 0x" + [&] {
                        char hex[16];
                        snprintf(hex, sizeof hex, "%x", typeBits);
                        return std::string(hex);
                    }() + ")");
}

void GpuContext::submitAndWait(const std::function<void(CommandRecorder&)>& record) const {
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = commandPool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(device_.handle, &ai, &cmd));
    // Freed however recording ends (a UserError thrown mid-record must not leak it).
    struct Free {
        VkDevice device;
        VkCommandPool pool;
        VkCommandBuffer cmd;
        ~Free() { vkFreeCommandBuffers(device, pool, 1, &cmd); }
    } freeOnExit{device_.handle, commandPool_, cmd};
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    CommandRecorder rec(cmd);
    record(rec);
    VK_CHECK(vkEndCommandBuffer(cmd));
    wait(submit(cmd));
}

void GpuContext::setObjectName(uint64_t handle, VkObjectType type, const char* name) const {
    if (!rt_.setObjectName) return;
    VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
    info.objectType = type;
    info.objectHandle = handle;
    info.pObjectName = name;
    rt_.setObjectName(device_.handle, &info);
}

void GpuContext::beginLabel(VkCommandBuffer cmd, const char* name) const {
    if (!rt_.cmdBeginDebugLabel) return;
    VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
    label.pLabelName = name;
    rt_.cmdBeginDebugLabel(cmd, &label);
}

void GpuContext::endLabel(VkCommandBuffer cmd) const {
    if (rt_.cmdEndDebugLabel) rt_.cmdEndDebugLabel(cmd);
}

}  // namespace voltex
