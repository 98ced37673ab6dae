// glTF 2.0 (.gltf / .glb) -> Scene through tinygltf.
//
// tinygltf parses the JSON and loads buffers; everything it does not check (accessor and
// buffer-view bounds, indices, node references, cycles) is validated here before any read, so
// a malformed file is a SceneError and never an out-of-bounds access. Images are kept as
// encoded bytes and decoded (through image_io's stb) only when a material uses them as its
// base colour.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE        // image_io.cpp owns the stb_image implementation
#define TINYGLTF_NO_STB_IMAGE_WRITE  // and the writer; we never save glTF
#include <tiny_gltf.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "scene/image_io.h"
#include "scene/mesh_util.h"
#include "scene/scene.h"

namespace voltex {
namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and are read with memcpy");

// Bounds on what a file may claim before we allocate or recurse; far above real assets.
constexpr size_t kMaxAccessorElements = size_t(1) << 31;
constexpr size_t kMaxNodeVisits = 10'000'000;
constexpr int kMaxNodeDepth = 4096;

// Required extensions whose data we cannot read; anything else required is ignorable for a
// visibility renderer (materials, texture transforms) or handled (quantised attributes).
// EXT_mesh_gpu_instancing is listed because, when required, the file has no per-node fallback.
const char* const kUnsupportedExtensions[] = {
    "KHR_draco_mesh_compression",
    "EXT_meshopt_compression",
    "KHR_meshopt_compression",
    "KHR_texture_basisu",
    "EXT_texture_webp",
    "EXT_texture_avif",
    "EXT_mesh_gpu_instancing",
};

// Encoded bytes of images that tinygltf read from a URI, by image index.
struct CapturedImages {
    std::map<int, std::vector<uint8_t>> bytes;
};

bool captureImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void* user) {
    // Images stored in a buffer view are read later through a validated view: tinygltf hands
    // them over with a pointer it computed without checking the view against its buffer.
    if (image->bufferView >= 0) return true;
    if (bytes && size > 0) {
        static_cast<CapturedImages*>(user)->bytes[index].assign(bytes, bytes + size);
    }
    return true;
}

std::string firstLine(const std::string& text) {
    size_t start = text.find_first_not_of(" \t\r\n");
    if (start == std::string::npos) return {};
    size_t end = text.find_first_of("\r\n", start);
    return text.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

bool isFiniteMatrix(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) return false;
        }
    }
    return true;
}

float readComponentAsFloat(const uint8_t* p, int componentType, bool normalized) {
    // glTF 2.0 section 3.11: normalised signed values map with max(c / MAX, -1).
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? float(*p) / 255.0f : float(*p);
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            float v = float(int8_t(*p));
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? float(v) / 65535.0f : float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return float(v);
        }
        case TINYGLTF_COMPONENT_TYPE_INT: {
            int32_t v;
            std::memcpy(&v, p, 4);
            return float(v);
        }
        default:
            return 0.0f;  // rejected before any read
    }
}

uint32_t readComponentAsIndex(const uint8_t* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return *p;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        default:
            return 0;  // rejected before any read
    }
}

