// Embedded SPIR-V, compiled at build time from shaders/ (see cmake/Shaders.cmake).
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace voltex {
// By file name, e.g. shaderCode("rt_shadow.comp"). Throws std::logic_error if unknown.
std::span<const uint32_t> shaderCode(std::string_view name);
}  // namespace voltex
