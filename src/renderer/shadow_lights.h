// The frame's shadowed lights as the GPU reads them (shaders/shared/shadow_lights.h): the
// sun first when the scene has one, then the point and spot lights -- the dump's order.
#pragma once

#include <vector>

#include "scene/scene.h"
#include "shaders/shared/shadow_lights.h"

namespace voltex {

struct ShadowLightsFrame {
    uint32_t width = 0, height = 0;
    glm::vec3 eye{0.0f};
    float yfov = 1.0f;
    uint32_t samples = 1;  // per light per pixel
    uint32_t frameIndex = 0;
    // The first still frame after the view moved: every light's sample sequence starts again
    // (its history goes on; ShadowLight.params.y, docs/soft_shadows.md Sampling).
    bool viewStopped = false;
    float sceneRadius = 0.0f;  // half the scene bounds' diagonal (ShadowLightsUniform::rays)
    // Last frame's rays are valid for this frame's geometry (ShadowLightsUniform::rays.y).
    bool sameGeometry = false;
};

// Packs the lights; a light whose packed parameters differ from `previous` (same index) is
// flagged VOLTEX_LIGHT_FLAG_RESET_HISTORY, as is every light when `previous` is null (no
// usable history). Throws UserError when there are more than VOLTEX_MAX_SHADOW_LIGHTS.
gpu::ShadowLightsUniform packShadowLights(const DirectionalLight& sun, const std::vector<LocalLight>& locals,
                                          const ShadowLightsFrame& frame,
                                          const gpu::ShadowLightsUniform* previous);

// True when any light needs the soft path: a sized sun, or any point or spot light (the
// spec's one-ray mask traces the hard sun alone).
bool needsSoftShadows(const DirectionalLight& sun, const std::vector<LocalLight>& locals);

}  // namespace voltex
