// Error handling for the Vulkan layer.
//
// VK_CHECK stays on in release builds: a failed Vulkan call is a bug or an environment
// problem, and either way the message must name the call, the file, the line and the result.
// UserError (common/errors.h) is for conditions a user can act on.
#pragma once

#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

#include "common/errors.h"

namespace voltex {

class VulkanError : public std::runtime_error {
public:
    VulkanError(VkResult result, const std::string& what)
        : std::runtime_error(what), result(result) {}
    VkResult result;
};

const char* vkResultName(VkResult result);
[[noreturn]] void throwVulkanError(VkResult result, const char* call, const char* file, int line);

}  // namespace voltex

#define VK_CHECK(call)                                                          \
    do {                                                                        \
        VkResult vk_check_result_ = (call);                                     \
        if (vk_check_result_ != VK_SUCCESS)                                     \
            ::voltex::throwVulkanError(vk_check_result_, #call, __FILE__, __LINE__); \
    } while (0)
