// The built-in scenes that issue 10's soft shadows are measured on: what each is for must hold
// in its data (a box that touches the floor, lights clear of the geometry, a lit floor).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene.h"

namespace voltex {
namespace {

Bounds instanceBounds(const Scene& s, const Instance& inst) {
    Bounds b;
    for (const Vertex& v : s.meshes[inst.mesh].vertices) b.grow(glm::vec3(inst.transform * glm::vec4(v.position, 1.0f)));
    return b;
}

// Where a world point lands in the camera's image, x and y in [-1, 1] when it is in view.
glm::vec3 project(const Camera& c, const glm::vec3& p, float aspect = 16.0f / 9.0f) {
    const glm::mat4 vp = glm::perspective(c.yfov, aspect, 0.05f, 100.0f) * glm::lookAt(c.eye, c.target, c.up);
    const glm::vec4 clip = vp * glm::vec4(p, 1.0f);
    return glm::vec3(clip) / clip.w;
}

bool inView(const Camera& c, const glm::vec3& p) {
    const glm::vec3 ndc = project(c, p);
    return std::abs(ndc.x) < 1.0f && std::abs(ndc.y) < 1.0f && ndc.z > -1.0f && ndc.z < 1.0f;
}

// Unshadowed illuminance a floor point (normal +Y) receives from the local lights, with the
// attenuation docs/soft_shadows.md specifies, weighted by the colour's luminance.
float floorIlluminance(const std::vector<LocalLight>& lights, const glm::vec3& p) {
    float e = 0.0f;
    for (const LocalLight& l : lights) {
        const glm::vec3 v = l.position - p;
        const float d = glm::length(v);
        const glm::vec3 toLight = v / d;
        float w = std::max(toLight.y, 0.0f) / (d * d);
        if (l.range > 0.0f) w *= std::clamp(1.0f - std::pow(d / l.range, 4.0f), 0.0f, 1.0f);
        if (l.type == LocalLightType::Spot) {
            const float cosOuter = std::cos(l.outerConeAngle), cosInner = std::cos(l.innerConeAngle);
            const float t = std::clamp((glm::dot(-toLight, l.direction) - cosOuter) / std::max(1e-3f, cosInner - cosOuter),
                                       0.0f, 1.0f);
            w *= t * t;
        }
        e += w * l.intensity * glm::dot(l.color, glm::vec3(0.2126f, 0.7152f, 0.0722f));
    }
    return e;
}

TEST(BuiltinScenes, EveryNameBuilds) {
    for (const std::string& name : builtinSceneNames()) {
        SCOPED_TRACE(name);
        Scene s = makeBuiltinScene(name);
        EXPECT_EQ(s.name, name);
        EXPECT_GT(s.triangleCount(), 0u);
        EXPECT_TRUE(s.hasCamera);
    }
    EXPECT_THROW(makeBuiltinScene("nope"), SceneError);
}

TEST(BuiltinScenes, ContactBoxTouchesTheFloorInView) {
    Scene s = makeBuiltinScene("contact");
    ASSERT_EQ(s.instances.size(), 2u);
    const Bounds floor = instanceBounds(s, s.instances[0]);
    const Bounds box = instanceBounds(s, s.instances[1]);
    EXPECT_EQ(floor.min.y, 0.0f);
    EXPECT_EQ(floor.max.y, 0.0f);
    EXPECT_EQ(box.min.y, 0.0f);  // exactly: no gap for light to pass under the box
    // The sun about 35 degrees up; the bottom corners the shadow's edges start from and the
    // far end of the shadow (the top edge's, 1.5 / tan 35 degrees away) in view.
    EXPECT_TRUE(s.light.enabled());
    EXPECT_NEAR(std::asin(-s.light.direction.y), glm::radians(35.0f), 1e-4f);
    EXPECT_TRUE(inView(s.camera, {box.min.x, 0.0f, box.max.z}));
    EXPECT_TRUE(inView(s.camera, {box.max.x, 0.0f, box.min.z}));
    const glm::vec3 along = glm::normalize(glm::vec3(s.light.direction.x, 0.0f, s.light.direction.z));
    EXPECT_TRUE(inView(s.camera, glm::vec3(box.max.x, 0.0f, box.max.z) + along * (1.5f / std::tan(glm::radians(35.0f)))));
    // Close up: the box fills a good part of the image.
    const glm::vec3 top = project(s.camera, {box.max.x, box.max.y, box.max.z});
    const glm::vec3 bottom = project(s.camera, {box.max.x, 0.0f, box.max.z});
    EXPECT_GT(top.y - bottom.y, 0.5f);  // NDC: a quarter of the image height
}

TEST(BuiltinScenes, RoomsAreLitByLocalLightsClearOfTheGeometry) {
    for (const char* name : {"room", "room32"}) {
        SCOPED_TRACE(name);
        Scene s = makeBuiltinScene(name);
        EXPECT_FALSE(s.light.enabled());  // no sun
        EXPECT_EQ(s.localLights.size(), std::string(name) == "room" ? 10u : 32u);
        size_t points = 0, spots = 0;
        float minRadius = 1e9f, maxRadius = 0.0f;
        for (const LocalLight& l : s.localLights) {
            (l.type == LocalLightType::Spot ? spots : points) += 1;
            minRadius = std::min(minRadius, l.radius);
            maxRadius = std::max(maxRadius, l.radius);
            EXPECT_GT(l.intensity, 0.0f);
            EXPECT_NEAR(glm::length(l.direction), 1.0f, 1e-5f);
            EXPECT_TRUE(l.innerConeAngle >= 0.0f && l.innerConeAngle < l.outerConeAngle &&
                        l.outerConeAngle <= glm::half_pi<float>());
            // A light sphere that cut into an occluder would shadow itself.
            for (const Instance& inst : s.instances) {
                const Bounds b = instanceBounds(s, inst);
                const glm::vec3 nearest = glm::clamp(l.position, b.min, b.max);
                EXPECT_GT(glm::length(l.position - nearest), l.radius) << "light at y " << l.position.y;
            }
            EXPECT_TRUE(inView(s.camera, l.position));
        }
        EXPECT_GT(points, 2u);
        EXPECT_GT(spots, 2u);
        EXPECT_LE(minRadius, 0.02f);
        EXPECT_GE(maxRadius, 0.3f);
        // The floor inside the walls gets on average about what a 25 000 lux sun gives a floor
        // (2.5 * sin(37 degrees) = 1.5 in the renderer's 10^4 lux), and nowhere is it dark.
        float sum = 0.0f, darkest = 1e9f;
        int n = 0;
        for (float x = -3.5f; x <= 3.5f; x += 0.5f)
            for (float z = -2.5f; z <= 2.5f; z += 0.5f) {
                const float e = floorIlluminance(s.localLights, {x, 0.0f, z}) / 10000.0f;
                sum += e;
                darkest = std::min(darkest, e);
                ++n;
            }
        EXPECT_GT(sum / float(n), 1.5f);
        EXPECT_LT(sum / float(n), 4.0f);
        EXPECT_GT(darkest, 0.5f);
        // Every corner of the floor inside the walls is in view.
        for (float x : {-4.0f, 4.0f})
            for (float z : {-3.0f, 3.0f}) EXPECT_TRUE(inView(s.camera, {x, 0.0f, z})) << x << ", " << z;
    }
}

TEST(BuiltinScenes, RoomLightsHaveDifferentRangesAndColours) {
    Scene s = makeBuiltinScene("room");
    bool infinite = false, finite = false, coloured = false;
    for (const LocalLight& l : s.localLights) {
        (l.range == 0.0f ? infinite : finite) = true;
        coloured = coloured || l.color != s.localLights[0].color;
    }
    EXPECT_TRUE(infinite && finite && coloured);
}

}  // namespace
}  // namespace voltex
