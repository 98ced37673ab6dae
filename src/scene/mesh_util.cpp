#include "scene/mesh_util.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <unordered_map>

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

void generateFlatNormals(Mesh& mesh, std::vector<VertexAttributes>& perVertex) {
    std::vector<Vertex> vertices;
    std::vector<VertexAttributes> attributes;
    vertices.reserve(mesh.indices.size());
    if (!perVertex.empty()) attributes.reserve(mesh.indices.size());
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const uint32_t c[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        const glm::vec3& p0 = mesh.vertices[c[0]].position;
        const glm::vec3 n = glm::cross(mesh.vertices[c[1]].position - p0, mesh.vertices[c[2]].position - p0);
        const float len = glm::length(n);
        const glm::vec3 face = len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0.0f);
        for (uint32_t k = 0; k < 3; ++k) {
            mesh.indices[t + k] = uint32_t(vertices.size());
            vertices.push_back(mesh.vertices[c[k]]);
            vertices.back().normal = face;
            if (!perVertex.empty()) attributes.push_back(perVertex[c[k]]);
        }
    }
    mesh.vertices = std::move(vertices);
    if (!perVertex.empty()) perVertex = std::move(attributes);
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

namespace {

void checkTextureBudget(uint64_t decoded, uint64_t usedBytes, const LoadLimits& limits,
                        const std::function<SceneError(const std::string&)>& overBudget) {
    if (decoded > limits.maxTextureBytes - std::min(usedBytes, limits.maxTextureBytes)) {
        throw overBudget("decodes to " + std::to_string(decoded) + " bytes, which takes the "
                         "scene's textures past the limit of " +
                         describeBytes(limits.maxTextureBytes));
    }
}

}  // namespace

Image8 decodeTexture(const uint8_t* bytes, size_t size, uint64_t usedBytes, const LoadLimits& limits,
                     const std::function<SceneError(const std::string&)>& overBudget,
                     uint32_t* fileChannels) {
    const ImageInfo info = probeImage(bytes, size);
    const uint32_t maxSide = std::min(limits.maxTextureDimension, kMaxImageDimension);
    if (info.width > maxSide || info.height > maxSide) {
        throw std::runtime_error("the image is " + std::to_string(info.width) + "x" +
                                 std::to_string(info.height) + ", above the limit of " +
                                 std::to_string(maxSide) + " texels per side");
    }
    checkTextureBudget(uint64_t(info.width) * info.height * 4, usedBytes, limits, overBudget);
    if (fileChannels) *fileChannels = info.channels;
    return decodeImageRgba8(bytes, size, maxSide);
}

int32_t addDerivedTexture(Scene& scene, uint64_t& usedBytes, Texture texture, const LoadLimits& limits,
                          const std::function<SceneError(const std::string&)>& overBudget) {
    checkTextureBudget(texture.rgba.size(), usedBytes, limits, overBudget);
    usedBytes += texture.rgba.size();
    scene.textures.push_back(std::move(texture));
    return int32_t(scene.textures.size() - 1);
}

int32_t addTexture(Scene& scene, uint64_t& usedBytes, const uint8_t* bytes, size_t size,
                   const LoadLimits& limits,
                   const std::function<SceneError(const std::string&)>& overBudget,
                   ColorSpace colorSpace) {
    Image8 image = decodeTexture(bytes, size, usedBytes, limits, overBudget);
    Texture tex;
    tex.width = image.width;
    tex.height = image.height;
    tex.rgba = std::move(image.pixels);
    tex.colorSpace = colorSpace;
    return addDerivedTexture(scene, usedBytes, std::move(tex), limits, overBudget);
}

}  // namespace voltex

