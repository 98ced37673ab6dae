#include "renderer/shadow_lights.h"

#include <cmath>
#include <cstring>

#include "common/errors.h"
#include "shaders/shared/exposure.h"

namespace voltex {

namespace {
uint32_t floatBits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

// Whether light b casts the shadows a did: the same place, size, direction, range and cone.
// Its colour and intensity change what it lights, not what it sees, so they keep the
// visibility history (a dimmed lamp's shadows do not go back to one frame's noise) -- unless
// it goes dark or comes back, which no ray traced in between.
bool sameLight(const gpu::ShadowLight& a, const gpu::ShadowLight& b) {
    return a.positionRadius == b.positionRadius && a.directionAngle == b.directionAngle &&
           a.colorRange.w == b.colorRange.w && a.params.x == b.params.x && a.params.z == b.params.z &&
           a.params.w == b.params.w && (a.params.y & VOLTEX_LIGHT_FLAG_DARK) == (b.params.y & VOLTEX_LIGHT_FLAG_DARK);
}
// Light of this colour times intensity lights nothing: no rays for it (VOLTEX_LIGHT_FLAG_DARK).
uint32_t darkFlag(const glm::vec3& radiance) {
    return glm::any(glm::greaterThan(radiance, glm::vec3(0.0f))) ? 0u : VOLTEX_LIGHT_FLAG_DARK;
}
}  // namespace

bool needsSoftShadows(const DirectionalLight& sun, const std::vector<LocalLight>& locals) {
    return (sun.enabled() && sun.angularDiameter > 0.0f) || !locals.empty();
}

gpu::ShadowLightsUniform packShadowLights(const DirectionalLight& sun, const std::vector<LocalLight>& locals,
                                          const ShadowLightsFrame& frame,
                                          const gpu::ShadowLightsUniform* previous) {
    gpu::ShadowLightsUniform u{};
    uint32_t count = 0;
    auto add = [&](const gpu::ShadowLight& light) {
        if (count == VOLTEX_MAX_SHADOW_LIGHTS)
            throw UserError("the scene has " + std::to_string(locals.size() + (sun.enabled() ? 1 : 0)) +
                            " lights; Voltex shadows at most " + std::to_string(VOLTEX_MAX_SHADOW_LIGHTS));
        u.lights[count] = light;
        const bool unchanged = previous && count < previous->counts.x && sameLight(previous->lights[count], light);
        if (!unchanged) u.lights[count].params.y |= VOLTEX_LIGHT_FLAG_RESET_HISTORY;
        // The light's frames since its history restarted index its samples, so that every
        // history starts at the sample sequence's start (aligned: its first 2^m frames a net,
        // docs/soft_shadows.md, Sampling), not wherever the frame counter happens to be. A view
        // that stops restarts the sequence too: the still frames after it are then one net
        // (beside the moving frames' history, which fades).
        const uint32_t since = unchanged && !frame.viewStopped
                                   ? ((previous->lights[count].params.y >> VOLTEX_LIGHT_FRAMES_SHIFT) + 1u) & 0xFFFFFFu
                                   : 0u;
        uint32_t& flags = u.lights[count].params.y;
        flags = (flags & VOLTEX_LIGHT_FLAGS_MASK) | (since << VOLTEX_LIGHT_FRAMES_SHIFT);
        ++count;
    };
    if (sun.enabled()) {
        gpu::ShadowLight l{};
        // Normalised here and again in the shader, exactly as the hard pass does: a hard sun
        // traces the very rays of the spec's mask.
        l.directionAngle = glm::vec4(glm::normalize(sun.direction), 0.5f * sun.angularDiameter);
        // Lux and candela in the renderer's units (shaders/shared/exposure.h).
        l.colorRange = glm::vec4(sun.color * sun.intensity / float(VOLTEX_NITS_PER_UNIT), 0.0f);
        l.params = {VOLTEX_LIGHT_DIRECTIONAL, darkFlag(glm::vec3(l.colorRange)), 0u, 0u};
        add(l);
    }
    for (const LocalLight& local : locals) {
        gpu::ShadowLight l{};
        l.positionRadius = glm::vec4(local.position, std::max(local.radius, 0.0f));
        const bool spot = local.type == LocalLightType::Spot;
        // Only a spot has an axis. A point light keeps a fixed one, so that one turning on an
        // animated node (its node's -Z, which lights nothing) does not look like a change and
        // restart its history every frame.
        glm::vec3 axis = spot && glm::length(local.direction) > 0.0f ? glm::normalize(local.direction) : glm::vec3(0, -1, 0);
        l.directionAngle = glm::vec4(axis, 0.0f);
        l.colorRange = glm::vec4(local.color * local.intensity / float(VOLTEX_NITS_PER_UNIT), std::max(local.range, 0.0f));
        l.params = {spot ? VOLTEX_LIGHT_SPOT : VOLTEX_LIGHT_POINT, darkFlag(glm::vec3(l.colorRange)),
                    floatBits(spot ? std::cos(local.outerConeAngle) : -1.0f),
                    floatBits(spot ? std::cos(local.innerConeAngle) : -1.0f)};
        add(l);
    }
    u.counts = {count, std::max(frame.samples, 1u), frame.frameIndex, sun.enabled() ? 1u : 0u};
    u.viewport = {frame.width, frame.height, 0u, 0u};
    const float pixelAtUnitDistance = 2.0f * std::tan(0.5f * frame.yfov) / float(std::max(frame.height, 1u));
    u.camera = glm::vec4(frame.eye, pixelAtUnitDistance);
    u.rays = glm::vec4(1e-4f * frame.sceneRadius, frame.sameGeometry ? 1.0f : 0.0f, 0.0f, 0.0f);
    return u;
}

}  // namespace voltex
