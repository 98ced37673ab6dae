#include "scene/ground.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace voltex {

FloorCoverage detectFloor(const Scene& scene) {
    const Bounds b = scene.bounds();
    if (b.empty()) return {1.0f};
    const glm::vec3 ext = b.extent();
    const float side = std::max({ext.x, ext.y, ext.z});
    // A footprint with (almost) no area: nothing to stand a plane under.
    if (!(side > 0.0f) || ext.x < 1e-4f * side || ext.z < 1e-4f * side) return {1.0f};
    const int n = kFloorGrid;
    const float cellX = ext.x / n, cellZ = ext.z / n;
    std::vector<float> lowest(size_t(n) * n, std::numeric_limits<float>::max());
    std::vector<uint8_t> up(size_t(n) * n, 0);
    for (const Instance& inst : scene.instances) {
        if (inst.mesh >= scene.meshes.size()) continue;
        const Mesh& mesh = scene.meshes[inst.mesh];
        std::vector<glm::vec3> world(mesh.vertices.size());
        for (size_t i = 0; i < world.size(); ++i)
            world[i] = glm::vec3(inst.transform * glm::vec4(mesh.vertices[i].position, 1.0f));
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
            if (i0 >= world.size() || i1 >= world.size() || i2 >= world.size()) continue;
            const glm::vec3 a = world[i0], p1 = world[i1], p2 = world[i2];
            const glm::vec3 cr = glm::cross(p1 - a, p2 - a);
            const float len = glm::length(cr);
            if (!(len > 0.0f)) continue;
            const float ny = cr.y / len;
            // Edge-on from above (walls): covers no cell centre anyway.
            if (std::abs(ny) < 1e-3f) continue;
            // XZ barycentrics: d = signed doubled area of the projected triangle.
            const glm::vec2 A(a.x, a.z), B(p1.x, p1.z), C(p2.x, p2.z);
            const float d = (B.x - A.x) * (C.y - A.y) - (C.x - A.x) * (B.y - A.y);
            if (std::abs(d) < 1e-20f) continue;
            const float minX = std::min({A.x, B.x, C.x}), maxX = std::max({A.x, B.x, C.x});
            const float minZ = std::min({A.y, B.y, C.y}), maxZ = std::max({A.y, B.y, C.y});
            const int x0 = std::max(0, int(std::ceil((minX - b.min.x) / cellX - 0.5f)));
            const int x1 = std::min(n - 1, int(std::floor((maxX - b.min.x) / cellX - 0.5f)));
            const int z0 = std::max(0, int(std::ceil((minZ - b.min.z) / cellZ - 0.5f)));
            const int z1 = std::min(n - 1, int(std::floor((maxZ - b.min.z) / cellZ - 0.5f)));
            for (int z = z0; z <= z1; ++z)
                for (int x = x0; x <= x1; ++x) {
                    const glm::vec2 P(b.min.x + (x + 0.5f) * cellX, b.min.z + (z + 0.5f) * cellZ);
                    const float w1 = ((P.x - A.x) * (C.y - A.y) - (C.x - A.x) * (P.y - A.y)) / d;
                    const float w2 = ((B.x - A.x) * (P.y - A.y) - (P.x - A.x) * (B.y - A.y)) / d;
                    const float w0 = 1.0f - w1 - w2;
                    if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
                    const float y = w0 * a.y + w1 * p1.y + w2 * p2.y;
                    const size_t cell = size_t(z) * n + x;
                    if (y < lowest[cell]) {
                        lowest[cell] = y;
                        up[cell] = ny >= 0.7f;
                    }
                }
        }
    }
    size_t floored = 0;
    for (size_t c = 0; c < lowest.size(); ++c) floored += up[c];
    return {float(floored) / float(lowest.size())};
}

GroundPlane groundUnder(const Bounds& b) {
    GroundPlane g;
    const glm::vec3 c = b.center();
    g.center = {c.x, b.min.y, c.z};
    const glm::vec3 ext = b.extent();
    g.halfSize = 5.0f * std::max({ext.x, ext.y, ext.z, 1e-3f});
    return g;
}

std::optional<GroundPlane> autoGround(const Scene& scene) {
    if (detectFloor(scene).hasFloor()) return std::nullopt;
    return groundUnder(scene.bounds());
}

void addGroundPlane(Scene& scene, const GroundPlane& g) {
    Material m;
    m.baseColorFactor = glm::vec4(glm::vec3(kGroundAlbedo), 1.0f);
    m.roughness = 1.0f;
    m.metallic = 0.0f;
    scene.materials.push_back(m);
    Mesh mesh;
    mesh.name = "voltex_ground";
    mesh.material = uint32_t(scene.materials.size() - 1);
    // A grid rather than one quad keeps raster interpolation error small on a big plane.
    const int n = 16;
    const float step = 2.0f * g.halfSize / n;
    const glm::vec3 origin = g.center - glm::vec3(g.halfSize, 0.0f, g.halfSize);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            mesh.vertices.push_back({origin + glm::vec3(i * step, 0.0f, j * step), {0.0f, 1.0f, 0.0f},
                                     {float(i) / n, float(j) / n}});
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
            // Counter-clockwise seen from above (+Y): a, c, d then a, d, b (x right, z toward the viewer).
            mesh.indices.insert(mesh.indices.end(), {a, c, d, a, d, b});
        }
    scene.meshes.push_back(std::move(mesh));
    Instance inst;
    inst.mesh = uint32_t(scene.meshes.size() - 1);
    scene.instances.push_back(inst);
}

}  // namespace voltex
