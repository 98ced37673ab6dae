#include "bench/workloads.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <meshoptimizer.h>

#include "common/errors.h"

namespace voltex::bench {

namespace fs = std::filesystem;

namespace {

constexpr int kModelGrid = 8;             // 8x8 model instances on the terrain...
constexpr float kGridSize = 40.0f;        // ...over the central 40 m
constexpr float kTerrainSize = 80.0f;     // metres, square, centred at the origin: the frame
                                          // shows terrain to its corners, few sky pixels
constexpr float kModelHeight = 2.5f;      // metres
constexpr uint64_t kMinSeries = 1000, kMaxSeries = 100'000'000;

// Rolling hills, about +-2 m (the shape of the built-in "terrain" scene, softer).
float terrainHeight(float x, float z) {
    return 1.2f * std::sin(0.21f * x) * std::cos(0.17f * z) + 0.6f * std::sin(0.43f * x + 0.31f * z) +
           0.25f * std::cos(0.9f * z - 0.2f * x);
}

// An n x n quad grid (2 n^2 triangles) with analytic smooth normals.
Mesh makeTerrainMesh(uint32_t n) {
    Mesh m;
    m.name = "terrain";
    m.vertices.reserve(size_t(n + 1) * (n + 1));
    m.indices.reserve(size_t(n) * n * 6);
    const float e = 0.01f;
    for (uint32_t j = 0; j <= n; ++j)
        for (uint32_t i = 0; i <= n; ++i) {
            float x = -kTerrainSize / 2 + kTerrainSize * float(i) / float(n);
            float z = -kTerrainSize / 2 + kTerrainSize * float(j) / float(n);
            glm::vec3 dx{2 * e, terrainHeight(x + e, z) - terrainHeight(x - e, z), 0};
            glm::vec3 dz{0, terrainHeight(x, z + e) - terrainHeight(x, z - e), 2 * e};
            m.vertices.push_back({{x, terrainHeight(x, z), z}, glm::normalize(glm::cross(dz, dx)),
                                  {float(i) / float(n), float(j) / float(n)}});
        }
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + n + 1;
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    return m;
}

// The model file as one welded mesh in object space, scaled to kModelHeight with its base
// centred on the origin, so instances can stand on the terrain.
Mesh loadModel(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw UserError("the triangle series needs the model " + path.string() +
                        " (Debian package glmark2-data; or pass --model FILE.obj)", 2);
    Scene s = loadScene(path.string());
    Mesh merged;
    merged.name = path.filename().string();
    for (const Instance& inst : s.instances) {
        const Mesh& src = s.meshes.at(inst.mesh);
        const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(inst.transform)));
        const uint32_t base = uint32_t(merged.vertices.size());
        for (Vertex v : src.vertices) {
            v.position = glm::vec3(inst.transform * glm::vec4(v.position, 1.0f));
            v.normal = glm::normalize(normalMatrix * v.normal);
            merged.vertices.push_back(v);
        }
        for (uint32_t i : src.indices) merged.indices.push_back(base + i);
    }
    if (merged.indices.empty()) throw SceneError(path.string() + ": the model contains no triangles");
    // Weld exact duplicates (loaders may split vertices per face), so the simplifier sees
    // connected topology.
    std::vector<uint32_t> remap(merged.vertices.size());
    size_t unique = meshopt_generateVertexRemap(remap.data(), merged.indices.data(), merged.indices.size(),
                                                merged.vertices.data(), merged.vertices.size(), sizeof(Vertex));
    std::vector<Vertex> welded(unique);
    meshopt_remapVertexBuffer(welded.data(), merged.vertices.data(), merged.vertices.size(), sizeof(Vertex),
                              remap.data());
    meshopt_remapIndexBuffer(merged.indices.data(), merged.indices.data(), merged.indices.size(), remap.data());
    merged.vertices = std::move(welded);

    Bounds b;
    for (const Vertex& v : merged.vertices) b.grow(v.position);
    const float scale = kModelHeight / std::max(b.extent().y, 1e-6f);
    const glm::vec3 base{b.center().x, b.min.y, b.center().z};
    for (Vertex& v : merged.vertices) v.position = (v.position - base) * scale;
    return merged;
}

// At most `triangles` triangles of `model` (all of them when it has fewer). meshopt_simplify
// keeps the topology and can stop short of a low target; the sloppy simplifier then finishes.
// Both keep a subset of the original vertices, so the normals stay valid.
Mesh simplifyModel(const Mesh& model, size_t triangles) {
    const size_t target = std::max<size_t>(triangles, 4) * 3;
    if (target >= model.indices.size()) return model;
    std::vector<uint32_t> out(model.indices.size());
    const float* positions = &model.vertices[0].position.x;
    size_t count = meshopt_simplify(out.data(), model.indices.data(), model.indices.size(), positions,
                                    model.vertices.size(), sizeof(Vertex), target, 1.0f, 0, nullptr);
    if (count > target + target / 10) {
        std::vector<uint32_t> sloppy(out.size());
        count = meshopt_simplifySloppy(sloppy.data(), out.data(), count, positions, model.vertices.size(),
                                       sizeof(Vertex), target, 1.0f, nullptr);
        out.swap(sloppy);
    }
    out.resize(count);
    Mesh lod;
    lod.name = model.name + " lod";
    lod.vertices.resize(model.vertices.size());
    size_t used = meshopt_optimizeVertexFetch(lod.vertices.data(), out.data(), out.size(), model.vertices.data(),
                                              model.vertices.size(), sizeof(Vertex));
    lod.vertices.resize(used);
    lod.indices = std::move(out);
    return lod;
}

