// The frame's light list as the soft shadow pass, the denoiser and lighting read it.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "common/errors.h"
#include "renderer/shadow_lights.h"

namespace voltex {
namespace {

float bitsToFloat(uint32_t u) {
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
}

ShadowLightsFrame frame() {
    ShadowLightsFrame f;
    f.width = 640;
    f.height = 360;
    f.yfov = glm::radians(60.0f);
    f.samples = 2;
    f.frameIndex = 7;
    return f;
}

TEST(ShadowLights, SunFirstThenLocalLightsInOrder) {
    DirectionalLight sun;
    sun.direction = {0.0f, -2.0f, 0.0f};
    sun.angularDiameter = glm::radians(1.0f);
    LocalLight spot;
    spot.type = LocalLightType::Spot;
    spot.position = {1, 2, 3};
    spot.direction = {0, 0, -5};
    spot.radius = 0.1f;
    spot.range = 4.0f;
    spot.innerConeAngle = 0.2f;
    spot.outerConeAngle = 0.5f;
    spot.intensity = 10.0f;
    LocalLight point;
    point.position = {4, 5, 6};
    const gpu::ShadowLightsUniform u = packShadowLights(sun, {spot, point}, frame(), nullptr);
    EXPECT_EQ(u.counts, glm::uvec4(3, 2, 7, 1));
    EXPECT_EQ(u.viewport.x, 640u);
    EXPECT_NEAR(u.camera.w, 2.0f * std::tan(glm::radians(30.0f)) / 360.0f, 1e-9f);
    EXPECT_EQ(u.lights[0].params.x, VOLTEX_LIGHT_DIRECTIONAL);
    EXPECT_EQ(glm::vec3(u.lights[0].directionAngle), glm::vec3(0, -1, 0));
    EXPECT_FLOAT_EQ(u.lights[0].directionAngle.w, glm::radians(0.5f));  // half the diameter
    EXPECT_EQ(u.lights[1].params.x, VOLTEX_LIGHT_SPOT);
    EXPECT_EQ(glm::vec3(u.lights[1].positionRadius), spot.position);
    EXPECT_FLOAT_EQ(u.lights[1].positionRadius.w, 0.1f);
    EXPECT_EQ(glm::vec3(u.lights[1].directionAngle), glm::vec3(0, 0, -1));
    EXPECT_FLOAT_EQ(u.lights[1].colorRange.x, 10.0f / 10000.0f);  // candela in the renderer's 10^4 units
    EXPECT_FLOAT_EQ(u.lights[1].colorRange.w, 4.0f);
    EXPECT_FLOAT_EQ(bitsToFloat(u.lights[1].params.z), std::cos(0.5f));
    EXPECT_FLOAT_EQ(bitsToFloat(u.lights[1].params.w), std::cos(0.2f));
    EXPECT_EQ(u.lights[2].params.x, VOLTEX_LIGHT_POINT);
    // No previous frame: every light starts its history again.
    for (uint32_t i = 0; i < 3; ++i) EXPECT_TRUE(u.lights[i].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY) << i;
}

TEST(ShadowLights, OnlyChangedLightsResetTheirHistory) {
    DirectionalLight sun;
    LocalLight a, b;
    a.position = {1, 0, 0};
    b.position = {2, 0, 0};
    const gpu::ShadowLightsUniform first = packShadowLights(sun, {a, b}, frame(), nullptr);
    ShadowLightsFrame next = frame();
    next.frameIndex = 8;  // the sequence and the camera may change freely
    next.eye = {5, 5, 5};
    const gpu::ShadowLightsUniform same = packShadowLights(sun, {a, b}, next, &first);
    for (uint32_t i = 0; i < 3; ++i) EXPECT_FALSE(same.lights[i].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY) << i;
    b.radius = 0.2f;
    const gpu::ShadowLightsUniform moved = packShadowLights(sun, {a, b}, next, &same);
    EXPECT_FALSE(moved.lights[1].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY);
    EXPECT_TRUE(moved.lights[2].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY);

    // What does not change the shadows keeps the history: a point light turned on its node
    // (its direction lights nothing), a light dimmed or tinted. A spot turned, or a range
    // changed, restarts it.
    a.direction = {1, 0, 0};
    b.intensity = 3.0f;
    b.color = {1, 0.5f, 0.2f};
    const gpu::ShadowLightsUniform kept = packShadowLights(sun, {a, b}, next, &moved);
    for (uint32_t i = 0; i < 3; ++i) EXPECT_FALSE(kept.lights[i].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY) << i;
    EXPECT_EQ(kept.lights[2].params.y >> VOLTEX_LIGHT_FRAMES_SHIFT, 1u) << "its frames go on counting";
    b.range = 5.0f;
    const gpu::ShadowLightsUniform ranged = packShadowLights(sun, {a, b}, next, &kept);
    EXPECT_TRUE(ranged.lights[2].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY);
    LocalLight spot = a;
    spot.type = LocalLightType::Spot;
    const gpu::ShadowLightsUniform aimed = packShadowLights(sun, {spot, b}, next, &ranged);
    spot.direction = {0, -1, 0};
    const gpu::ShadowLightsUniform turned = packShadowLights(sun, {spot, b}, next, &aimed);
    EXPECT_TRUE(turned.lights[1].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY);
}

// A light of colour or intensity 0 lights nothing: it is flagged dark (no pixel traces it),
// keeps its layer, and restarts its history when it goes dark or comes back on -- no ray saw
// the scene for it in between -- but not while it only dims or stays dark.
TEST(ShadowLights, DarkLightsAreFlaggedAndRestartWhenSwitched) {
    DirectionalLight sun;
    LocalLight on, off, black;
    on.position = {1, 0, 0};
    off.position = {2, 0, 0};
    off.intensity = 0.0f;
    black.position = {3, 0, 0};
    black.color = glm::vec3(0.0f);
    const gpu::ShadowLightsUniform first = packShadowLights(sun, {on, off, black}, frame(), nullptr);
    ASSERT_EQ(first.counts.x, 4u);
    EXPECT_FALSE(first.lights[0].params.y & VOLTEX_LIGHT_FLAG_DARK);
    EXPECT_FALSE(first.lights[1].params.y & VOLTEX_LIGHT_FLAG_DARK);
    EXPECT_TRUE(first.lights[2].params.y & VOLTEX_LIGHT_FLAG_DARK);
    EXPECT_TRUE(first.lights[3].params.y & VOLTEX_LIGHT_FLAG_DARK);
    const gpu::ShadowLightsUniform still = packShadowLights(sun, {on, off, black}, frame(), &first);
    for (uint32_t i = 0; i < 4; ++i) EXPECT_FALSE(still.lights[i].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY) << i;
    EXPECT_TRUE(still.lights[2].params.y & VOLTEX_LIGHT_FLAG_DARK) << "flags survive the frame count";
    std::swap(on.intensity, off.intensity);  // one switched off, the other on
    const gpu::ShadowLightsUniform switched = packShadowLights(sun, {on, off, black}, frame(), &still);
    EXPECT_TRUE(switched.lights[1].params.y & VOLTEX_LIGHT_FLAG_DARK);
    EXPECT_FALSE(switched.lights[2].params.y & VOLTEX_LIGHT_FLAG_DARK);
    EXPECT_TRUE(switched.lights[1].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY);
    EXPECT_TRUE(switched.lights[2].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY);
    EXPECT_FALSE(switched.lights[3].params.y & VOLTEX_LIGHT_FLAG_RESET_HISTORY);
    // A sun of colour 0 is dark too (intensity 0 is no sun at all).
    sun.color = glm::vec3(0.0f);
    EXPECT_TRUE(packShadowLights(sun, {}, frame(), nullptr).lights[0].params.y & VOLTEX_LIGHT_FLAG_DARK);
}

TEST(ShadowLights, NoSunMeansLocalLightsFromLayerZero) {
    DirectionalLight off;
    off.intensity = 0.0f;
    LocalLight p;
    const gpu::ShadowLightsUniform u = packShadowLights(off, {p}, frame(), nullptr);
    EXPECT_EQ(u.counts.x, 1u);
    EXPECT_EQ(u.counts.w, 0u);
    EXPECT_EQ(u.lights[0].params.x, VOLTEX_LIGHT_POINT);
}

TEST(ShadowLights, SoftPathOnlyWhereALightHasASizeOrIsLocal) {
    DirectionalLight sun;
    sun.angularDiameter = 0.0f;
    EXPECT_FALSE(needsSoftShadows(sun, {}));
    EXPECT_TRUE(needsSoftShadows(sun, {LocalLight{}}));
    sun.angularDiameter = 0.01f;
    EXPECT_TRUE(needsSoftShadows(sun, {}));
    sun.intensity = 0.0f;  // no sun at all
    EXPECT_FALSE(needsSoftShadows(sun, {}));
}

TEST(ShadowLights, MoreThanTheListHoldsIsAUserError) {
    DirectionalLight sun;
    std::vector<LocalLight> many(VOLTEX_MAX_SHADOW_LIGHTS);
    EXPECT_THROW(packShadowLights(sun, many, frame(), nullptr), UserError);
    many.pop_back();
    EXPECT_NO_THROW(packShadowLights(sun, many, frame(), nullptr));
}

}  // namespace
}  // namespace voltex
