// Built-in scenes, generated in code so the demo and the tests need no files.
//
//  default    ground, pillars, an overhang (slab on two pillars) that shades the world
//             origin, a thin fence, a sphere; a sun that makes every shadow obvious
//  instances  many instances of three meshes with rotations and non-uniform scales
//  terrain    a low-poly smooth-shaded heightfield under a sun 8 degrees above the horizon
//  thin       slats and wires (a few cm) over a floor: thin occluders that BVHs must not miss
//  contact    a box resting on a floor with no gap, seen close up: soft shadows must harden to
//             nothing where the box meets the floor (contact hardening)
//  room       an open-top room (floor, three walls) with boxes and pillars lit by 10 point and
//             spot lights of different sizes, ranges and colours, and no sun
//  room32     the same room under a grid of 32 point and spot lights (the many-lights benchmark)
//  fence      alpha-tested shadows (issue 11): a 4 m fence card (one quad, MASK, a procedural
//             RGBA texture of slats, rails and knot holes repeated 4x by KHR_texture_transform)
//             and six leaf cards (MASK, sampled from TEXCOORD_1, COLOR_0 alpha fading across
//             each card) over a floor, sun 30 degrees up
//  fence8     the same under a sun 8 degrees above the horizon (long, stretched shadows)
//  fence_blend the fence as BLEND with a nearest-filtered texture of alpha 0.7 (slats), 0.3
//             (gaps) and 0.45 (holes): its shadow is the coverage thresholded at 0.5
//  fence_opaque the fence scene with every material OPAQUE (the cost benchmark's baseline)
#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene.h"

namespace voltex {
namespace {

constexpr float kPi = 3.14159265358979f;

uint32_t addMaterial(Scene& s, glm::vec3 color, float roughness, float metallic = 0.0f) {
    Material m;
    m.baseColorFactor = glm::vec4(color, 1.0f);
    m.roughness = roughness;
    m.metallic = metallic;
    s.materials.push_back(m);
    return uint32_t(s.materials.size() - 1);
}

uint32_t addMesh(Scene& s, Mesh mesh) {
    s.meshes.push_back(std::move(mesh));
    return uint32_t(s.meshes.size() - 1);
}

void addInstance(Scene& s, uint32_t mesh, const glm::mat4& t) { s.instances.push_back({mesh, t}); }

glm::mat4 trs(glm::vec3 t, glm::vec3 scale, float yawDeg = 0.0f, glm::vec3 axis = {0, 1, 0}) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
    m = glm::rotate(m, glm::radians(yawDeg), axis);
    return glm::scale(m, scale);
}

void quad(Mesh& m, glm::vec3 o, glm::vec3 u, glm::vec3 v) {
    glm::vec3 n = glm::normalize(glm::cross(u, v));
    uint32_t b = uint32_t(m.vertices.size());
    m.vertices.push_back({o, n, {0, 0}});
    m.vertices.push_back({o + u, n, {1, 0}});
    m.vertices.push_back({o + u + v, n, {1, 1}});
    m.vertices.push_back({o + v, n, {0, 1}});
    m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
}

// Unit cube centred at the origin, flat-shaded, counter-clockwise outward faces.
Mesh makeCube(uint32_t material) {
    Mesh m;
    m.name = "cube";
    m.material = material;
    const glm::vec3 X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};
    quad(m, glm::vec3(-0.5f, -0.5f, 0.5f), X, Y);   // +Z
    quad(m, glm::vec3(0.5f, -0.5f, 0.5f), -Z, Y);   // +X
    quad(m, glm::vec3(0.5f, -0.5f, -0.5f), -X, Y);  // -Z
    quad(m, glm::vec3(-0.5f, -0.5f, -0.5f), Z, Y);  // -X
    quad(m, glm::vec3(-0.5f, 0.5f, 0.5f), X, -Z);   // +Y
    quad(m, glm::vec3(-0.5f, -0.5f, -0.5f), X, Z);  // -Y
    return m;
}

Mesh makeGround(uint32_t material, float half) {
    Mesh m;
    m.name = "ground";
    m.material = material;
    // A grid rather than one quad keeps raster interpolation error small on big grounds.
    const int n = 8;
    float step = 2.0f * half / n;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            quad(m, {-half + i * step, 0.0f, -half + (j + 1) * step}, {step, 0, 0}, {0, 0, -step});
    return m;
}

