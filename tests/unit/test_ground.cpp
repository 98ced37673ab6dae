// The shadow-catcher ground (scene/ground.h): the floor test, the plane, and what
// --ground auto does to every built-in scene (nothing: they have floors) and to a model alone.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <glm/gtc/matrix_transform.hpp>

#include "app/cli.h"
#include "app/demo.h"
#include "reference/embree_reference.h"
#include "scene/ground.h"
#include "temp_dir.h"

namespace voltex {
namespace {

namespace fs = std::filesystem;

// A white box floating on nothing (the generated stand-in for a model without a floor).
Scene boxOnNothing() {
    Scene s;
    s.materials.push_back({});
    Mesh m;
    m.name = "box";
    const glm::vec3 lo{-0.5f, 0.0f, -0.5f}, hi{0.5f, 1.0f, 0.5f};
    auto quad = [&](glm::vec3 o, glm::vec3 u, glm::vec3 v) {
        const glm::vec3 n = glm::normalize(glm::cross(u, v));
        const uint32_t b = uint32_t(m.vertices.size());
        m.vertices.push_back({o, n, {0, 0}});
        m.vertices.push_back({o + u, n, {1, 0}});
        m.vertices.push_back({o + u + v, n, {1, 1}});
        m.vertices.push_back({o + v, n, {0, 1}});
        m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    };
    const glm::vec3 X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};
    quad({lo.x, lo.y, hi.z}, X, Y);
    quad({hi.x, lo.y, hi.z}, -Z, Y);
    quad({hi.x, lo.y, lo.z}, -X, Y);
    quad({lo.x, lo.y, lo.z}, Z, Y);
    quad({lo.x, hi.y, hi.z}, X, -Z);  // top: faces up, but at the top of the bounds
    quad({lo.x, lo.y, lo.z}, X, Z);   // bottom: faces down
    s.meshes.push_back(m);
    s.instances.push_back({0, glm::mat4(1.0f)});
    return s;
}

TEST(Ground, EveryBuiltinSceneHasAFloorSoAutoAddsNothing) {
    for (const std::string& name : builtinSceneNames()) {
        const Scene s = makeBuiltinScene(name);
        const FloorCoverage c = detectFloor(s);
        std::cout << "[ground] " << name << ": floored share " << c.flooredShare << "\n";
        EXPECT_TRUE(c.hasFloor()) << name << ": floored share " << c.flooredShare;
        EXPECT_FALSE(autoGround(s).has_value()) << name;
        const Scene prepared = prepareScene(parseDemoArgs({"--scene", "builtin:" + name}));
        EXPECT_EQ(prepared.meshes.size(), s.meshes.size()) << name;
        EXPECT_EQ(prepared.instances.size(), s.instances.size()) << name;
    }
}

TEST(Ground, ABoxOnNothingGetsAPlaneAtItsBottom) {
    Scene s = boxOnNothing();
    const FloorCoverage c = detectFloor(s);
    EXPECT_FALSE(c.hasFloor()) << c.flooredShare;
    const std::optional<GroundPlane> g = autoGround(s);
    ASSERT_TRUE(g);
    EXPECT_FLOAT_EQ(g->center.y, 0.0f);
    EXPECT_FLOAT_EQ(g->center.x, 0.0f);
    EXPECT_FLOAT_EQ(g->center.z, 0.0f);
    EXPECT_FLOAT_EQ(g->halfSize, 5.0f);
    const size_t meshes = s.meshes.size();
    addGroundPlane(s, *g);
    ASSERT_EQ(s.meshes.size(), meshes + 1);
    const Mesh& plane = s.meshes.back();
    EXPECT_EQ(plane.indices.size(), 16u * 16u * 6u);
    // Every triangle faces +Y (counter-clockwise seen from above).
    for (size_t t = 0; t < plane.indices.size(); t += 3) {
        const glm::vec3 a = plane.vertices[plane.indices[t]].position, b = plane.vertices[plane.indices[t + 1]].position,
                        c2 = plane.vertices[plane.indices[t + 2]].position;
        ASSERT_GT(glm::cross(b - a, c2 - a).y, 0.0f);
    }
    EXPECT_EQ(s.materials[plane.material].roughness, 1.0f);
    // With its ground the scene has a floor: auto never adds a second one.
    EXPECT_TRUE(detectFloor(s).hasFloor());
    const Bounds b = s.bounds();
    EXPECT_FLOAT_EQ(b.min.y, 0.0f);
    EXPECT_FLOAT_EQ(b.min.x, -5.0f);
    EXPECT_FLOAT_EQ(b.max.z, 5.0f);
}

TEST(Ground, ATableTopIsNotAFloorButAFloorUnderItIs) {
    // A slab on a leg: from below, the slab's underside (facing down) comes first.
    Scene s = boxOnNothing();
    s.instances[0].transform = glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 0.05f, 2.0f));
    s.instances.push_back({0, glm::translate(glm::mat4(1.0f), {0.8f, -1.0f, 0.8f}) *
                                  glm::scale(glm::mat4(1.0f), {0.1f, 1.0f, 0.1f})});
    EXPECT_FALSE(detectFloor(s).hasFloor()) << detectFloor(s).flooredShare;
    addGroundPlane(s, {{0.0f, -1.0f, 0.0f}, 1.0f});  // exactly under the footprint
    EXPECT_TRUE(detectFloor(s).hasFloor()) << detectFloor(s).flooredShare;
}

