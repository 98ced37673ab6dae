// Error handling for the Vulkan layer.
//
// VK_CHECK stays on in release builds: a failed Vulkan call is a bug or an environment
// problem, and either way the message must name the call, the file, the line and the result.
// UserError is for conditions a user can act on (no suitable GPU, a forced backend the
// device lacks); the apps print its what() as one sentence and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace voltex {

class VulkanError : public std::runtime_error {
public:
    VulkanError(VkResult result, const std::string& what)
        : std::runtime_error(what), result(result) {}
    VkResult result;
};

// A problem the user can fix; exitCode says how the app should exit (2 = bad usage).
class UserError : public std::runtime_error {
public:
    explicit UserError(const std::string& what, int exitCode = 1)
        : std::runtime_error(what), exitCode(exitCode) {}
    int exitCode;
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