Mesh makeSphere(uint32_t material, int slices = 48, int stacks = 24) {
    Mesh m;
    m.name = "sphere";
    m.material = material;
    for (int j = 0; j <= stacks; ++j) {
        float v = float(j) / stacks, theta = v * kPi;
        for (int i = 0; i <= slices; ++i) {
            float u = float(i) / slices, phi = u * 2.0f * kPi;
            glm::vec3 n{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
            m.vertices.push_back({n * 0.5f, n, {u, v}});
        }
    }
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) {
            uint32_t a = j * (slices + 1) + i, b = a + slices + 1;
            m.indices.insert(m.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
        }
    return m;
}

// Cylinder of radius 0.5 along Y from -0.5 to 0.5, capped.
Mesh makeCylinder(uint32_t material, int segments = 16) {
    Mesh m;
    m.name = "cylinder";
    m.material = material;
    for (int i = 0; i <= segments; ++i) {
        float a = 2.0f * kPi * i / segments;
        glm::vec3 n{std::cos(a), 0.0f, -std::sin(a)};
        m.vertices.push_back({n * 0.5f + glm::vec3(0, -0.5f, 0), n, {float(i) / segments, 0}});
        m.vertices.push_back({n * 0.5f + glm::vec3(0, 0.5f, 0), n, {float(i) / segments, 1}});
    }
    for (int i = 0; i < segments; ++i) {
        uint32_t a = 2 * i;
        m.indices.insert(m.indices.end(), {a, a + 2, a + 1, a + 1, a + 2, a + 3});
    }
    for (int cap = 0; cap < 2; ++cap) {
        float y = cap ? 0.5f : -0.5f;
        glm::vec3 n{0, cap ? 1.0f : -1.0f, 0};
        uint32_t centre = uint32_t(m.vertices.size());
        m.vertices.push_back({{0, y, 0}, n, {0.5f, 0.5f}});
        for (int i = 0; i <= segments; ++i) {
            float a = 2.0f * kPi * i / segments;
            m.vertices.push_back({{0.5f * std::cos(a), y, -0.5f * std::sin(a)}, n, {0, 0}});
        }
        for (int i = 0; i < segments; ++i) {
            uint32_t a = centre + 1 + i;
            if (cap) m.indices.insert(m.indices.end(), {centre, a, a + 1});
            else m.indices.insert(m.indices.end(), {centre, a + 1, a});
        }
    }
    return m;
}

Scene makeDefault() {
    Scene s;
    s.name = "default";
    uint32_t groundMat = addMaterial(s, {0.58f, 0.56f, 0.52f}, 0.9f);
    uint32_t stoneMat = addMaterial(s, {0.75f, 0.30f, 0.22f}, 0.6f);
    uint32_t slabMat = addMaterial(s, {0.30f, 0.45f, 0.70f}, 0.5f);
    uint32_t fenceMat = addMaterial(s, {0.55f, 0.42f, 0.28f}, 0.8f);
    uint32_t sphereMat = addMaterial(s, {0.90f, 0.80f, 0.30f}, 0.25f, 1.0f);

    uint32_t ground = addMesh(s, makeGround(groundMat, 12.0f));
    uint32_t cube = addMesh(s, makeCube(stoneMat));
    uint32_t slab = addMesh(s, makeCube(slabMat));
    uint32_t post = addMesh(s, makeCube(fenceMat));
    uint32_t sphere = addMesh(s, makeSphere(sphereMat));

    addInstance(s, ground, glm::mat4(1.0f));
    // Pillars.
    addInstance(s, cube, trs({-4.0f, 1.5f, -2.5f}, {1.0f, 3.0f, 1.0f}));
    addInstance(s, cube, trs({-1.5f, 0.6f, -4.0f}, {1.2f, 1.2f, 1.2f}, 30.0f));
    addInstance(s, cube, trs({3.5f, 1.0f, -3.0f}, {0.8f, 2.0f, 0.8f}, 15.0f));
    // Overhang: a slab on two pillars whose shadow covers the world origin.
    addInstance(s, cube, trs({0.9f, 0.9f, -0.6f}, {0.4f, 1.8f, 0.4f}));
    addInstance(s, cube, trs({3.5f, 0.9f, -0.6f}, {0.4f, 1.8f, 0.4f}));
    addInstance(s, slab, trs({2.2f, 1.95f, -0.6f}, {3.2f, 0.3f, 2.0f}));
    // Fence: thin posts and two rails (5 cm and 4 cm thick).
    for (int i = 0; i < 9; ++i)
        addInstance(s, post, trs({-6.0f + i * 0.5f, 0.5f, 3.5f}, {0.05f, 1.0f, 0.05f}));
    addInstance(s, post, trs({-4.0f, 0.85f, 3.5f}, {4.2f, 0.04f, 0.04f}));
    addInstance(s, post, trs({-4.0f, 0.45f, 3.5f}, {4.2f, 0.04f, 0.04f}));
    // Sphere.
    addInstance(s, sphere, trs({4.0f, 1.0f, 2.0f}, glm::vec3(2.0f)));

    s.camera.eye = {7.5f, 6.0f, 11.0f};
    s.camera.target = {0.0f, 0.5f, 0.0f};
    s.hasCamera = true;
    // Afternoon sun from the right (about 37 degrees up): long shadows that fall toward the
    // viewer's left, the slab's covering the world origin.
    s.light.direction = glm::normalize(glm::vec3(-0.75f, -0.6f, 0.25f));
    s.light.intensity = DirectionalLight::kDefaultIlluminanceLux;
    s.hasLight = true;
    return s;
}

Scene makeInstances() {
    Scene s;
    s.name = "instances";
    uint32_t groundMat = addMaterial(s, {0.65f, 0.65f, 0.62f}, 0.9f);
    uint32_t a = addMaterial(s, {0.8f, 0.3f, 0.2f}, 0.5f);
    uint32_t b = addMaterial(s, {0.2f, 0.6f, 0.3f}, 0.5f);
    uint32_t c = addMaterial(s, {0.3f, 0.4f, 0.8f}, 0.4f);
    uint32_t ground = addMesh(s, makeGround(groundMat, 14.0f));
    uint32_t meshes[3] = {addMesh(s, makeCube(a)), addMesh(s, makeSphere(b, 24, 12)),
                          addMesh(s, makeCylinder(c, 12))};
    addInstance(s, ground, glm::mat4(1.0f));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    for (int i = 0; i < 160; ++i) {
        glm::vec3 scale{0.2f + 1.2f * u01(rng), 0.2f + 2.0f * u01(rng), 0.2f + 1.2f * u01(rng)};
        glm::vec3 axis = glm::normalize(glm::vec3(u01(rng) - 0.5f, 1.0f, u01(rng) - 0.5f));
        glm::vec3 pos{-11.0f + 22.0f * u01(rng), 0.3f + 2.5f * u01(rng), -11.0f + 22.0f * u01(rng)};
        glm::mat4 t = glm::translate(glm::mat4(1.0f), pos);
        t = glm::rotate(t, u01(rng) * 2.0f * kPi, axis);
        t = glm::scale(t, scale);
        addInstance(s, meshes[i % 3], t);
    }
    s.camera.eye = {12.0f, 11.0f, 16.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.hasCamera = true;
    s.light.direction = glm::normalize(glm::vec3(0.5f, -1.0f, -0.3f));
    s.hasLight = true;
    return s;
}

// Low-poly rolling hills (a 48x48 grid over 40 m) with smooth vertex normals: at a grazing
// sun the smooth normals disagree with the faces, the classic terminator/acne trap.
Scene makeTerrain() {
    Scene s;
    s.name = "terrain";
    uint32_t mat = addMaterial(s, {0.45f, 0.55f, 0.30f}, 0.95f);
    const int n = 48;
    const float size = 40.0f;
    auto height = [](float x, float z) {
        return 1.6f * std::sin(0.21f * x) * std::cos(0.17f * z) + 0.9f * std::sin(0.43f * x + 0.31f * z) +
               0.35f * std::cos(0.9f * z - 0.2f * x);
    };
    Mesh m;
    m.name = "terrain";
    m.material = mat;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            float x = -size / 2 + size * i / n, z = -size / 2 + size * j / n;
            const float e = 0.05f;
            glm::vec3 dx{2 * e, height(x + e, z) - height(x - e, z), 0};
            glm::vec3 dz{0, height(x, z + e) - height(x, z - e), 2 * e};
            glm::vec3 normal = glm::normalize(glm::cross(dz, dx));
            m.vertices.push_back({{x, height(x, z), z}, normal, {float(i) / n, float(j) / n}});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + n + 1;
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    addInstance(s, addMesh(s, std::move(m)), glm::mat4(1.0f));
    s.camera.eye = {-14.0f, 9.0f, 20.0f};
    s.camera.target = {2.0f, 0.0f, 0.0f};
    s.hasCamera = true;
    // 8 degrees above the horizon.
    float elev = glm::radians(8.0f), az = glm::radians(35.0f);
    s.light.direction = -glm::vec3(std::cos(elev) * std::cos(az), std::sin(elev), std::cos(elev) * std::sin(az));
    s.hasLight = true;
    return s;
}

// Slats 2 cm thick with 4 cm gaps, and wires 8 mm across: occluders thinner than a pixel's
// footprint on the floor, which a shadow map resolves poorly and a BVH must not lose.
Scene makeThin() {
    Scene s;
    s.name = "thin";
    uint32_t floorMat = addMaterial(s, {0.8f, 0.8f, 0.78f}, 0.9f);
    uint32_t woodMat = addMaterial(s, {0.6f, 0.45f, 0.3f}, 0.7f);
    uint32_t wireMat = addMaterial(s, {0.3f, 0.3f, 0.32f}, 0.3f, 1.0f);
    uint32_t floor = addMesh(s, makeGround(floorMat, 2.0f));
    uint32_t slat = addMesh(s, makeCube(woodMat));
    uint32_t wire = addMesh(s, makeCylinder(wireMat, 8));
    addInstance(s, floor, glm::mat4(1.0f));
    // A slatted bench top 0.6 m above the floor: 2 cm slats with 4 cm gaps.
    for (int i = 0; i < 20; ++i)
        addInstance(s, slat, trs({-0.6f + i * 0.06f, 0.6f, -0.2f}, {0.02f, 0.02f, 1.2f}));
    // Wires 8 mm across, strung along x at several heights.
    for (int i = 0; i < 6; ++i)
        addInstance(s, wire, trs({0.0f, 0.25f + 0.06f * i, 0.75f + 0.08f * i}, {0.008f, 1.6f, 0.008f},
                                 90.0f, {0, 0, 1}));
    // Low camera: it sees the floor under the bench, where the slats' shadows fall.
    s.camera.eye = {0.2f, 0.5f, 2.1f};
    s.camera.target = {-0.1f, 0.0f, 0.0f};
    s.hasCamera = true;
    s.light.direction = glm::normalize(glm::vec3(0.2f, -1.0f, -0.25f));
    s.hasLight = true;
    return s;
}

// A 1 x 1.5 x 1 m box whose bottom face lies exactly in the floor's plane (y = 0 in float:
// 0.75 - 0.5 * 1.5), so there is no gap for light to pass under it: the shadow's penumbra
// must shrink to zero width along the contact line.
Scene makeContact() {
    Scene s;
    s.name = "contact";
    uint32_t floorMat = addMaterial(s, {0.75f, 0.75f, 0.72f}, 0.9f);
    uint32_t boxMat = addMaterial(s, {0.70f, 0.35f, 0.25f}, 0.6f);
    addInstance(s, addMesh(s, makeGround(floorMat, 10.0f)), glm::mat4(1.0f));
    addInstance(s, addMesh(s, makeCube(boxMat)), trs({0.0f, 0.75f, 0.0f}, {1.0f, 1.5f, 1.0f}));
    // Sun 35 degrees up, travelling toward +x and +z: the shadow falls to the front right, and
    // its two side edges start at the box's front-right and back-left bottom corners.
    const float elev = glm::radians(35.0f);
    const glm::vec3 across = glm::normalize(glm::vec3(0.8f, 0.0f, 0.6f));
    s.light.direction = glm::normalize(across * std::cos(elev) - glm::vec3(0, std::sin(elev), 0));
    s.hasLight = true;
    // Close enough that the contact line spans many pixels, far enough to see each shadow
    // edge from the corner where it starts (no penumbra) to the far end (the widest).
    s.camera.eye = {2.2f, 1.9f, 3.9f};
    s.camera.target = {0.9f, 0.35f, 0.9f};
    s.hasCamera = true;
    return s;
}

// Floor, back and side walls 3 m high, boxes on the floor and two pillars: occluders at
// several distances from lights at several heights. The front and the top are open so that
// one camera sees the whole floor.
void addRoomGeometry(Scene& s) {
    uint32_t floorMat = addMaterial(s, {0.70f, 0.68f, 0.64f}, 0.9f);
    uint32_t wallMat = addMaterial(s, {0.80f, 0.78f, 0.74f}, 0.95f);
    uint32_t boxMat = addMaterial(s, {0.35f, 0.50f, 0.70f}, 0.6f);
    uint32_t pillarMat = addMaterial(s, {0.65f, 0.60f, 0.50f}, 0.7f);
    addInstance(s, addMesh(s, makeGround(floorMat, 6.0f)), glm::mat4(1.0f));
    uint32_t wall = addMesh(s, makeCube(wallMat));
    addInstance(s, wall, trs({0.0f, 1.5f, -3.1f}, {8.4f, 3.0f, 0.2f}));   // back
    addInstance(s, wall, trs({-4.1f, 1.5f, 0.0f}, {0.2f, 3.0f, 6.0f}));   // left
    addInstance(s, wall, trs({4.1f, 1.5f, 0.0f}, {0.2f, 3.0f, 6.0f}));    // right
    uint32_t box = addMesh(s, makeCube(boxMat));
    addInstance(s, box, trs({-1.0f, 0.5f, -1.0f}, {1.0f, 1.0f, 1.0f}, 20.0f));
    addInstance(s, box, trs({1.8f, 0.3f, 0.4f}, {0.8f, 0.6f, 1.2f}, -15.0f));
    addInstance(s, box, trs({-2.6f, 0.2f, 1.2f}, {0.6f, 0.4f, 0.6f}));
    // A shelf: a slab on two posts, 0.9 m up, that overhead lights shadow the floor under.
    addInstance(s, box, trs({1.2f, 0.9f, -2.2f}, {1.8f, 0.08f, 0.6f}));
    addInstance(s, box, trs({0.4f, 0.43f, -2.2f}, {0.08f, 0.86f, 0.5f}));
    addInstance(s, box, trs({2.0f, 0.43f, -2.2f}, {0.08f, 0.86f, 0.5f}));
    uint32_t pillar = addMesh(s, makeCylinder(pillarMat));
    addInstance(s, pillar, trs({0.6f, 1.25f, 1.6f}, {0.5f, 2.5f, 0.5f}));
    addInstance(s, pillar, trs({-2.2f, 1.25f, -1.8f}, {0.4f, 2.5f, 0.4f}));
    s.camera.eye = {0.0f, 6.0f, 9.0f};
    s.camera.target = {0.0f, 0.6f, -0.4f};
    s.hasCamera = true;
    // Lit by its local lights only.
    s.light.intensity = 0.0f;
    s.hasLight = true;
}

constexpr float kCandelaScale = 10000.0f;

LocalLight pointLight(glm::vec3 position, glm::vec3 color, float candela, float range, float radius) {
    LocalLight l;
    l.type = LocalLightType::Point;
    l.position = position;
    l.color = color;
    l.intensity = candela * kCandelaScale;
    l.range = range;
    l.radius = radius;
    return l;
}

LocalLight spotLight(glm::vec3 position, glm::vec3 target, glm::vec3 color, float candela, float range,
                     float radius, float inner, float outer) {
    LocalLight l = pointLight(position, color, candela, range, radius);
    l.type = LocalLightType::Spot;
    l.direction = glm::normalize(target - position);
    l.innerConeAngle = inner;
    l.outerConeAngle = outer;
    return l;
}

// Candela are chosen so that the floor receives, on average, about what a 25 000 lux sun
// (2.5 in the renderer's units of 10^4 lux, i.e. 1.5 at 37 degrees) gives it: a point light
// adds color * intensity * cos / d^2, so a few "candela" 2-3 m away compare with that sun. The
// values below are in units of 10^4 cd (kCandelaScale), the renderer's unit
// (shaders/shared/exposure.h), so the rooms' HDR images are what they were before the units.
Scene makeRoom() {
    Scene s;
    s.name = "room";
    addRoomGeometry(s);
    // Radii from 2 cm (near-hard shadows) to 30 cm (wide penumbrae); ranges 0 (infinite) to 12 m.
    s.localLights = {
        pointLight({-2.8f, 2.4f, -0.9f}, {1.0f, 0.85f, 0.7f}, 9.0f, 0.0f, 0.3f),
        pointLight({2.5f, 2.4f, -1.5f}, {0.7f, 0.8f, 1.0f}, 9.0f, 8.0f, 0.2f),
        pointLight({0.0f, 1.2f, 1.0f}, {1.0f, 1.0f, 1.0f}, 3.0f, 5.0f, 0.02f),
        pointLight({-3.0f, 0.6f, 1.8f}, {1.0f, 0.6f, 0.3f}, 2.5f, 4.0f, 0.05f),
        pointLight({3.0f, 1.5f, 1.5f}, {0.6f, 1.0f, 0.6f}, 4.5f, 0.0f, 0.1f),
        pointLight({0.0f, 2.6f, -2.5f}, {1.0f, 1.0f, 1.0f}, 7.5f, 6.0f, 0.15f),
        spotLight({-3.5f, 2.7f, -2.6f}, {-1.5f, 0.0f, -0.5f}, {1.0f, 0.6f, 0.8f}, 30.0f, 10.0f, 0.05f, 0.3f, 0.5f),
        spotLight({3.5f, 2.7f, -2.6f}, {1.5f, 0.0f, 0.0f}, {0.6f, 0.7f, 1.0f}, 30.0f, 0.0f, 0.08f, 0.25f, 0.45f),
        spotLight({0.0f, 2.8f, 2.0f}, {0.0f, 0.0f, 1.0f}, {1.0f, 0.9f, 0.75f}, 18.0f, 0.0f, 0.03f, 0.4f, 0.7f),
        spotLight({-1.5f, 2.0f, 2.5f}, {-1.0f, 0.0f, -1.0f}, {1.0f, 1.0f, 0.6f}, 15.0f, 12.0f, 0.25f, 0.1f, 0.35f),
    };
    return s;
}

// An 8 x 4 grid of lights 2.7 m up (above the pillars), points and down-facing spots alternating, cycling through
// radii, ranges and colours; each dimmer than the room's so that the floor is lit alike.
Scene makeRoom32() {
    Scene s;
    s.name = "room32";
    addRoomGeometry(s);
    const glm::vec3 colors[] = {{1.0f, 0.85f, 0.7f}, {0.7f, 0.8f, 1.0f}, {1.0f, 0.6f, 0.8f},
                                {0.6f, 1.0f, 0.6f},  {1.0f, 1.0f, 1.0f}, {1.0f, 0.9f, 0.5f}};
    const float radii[] = {0.02f, 0.05f, 0.1f, 0.2f, 0.3f};
    const float ranges[] = {0.0f, 3.0f, 5.0f, 8.0f};
    for (int i = 0; i < 32; ++i) {
        const glm::vec3 p{-3.5f + float(i % 8), 2.7f, -2.25f + 1.5f * float(i / 8)};
        const glm::vec3 color = colors[i % 6];
        const float range = ranges[i % 4], radius = radii[i % 5];
        if (i % 2 == 0)
            s.localLights.push_back(pointLight(p, color, 3.0f, range, radius));
        else
            s.localLights.push_back(
                spotLight(p, p + glm::vec3(0.0f, -2.7f, 0.3f), color, 6.0f, range, radius, 0.35f, 0.75f));
    }
    return s;
}


// ---- Alpha-tested cards (issue 11). Textures are generated here so the CPU reference
// (which rebuilds the scene from its name) samples the very same texels.

// One period of the fence (128 x 128 texels = 1 m wide, the card's height): three vertical
// slats 25 texels wide with 18-texel gaps, two horizontal rails, and a round knot hole in
// each slat between the rails. `slat`, `gap`, `hole` are the alpha values (0-255).
Texture makeFenceTexture(uint8_t slat, uint8_t gap, uint8_t hole) {
    const uint32_t n = 128;
    Texture t;
    t.width = t.height = n;
    t.rgba.resize(size_t(n) * n * 4);
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            const uint32_t column = x % 43;  // 3 periods of 43 texels (the last one 42)
            const bool inSlat = column < 25;
            const bool rail = (y >= 18 && y < 30) || (y >= 98 && y < 110);
            const float cx = float(x - column) + 12.5f, cy = 64.0f;
            const float dx = float(x) + 0.5f - cx, dy = float(y) + 0.5f - cy;
            const bool inHole = inSlat && dx * dx + dy * dy < 9.5f * 9.5f;
            uint8_t a = rail ? slat : inSlat ? (inHole ? hole : slat) : gap;
            // Wood grain in the colour (alpha carries the shape).
            const uint8_t g = uint8_t(150 + 40 * std::sin(0.7f * float(x) + 0.05f * float(y)));
            uint8_t* p = &t.rgba[(size_t(y) * n + x) * 4];
            p[0] = g;
            p[1] = uint8_t(g * 0.75f);
            p[2] = uint8_t(g * 0.5f);
            p[3] = a;
        }
    return t;
}

// A leaf: an asymmetric blade (wider toward +u, a notch cut near the tip at high v) so a
// mirrored or swapped texture coordinate would cast a visibly different shadow.
Texture makeLeafTexture() {
    const uint32_t n = 64;
    Texture t;
    t.width = t.height = n;
    t.rgba.resize(size_t(n) * n * 4);
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            const float u = (float(x) + 0.5f) / n, v = (float(y) + 0.5f) / n;
            // Blade half-width along v, offset toward +u.
            const float half = 0.42f * std::sin(kPi * v) * (0.6f + 0.4f * v);
            const float centre = 0.5f + 0.1f * v;
            bool inside = std::abs(u - centre) < half;
            if (v > 0.7f && v < 0.8f && u > centre) inside = false;  // the notch
            uint8_t* p = &t.rgba[(size_t(y) * n + x) * 4];
            p[0] = 60;
            p[1] = uint8_t(120 + 60 * v);
            p[2] = 40;
            p[3] = inside ? 255 : 0;
        }
    return t;
}

