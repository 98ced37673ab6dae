// Scene-level operations: bounds, triangle count, transformScene, rotateZUpToYUp,
// fitCameraToBounds, and the camera's view and projection matrices.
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

TEST(Scene, FitCameraUsesTheScenesFieldOfView) {
    Scene scene = cubeScene();
    scene.instances.push_back(Instance{0, glm::mat4(1.0f)});
    scene.camera.yfov = glm::radians(20.0f);
    scene.camera.projection = Projection::Orthographic;
    fitCameraToBounds(scene);
    EXPECT_EQ(scene.camera.projection, Projection::Perspective);
    EXPECT_NEAR(scene.camera.yfov, glm::radians(20.0f), 1e-6f);
    const Bounds b = scene.bounds();
    EXPECT_NEAR(glm::length(scene.camera.eye - b.center()) * std::sin(glm::radians(10.0f)), b.radius(), 1e-3f);
}

TEST(Scene, RotateZUpMakesPlusZPlusYAndKeepsWhatTheFileDidNotGive) {
    Scene scene = cubeScene();
    scene.instances.push_back(Instance{0, glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 5))});
    scene.hasCamera = true;
    scene.camera.eye = glm::vec3(0, -10, 2);  // a Z-up file's camera, looking along +Y
    scene.camera.target = glm::vec3(0, 0, 2);
    scene.camera.up = glm::vec3(0, 0, 1);
    scene.localLights.push_back(LocalLight{});
    scene.localLights[0].position = glm::vec3(1, 2, 3);
    scene.localLights[0].direction = glm::vec3(0, 0, -1);
    const glm::vec3 defaultSun = scene.light.direction;  // hasLight false: the renderer's, Y-up
    rotateZUpToYUp(scene);
    const Bounds b = scene.bounds();  // cube [0,1]^3 at z 5..6 -> y 5..6, z -1..0
    expectVec3Near(b.min, glm::vec3(0, 5, -1));
    expectVec3Near(b.max, glm::vec3(1, 6, 0));
    expectVec3Near(scene.camera.eye, glm::vec3(0, 2, 10));
    expectVec3Near(scene.camera.target, glm::vec3(0, 2, 0));
    expectVec3Near(scene.camera.up, glm::vec3(0, 1, 0));
    expectVec3Near(scene.localLights[0].position, glm::vec3(1, 3, -2));
    expectVec3Near(scene.localLights[0].direction, glm::vec3(0, -1, 0));
    expectVec3Near(scene.light.direction, defaultSun);
    expectVec3Near(glm::vec3(scene.rootTransform * glm::vec4(0, 0, 1, 0)), glm::vec3(0, 1, 0));
    // The file's own sun turns with the file.
    scene.hasLight = true;
    scene.light.direction = glm::vec3(0, 0, -1);
    rotateZUpToYUp(scene);
    expectVec3Near(scene.light.direction, glm::vec3(0, -1, 0));
}

// Where `world` lands in the image: x, y in -1..1 (y down, Vulkan) and depth 0..1.
glm::vec3 project(const Camera& c, const glm::vec3& world, float aspect = 1.0f) {
    glm::vec4 clip = c.projectionMatrix(aspect, 0.1f, 100.0f) * c.view() * glm::vec4(world, 1.0f);
    return glm::vec3(clip) / clip.w;
}

TEST(Camera, StraightDownAndUpViewsAreNotDegenerate) {
    Camera down;
    down.eye = glm::vec3(0, 150, 0);  // --camera 0,150,0,0,30,0
    down.target = glm::vec3(0, 30, 0);
    const glm::mat4 view = down.view();
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) ASSERT_TRUE(std::isfinite(view[c][r]));
    const glm::vec3 centre = project(down, glm::vec3(0, 0, 0));
    EXPECT_NEAR(centre.x, 0.0f, 1e-5f);
    EXPECT_NEAR(centre.y, 0.0f, 1e-5f);
    // Like a camera facing -Z that pitched down: -Z is the top of the image (y < 0), +X right.
    EXPECT_LT(project(down, glm::vec3(0, 0, -10)).y, -0.01f);
    EXPECT_GT(project(down, glm::vec3(10, 0, 0)).x, 0.01f);
    Camera up = down;
    up.eye = glm::vec3(0, -150, 0);
    up.target = glm::vec3(0, 0, 0);
    EXPECT_LT(project(up, glm::vec3(0, 10, 10)).y, -0.01f);  // +Z is the top when looking up
    EXPECT_GT(project(up, glm::vec3(10, 10, 0)).x, 0.01f);
    // Any other view keeps its up exactly as lookAt has it.
    Camera tilted = down;
    tilted.eye = glm::vec3(0.5f, 150, 0);
    const glm::mat4 expected = glm::lookAt(tilted.eye, tilted.target, tilted.up);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_FLOAT_EQ(tilted.view()[c][r], expected[c][r]);
}

TEST(Camera, OrthographicProjectionSpansYmagAndTheAspect) {
    Camera c;
    c.eye = glm::vec3(0, 0, 10);
    c.target = glm::vec3(0);
    c.projection = Projection::Orthographic;
    c.ymag = 4.0f;
    c.xmag = 99.0f;  // the width follows the image's aspect, not xmag
    EXPECT_NEAR(project(c, glm::vec3(0, 4, 0), 2.0f).y, -1.0f, 1e-5f);
    EXPECT_NEAR(project(c, glm::vec3(8, 0, 0), 2.0f).x, 1.0f, 1e-5f);
    // Parallel rays: the same point nearer or farther lands on the same pixel.
    EXPECT_NEAR(project(c, glm::vec3(2, 1, 5), 2.0f).x, project(c, glm::vec3(2, 1, -50), 2.0f).x, 1e-5f);
    EXPECT_LT(project(c, glm::vec3(0, 0, 5), 2.0f).z, project(c, glm::vec3(0, 0, -5), 2.0f).z);
    c.projection = Projection::Perspective;
    EXPECT_GT(std::abs(project(c, glm::vec3(2, 1, 5), 2.0f).x - project(c, glm::vec3(2, 1, -50), 2.0f).x), 0.1f);
}

}  // namespace
}  // namespace voltex
