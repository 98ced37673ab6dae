#include "viewer/scene_controls.h"

#include <algorithm>
#include <cmath>

namespace voltex {

std::vector<LocalLight> enabledLocalLights(const std::vector<LocalLight>& lights, uint32_t count,
                                           std::optional<float> radius) {
    std::vector<LocalLight> on(lights.begin(), lights.begin() + std::min<size_t>(count, lights.size()));
    if (radius)
        for (LocalLight& l : on) l.radius = *radius;
    return on;
}

float advanceAnimationTime(float time, float dt, float duration) {
    return duration > 0.0f ? std::fmod(time + dt, duration) : 0.0f;
}

}  // namespace voltex