bool isIndexComponent(int componentType) {
    return componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

// Maps a KHR_lights_punctual intensity to the renderer's unitless scale (default 3). The
// extension specifies lux for directional lights, so exporters write e.g. 1000-100000 for a
// sun; Voltex has no exposure, so anything above 100 is taken as physical and mapped to 3.
// Values up to 100 are used as they are (many exporters write 1-10 for a sun).
float mapLightIntensity(double intensity) {
    if (!std::isfinite(intensity) || intensity < 0.0) return 3.0f;
    if (intensity > 100.0) return 3.0f;
    return float(intensity);
}

class GltfLoader {
public:
    explicit GltfLoader(const std::filesystem::path& path) : path_(path) {}

    Scene load() {
        parse();
        checkRequiredExtensions();
        convertMaterials();
        traverseScene();
        if (scene_.triangleCount() == 0) throw error("contains no triangles");
        if (scene_.materials.empty()) scene_.materials.push_back(Material{});
        fitCameraToBounds(scene_);
        return std::move(scene_);
    }

private:
    SceneError error(const std::string& reason) const { return sceneError(path_, reason); }

    void warn(const std::string& message) const {
        std::cerr << "warning: " << path_.string() << ": " << message << "\n";
    }

    void parse() {
        std::error_code ec;
        if (!std::filesystem::exists(path_, ec)) throw error("file not found");
        // Pick the parser by content, not extension: a .gltf that is really binary is common.
        char magic[4] = {};
        {
            std::ifstream in(path_, std::ios::binary);
            if (!in) throw error("cannot open file for reading");
            in.read(magic, 4);
        }
        bool binary = std::memcmp(magic, "glTF", 4) == 0;

        tinygltf::TinyGLTF ctx;
        ctx.SetImageLoader(&captureImage, &images_);
        std::string err, warnings;
        bool ok = false;
        try {
            ok = binary ? ctx.LoadBinaryFromFile(&model_, &err, &warnings, path_.string())
                        : ctx.LoadASCIIFromFile(&model_, &err, &warnings, path_.string());
        } catch (const std::exception& e) {
            throw error(std::string("cannot parse glTF (") + e.what() + ")");
        }
        if (!ok) {
            // tinygltf trips over compressed data (e.g. accessors without a buffer view) before
            // we see the model, so name the unsupported extension if the JSON requires one.
            if (std::string ext = unsupportedRequiredExtension(binary); !ext.empty()) {
                throw error("requires " + ext + ", which Voltex does not support");
            }
            std::string reason = firstLine(err);
            if (reason.empty()) reason = firstLine(warnings);
            if (reason.empty()) reason = "tinygltf could not load the file";
            throw error(reason);
        }
        for (size_t start = 0; start < warnings.size();) {
            size_t end = warnings.find('\n', start);
            std::string line = warnings.substr(start, end == std::string::npos ? end : end - start);
            if (!firstLine(line).empty()) warn(line);
            if (end == std::string::npos) break;
            start = end + 1;
        }
        scene_.name = path_.stem().string();
    }

    // Reads only the JSON (the first chunk of a .glb) and returns the first unsupported
    // extension in extensionsRequired, or "" when there is none or the JSON is unreadable.
    std::string unsupportedRequiredExtension(bool binary) const {
        std::ifstream in(path_, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (binary) {
            // 12-byte header, then chunk 0: uint32 length, uint32 type "JSON", payload.
            uint32_t length = 0;
            if (bytes.size() < 20 || bytes.compare(16, 4, "JSON") != 0) return {};
            std::memcpy(&length, bytes.data() + 12, 4);
            if (length > bytes.size() - 20) return {};
            bytes = bytes.substr(20, length);
        }
        nlohmann::json json = nlohmann::json::parse(bytes, nullptr, /*allow_exceptions=*/false);
        if (!json.is_object()) return {};
        auto required = json.find("extensionsRequired");
        if (required == json.end() || !required->is_array()) return {};
        for (const auto& ext : *required) {
            if (!ext.is_string()) continue;
            for (const char* unsupported : kUnsupportedExtensions) {
                if (ext.get<std::string>() == unsupported) return unsupported;
            }
        }
        return {};
    }

    void checkRequiredExtensions() {
        for (const std::string& ext : model_.extensionsRequired) {
            for (const char* unsupported : kUnsupportedExtensions) {
                if (ext == unsupported) {
                    throw error("requires " + ext + ", which Voltex does not support");
                }
            }
        }
    }

    // ---- accessors -------------------------------------------------------------------------

    const tinygltf::BufferView& bufferView(int index, const std::string& user) const {
        if (index < 0 || size_t(index) >= model_.bufferViews.size()) {
            throw error(user + " refers to missing buffer view " + std::to_string(index));
        }
        return model_.bufferViews[size_t(index)];
    }

    // Returns the start of `count` elements of `elementSize` bytes, `stride` apart, at `offset`
    // in buffer view `viewIndex`, after checking the view against its buffer and the elements
    // against the view.
    const uint8_t* viewData(int viewIndex, size_t offset, size_t stride, size_t count,
                            size_t elementSize, const std::string& user) const {
        const tinygltf::BufferView& view = bufferView(viewIndex, user);
        const std::string viewName = "buffer view " + std::to_string(viewIndex);
        if (view.buffer < 0 || size_t(view.buffer) >= model_.buffers.size()) {
            throw error(viewName + " refers to missing buffer " + std::to_string(view.buffer));
        }
        const tinygltf::Buffer& buffer = model_.buffers[size_t(view.buffer)];
        if (view.byteOffset > buffer.data.size() ||
            view.byteLength > buffer.data.size() - view.byteOffset) {
            throw error(viewName + " reads past the end of buffer " + std::to_string(view.buffer));
        }
        if (count > 0) {
            // count <= 2^31 and stride, elementSize <= 2^16: no overflow in 64 bits.
            uint64_t span = uint64_t(count - 1) * stride + elementSize;
            if (offset > view.byteLength || span > view.byteLength - offset) {
                throw error(user + " reads past the end of " + viewName);
            }
        }
        return buffer.data.data() + view.byteOffset + offset;
    }

    // Decodes accessor `index` into count * components values of T, honouring byteStride and
    // sparse substitution. `convert(bytes, componentType, normalized)` reads one component.
    template <typename T, typename Convert>
    std::vector<T> readAccessor(int index, int components, const std::string& user,
                                bool indexComponents, Convert convert) const {
        if (index < 0 || size_t(index) >= model_.accessors.size()) {
            throw error(user + " refers to missing accessor " + std::to_string(index));
        }
        const tinygltf::Accessor& acc = model_.accessors[size_t(index)];
        const std::string name = "accessor " + std::to_string(index);
        if (tinygltf::GetNumComponentsInType(uint32_t(acc.type)) != components) {
            throw error(name + " (" + user + ") has " +
                        std::to_string(tinygltf::GetNumComponentsInType(uint32_t(acc.type))) +
                        " components per element, expected " + std::to_string(components));
        }
        int componentSize = tinygltf::GetComponentSizeInBytes(uint32_t(acc.componentType));
        bool typeOk = indexComponents ? isIndexComponent(acc.componentType)
                                      : componentSize > 0 && componentSize <= 4;
        if (!typeOk) {
            throw error(name + " (" + user + ") has unsupported component type " +
                        std::to_string(acc.componentType));
        }
        if (acc.count > kMaxAccessorElements) {
            throw error(name + " has an implausible element count " + std::to_string(acc.count));
        }
        const size_t elementSize = size_t(componentSize) * size_t(components);
        std::vector<T> out(acc.count * size_t(components), T{});

        // Without a buffer view the accessor is all zeros (plus its sparse values).
        if (acc.bufferView >= 0) {
            size_t stride = bufferView(acc.bufferView, name).byteStride;
            if (stride == 0) stride = elementSize;
            const uint8_t* base =
                viewData(acc.bufferView, acc.byteOffset, stride, acc.count, elementSize, name);
            for (size_t i = 0; i < acc.count; ++i) {
                const uint8_t* element = base + i * stride;
                for (int c = 0; c < components; ++c) {
                    out[i * size_t(components) + size_t(c)] =
                        convert(element + size_t(c) * size_t(componentSize), acc.componentType,
                                acc.normalized);
                }
            }
        }

        if (acc.sparse.isSparse) {
            const auto& sparse = acc.sparse;
            if (sparse.count < 0 || size_t(sparse.count) > acc.count ||
                sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
                throw error(name + " has an invalid sparse section");
            }
            if (!isIndexComponent(sparse.indices.componentType)) {
                throw error(name + " has sparse indices of unsupported component type " +
                            std::to_string(sparse.indices.componentType));
            }
            size_t n = size_t(sparse.count);
            size_t indexSize =
                size_t(tinygltf::GetComponentSizeInBytes(uint32_t(sparse.indices.componentType)));
            const uint8_t* indices =
                viewData(sparse.indices.bufferView, size_t(sparse.indices.byteOffset), indexSize, n,
                         indexSize, name + " sparse indices");
            const uint8_t* values =
                viewData(sparse.values.bufferView, size_t(sparse.values.byteOffset), elementSize, n,
                         elementSize, name + " sparse values");
            for (size_t k = 0; k < n; ++k) {
                uint32_t target =
                    readComponentAsIndex(indices + k * indexSize, sparse.indices.componentType);
                if (target >= acc.count) {
                    throw error(name + " has sparse index " + std::to_string(target) +
                                " out of range (" + std::to_string(acc.count) + " elements)");
                }
                for (int c = 0; c < components; ++c) {
                    out[size_t(target) * size_t(components) + size_t(c)] =
                        convert(values + k * elementSize + size_t(c) * size_t(componentSize),
                                acc.componentType, acc.normalized);
                }
            }
        }
        return out;
    }

    std::vector<float> readFloats(int index, int components, const std::string& user) const {
        return readAccessor<float>(index, components, user, false, &readComponentAsFloat);
    }

    std::vector<uint32_t> readIndices(int index, const std::string& user) const {
        return readAccessor<uint32_t>(index, 1, user, true, [](const uint8_t* p, int type, bool) {
            return readComponentAsIndex(p, type);
        });
    }

    // ---- materials and textures ------------------------------------------------------------

    void convertMaterials() {
        for (size_t i = 0; i < model_.materials.size(); ++i) {
            const tinygltf::Material& gm = model_.materials[i];
            const tinygltf::PbrMetallicRoughness& pbr = gm.pbrMetallicRoughness;
            Material m;
            if (pbr.baseColorFactor.size() == 4) {
                m.baseColorFactor =
                    glm::vec4(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                              float(pbr.baseColorFactor[2]), float(pbr.baseColorFactor[3]));
                if (!std::isfinite(m.baseColorFactor.x + m.baseColorFactor.y + m.baseColorFactor.z +
                                   m.baseColorFactor.w)) {
                    m.baseColorFactor = glm::vec4(1.0f);
                }
            }
            m.metallic = std::isfinite(pbr.metallicFactor)
                             ? std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f)
                             : 1.0f;
            m.roughness = std::isfinite(pbr.roughnessFactor)
                              ? std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f)
                              : 1.0f;
            m.baseColorTexture = baseColorTexture(pbr.baseColorTexture, i);
            scene_.materials.push_back(m);
        }
    }

    int32_t baseColorTexture(const tinygltf::TextureInfo& info, size_t materialIndex) {
        if (info.index < 0) return -1;
        const std::string user = "material " + std::to_string(materialIndex);
        if (size_t(info.index) >= model_.textures.size()) {
            throw error(user + " refers to missing texture " + std::to_string(info.index));
        }
        if (info.texCoord != 0) {
            warn(user + " samples its base colour with TEXCOORD_" + std::to_string(info.texCoord) +
                 "; Voltex uses TEXCOORD_0");
        }
        int source = model_.textures[size_t(info.index)].source;
        if (source < 0) {
            warn("texture " + std::to_string(info.index) + " has no image Voltex can decode; " +
                 user + " is drawn untextured");
            return -1;
        }
        if (size_t(source) >= model_.images.size()) {
            throw error("texture " + std::to_string(info.index) + " refers to missing image " +
                        std::to_string(source));
        }
        auto known = textureOfImage_.find(source);
        if (known != textureOfImage_.end()) return known->second;

        const tinygltf::Image& image = model_.images[size_t(source)];
        const std::string imageName = "image " + std::to_string(source);
        const uint8_t* bytes = nullptr;
        size_t size = 0;
        if (image.bufferView >= 0) {
            size = bufferView(image.bufferView, imageName).byteLength;
            bytes = viewData(image.bufferView, 0, 1, size, 1, imageName);
        } else if (auto it = images_.bytes.find(source); it != images_.bytes.end()) {
            bytes = it->second.data();
            size = it->second.size();
        }
        int32_t result = -1;
        if (!bytes || size == 0) {
            warn(imageName + " ('" + image.uri + "') could not be loaded; " + user +
                 " is drawn untextured");
        } else {
            try {
                Image8 decoded = decodeImageRgba8(bytes, size);
                Texture tex;
                tex.width = decoded.width;
                tex.height = decoded.height;
                tex.rgba = std::move(decoded.pixels);
                result = int32_t(scene_.textures.size());
                scene_.textures.push_back(std::move(tex));
            } catch (const std::runtime_error& e) {
                warn(imageName + ": " + e.what() + "; " + user + " is drawn untextured");
            }
        }
        textureOfImage_[source] = result;
        return result;
    }

    uint32_t materialIndex(int gltfMaterial, const std::string& user) {
        if (gltfMaterial >= 0) {
            if (size_t(gltfMaterial) >= model_.materials.size()) {
                throw error(user + " refers to missing material " + std::to_string(gltfMaterial));
            }
            return uint32_t(gltfMaterial);  // materials were converted one to one
        }
        if (defaultMaterial_ < 0) {
            defaultMaterial_ = int(scene_.materials.size());
            scene_.materials.push_back(Material{});
        }
        return uint32_t(defaultMaterial_);
    }

    // ---- meshes ----------------------------------------------------------------------------

    // Scene mesh for (glTF mesh, primitive), converted on first use; -1 when not drawable.
    int meshFor(int meshIndex, int primIndex) {
        auto key = std::make_pair(meshIndex, primIndex);
        auto it = meshOfPrimitive_.find(key);
        if (it != meshOfPrimitive_.end()) return it->second;
        std::optional<Mesh> mesh = convertPrimitive(meshIndex, primIndex);
        int result = -1;
        if (mesh) {
            result = int(scene_.meshes.size());
            scene_.meshes.push_back(std::move(*mesh));
        }
        meshOfPrimitive_[key] = result;
        return result;
    }

    std::optional<Mesh> convertPrimitive(int meshIndex, int primIndex) {
        const tinygltf::Mesh& gmesh = model_.meshes[size_t(meshIndex)];
        const tinygltf::Primitive& prim = gmesh.primitives[size_t(primIndex)];
        const std::string label =
            "mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(primIndex);
        int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            return std::nullopt;  // points and lines have no surface to draw
        }
        auto position = prim.attributes.find("POSITION");
        if (position == prim.attributes.end()) throw error(label + " has no POSITION attribute");

        Mesh mesh;
        mesh.name = gmesh.name.empty() ? label : gmesh.name;
        if (gmesh.primitives.size() > 1) mesh.name += "#" + std::to_string(primIndex);

        std::vector<float> positions = readFloats(position->second, 3, label + " POSITION");
        const size_t vertexCount = positions.size() / 3;
        if (vertexCount > size_t(UINT32_MAX)) throw error(label + " has too many vertices");
        mesh.vertices.resize(vertexCount,
                             Vertex{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec2(0.0f)});
        for (size_t i = 0; i < vertexCount; ++i) {
            mesh.vertices[i].position = glm::make_vec3(&positions[i * 3]);
        }

        bool hasNormals = false;
        if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
            std::vector<float> normals = readFloats(it->second, 3, label + " NORMAL");
            requireCount(normals.size() / 3, vertexCount, label, "NORMAL");
            for (size_t i = 0; i < vertexCount; ++i) {
                mesh.vertices[i].normal = glm::make_vec3(&normals[i * 3]);
            }
            hasNormals = true;
        }
        if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end()) {
            std::vector<float> uvs = readFloats(it->second, 2, label + " TEXCOORD_0");
            requireCount(uvs.size() / 2, vertexCount, label, "TEXCOORD_0");
            for (size_t i = 0; i < vertexCount; ++i) {
                mesh.vertices[i].uv = glm::make_vec2(&uvs[i * 2]);
            }
        }

        std::vector<uint32_t> order;
        if (prim.indices >= 0) {
            order = readIndices(prim.indices, label + " indices");
        } else {
            order.resize(vertexCount);
            for (size_t i = 0; i < vertexCount; ++i) order[i] = uint32_t(i);
        }
        for (uint32_t index : order) {
            if (index >= vertexCount) {
                throw error(label + " index " + std::to_string(index) + " is out of range (" +
                            std::to_string(vertexCount) + " vertices)");
            }
        }
        mesh.indices = toTriangleList(order, mode, label);
        if (mesh.indices.empty()) return std::nullopt;

        mesh.material = materialIndex(prim.material, label);
        if (!hasNormals) generateSmoothNormals(mesh);
        validateMesh(path_, mesh);
        return mesh;
    }

    void requireCount(size_t count, size_t vertexCount, const std::string& label,
                      const char* semantic) const {
        if (count != vertexCount) {
            throw error(label + " has " + std::to_string(count) + " " + semantic + " values for " +
                        std::to_string(vertexCount) + " positions");
        }
    }

    std::vector<uint32_t> toTriangleList(const std::vector<uint32_t>& order, int mode,
                                         const std::string& label) const {
        std::vector<uint32_t> tris;
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            tris = order;
            if (tris.size() % 3 != 0) {
                warn(label + " has " + std::to_string(tris.size()) +
                     " indices, not a multiple of 3; the last partial triangle is dropped");
                tris.resize(tris.size() - tris.size() % 3);
            }
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            // Every other triangle is flipped back to keep counter-clockwise winding.
            for (size_t i = 0; i + 2 < order.size(); ++i) {
                bool even = (i % 2) == 0;
                tris.insert(tris.end(),
                            {order[even ? i : i + 1], order[even ? i + 1 : i], order[i + 2]});
            }
        } else {  // TRIANGLE_FAN
            for (size_t i = 1; i + 1 < order.size(); ++i) {
                tris.insert(tris.end(), {order[0], order[i], order[i + 1]});
            }
        }
        return tris;
    }

    // ---- node hierarchy --------------------------------------------------------------------

    glm::mat4 localTransform(const tinygltf::Node& node, int index) const {
        glm::mat4 m(1.0f);
        if (node.matrix.size() == 16) {
            m = glm::mat4(glm::make_mat4(node.matrix.data()));  // both column-major
        } else {
            if (node.translation.size() == 3) {
                m = glm::translate(m,
                                   glm::vec3(float(node.translation[0]), float(node.translation[1]),
                                             float(node.translation[2])));
            }
            if (node.rotation.size() == 4) {
                // glTF stores (x, y, z, w); glm::quat's constructor takes w first.
                glm::quat q(float(node.rotation[3]), float(node.rotation[0]),
                            float(node.rotation[1]), float(node.rotation[2]));
                float len = glm::length(q);
                if (len > 0.0f && std::isfinite(len)) m *= glm::mat4_cast(q / len);
            }
            if (node.scale.size() == 3) {
                m = glm::scale(
                    m, glm::vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2])));
            }
        }
        if (!isFiniteMatrix(m)) {
            throw error("node " + std::to_string(index) + " has a non-finite transform");
        }
        return m;
    }

    void traverseScene() {
        std::vector<int> roots;
        if (!model_.scenes.empty()) {
            size_t s =
                (model_.defaultScene >= 0 && size_t(model_.defaultScene) < model_.scenes.size())
                    ? size_t(model_.defaultScene)
                    : 0;
            roots = model_.scenes[s].nodes;
        } else {
            // No scene: every node that is nobody's child is a root.
            std::vector<bool> isChild(model_.nodes.size(), false);
            for (const tinygltf::Node& node : model_.nodes) {
                for (int child : node.children) {
                    if (child >= 0 && size_t(child) < isChild.size()) isChild[size_t(child)] = true;
                }
            }
            for (size_t i = 0; i < model_.nodes.size(); ++i) {
                if (!isChild[i]) roots.push_back(int(i));
            }
        }
        std::vector<char> onPath(model_.nodes.size(), 0);
        for (int root : roots) visitNode(root, glm::mat4(1.0f), onPath, 0);
    }

    void visitNode(int index, const glm::mat4& parent, std::vector<char>& onPath, int depth) {
        if (index < 0 || size_t(index) >= model_.nodes.size()) {
            throw error("the node hierarchy refers to missing node " + std::to_string(index));
        }
        if (onPath[size_t(index)]) {
            throw error("node " + std::to_string(index) +
                        " is its own ancestor (the node hierarchy has a cycle)");
        }
        if (++nodeVisits_ > kMaxNodeVisits || depth > kMaxNodeDepth) {
            throw error("the node hierarchy is too large or too deep");
        }
        const tinygltf::Node& node = model_.nodes[size_t(index)];
        const glm::mat4 world = parent * localTransform(node, index);
        const std::string name = "node " + std::to_string(index);

        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= model_.meshes.size()) {
                throw error(name + " refers to missing mesh " + std::to_string(node.mesh));
            }
            const size_t primitives = model_.meshes[size_t(node.mesh)].primitives.size();
            for (size_t p = 0; p < primitives; ++p) {
                int mesh = meshFor(node.mesh, int(p));
                if (mesh >= 0) scene_.instances.push_back(Instance{uint32_t(mesh), world});
            }
        }
        if (node.camera >= 0 && !scene_.hasCamera) takeCamera(node, world, name);
        if (!scene_.hasLight) takeLight(node, world, name);

        onPath[size_t(index)] = 1;
        for (int child : node.children) visitNode(child, world, onPath, depth + 1);
        onPath[size_t(index)] = 0;
    }

    void takeCamera(const tinygltf::Node& node, const glm::mat4& world, const std::string& name) {
        if (size_t(node.camera) >= model_.cameras.size()) {
            throw error(name + " refers to missing camera " + std::to_string(node.camera));
        }
        const tinygltf::Camera& cam = model_.cameras[size_t(node.camera)];
        if (cam.type != "perspective") return;  // orthographic cameras are not supported
        glm::vec3 forward = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
        glm::vec3 up = glm::mat3(world) * glm::vec3(0.0f, 1.0f, 0.0f);
        if (!(glm::length(forward) > 0.0f) || !(glm::length(up) > 0.0f)) return;
        Camera& out = scene_.camera;
        out.eye = glm::vec3(world[3]);
        out.target = out.eye + glm::normalize(forward);
        out.up = glm::normalize(up);
        double yfov = cam.perspective.yfov;
        if (std::isfinite(yfov) && yfov > 0.0 && yfov < glm::pi<double>()) out.yfov = float(yfov);
        scene_.hasCamera = true;
    }

    void takeLight(const tinygltf::Node& node, const glm::mat4& world, const std::string& name) {
        auto ext = node.extensions.find("KHR_lights_punctual");
        if (ext == node.extensions.end() || !ext->second.IsObject()) return;
        const tinygltf::Value& lightRef = ext->second.Get("light");
        if (!lightRef.IsNumber()) return;
        int index = lightRef.GetNumberAsInt();
        if (index < 0 || size_t(index) >= model_.lights.size()) {
            throw error(name + " refers to missing light " + std::to_string(index));
        }
        const tinygltf::Light& light = model_.lights[size_t(index)];
        if (light.type != "directional") return;  // point and spot lights are not supported
        glm::vec3 dir = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
        if (!(glm::length(dir) > 0.0f)) return;
        scene_.light.direction = glm::normalize(dir);
        if (light.color.size() == 3) {
            glm::vec3 color(float(light.color[0]), float(light.color[1]), float(light.color[2]));
            if (std::isfinite(color.x + color.y + color.z)) {
                scene_.light.color = glm::max(color, glm::vec3(0.0f));
            }
        }
        scene_.light.intensity = mapLightIntensity(light.intensity);
        scene_.hasLight = true;
    }

    std::filesystem::path path_;
    tinygltf::Model model_;
    CapturedImages images_;
    Scene scene_;
    std::map<std::pair<int, int>, int> meshOfPrimitive_;
    std::map<int, int32_t> textureOfImage_;
    int defaultMaterial_ = -1;
    size_t nodeVisits_ = 0;
};

}  // namespace

Scene loadGltf(const std::filesystem::path& path) { return GltfLoader(path).load(); }

}  // namespace voltex
