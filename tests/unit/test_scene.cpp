// Scene-level operations: bounds, triangle count, transformScene and fitCameraToBounds.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene.h"

namespace voltex {
namespace {

// A unit cube's 8 corners as one mesh with 12 triangles.
Mesh unitCube() {
    Mesh mesh;
    mesh.name = "cube";
    for (int i = 0; i < 8; ++i) {
        glm::vec3 p(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
        mesh.vertices.push_back(Vertex{p, glm::normalize(p - 0.5f), glm::vec2(0.0f)});
    }
    mesh.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                    2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    return mesh;
}

Scene cubeScene() {
    Scene scene;
    scene.meshes.push_back(unitCube());
    scene.materials.push_back(Material{});
    return scene;
}

void expectVec3Near(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(Scene, EmptySceneHasEmptyBounds) {
    Scene scene = cubeScene();  // a mesh but no instance: nothing is drawn
    EXPECT_TRUE(scene.bounds().empty());
    EXPECT_EQ(scene.triangleCount(), 0u);
}

TEST(Scene, BoundsAndTrianglesAreOverInstances) {
    Scene scene = cubeScene();
    scene.instances.push_back(Instance{0, glm::mat4(1.0f)});
    glm::mat4 moved =
        glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(5, 0, 0)), glm::vec3(2, 1, 1));
    scene.instances.push_back(Instance{0, moved});
    EXPECT_EQ(scene.triangleCount(), 24u);
    Bounds b = scene.bounds();
    expectVec3Near(b.min, glm::vec3(0, 0, 0));
    expectVec3Near(b.max, glm::vec3(7, 1, 1));
}

TEST(Scene, RotatedInstanceBoundsAreTight) {
    Scene scene = cubeScene();
    // 45 degrees about Z around the origin: the cube's XY footprint becomes a diamond whose
    // box is exactly [-sqrt(2)/2, sqrt(2)/2] x [0, sqrt(2)], not the box of a rotated box.
    glm::mat4 r = glm::rotate(glm::mat4(1.0f), glm::radians(45.0f), glm::vec3(0, 0, 1));
    scene.instances.push_back(Instance{0, r});
    Bounds b = scene.bounds();
    float h = std::sqrt(2.0f) / 2.0f;
    expectVec3Near(b.min, glm::vec3(-h, 0, 0));
    expectVec3Near(b.max, glm::vec3(h, 2 * h, 1));
}

TEST(Scene, TransformSceneMovesInstancesAndCamera) {
    Scene scene = cubeScene();
    scene.instances.push_back(Instance{0, glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0))});
    scene.camera.eye = glm::vec3(0, 0, 10);
    scene.camera.target = glm::vec3(0, 0, 0);
    glm::vec3 lightBefore = scene.light.direction;
    transformScene(scene, 2.0f, glm::vec3(0, 3, 0));
    Bounds b = scene.bounds();
    expectVec3Near(b.min, glm::vec3(2, 3, 0));  // world = T * (translate(1,0,0) * cube)
    expectVec3Near(b.max, glm::vec3(4, 5, 2));
    expectVec3Near(scene.camera.eye, glm::vec3(0, 3, 20));
    expectVec3Near(scene.camera.target, glm::vec3(0, 3, 0));
    expectVec3Near(scene.light.direction, lightBefore);
}

TEST(Scene, FitCameraFramesBoundingSphere) {
    Scene scene = cubeScene();
    scene.instances.push_back(Instance{0, glm::scale(glm::mat4(1.0f), glm::vec3(10.0f))});
    fitCameraToBounds(scene);
    Bounds b = scene.bounds();
    expectVec3Near(scene.camera.target, b.center());
    glm::vec3 toEye = scene.camera.eye - scene.camera.target;
    // From the front (+Z), above (+Y), and just far enough for the sphere to fill the fov.
    EXPECT_GT(toEye.z, 0.0f);
    EXPECT_GT(toEye.y, 0.0f);
    EXPECT_NEAR(glm::length(toEye) * std::sin(scene.camera.yfov / 2.0f), b.radius(), 1e-3f);
    EXPECT_NEAR(scene.camera.yfov, glm::radians(50.0f), 1e-6f);
    EXPECT_FALSE(scene.hasCamera);
}

TEST(Scene, FitCameraKeepsFileCamera) {
    Scene scene = cubeScene();
    scene.instances.push_back(Instance{0, glm::mat4(1.0f)});
    scene.hasCamera = true;
    scene.camera.eye = glm::vec3(7, 8, 9);
    fitCameraToBounds(scene);
    expectVec3Near(scene.camera.eye, glm::vec3(7, 8, 9));
}

}  // namespace
}  // namespace voltex
