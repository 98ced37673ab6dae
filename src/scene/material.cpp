// The material model's small pieces of math (scene.h).
#include <cmath>

#include "scene/scene.h"

namespace voltex {

glm::mat3 TextureTransform::matrix() const {
    // KHR_texture_transform: T * R * S (column-major like glm). R is NOT the extension's GLSL
    // listing, whose (cos, sin), (-sin, cos) columns rotate the other way in glTF's v-down UV
    // space (KhronosGroup/glTF issue 1563): R's columns are (cos, -sin) and (sin, cos), which is
    // what three.js, Babylon.js, Blender and the TextureTransformTest sample model agree on, and
    // what makes the extension's own example (offset (0, 1), rotation pi/2, scale 0.5) sample
    // the image's lower-left quadrant.
    const float c = std::cos(rotation), s = std::sin(rotation);
    const glm::mat3 t(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
    const glm::mat3 r(c, -s, 0, s, c, 0, 0, 0, 1);
    const glm::mat3 sc(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    return t * r * sc;
}

}  // namespace voltex
