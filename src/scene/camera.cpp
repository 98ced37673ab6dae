// The camera's view and projection matrices: what every renderer path and the viewer share.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene.h"

namespace voltex {

glm::mat4 Camera::view() const {
    const glm::vec3 forward = glm::normalize(target - eye);
    const glm::vec3 hint = glm::length(up) > 0.0f ? glm::normalize(up) : glm::vec3(0.0f, 1.0f, 0.0f);
    if (glm::length(glm::cross(forward, hint)) > 1e-4f) return glm::lookAt(eye, target, hint);
    // Looking along the up hint, lookAt has no side vector (a NaN view: a blank image). A camera
    // facing "ahead" (-Z for +Y up) that pitches down to vertical ends with its up leaning
    // ahead, and one pitching up with its up leaning back; take that limit.
    glm::vec3 ahead = glm::cross(hint, glm::vec3(1.0f, 0.0f, 0.0f));
    if (glm::length(ahead) < 0.5f) ahead = glm::cross(hint, glm::vec3(0.0f, 1.0f, 0.0f));
    ahead = glm::normalize(ahead);
    return glm::lookAt(eye, target, glm::dot(forward, hint) < 0.0f ? ahead : -ahead);
}

glm::mat4 Camera::projectionMatrix(float aspect, float znear, float zfar) const {
    glm::mat4 proj = projection == Projection::Orthographic
                         ? glm::orthoRH_ZO(-ymag * aspect, ymag * aspect, -ymag, ymag, znear, zfar)
                         : glm::perspectiveRH_ZO(yfov, aspect, znear, zfar);
    proj[1][1] *= -1.0f;  // Vulkan's clip-space y points down
    return proj;
}

}  // namespace voltex