Scene makeSeries(uint64_t budget, const fs::path& modelPath) {
    Scene s;
    s.name = "tri" + std::to_string(budget);
    Material ground;
    ground.baseColorFactor = {0.46f, 0.52f, 0.34f, 1.0f};
    ground.roughness = 0.95f;
    Material model;
    model.baseColorFactor = {0.70f, 0.64f, 0.58f, 1.0f};
    model.roughness = 0.6f;
    s.materials = {ground, model};

    const uint32_t instances = kModelGrid * kModelGrid;
    const Mesh full = loadModel(modelPath);
    Mesh lod = simplifyModel(full, size_t(budget / 2 / instances));
    lod.material = 1;
    const uint64_t modelTriangles = uint64_t(lod.indices.size() / 3) * instances;
    const uint64_t terrainBudget = budget > modelTriangles ? budget - modelTriangles : 2;
    const uint32_t n = std::max<uint32_t>(1, uint32_t(std::lround(std::sqrt(double(terrainBudget) / 2.0))));
    Mesh terrain = makeTerrainMesh(n);
    terrain.material = 0;
    s.meshes.push_back(std::move(terrain));
    s.meshes.push_back(std::move(lod));
    s.instances.push_back({0, glm::mat4(1.0f)});

    // A regular grid with a deterministic yaw per instance, each sunk 5 cm into the ground.
    const float spacing = kGridSize / float(kModelGrid + 1);
    for (int j = 0; j < kModelGrid; ++j)
        for (int i = 0; i < kModelGrid; ++i) {
            float x = -kGridSize / 2 + spacing * float(i + 1), z = -kGridSize / 2 + spacing * float(j + 1);
            glm::mat4 t = glm::translate(glm::mat4(1.0f), {x, terrainHeight(x, z) - 0.05f, z});
            t = glm::rotate(t, glm::radians(float((i * 7 + j * 13) % 12) * 30.0f), {0.0f, 1.0f, 0.0f});
            s.instances.push_back({1, t});
        }

    // Looking down at the grid with terrain to the frame's edges (few background pixels, so
    // nearly every pixel traces a ray); sun 35 degrees up, shadows across the grid.
    s.camera.eye = {0.0f, 22.0f, 28.0f};
    s.camera.target = {0.0f, -1.0f, -1.0f};
    s.hasCamera = true;
    const float elev = glm::radians(35.0f), az = glm::radians(30.0f);
    s.light.direction = -glm::vec3(std::cos(elev) * std::cos(az), std::sin(elev), std::cos(elev) * std::sin(az));
    s.hasLight = true;
    return s;
}

bool parseSeries(const std::string& item, uint64_t& triangles) {
    if (item.size() < 4 || item.compare(0, 3, "tri") != 0) return false;
    std::string digits = item.substr(3);
    uint64_t mult = 1;
    char last = digits.back();
    if (last == 'k' || last == 'K') mult = 1000;
    if (last == 'm' || last == 'M') mult = 1000000;
    if (mult != 1) digits.pop_back();
    uint64_t v = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size())
        throw UserError("--scenes: '" + item + "' is not a triangle-series name (tri<N>, tri<N>k or tri<N>m)", 2);
    triangles = v * mult;
    if (triangles < kMinSeries || triangles > kMaxSeries)
        throw UserError("--scenes: '" + item + "' is outside the triangle series' range (tri1k to tri100m)", 2);
    return true;
}

}  // namespace

WorkloadSpec parseWorkload(const std::string& item) {
    WorkloadSpec w;
    w.name = item;
    if (parseSeries(item, w.seriesTriangles)) return w;
    for (const std::string& b : builtinSceneNames())
        if (item == b || item == "builtin:" + b) {
            w.name = b;
            w.sceneSpec = "builtin:" + b;
            return w;
        }
    const std::string ext = fs::path(item).extension().string();
    if (ext == ".gltf" || ext == ".glb" || ext == ".obj") {
        w.sceneSpec = item;
        return w;
    }
    std::string names;
    for (const std::string& b : builtinSceneNames()) names += b + ", ";
    throw UserError("--scenes: '" + item + "' is not a scene (" + names +
                        "tri<N>[k|m] such as tri100k, or a .gltf/.glb/.obj file)", 2);
}

fs::path defaultModelPath() {
    // build/bin/../share/voltex_bench (the build copies it there) or gpu-bundle/bin/../data
    // (scripts/gpu-bundle): a carried tree finds its model where glmark2-data is not installed.
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec)
        for (const char* dir : {"share/voltex_bench", "data"}) {
            fs::path carried = exe.parent_path().parent_path() / dir / "bunny.obj";
            if (fs::is_regular_file(carried, ec)) return carried;
        }
    return "/usr/share/glmark2/models/bunny.obj";
}

Scene makeWorkload(const WorkloadSpec& spec, const fs::path& modelPath) {
    if (spec.isSeries()) return makeSeries(spec.seriesTriangles, modelPath);
    Scene scene = loadScene(spec.sceneSpec);
    if (scene.instances.empty() || scene.triangleCount() == 0)
        throw SceneError(spec.sceneSpec + ": the scene contains no triangles");
    if (!scene.hasCamera) fitCameraToBounds(scene);
    return scene;
}

}  // namespace voltex::bench
