// The viewer's fly camera and sun angles (plain math; no GLFW).
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace voltex {

struct FlyInput {
    glm::vec3 move{0.0f};   // x right, y up, z forward, each -1..1
    glm::vec2 look{0.0f};   // degrees: yaw right, pitch up
};

class FlyCamera {
public:
    FlyCamera() = default;
    // Takes position, orientation and projection from `camera`; `sceneSize` (the bounds'
    // diagonal) sets the initial speed.
    FlyCamera(const Camera& camera, float sceneSize);

    void apply(const FlyInput& input, float dtSeconds);
    Camera camera() const;
    void setSpeed(float unitsPerSecond) { speed_ = unitsPerSecond; }
    float speed() const { return speed_; }
    void scaleSpeed(float steps);  // scroll: each step x1.2

    glm::vec3 forward() const;

private:
    glm::vec3 eye_{0.0f};
    glm::vec3 up_{0.0f, 1.0f, 0.0f};
    float yaw_ = 0.0f, pitch_ = 0.0f;  // radians, about up_
    Camera lens_;  // the projection the camera started with (perspective or orthographic)
    float speed_ = 1.0f;
    glm::vec3 basisX_{1, 0, 0}, basisZ_{0, 0, 1};  // horizontal axes perpendicular to up_
};

// Sun angles in degrees: azimuth around the up axis, elevation above the horizon. The light
// direction is where light travels, i.e. from the sun down to the scene.
struct SunAngles {
    float azimuth = 0.0f, elevation = 45.0f;
};
SunAngles sunFromDirection(const glm::vec3& lightDirection);
glm::vec3 directionFromSun(const SunAngles& sun);

}  // namespace voltex
