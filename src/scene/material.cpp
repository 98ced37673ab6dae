// The material model's small pieces of math (scene.h).
#include <cmath>

#include "scene/scene.h"

namespace voltex {

glm::mat3 TextureTransform::matrix() const {
    // KHR_texture_transform: T * R * S, the extension's GLSL matrices verbatim (column-major
    // like glm): R's columns are (cos, sin) and (-sin, cos).
    const float c = std::cos(rotation), s = std::sin(rotation);
    const glm::mat3 t(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
    const glm::mat3 r(c, s, 0, -s, c, 0, 0, 0, 1);
    const glm::mat3 sc(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    return t * r * sc;
}

}  // namespace voltex