namespace voltex {
namespace {

// A vertex's position, normal and texture coordinate, bit for bit (tangent welding).
struct WeldKey {
    std::array<uint32_t, 8> bits;
    bool operator==(const WeldKey&) const = default;
};

struct WeldKeyHash {
    size_t operator()(const WeldKey& k) const {
        uint64_t h = 0xcbf29ce484222325ull;
        for (uint32_t b : k.bits) h = (h ^ b) * 0x100000001b3ull;
        return size_t(h ^ (h >> 29));
    }
};

WeldKey weldKey(const Vertex& v, const glm::vec2& uv) {
    // +0 and -0 weld (as they compare equal); every value here is finite (validateMesh).
    auto bitsOf = [](float f) { return std::bit_cast<uint32_t>(f == 0.0f ? 0.0f : f); };
    return WeldKey{{bitsOf(v.position.x), bitsOf(v.position.y), bitsOf(v.position.z),
                    bitsOf(v.normal.x), bitsOf(v.normal.y), bitsOf(v.normal.z), bitsOf(uv.x),
                    bitsOf(uv.y)}};
}

// `v` without its component along the unit vector `n`, normalised; zero when nothing is left.
glm::vec3 projectedUnit(const glm::vec3& v, const glm::vec3& n) {
    const glm::vec3 p = v - n * glm::dot(n, v);
    const float len = glm::length(p);
    return len > 1e-20f && std::isfinite(len) ? p / len : glm::vec3(0.0f);
}

}  // namespace

glm::vec3 anyOrthogonal(const glm::vec3& n) {
    const glm::vec3 a = glm::abs(n);
    const glm::vec3 axis = a.x <= a.y && a.x <= a.z ? glm::vec3(1, 0, 0)
                           : a.y <= a.z             ? glm::vec3(0, 1, 0)
                                                    : glm::vec3(0, 0, 1);
    return glm::normalize(axis - n * glm::dot(n, axis));
}

size_t generateTangents(Mesh& mesh, uint32_t texCoord, const TextureTransform& transform) {
    const size_t count = mesh.vertices.size();
    if (mesh.attributes.size() != count) mesh.attributes.resize(count);
    // The uv the normal map is sampled at (material_sampling.glsl applies the same matrix).
    const glm::mat3 uvMatrix = transform.matrix();
    auto uvOf = [&](uint32_t i) {
        const glm::vec2 uv = texCoord == 1 ? mesh.attributes[i].uv1 : mesh.vertices[i].uv;
        return glm::vec2(uvMatrix * glm::vec3(uv, 1.0f));
    };

    // 1. Weld identical vertices.
    std::vector<uint32_t> weld(count);
    {
        std::unordered_map<WeldKey, uint32_t, WeldKeyHash> first;
        first.reserve(count);
        for (uint32_t i = 0; i < count; ++i)
            weld[i] = first.try_emplace(weldKey(mesh.vertices[i], uvOf(i)), i).first->second;
    }

    // 2. Per triangle: unit dP/du and the handedness (0: w = -1, 1: w = +1; -1: degenerate).
    const size_t triangles = mesh.indices.size() / 3;
    std::vector<glm::vec3> triTangent(triangles, glm::vec3(0.0f));
    std::vector<int8_t> triSide(triangles, -1);
    for (size_t t = 0; t < triangles; ++t) {
        const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
        const glm::vec3 e1 = mesh.vertices[i1].position - mesh.vertices[i0].position;
        const glm::vec3 e2 = mesh.vertices[i2].position - mesh.vertices[i0].position;
        const glm::vec2 d1 = uvOf(i1) - uvOf(i0), d2 = uvOf(i2) - uvOf(i0);
        const float area = d1.x * d2.y - d2.x * d1.y;  // twice the signed UV area (v down)
        if (!(std::abs(area) > 1e-30f)) continue;
        // e1 = T du1 + B dv1, e2 = T du2 + B dv2, solved for T = dP/du.
        const glm::vec3 tangent = (e1 * d2.y - e2 * d1.y) / area;
        const float len = glm::length(tangent);
        if (!(len > 1e-30f) || !std::isfinite(len)) continue;
        triTangent[t] = tangent / len;
        // With v running down the image, a counter-clockwise UV triangle has area < 0 and is
        // the unmirrored case (bitangent cross(N, T) = -dP/dv, the image's up): w = +1.
        triSide[t] = area < 0.0f ? 1 : 0;
    }

    // 3. Sums per welded vertex and handedness, angle-weighted in the normal's plane.
    std::vector<std::array<glm::vec3, 2>> sum(count, {glm::vec3(0.0f), glm::vec3(0.0f)});
    std::vector<std::array<bool, 2>> seen(count, {false, false});
    for (size_t t = 0; t < triangles; ++t) {
        if (triSide[t] < 0) continue;
        for (int k = 0; k < 3; ++k) {
            const uint32_t i = mesh.indices[3 * t + size_t(k)];
            const uint32_t prev = mesh.indices[3 * t + size_t((k + 2) % 3)];
            const uint32_t next = mesh.indices[3 * t + size_t((k + 1) % 3)];
            const glm::vec3& n = mesh.vertices[i].normal;
            const glm::vec3& p = mesh.vertices[i].position;
            const glm::vec3 a = projectedUnit(mesh.vertices[prev].position - p, n);
            const glm::vec3 b = projectedUnit(mesh.vertices[next].position - p, n);
            const float angle = std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f));
            const uint32_t w = weld[i];
            sum[w][size_t(triSide[t])] += projectedUnit(triTangent[t], n) * angle;
            seen[w][size_t(triSide[t])] = true;
        }
    }

    // 4. Corners to output vertices: a vertex keeps the handedness of its first corner; a
    // corner of the other handedness gets a copy. Degenerate triangles follow their vertex.
    std::vector<int8_t> sideOf(count, -1);  // the handedness vertex i was given
    std::vector<uint32_t> copyOf(count, UINT32_MAX);
    const size_t before = count;
    auto tangentFor = [&](uint32_t i, int side) {
        const glm::vec3& n = mesh.vertices[i].normal;
        const glm::vec3 s = sum[weld[i]][size_t(side)];
        glm::vec3 t = s - n * glm::dot(n, s);
        const float len = glm::length(t);
        t = len > 1e-12f && std::isfinite(len) ? t / len : anyOrthogonal(n);
        return glm::vec4(t, side == 1 ? 1.0f : -1.0f);
    };
    auto duplicate = [&](uint32_t i) {
        const uint32_t copy = uint32_t(mesh.vertices.size());
        mesh.vertices.push_back(mesh.vertices[i]);
        mesh.attributes.push_back(mesh.attributes[i]);
        MeshDeformation& d = mesh.deformation;
        if (!d.joints.empty()) d.joints.push_back(d.joints[i]);
        if (!d.weights.empty()) d.weights.push_back(d.weights[i]);
        for (auto& target : d.targetPositions)
            if (!target.empty()) target.push_back(target[i]);
        for (auto& target : d.targetNormals)
            if (!target.empty()) target.push_back(target[i]);
        for (auto& target : d.targetTangents)
            if (!target.empty()) target.push_back(target[i]);
        return copy;
    };
    for (int pass = 0; pass < 2; ++pass) {  // the degenerate triangles' corners second
        for (size_t t = 0; t < triangles; ++t) {
            if ((triSide[t] < 0) != (pass == 1)) continue;
            for (size_t k = 0; k < 3; ++k) {
                uint32_t& index = mesh.indices[3 * t + k];
                const uint32_t i = index;
                int side = triSide[t];
                if (side < 0) {
                    const auto& s = seen[weld[i]];
                    side = sideOf[i] >= 0 ? sideOf[i] : (s[1] || !s[0] ? 1 : 0);
                }
                if (sideOf[i] < 0) {
                    sideOf[i] = int8_t(side);
                    mesh.attributes[i].tangent = tangentFor(i, side);
                } else if (sideOf[i] != side) {
                    if (copyOf[i] == UINT32_MAX) {
                        copyOf[i] = duplicate(i);
                        mesh.attributes[copyOf[i]].tangent = tangentFor(i, side);
                    }
                    index = copyOf[i];
                }
            }
        }
    }
    // Vertices no triangle uses still get a valid tangent.
    for (uint32_t i = 0; i < before; ++i)
        if (sideOf[i] < 0) mesh.attributes[i].tangent = tangentFor(i, 1);
    mesh.hasTangents = true;
    return mesh.vertices.size() - before;
}

