#include "scene/mesh_util.h"

#include <algorithm>
#include <cmath>

#include "scene/file_io.h"
#include "scene/image_io.h"

namespace voltex {
namespace {

bool isFinite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool isUsableNormal(const glm::vec3& n) { return isFinite(n) && glm::dot(n, n) > 1e-12f; }

std::vector<glm::vec3> smoothNormals(const Mesh& mesh) {
    std::vector<glm::vec3> normals(mesh.vertices.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
        const glm::vec3& p0 = mesh.vertices[i0].position;
        glm::vec3 n = glm::cross(mesh.vertices[i1].position - p0, mesh.vertices[i2].position - p0);
        if (!isFinite(n)) continue;
        normals[i0] += n;
        normals[i1] += n;
        normals[i2] += n;
    }
    for (glm::vec3& n : normals) {
        float len = glm::length(n);
        n = (len > 0.0f && std::isfinite(len)) ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
    }
    return normals;
}

}  // namespace

SceneError sceneError(const std::filesystem::path& path, const std::string& reason) {
    return SceneError(path.string() + ": " + reason);
}

void generateSmoothNormals(Mesh& mesh) {
    std::vector<glm::vec3> normals = smoothNormals(mesh);
    for (size_t i = 0; i < normals.size(); ++i) mesh.vertices[i].normal = normals[i];
}

void validateMesh(const std::filesystem::path& path, Mesh& mesh) {
    const std::string label = "mesh '" + mesh.name + "'";
    if (mesh.indices.size() % 3 != 0) {
        throw sceneError(path, label + " has " + std::to_string(mesh.indices.size()) +
                                   " indices, which is not a multiple of 3");
    }
    const size_t count = mesh.vertices.size();
    for (size_t i = 0; i < mesh.indices.size(); ++i) {
        if (mesh.indices[i] >= count) {
            throw sceneError(path, label + " index " + std::to_string(mesh.indices[i]) +
                                       " is out of range (" + std::to_string(count) + " vertices)");
        }
    }
    bool badNormal = false;
    for (size_t i = 0; i < count; ++i) {
        Vertex& v = mesh.vertices[i];
        if (!isFinite(v.position)) {
            throw sceneError(path,
                             label + " vertex " + std::to_string(i) + " has a non-finite position");
        }
        if (!std::isfinite(v.uv.x) || !std::isfinite(v.uv.y)) v.uv = glm::vec2(0.0f);
        if (!isUsableNormal(v.normal)) badNormal = true;
    }
    if (badNormal) {
        // Only the broken normals are replaced: the file's valid ones may carry hard edges.
        std::vector<glm::vec3> normals = smoothNormals(mesh);
        for (size_t i = 0; i < count; ++i) {
            if (!isUsableNormal(mesh.vertices[i].normal)) mesh.vertices[i].normal = normals[i];
        }
    }
}

}  // namespace voltex

namespace voltex {
namespace {

bool hasAreaTriangle(const Mesh& mesh) {
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::vec3& p0 = mesh.vertices[mesh.indices[t]].position;
        const glm::vec3 n = glm::cross(mesh.vertices[mesh.indices[t + 1]].position - p0,
                                       mesh.vertices[mesh.indices[t + 2]].position - p0);
        if (glm::dot(n, n) > 0.0f) return true;
    }
    return false;
}

}  // namespace

