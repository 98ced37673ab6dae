#include "gpu/vk_check.h"

namespace voltex {

const char* vkResultName(VkResult result) {
    switch (result) {
#define VOLTEX_RESULT(r) \
    case r:              \
        return #r;
        VOLTEX_RESULT(VK_SUCCESS)
        VOLTEX_RESULT(VK_NOT_READY)
        VOLTEX_RESULT(VK_TIMEOUT)
        VOLTEX_RESULT(VK_INCOMPLETE)
        VOLTEX_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
        VOLTEX_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        VOLTEX_RESULT(VK_ERROR_INITIALIZATION_FAILED)
        VOLTEX_RESULT(VK_ERROR_DEVICE_LOST)
        VOLTEX_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
        VOLTEX_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
        VOLTEX_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
        VOLTEX_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
        VOLTEX_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
        VOLTEX_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
        VOLTEX_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
        VOLTEX_RESULT(VK_ERROR_FRAGMENTED_POOL)
        VOLTEX_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
        VOLTEX_RESULT(VK_ERROR_UNKNOWN)
#undef VOLTEX_RESULT
        default:
            return "VK_RESULT_UNKNOWN";
    }
}

void throwVulkanError(VkResult result, const char* call, const char* file, int line) {
    throw VulkanError(result, std::string(call) + " failed with " + vkResultName(result) +
                                  " at " + file + ":" + std::to_string(line));
}

}  // namespace voltex
