// Makes the shared headers compile as both C++ and GLSL (Wicked Engine's ShaderInterop idea):
// in C++ the GLSL vector types are glm's and every struct gets its size pinned by a
// static_assert, so a layout change on either side fails the build instead of the image.
#ifndef VOLTEX_INTEROP_H
#define VOLTEX_INTEROP_H

#ifdef __cplusplus
#include <cstdint>
#include <cstddef>
#include <glm/glm.hpp>
namespace voltex::gpu {
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec2 = glm::uvec2;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
using uint = uint32_t;
}  // namespace voltex::gpu
#define VOLTEX_BEGIN_NAMESPACE namespace voltex::gpu {
#define VOLTEX_END_NAMESPACE }
#define VOLTEX_ASSERT_SIZE(type, bytes) \
    static_assert(sizeof(type) == (bytes), #type " must be " #bytes " bytes to match GLSL")
#define VOLTEX_ASSERT_OFFSET(type, member, bytes) \
    static_assert(offsetof(type, member) == (bytes), #type "::" #member " offset")
#else
#define VOLTEX_BEGIN_NAMESPACE
#define VOLTEX_END_NAMESPACE
#define VOLTEX_ASSERT_SIZE(type, bytes)
#define VOLTEX_ASSERT_OFFSET(type, member, bytes)
#endif

#endif
