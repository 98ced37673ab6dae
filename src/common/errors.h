// UserError: a problem the user can act on (a bad flag, a missing file, no suitable GPU, a
// forced backend the device lacks). The apps print its what() as one sentence and exit with
// exitCode (2 = bad usage). No Vulkan here: every layer may throw it.
#pragma once

#include <stdexcept>
#include <string>

namespace voltex {

class UserError : public std::runtime_error {
public:
    explicit UserError(const std::string& what, int exitCode = 1)
        : std::runtime_error(what), exitCode(exitCode) {}
    int exitCode;
};

}  // namespace voltex
