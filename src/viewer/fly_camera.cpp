#include "viewer/fly_camera.h"

#include <algorithm>
#include <cmath>

namespace voltex {

FlyCamera::FlyCamera(const Camera& c, float sceneSize) : eye_(c.eye), lens_(c) {
    up_ = glm::length(c.up) > 0.0f ? glm::normalize(c.up) : glm::vec3(0, 1, 0);
    // Horizontal basis: any vector not parallel to up.
    glm::vec3 ref = std::abs(up_.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
    basisX_ = glm::normalize(ref - up_ * glm::dot(ref, up_));
    basisZ_ = glm::cross(basisX_, up_);
    glm::vec3 d = c.target - c.eye;
    d = glm::length(d) > 0.0f ? glm::normalize(d) : -basisZ_;
    pitch_ = std::asin(std::clamp(glm::dot(d, up_), -1.0f, 1.0f));
    yaw_ = std::atan2(glm::dot(d, basisZ_), glm::dot(d, basisX_));
    speed_ = std::max(sceneSize * 0.25f, 1e-3f);
}

glm::vec3 FlyCamera::forward() const {
    return std::cos(pitch_) * (std::cos(yaw_) * basisX_ + std::sin(yaw_) * basisZ_) + std::sin(pitch_) * up_;
}

void FlyCamera::apply(const FlyInput& in, float dt) {
    yaw_ += glm::radians(in.look.x);
    pitch_ = std::clamp(pitch_ + glm::radians(in.look.y), glm::radians(-89.0f), glm::radians(89.0f));
    const glm::vec3 f = forward();
    const glm::vec3 right = glm::normalize(glm::cross(f, up_));
    eye_ += (right * in.move.x + up_ * in.move.y + f * in.move.z) * speed_ * dt;
}

Camera FlyCamera::camera() const {
    Camera c = lens_;
    c.eye = eye_;
    c.target = eye_ + forward();
    c.up = up_;
    return c;
}

void FlyCamera::scaleSpeed(float steps) { speed_ = std::clamp(speed_ * std::pow(1.2f, steps), 1e-4f, 1e6f); }

SunAngles sunFromDirection(const glm::vec3& lightDirection) {
    const glm::vec3 s = -glm::normalize(lightDirection);  // towards the sun
    return {glm::degrees(std::atan2(s.z, s.x)), glm::degrees(std::asin(std::clamp(s.y, -1.0f, 1.0f)))};
}

glm::vec3 directionFromSun(const SunAngles& sun) {
    const float az = glm::radians(sun.azimuth), el = glm::radians(sun.elevation);
    return -glm::vec3(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az));
}

}  // namespace voltex