enum class FenceVariant { Mask, Sun8, Blend, Opaque };

Scene makeFence(FenceVariant variant) {
    Scene s;
    s.name = variant == FenceVariant::Sun8    ? "fence8"
             : variant == FenceVariant::Blend ? "fence_blend"
             : variant == FenceVariant::Opaque ? "fence_opaque"
                                               : "fence";
    uint32_t floorMat = addMaterial(s, {0.80f, 0.80f, 0.78f}, 0.9f);
    const bool blend = variant == FenceVariant::Blend;
    const bool opaque = variant == FenceVariant::Opaque;
    s.textures.push_back(blend ? makeFenceTexture(179, 77, 115) : makeFenceTexture(255, 0, 0));
    s.textures.push_back(makeLeafTexture());
    for (Texture& t : s.textures) t.colorSpace = ColorSpace::Srgb;

    Material fence;
    fence.name = "fence";
    fence.baseColorFactor = {0.9f, 0.9f, 0.9f, 1.0f};
    fence.roughness = 0.8f;
    fence.baseColorTexture.texture = 0;
    fence.baseColorTexture.transform.scale = {4.0f, 1.0f};  // 4 periods over the 4 m card
    fence.baseColorTexture.sampler.wrapS = TextureWrap::Repeat;
    fence.baseColorTexture.sampler.wrapT = TextureWrap::ClampToEdge;
    if (blend) {
        fence.baseColorTexture.sampler.magFilter = TextureFilter::Nearest;
        fence.baseColorTexture.sampler.minFilter = TextureFilter::Nearest;
    }
    fence.alphaMode = opaque ? AlphaMode::Opaque : blend ? AlphaMode::Blend : AlphaMode::Mask;
    fence.alphaCutoff = 0.5f;
    s.materials.push_back(fence);
    const uint32_t fenceMat = uint32_t(s.materials.size() - 1);

    Material leaf;
    leaf.name = "leaf";
    leaf.baseColorFactor = {1.0f, 1.0f, 1.0f, 0.9f};  // factor alpha multiplies texture alpha
    leaf.roughness = 0.6f;
    leaf.baseColorTexture.texture = 1;
    leaf.baseColorTexture.texCoord = 1;
    leaf.baseColorTexture.sampler.wrapS = leaf.baseColorTexture.sampler.wrapT = TextureWrap::ClampToEdge;
    leaf.alphaMode = opaque ? AlphaMode::Opaque : AlphaMode::Mask;
    leaf.alphaCutoff = 0.4f;
    s.materials.push_back(leaf);
    const uint32_t leafMat = uint32_t(s.materials.size() - 1);

    addInstance(s, addMesh(s, makeGround(floorMat, 14.0f)), glm::mat4(1.0f));

    // The fence card: x from -2 to 2, y from 0.1 to 1.3 m (a gap under it), in the plane z = 0.
    Mesh card;
    card.name = "fence card";
    card.material = fenceMat;
    quad(card, {-2.0f, 0.1f, 0.0f}, {4.0f, 0.0f, 0.0f}, {0.0f, 1.2f, 0.0f});
    addInstance(s, addMesh(s, std::move(card)), glm::mat4(1.0f));

    // Leaf cards: uv1 mirrors uv0 in u (the texture is sampled through TEXCOORD_1), and
    // COLOR_0's alpha fades from 1 at u = 0 to 0.1 at u = 1: with the factor's 0.9 the
    // product crosses the 0.4 cutoff inside the blade, so part of each leaf casts no shadow.
    Mesh leafMesh;
    leafMesh.name = "leaf card";
    leafMesh.material = leafMat;
    quad(leafMesh, {-0.3f, 0.0f, -0.3f}, {0.6f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.6f});
    for (const Vertex& v : leafMesh.vertices) {
        VertexAttributes a;
        a.uv1 = {1.0f - v.uv.x, v.uv.y};
        const float alpha = 1.0f - 0.9f * v.uv.x;
        a.color = glm::u16vec4(65535, 65535, 65535, uint16_t(std::lround(alpha * 65535.0f)));
        leafMesh.attributes.push_back(a);
    }
    leafMesh.hasColors = true;
    const uint32_t leafId = addMesh(s, std::move(leafMesh));
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    for (int i = 0; i < 6; ++i) {
        glm::vec3 pos{-1.8f + 0.75f * float(i), 1.8f + 0.4f * u01(rng), -0.8f + 0.4f * u01(rng)};
        glm::mat4 t = glm::translate(glm::mat4(1.0f), pos);
        t = glm::rotate(t, 2.0f * kPi * u01(rng), glm::vec3(0, 1, 0));
        t = glm::rotate(t, 0.5f * (u01(rng) - 0.5f), glm::vec3(1, 0, 0));
        addInstance(s, leafId, t);
    }

    // The sun behind the fence (travelling toward +z, a little toward +x): the shadow falls on
    // the camera's side.
    const float elev = glm::radians(variant == FenceVariant::Sun8 ? 8.0f : 30.0f);
    const glm::vec3 across = glm::normalize(glm::vec3(0.25f, 0.0f, 1.0f));
    s.light.direction = glm::normalize(across * std::cos(elev) - glm::vec3(0, std::sin(elev), 0));
    s.hasLight = true;
    if (variant == FenceVariant::Sun8) {
        // The fence's shadow is 1.3 / tan 8 = 9.2 m long: look down on it from further back.
        s.camera.eye = {1.8f, 6.0f, 13.5f};
        s.camera.target = {1.0f, 0.0f, 4.8f};
    } else {
        s.camera.eye = {1.2f, 3.6f, 6.5f};
        s.camera.target = {0.2f, 0.3f, 1.4f};
    }
    s.hasCamera = true;
    return s;
}

}  // namespace

std::vector<std::string> builtinSceneNames() {
    return {"default", "instances", "terrain", "thin", "contact", "room", "room32",
            "fence", "fence8", "fence_blend", "fence_opaque"};
}

Scene makeBuiltinScene(const std::string& name) {
    if (name == "default") return makeDefault();
    if (name == "instances") return makeInstances();
    if (name == "terrain") return makeTerrain();
    if (name == "thin") return makeThin();
    if (name == "contact") return makeContact();
    if (name == "room") return makeRoom();
    if (name == "room32") return makeRoom32();
    if (name == "fence") return makeFence(FenceVariant::Mask);
    if (name == "fence8") return makeFence(FenceVariant::Sun8);
    if (name == "fence_blend") return makeFence(FenceVariant::Blend);
    if (name == "fence_opaque") return makeFence(FenceVariant::Opaque);
    std::string list;
    for (const std::string& n : builtinSceneNames()) list += (list.empty() ? "" : ", ") + n;
    throw SceneError("builtin:" + name + ": no such built-in scene (available: " + list + ")");
}

}  // namespace voltex