void transformTangents(Mesh& mesh, const TextureTransform& transform) {
    if (transform.identity() || mesh.attributes.size() != mesh.vertices.size()) return;
    const glm::mat2 a(transform.matrix());  // the linear part: d(u', v') / d(u, v)
    const float det = glm::determinant(a);
    if (!(std::abs(det) > 1e-30f)) return;  // a zero scale samples one texel: no frame to follow
    // d(u, v) / du' is A^-1's first column; dP/du' = that.x * dP/du + that.y * dP/dv, and with
    // v down the image dP/dv is -B (B = cross(N, T) w, the image's up).
    const glm::vec2 du = glm::inverse(a)[0];
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
        glm::vec4& t = mesh.attributes[i].tangent;
        const glm::vec3& n = mesh.vertices[i].normal;
        // Linear in the tangent for a fixed normal and handedness, so morph targets' tangent
        // deltas (defined against the file's frame too) go through the same map.
        auto map = [&](const glm::vec3& x) { return du.x * x - du.y * glm::cross(n, x) * t.w; };
        const glm::vec3 mapped = map(glm::vec3(t));
        const float len = glm::length(mapped);
        if (!(len > 1e-20f) || !std::isfinite(len)) continue;
        for (auto& target : mesh.deformation.targetTangents)
            if (!target.empty()) target[i] = map(target[i]) / len;
        t = glm::vec4(mapped / len, det < 0.0f ? -t.w : t.w);
    }
}

}  // namespace voltex
