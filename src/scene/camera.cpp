// The camera's view and projection matrices: what every renderer path and the viewer share.
#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdio>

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

Camera Camera::orbited(float degrees) const {
    const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::vec3(0, 1, 0));
    Camera c = *this;
    c.eye = target + glm::vec3(turn * glm::vec4(eye - target, 0.0f));
    return c;
}

ClipRange clipRange(const Camera& camera, const Bounds& sceneBounds) {
    const float radius = std::max(sceneBounds.radius(), 1e-6f);
    const float dist = glm::length(camera.eye - sceneBounds.center());
    ClipRange r;
    r.zfar = dist + 2.0f * radius;
    r.znear = std::max(r.zfar * 1e-4f, std::max(dist - 1.5f * radius, 0.0f) * 0.5f);
    if (camera.znear > 0.0f) r.znear = std::max(r.znear, camera.znear);
    if (camera.zfar > 0.0f) r.zfar = std::min(r.zfar, camera.zfar);
    // Planes that leave nothing of the scene between them still need a valid projection.
    r.zfar = std::max(r.zfar, r.znear * (1.0f + 1e-3f));
    return r;
}

namespace {
std::string number(float v) {
    char buf[32];
    snprintf(buf, sizeof buf, "%.3g", double(v));
    return buf;
}
}  // namespace

std::vector<std::string> cameraWarnings(const Camera& camera, const Bounds& sceneBounds, uint32_t width,
                                        uint32_t height) {
    std::vector<std::string> w;
    const float imageAspect = float(width) / float(std::max(height, 1u));
    if (camera.aspectRatio > 0.0f && std::abs(camera.aspectRatio / imageAspect - 1.0f) > 0.01f)
        w.push_back("the file's camera has an aspect ratio of " + number(camera.aspectRatio) + " but the " +
                    std::to_string(width) + "x" + std::to_string(height) + " image has " + number(imageAspect) +
                    ": the view keeps its height and shows " +
                    (imageAspect > camera.aspectRatio ? "more" : "less") +
                    " of the width; --width and --height in the camera's ratio frame it as the file does");
    if (sceneBounds.empty() || (camera.znear <= 0.0f && camera.zfar <= 0.0f)) return w;
    // How far the bounds' corners lie along the view: an upper bound of the scene's reach.
    const glm::vec3 forward = glm::normalize(camera.target - camera.eye);
    float nearest = std::numeric_limits<float>::max(), farthest = -nearest;
    for (int c = 0; c < 8; ++c) {
        const glm::vec3 p((c & 1) ? sceneBounds.max.x : sceneBounds.min.x, (c & 2) ? sceneBounds.max.y : sceneBounds.min.y,
                          (c & 4) ? sceneBounds.max.z : sceneBounds.min.z);
        const float d = glm::dot(p - camera.eye, forward);
        nearest = std::min(nearest, d);
        farthest = std::max(farthest, d);
    }
    if (camera.znear > farthest) {
        w.push_back("the file's camera clips at znear " + number(camera.znear) + ", beyond the scene's bounds (they reach " +
                    number(farthest) + " along its view): nothing is drawn, as the file asks");
        return w;
    }
    // Otherwise only the far plane: a camera inside the scene's box (a room) always has part of the box
    // nearer than any znear, so the box cannot say that the near plane cuts geometry.
    if (camera.zfar > 0.0f && camera.zfar < farthest)
        w.push_back("the file's camera clips at zfar " + number(camera.zfar) + " and the scene's bounds reach " +
                    number(farthest) + " along its view (from " + number(nearest) +
                    "): what lies farther is clipped, as the file asks");
    return w;
}

}  // namespace voltex
