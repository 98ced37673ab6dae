#include "scene/mesh_util.h"

#include <cmath>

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