TEST(Ground, DumpInfoCarriesTheGroundToTheReference) {
    const reference::DumpInfo withGround = reference::parseDumpInfo(
        R"({"ground": {"center": [1.5, -0.25, 3.0000002], "half_size": 12.345678}})", "t.json");
    ASSERT_TRUE(withGround.ground);
    EXPECT_EQ(withGround.ground->center, glm::vec3(1.5f, -0.25f, 3.0000002f));
    EXPECT_EQ(withGround.ground->halfSize, 12.345678f);
    EXPECT_FALSE(reference::parseDumpInfo(R"({"ground": null})", "t.json").ground);
    EXPECT_FALSE(reference::parseDumpInfo(R"({})", "t.json").ground);
    for (const char* bad : {R"({"ground": 3})", R"({"ground": {"half_size": 1}})",
                            R"({"ground": {"center": [0, 0, 0], "half_size": -1}})",
                            R"({"ground": {"center": [0, 0], "half_size": 1}})"})
        EXPECT_THROW(reference::parseDumpInfo(bad, "t.json"), std::runtime_error) << bad;
}

// The Sweet Home 3D couch (issue 11): a model alone, so auto adds a ground.
TEST(Ground, TheSweetHomeCouchGetsAGround) {
    const fs::path archive = "/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f";
    if (!fs::exists(archive)) GTEST_SKIP() << archive << " is not installed (sweethome3d-furniture)";
    TempDir dir("ground_couch");
    const std::string cmd = "unzip -q -o '" + archive.string() + "' 'blendswap-cc-0/couch2/*' -d '" +
                            dir.path().string() + "' 2>/dev/null";
    const fs::path obj = dir.path() / "blendswap-cc-0/couch2/couch2.obj";
    if (std::system(cmd.c_str()) != 0 || !fs::exists(obj)) GTEST_SKIP() << "cannot unzip";
    const Scene couch = loadScene(obj.string());
    const FloorCoverage c = detectFloor(couch);
    std::cout << "[ground] couch2: floored share " << c.flooredShare << "\n";
    EXPECT_FALSE(c.hasFloor()) << c.flooredShare;
    std::optional<GroundPlane> g;
    const Scene prepared = prepareScene(parseDemoArgs({"--scene", obj.string()}), &g);
    ASSERT_TRUE(g);
    EXPECT_EQ(prepared.instances.size(), couch.instances.size() + 1);
    EXPECT_FLOAT_EQ(g->center.y, couch.bounds().min.y);
    EXPECT_EQ(prepareScene(parseDemoArgs({"--scene", obj.string(), "--ground", "off"})).instances.size(),
              couch.instances.size());
    // on: a plane even under a scene with a floor.
    EXPECT_EQ(prepareScene(parseDemoArgs({"--scene", "builtin:contact", "--ground", "on"})).instances.size(),
              makeBuiltinScene("contact").instances.size() + 1);
}

}  // namespace
}  // namespace voltex