namespace {

std::vector<uint32_t> fan(size_t n) {
    std::vector<uint32_t> tris;
    for (size_t k = 1; k + 1 < n; ++k) tris.insert(tris.end(), {0u, uint32_t(k), uint32_t(k + 1)});
    return tris;
}

float cross2(const glm::vec2& a, const glm::vec2& b, const glm::vec2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

}  // namespace

std::vector<uint32_t> triangulatePolygon(const std::vector<glm::vec3>& corners) {
    const size_t n = corners.size();
    if (n < 3) return {};
    if (n == 3) return {0, 1, 2};
    // Newell's normal is robust for non-planar and concave faces; its largest component picks
    // the projection plane, and its sign the polygon's orientation in that plane.
    glm::vec3 normal(0.0f);
    for (size_t i = 0; i < n; ++i) normal += glm::cross(corners[i], corners[(i + 1) % n]);
    const glm::vec3 a = glm::abs(normal);
    if (!std::isfinite(a.x + a.y + a.z) || a.x + a.y + a.z == 0.0f) return fan(n);
    const int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
    // Cyclic (u, v) axes keep the projected orientation equal to the sign of normal[axis]; a
    // mirrored u makes every face counter-clockwise (negating both would only rotate it).
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const float orient = normal[axis] > 0.0f ? 1.0f : -1.0f;
    std::vector<glm::vec2> p(n);
    for (size_t i = 0; i < n; ++i) p[i] = glm::vec2(corners[i][u] * orient, corners[i][v]);

    // Corners stay in a circular doubly linked list; clipping an ear unlinks its tip.
    std::vector<uint32_t> prev(n), next(n);
    for (size_t i = 0; i < n; ++i) {
        prev[i] = uint32_t((i + n - 1) % n);
        next[i] = uint32_t((i + 1) % n);
    }
    auto isEar = [&](uint32_t i) {
        const uint32_t i0 = prev[i], i2 = next[i];
        if (cross2(p[i0], p[i], p[i2]) <= 0.0f) return false;  // reflex or straight
        for (uint32_t k = next[i2]; k != i0; k = next[k]) {
            if (p[k] == p[i0] || p[k] == p[i] || p[k] == p[i2]) continue;  // repeated corner
            if (cross2(p[i0], p[i], p[k]) >= 0.0f && cross2(p[i], p[i2], p[k]) >= 0.0f &&
                cross2(p[i2], p[i0], p[k]) >= 0.0f) {
                return false;  // another corner inside or on the candidate ear
            }
        }
        return true;
    };
    std::vector<uint32_t> tris;
    tris.reserve((n - 2) * 3);
    uint32_t i = 0;
    size_t remaining = n, sinceEar = 0;
    while (remaining > 3) {
        if (isEar(i)) {
            tris.insert(tris.end(), {prev[i], i, next[i]});
            next[prev[i]] = next[i];
            prev[next[i]] = prev[i];
            --remaining;
            sinceEar = 0;
            i = prev[i];  // the corner before the tip may have just become an ear
        } else if (++sinceEar > remaining) {
            // A full lap without an ear: the face is not simple. Fan what is left.
            for (uint32_t k = next[i]; next[k] != i; k = next[k]) {
                tris.insert(tris.end(), {i, k, next[k]});
            }
            return tris;
        } else {
            i = next[i];
        }
    }
    tris.insert(tris.end(), {prev[i], i, next[i]});
    return tris;
}

void checkLoadedScene(const std::filesystem::path& path, const Scene& scene,
                      const LoadLimits& limits) {
    const size_t triangles = scene.triangleCount();
    if (triangles == 0) throw sceneError(path, "contains no triangles");
    if (scene.instances.size() > limits.maxInstances) {
        throw sceneError(path, "has " + std::to_string(scene.instances.size()) +
                                   " mesh instances, above the limit of " +
                                   std::to_string(limits.maxInstances));
    }
    if (triangles > limits.maxTriangles) {
        throw sceneError(path, "draws " + std::to_string(triangles) +
                                   " triangles, above the limit of " +
                                   std::to_string(limits.maxTriangles));
    }
    uint64_t vertices = 0;
    for (const Mesh& mesh : scene.meshes) vertices += mesh.vertices.size();
    if (vertices > limits.maxVertices) {
        throw sceneError(path, "has " + std::to_string(vertices) +
                                   " vertices, above the limit of " +
                                   std::to_string(limits.maxVertices));
    }
    bool anyArea = false;
    for (const Instance& inst : scene.instances) {
        if (hasAreaTriangle(scene.meshes[inst.mesh])) {
            anyArea = true;
            break;
        }
    }
    if (!anyArea) {
        throw sceneError(path, "all " + std::to_string(triangles) +
                                   " triangles are degenerate (zero area), so nothing is visible");
    }
    const Bounds b = scene.bounds();
    const float largest = std::max({std::abs(b.min.x), std::abs(b.min.y), std::abs(b.min.z),
                                    std::abs(b.max.x), std::abs(b.max.y), std::abs(b.max.z)});
    if (!std::isfinite(largest)) {
        throw sceneError(path, "has world-space coordinates that overflow (a transform times a "
                               "position is not finite)");
    }
    if (largest > kMaxCoordinate) {
        throw sceneError(path, "has world-space coordinates up to " + std::to_string(largest) +
                                   ", above the limit of 1e18 that 32-bit rendering can handle");
    }
}

int32_t addTexture(Scene& scene, uint64_t& usedBytes, const uint8_t* bytes, size_t size,
                   const LoadLimits& limits,
                   const std::function<SceneError(const std::string&)>& overBudget) {
    const ImageInfo info = probeImage(bytes, size);
    const uint32_t maxSide = std::min(limits.maxTextureDimension, kMaxImageDimension);
    if (info.width > maxSide || info.height > maxSide) {
        throw std::runtime_error("the image is " + std::to_string(info.width) + "x" +
                                 std::to_string(info.height) + ", above the limit of " +
                                 std::to_string(maxSide) + " texels per side");
    }
    const uint64_t decoded = uint64_t(info.width) * info.height * 4;
    if (decoded > limits.maxTextureBytes - std::min(usedBytes, limits.maxTextureBytes)) {
        throw overBudget("decodes to " + std::to_string(decoded) + " bytes, which takes the "
                         "scene's textures past the limit of " +
                         describeBytes(limits.maxTextureBytes));
    }
    Image8 image = decodeImageRgba8(bytes, size, maxSide);
    Texture tex;
    tex.width = image.width;
    tex.height = image.height;
    tex.rgba = std::move(image.pixels);
    usedBytes += tex.rgba.size();
    scene.textures.push_back(std::move(tex));
    return int32_t(scene.textures.size() - 1);
}

}  // namespace voltex
