// The viewer's light and animation controls as pure functions (no GLFW, ImGui or GPU), so
// that the panel and --script share them and the unit tests check them.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "scene/scene.h"

namespace voltex {

// The point/spot lights the renderer gets: the first `count` of `lights` (all if count is
// larger), each with radius `radius` when one is set, else its own.
std::vector<LocalLight> enabledLocalLights(const std::vector<LocalLight>& lights, uint32_t count,
                                           std::optional<float> radius);

// The animation clock one frame later: `time + dt`, looped over `duration` (evaluatePose
// holds the last key past the end; a viewer plays on). 0 for an animation of no length.
float advanceAnimationTime(float time, float dt, float duration);

}  // namespace voltex
