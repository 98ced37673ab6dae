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
#include <iostream>
#include <map>
#include <set>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "scene/file_io.h"
#include "scene/gltf_precheck.h"
#include "scene/image_io.h"
#include "scene/mesh_util.h"
#include "scene/scene.h"

namespace voltex {
namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and are read with memcpy");

// Bounds on what a file may claim before we allocate or expand; far above real assets. The
// scene-wide ones (triangles, vertices, instances, texture bytes) are in LoadLimits.
constexpr size_t kMaxAccessorElements = size_t(1) << 31;
// Nodes visited while expanding the hierarchy, instances or not: a DAG of 40 empty nodes that
// each list the next twice would otherwise be walked 2^40 times.
constexpr uint64_t kMaxNodeVisits = 10'000'000;

// tinygltf's file access, limited to regular files of at most kMaxSceneFileBytes: a buffer or
// image URI may name /dev/zero or a FIFO as easily as a .bin.
bool fileExists(const std::string& path, void*) {
    std::error_code ec;
    return std::filesystem::exists(path, ec);
}

std::string expandPath(const std::string& path, void*) { return path; }  // no "~" expansion

bool readFileForTinygltf(std::vector<unsigned char>* out, std::string* err,
                         const std::string& path, void*) {
    FileContents file = readRegularFile(path, kMaxSceneFileBytes);
    if (!file.ok()) {
        if (err) *err += "'" + path + "' " + file.problem + "\n";
        return false;
    }
    *out = std::move(file.bytes);
    return true;
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&,
                 void*) {
    if (err) *err += "writing is not supported\n";
    return false;
}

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

// The name of a point or line primitive mode (0 to 3).
const char* pointOrLineModeName(int mode) {
    static const char* const kNames[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    return kNames[mode];
}

bool isIndexComponent(int componentType) {
    return componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
           componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

// A KHR_lights_punctual directional light's intensity is an illuminance in lux, and so is
// DirectionalLight::intensity (docs/images.md): taken as written. Only a value that is not a
// finite non-negative number falls back to the default sun.
float mapLightIntensity(double intensity) {
    if (!std::isfinite(intensity) || intensity < 0.0) return DirectionalLight::kDefaultIlluminanceLux;
    return float(intensity);
}

class GltfLoader {
public:
    GltfLoader(const std::filesystem::path& path, const LoadLimits& limits)
        : path_(path), limits_(limits) {}

    Scene load() {
        parse();
        convertMaterials();
        traverseScene();
        // A file's lights replace the default sun: with point and spot lights but no
        // directional light, the scene has no sun at all.
        scene_.hasLight = sunTaken_ || !scene_.localLights.empty();
        if (!sunTaken_ && !scene_.localLights.empty()) scene_.light.intensity = 0.0f;
        if (scene_.materials.empty()) scene_.materials.push_back(Material{});
        reportUndrawnPrimitives();
        checkLoadedScene(path_, scene_, limits_);
        fitCameraToBounds(scene_);
        return std::move(scene_);
    }

private:
    SceneError error(const std::string& reason) const { return sceneError(path_, reason); }

    void warn(const std::string& message) const {
        std::cerr << "warning: " << path_.string() << ": " << message << "\n";
    }

    // Point and line primitives of the scene's meshes, which are not drawn: a warning, or the
    // reason a file has nothing to draw.
    void reportUndrawnPrimitives() const {
        if (undrawnPrimitives_ == 0) return;
        const size_t more = undrawnPrimitives_ - 1;
        const std::string which =
            firstUndrawn_ + (more == 0 ? "" : " and " + std::to_string(more) + " more point or line primitive" +
                                                  (more == 1 ? "" : "s"));
        if (scene_.triangleCount() == 0)
            throw error("contains no triangles: " + which + " " + (more == 0 ? "is" : "are") +
                        " not drawn (Voltex draws triangles only)");
        warn(which + (more == 0 ? " is" : " are") + " not drawn: Voltex draws triangles only");
    }

    void parse() {
        const std::vector<uint8_t> bytes = readRegularFileOrThrow(path_, kMaxSceneFileBytes);
        if (bytes.empty()) throw error("is empty");
        // Pick the parser by content, not extension: a .gltf that is really binary is common.
        const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
        // Everything tinygltf does not check about the JSON, checked before it converts it.
        const std::string_view json = gltfJsonText(path_, bytes, binary);
        checkJsonDepth(path_, json);
        checkGltfJson(path_, json, limits_.ignoreRequiredExtensions, [this](const std::string& m) { warn(m); });

        tinygltf::TinyGLTF ctx;
        ctx.SetImageLoader(&captureImage, &images_);
        tinygltf::FsCallbacks fs;
        fs.FileExists = &fileExists;
        fs.ExpandFilePath = &expandPath;
        fs.ReadWholeFile = &readFileForTinygltf;
        fs.WriteWholeFile = &refuseWrite;
        fs.user_data = nullptr;
        ctx.SetFsCallbacks(fs);
        const std::string baseDir = path_.parent_path().string();
        std::string err, warnings;
        bool ok = false;
        try {
            // Both sizes fit: readRegularFile caps the file at 2 GiB.
            ok = binary ? ctx.LoadBinaryFromMemory(&model_, &err, &warnings, bytes.data(),
                                                   unsigned(bytes.size()), baseDir)
                        : ctx.LoadASCIIFromString(&model_, &err, &warnings,
                                                  reinterpret_cast<const char*>(bytes.data()),
                                                  unsigned(bytes.size()), baseDir);
        } catch (const std::exception& e) {
            throw error(std::string("cannot parse glTF (") + e.what() + ")");
        }
        if (!ok) {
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
    // The element count of accessor `index`, checked against `maxElements` (what the caller
    // can accept: the vertex budget, the position count) before anything is allocated.
    size_t accessorCount(int index, size_t maxElements, const std::string& user,
                         const std::string& limit) const {
        if (index < 0 || size_t(index) >= model_.accessors.size()) {
            throw error(user + " refers to missing accessor " + std::to_string(index));
        }
        const size_t count = model_.accessors[size_t(index)].count;
        if (count > maxElements) {
            throw error("accessor " + std::to_string(index) + " (" + user + ") has " +
                        std::to_string(count) + " elements, above " + limit);
        }
        return count;
    }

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

        // Every view is checked against its buffer before `out` is allocated: the count is
        // the file's claim, and only a view that holds it makes the allocation legitimate.
        const uint8_t* base = nullptr;
        size_t stride = elementSize;
        if (acc.bufferView >= 0) {
            stride = bufferView(acc.bufferView, name).byteStride;
            if (stride == 0) stride = elementSize;
            if (stride < elementSize) {
                throw error(name + " has byteStride " + std::to_string(stride) +
                            ", less than its " + std::to_string(elementSize) + "-byte elements");
            }
            base = viewData(acc.bufferView, acc.byteOffset, stride, acc.count, elementSize, name);
        }
        const uint8_t* sparseIndices = nullptr;
        const uint8_t* sparseValues = nullptr;
        size_t sparseCount = 0, sparseIndexSize = 0;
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
            sparseCount = size_t(sparse.count);
            sparseIndexSize =
                size_t(tinygltf::GetComponentSizeInBytes(uint32_t(sparse.indices.componentType)));
            sparseIndices = viewData(sparse.indices.bufferView, size_t(sparse.indices.byteOffset),
                                     sparseIndexSize, sparseCount, sparseIndexSize,
                                     name + " sparse indices");
            sparseValues = viewData(sparse.values.bufferView, size_t(sparse.values.byteOffset),
                                    elementSize, sparseCount, elementSize, name + " sparse values");
        }

        // Without a buffer view the accessor is all zeros (plus its sparse values); its count
        // was bounded by the caller's budget.
        std::vector<T> out(acc.count * size_t(components), T{});
        if (base) {
            for (size_t i = 0; i < acc.count; ++i) {
                const uint8_t* element = base + i * stride;
                for (int c = 0; c < components; ++c) {
                    out[i * size_t(components) + size_t(c)] =
                        convert(element + size_t(c) * size_t(componentSize), acc.componentType,
                                acc.normalized);
                }
            }
        }

        for (size_t k = 0; k < sparseCount; ++k) {
            uint32_t target = readComponentAsIndex(sparseIndices + k * sparseIndexSize,
                                                   acc.sparse.indices.componentType);
            if (target >= acc.count) {
                throw error(name + " has sparse index " + std::to_string(target) +
                            " out of range (" + std::to_string(acc.count) + " elements)");
            }
            for (int c = 0; c < components; ++c) {
                out[size_t(target) * size_t(components) + size_t(c)] =
                    convert(sparseValues + k * elementSize + size_t(c) * size_t(componentSize),
                            acc.componentType, acc.normalized);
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
            const std::string user = "material " + std::to_string(i);
            Material m;
            m.name = gm.name;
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
            m.baseColorTexture = textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                            pbr.baseColorTexture.extensions, ColorSpace::Srgb, user,
                                            "base colour");
            m.metallicRoughnessTexture =
                textureRef(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                           pbr.metallicRoughnessTexture.extensions, ColorSpace::Linear, user,
                           "metallic-roughness");
            m.normalTexture = textureRef(gm.normalTexture.index, gm.normalTexture.texCoord,
                                         gm.normalTexture.extensions, ColorSpace::Linear, user, "normal");
            m.normalScale = finiteOr(gm.normalTexture.scale, 1.0, user + "'s normalTexture.scale");
            m.occlusionTexture = textureRef(gm.occlusionTexture.index, gm.occlusionTexture.texCoord,
                                            gm.occlusionTexture.extensions, ColorSpace::Linear, user,
                                            "occlusion");
            m.occlusionStrength = std::clamp(
                finiteOr(gm.occlusionTexture.strength, 1.0, user + "'s occlusionTexture.strength"), 0.0f, 1.0f);
            if (gm.emissiveFactor.size() == 3) {
                const glm::vec3 e(float(gm.emissiveFactor[0]), float(gm.emissiveFactor[1]),
                                  float(gm.emissiveFactor[2]));
                if (std::isfinite(e.x + e.y + e.z)) {
                    m.emissiveFactor = glm::max(e, glm::vec3(0.0f));
                } else {
                    warn(user + "'s emissiveFactor is not finite; it is drawn without emission");
                }
            }
            m.emissiveTexture = textureRef(gm.emissiveTexture.index, gm.emissiveTexture.texCoord,
                                           gm.emissiveTexture.extensions, ColorSpace::Srgb, user, "emissive");
            m.emissiveStrength = emissiveStrength(gm, user);
            if (gm.alphaMode == "MASK") {
                m.alphaMode = AlphaMode::Mask;
            } else if (gm.alphaMode == "BLEND") {
                m.alphaMode = AlphaMode::Blend;
            } else if (gm.alphaMode != "OPAQUE") {
                warn(user + " has alphaMode '" + gm.alphaMode + "', not OPAQUE, MASK or BLEND; it is drawn opaque");
            }
            m.alphaCutoff = finiteOr(gm.alphaCutoff, 0.5, user + "'s alphaCutoff");
            if (m.alphaCutoff < 0.0f) {
                warn(user + " has alphaCutoff " + std::to_string(m.alphaCutoff) + ", below 0; using 0.5");
                m.alphaCutoff = 0.5f;
            }
            m.doubleSided = gm.doubleSided;  // glTF's default is false (tinygltf's too)
            scene_.materials.push_back(m);
        }
    }

    // `value` as a float, or `fallback` with a warning when it is not finite (a JSON number
    // such as 1e999 parses as infinity).
    float finiteOr(double value, double fallback, const std::string& what) const {
        if (std::isfinite(value) && std::isfinite(float(value))) return float(value);
        warn(what + " is " + std::to_string(value) + ", not a finite number; using " + std::to_string(fallback));
        return float(fallback);
    }

    // KHR_materials_emissive_strength: a non-negative multiplier of the emissive colour.
    float emissiveStrength(const tinygltf::Material& gm, const std::string& user) const {
        auto ext = gm.extensions.find("KHR_materials_emissive_strength");
        if (ext == gm.extensions.end()) return 1.0f;
        const tinygltf::Value& v = ext->second;
        if (!v.IsObject() || !v.Has("emissiveStrength")) return 1.0f;  // the extension's default
        const tinygltf::Value& strength = v.Get("emissiveStrength");
        const double value = strength.IsNumber() ? strength.GetNumberAsDouble() : -1.0;
        if (!(value >= 0.0) || !std::isfinite(float(value))) {
            warn(user + "'s KHR_materials_emissive_strength has an emissiveStrength that is not a "
                 "finite number >= 0; using 1");
            return 1.0f;
        }
        return float(value);
    }

    // KHR_texture_transform on a textureInfo; its texCoord, when given, replaces `texCoord`.
    TextureTransform textureTransform(const tinygltf::ExtensionMap& extensions, const std::string& where,
                                      int& texCoord) const {
        TextureTransform t;
        auto ext = extensions.find("KHR_texture_transform");
        if (ext == extensions.end()) return t;
        const tinygltf::Value& v = ext->second;
        if (!v.IsObject()) {
            warn(where + " has a KHR_texture_transform that is not an object; it is drawn untransformed");
            return t;
        }
        bool ok = true;
        auto number = [&](const tinygltf::Value& x, float& out) {
            if (!x.IsNumber()) return false;
            out = float(x.GetNumberAsDouble());  // a double above 3.4e38 becomes inf here
            return std::isfinite(out);
        };
        auto pair = [&](const char* key, glm::vec2& out) {
            if (!v.Has(key)) return;
            const tinygltf::Value& a = v.Get(key);
            if (!a.IsArray() || a.ArrayLen() != 2 || !number(a.Get(0), out.x) || !number(a.Get(1), out.y))
                ok = false;
        };
        pair("offset", t.offset);
        pair("scale", t.scale);
        if (v.Has("rotation") && !number(v.Get("rotation"), t.rotation)) ok = false;
        if (!ok) {
            // (The JSON types and sizes are gltf_schema's: this is a number beyond a float.)
            warn(where + " has a KHR_texture_transform whose offset, rotation or scale is not finite "
                 "as a float; it is drawn untransformed");
            t = TextureTransform{};
        }
        if (v.Has("texCoord")) {
            const tinygltf::Value& c = v.Get("texCoord");
            if (c.IsNumber()) texCoord = c.GetNumberAsInt();  // gltf_precheck: an integer >= 0
        }
        return t;
    }

    // One texture slot of a material: the texture decoded in `colorSpace`, its set, transform
    // and sampler.
    TextureRef textureRef(int index, int texCoord, const tinygltf::ExtensionMap& extensions,
                          ColorSpace colorSpace, const std::string& user, const std::string& slot) {
        TextureRef ref;
        if (index < 0) return ref;
        const std::string where = user + "'s " + slot + " texture";
        ref.transform = textureTransform(extensions, where, texCoord);
        if (texCoord < 0 || texCoord > 1) {
            warn(where + " samples TEXCOORD_" + std::to_string(texCoord) +
                 "; Voltex reads sets 0 and 1, so it samples TEXCOORD_0");
            texCoord = 0;
        }
        ref.texCoord = uint32_t(texCoord);
        const std::string without = slot == "base colour" ? user + " is drawn untextured"
                                                          : user + " is drawn without its " + slot + " texture";
        ref.texture = textureFor(index, colorSpace, user, without);
        ref.sampler = samplerOf(index);
        return ref;
    }

    // The sampler of texture `index` (checked by textureFor); absent: repeat, linear, mipmapped.
    SamplerDesc samplerOf(int index) {
        const int sampler = model_.textures[size_t(index)].sampler;
        if (sampler < 0) return SamplerDesc{};
        if (size_t(sampler) >= model_.samplers.size()) {
            throw error("texture " + std::to_string(index) + " refers to missing sampler " + std::to_string(sampler));
        }
        if (auto known = samplers_.find(sampler); known != samplers_.end()) return known->second;
        const tinygltf::Sampler& gs = model_.samplers[size_t(sampler)];
        const std::string name = "sampler " + std::to_string(sampler);
        SamplerDesc d;
        switch (gs.magFilter) {
            case -1: break;  // absent: the implementation's choice
            case TINYGLTF_TEXTURE_FILTER_NEAREST: d.magFilter = TextureFilter::Nearest; break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR: d.magFilter = TextureFilter::Linear; break;
            default: warn(name + " has unknown magFilter " + std::to_string(gs.magFilter) + "; using LINEAR");
        }
        switch (gs.minFilter) {
            case -1: break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST:
                d.minFilter = TextureFilter::Nearest, d.mipFilter = TextureFilter::Nearest, d.mipmaps = false;
                break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR:
                d.minFilter = TextureFilter::Linear, d.mipFilter = TextureFilter::Nearest, d.mipmaps = false;
                break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
                d.minFilter = TextureFilter::Nearest, d.mipFilter = TextureFilter::Nearest;
                break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
                d.minFilter = TextureFilter::Linear, d.mipFilter = TextureFilter::Nearest;
                break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
                d.minFilter = TextureFilter::Nearest, d.mipFilter = TextureFilter::Linear;
                break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
                d.minFilter = TextureFilter::Linear, d.mipFilter = TextureFilter::Linear;
                break;
            default:
                warn(name + " has unknown minFilter " + std::to_string(gs.minFilter) +
                     "; using LINEAR_MIPMAP_LINEAR");
        }
        auto wrap = [&](int mode, const char* axis) {
            switch (mode) {
                case TINYGLTF_TEXTURE_WRAP_REPEAT: return TextureWrap::Repeat;
                case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::ClampToEdge;
                case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::MirroredRepeat;
                default:
                    warn(name + " has unknown " + axis + " " + std::to_string(mode) + "; using REPEAT");
                    return TextureWrap::Repeat;
            }
        };
        d.wrapS = wrap(gs.wrapS, "wrapS");
        d.wrapT = wrap(gs.wrapT, "wrapT");
        samplers_[sampler] = d;
        return d;
    }

    // Texture `index` decoded in `colorSpace`, -1 (warned) when it cannot be. Each image is
    // decoded once; one used both as colour and as data becomes two Textures, both counted in
    // the texture budget.
    int32_t textureFor(int index, ColorSpace colorSpace, const std::string& user, const std::string& without) {
        if (size_t(index) >= model_.textures.size()) {
            throw error(user + " refers to missing texture " + std::to_string(index));
        }
        int source = model_.textures[size_t(index)].source;
        if (source < 0) {
            warn("texture " + std::to_string(index) + " has no image Voltex can decode; " + without);
            return -1;
        }
        if (size_t(source) >= model_.images.size()) {
            throw error("texture " + std::to_string(index) + " refers to missing image " +
                        std::to_string(source));
        }
        const auto key = std::make_pair(source, colorSpace);
        if (auto known = textureOfImage_.find(key); known != textureOfImage_.end()) return known->second;
        const std::string imageName = "image " + std::to_string(source);
        auto budget = [&](const std::string& why) { return error(imageName + " " + why); };
        const ColorSpace other = colorSpace == ColorSpace::Srgb ? ColorSpace::Linear : ColorSpace::Srgb;
        if (auto decoded = textureOfImage_.find(std::make_pair(source, other)); decoded != textureOfImage_.end()) {
            int32_t result = -1;
            if (decoded->second >= 0) {  // the same texels, sampled the other way
                Texture copy = scene_.textures[size_t(decoded->second)];
                copy.colorSpace = colorSpace;
                result = addDerivedTexture(scene_, textureBytes_, std::move(copy), limits_, budget);
            }
            textureOfImage_[key] = result;
            return result;
        }

        const tinygltf::Image& image = model_.images[size_t(source)];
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
            warn(imageName + " ('" + image.uri + "') could not be loaded; " + without);
        } else {
            try {
                result = addTexture(scene_, textureBytes_, bytes, size, limits_, budget, colorSpace);
            } catch (const SceneError&) {
                throw;  // over the scene's texture budget: the scene is too large, not the image
            } catch (const std::runtime_error& e) {
                warn(imageName + ": " + e.what() + "; " + without);
            }
        }
        textureOfImage_[key] = result;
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
        if (mode > TINYGLTF_MODE_TRIANGLE_FAN)
            throw error(label + " has mode " + std::to_string(mode) + ", which is not a glTF primitive mode (0 to 6)");
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            // Points and lines have no surface to draw (or shadow); reported in load().
            if (undrawnPrimitives_++ == 0) firstUndrawn_ = label + " (" + pointOrLineModeName(mode) + ")";
            return std::nullopt;
        }
        auto position = prim.attributes.find("POSITION");
        if (position == prim.attributes.end()) throw error(label + " has no POSITION attribute");

        Mesh mesh;
        mesh.name = gmesh.name.empty() ? label : gmesh.name;
        if (gmesh.primitives.size() > 1) mesh.name += "#" + std::to_string(primIndex);

        const uint64_t vertexBudget = limits_.maxVertices - std::min(limits_.maxVertices, vertices_);
        accessorCount(position->second, size_t(std::min<uint64_t>(vertexBudget, UINT32_MAX)),
                      label + " POSITION",
                      "the limit of " + std::to_string(limits_.maxVertices) +
                          " vertices in a scene (with the meshes before it)");
        std::vector<float> positions = readFloats(position->second, 3, label + " POSITION");
        const size_t vertexCount = positions.size() / 3;
        vertices_ += vertexCount;
        mesh.vertices.resize(vertexCount,
                             Vertex{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec2(0.0f)});
        for (size_t i = 0; i < vertexCount; ++i) {
            mesh.vertices[i].position = glm::make_vec3(&positions[i * 3]);
        }

        bool hasNormals = false;
        const std::string perVertex = "its " + std::to_string(vertexCount) + " positions";
        if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
            accessorCount(it->second, vertexCount, label + " NORMAL", perVertex);
            std::vector<float> normals = readFloats(it->second, 3, label + " NORMAL");
            requireCount(normals.size() / 3, vertexCount, label, "NORMAL");
            for (size_t i = 0; i < vertexCount; ++i) {
                mesh.vertices[i].normal = glm::make_vec3(&normals[i * 3]);
            }
            hasNormals = true;
        }
        if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end()) {
            accessorCount(it->second, vertexCount, label + " TEXCOORD_0", perVertex);
            std::vector<float> uvs = readFloats(it->second, 2, label + " TEXCOORD_0");
            requireCount(uvs.size() / 2, vertexCount, label, "TEXCOORD_0");
            for (size_t i = 0; i < vertexCount; ++i) {
                mesh.vertices[i].uv = glm::make_vec2(&uvs[i * 2]);
            }
        }

        const ShadingAttributes shading = readShadingAttributes(prim, label, vertexCount, perVertex);
        readDeformation(gmesh, prim, label, vertexCount, perVertex, mesh.deformation);

        std::vector<uint32_t> order;
        if (prim.indices >= 0) {
            // Strips and fans make one triangle per index, lists one per three.
            const uint64_t maxIndices = limits_.maxTriangles * 3 + 2;
            accessorCount(prim.indices, size_t(std::min<uint64_t>(maxIndices, kMaxAccessorElements)),
                          label + " indices",
                          "what the limit of " + std::to_string(limits_.maxTriangles) +
                              " triangles can use");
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
        attachShadingAttributes(mesh, shading, label);
        return mesh;
    }

    // TANGENT, TEXCOORD_1 and COLOR_0, read into VertexAttributes (empty when it has none).
    struct ShadingAttributes {
        std::vector<VertexAttributes> values;
        bool tangents = false, uv1 = false, colors = false;
    };

    ShadingAttributes readShadingAttributes(const tinygltf::Primitive& prim, const std::string& label,
                                            size_t vertexCount, const std::string& perVertex) const {
        ShadingAttributes out;
        auto allocate = [&] {
            if (out.values.empty()) out.values.resize(vertexCount);
        };
        if (auto it = prim.attributes.find("TANGENT"); it != prim.attributes.end()) {
            accessorCount(it->second, vertexCount, label + " TANGENT", perVertex);
            std::vector<float> t = readFloats(it->second, 4, label + " TANGENT");
            requireCount(t.size() / 4, vertexCount, label, "TANGENT");
            allocate();
            for (size_t i = 0; i < vertexCount; ++i) out.values[i].tangent = glm::make_vec4(&t[i * 4]);
            out.tangents = true;
        }
        if (auto it = prim.attributes.find("TEXCOORD_1"); it != prim.attributes.end()) {
            accessorCount(it->second, vertexCount, label + " TEXCOORD_1", perVertex);
            std::vector<float> uv = readFloats(it->second, 2, label + " TEXCOORD_1");
            requireCount(uv.size() / 2, vertexCount, label, "TEXCOORD_1");
            allocate();
            for (size_t i = 0; i < vertexCount; ++i) {
                const glm::vec2 v = glm::make_vec2(&uv[i * 2]);
                out.values[i].uv1 = std::isfinite(v.x) && std::isfinite(v.y) ? v : glm::vec2(0.0f);
            }
            out.uv1 = true;
        }
        if (auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end()) {
            accessorCount(it->second, vertexCount, label + " COLOR_0", perVertex);
            const tinygltf::Accessor& acc = model_.accessors[size_t(it->second)];
            const int components = tinygltf::GetNumComponentsInType(uint32_t(acc.type));
            const std::string name = "accessor " + std::to_string(it->second) + " (" + label + " COLOR_0)";
            if (components != 3 && components != 4) {
                throw error(name + " has " + std::to_string(components) +
                            " components per element, expected 3 (RGB) or 4 (RGBA)");
            }
            if (acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
                acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
                throw error(name + " has component type " + std::to_string(acc.componentType) +
                            ", but colours are float, unsigned byte or unsigned short");
            }
            // Integer colours are unsigned normalised whether or not the file says so.
            std::vector<float> c = readAccessor<float>(it->second, components, label + " COLOR_0", false,
                                                       [](const uint8_t* p, int type, bool) {
                                                           return readComponentAsFloat(p, type, true);
                                                       });
            requireCount(c.size() / size_t(components), vertexCount, label, "COLOR_0");
            allocate();
            for (size_t i = 0; i < vertexCount; ++i) {
                glm::u16vec4 q(65535);
                for (int k = 0; k < components; ++k) {
                    const float v = c[i * size_t(components) + size_t(k)];
                    // NaN becomes 0 (std::clamp keeps NaN; the comparison below does not).
                    const float clamped = v > 0.0f ? std::min(v, 1.0f) : 0.0f;
                    q[k] = uint16_t(std::lround(clamped * 65535.0f));
                }
                out.values[i].color = q;
            }
            out.colors = true;
        }
        return out;
    }

    // After validateMesh (valid indices and unit normals): the file's tangents made unit and
    // orthogonal to the normal, TEXCOORD_1 where the material needs a set the primitive lacks
    // (TEXCOORD_0's, warned), and generated tangents where the material is normal-mapped and
    // the file has none.
    void attachShadingAttributes(Mesh& mesh, const ShadingAttributes& shading, const std::string& label) {
        mesh.attributes = shading.values;
        mesh.hasTangents = shading.tangents;
        mesh.hasColors = shading.colors;
        const size_t count = mesh.vertices.size();
        const Material& m = scene_.materials[mesh.material];
        if (shading.tangents) {
            size_t bad = 0;
            for (size_t i = 0; i < count; ++i) {
                glm::vec4& t = mesh.attributes[i].tangent;
                const glm::vec3& n = mesh.vertices[i].normal;
                glm::vec3 xyz(t);
                xyz -= n * glm::dot(n, xyz);
                const float len = glm::length(xyz);
                if (len > 1e-6f && std::isfinite(len)) {
                    xyz /= len;
                } else {
                    xyz = anyOrthogonal(n);
                    ++bad;
                }
                t = glm::vec4(xyz, t.w < 0.0f ? -1.0f : 1.0f);
            }
            // Only where a normal map reads them (sample models carry unused broken ones).
            if (bad > 0 && m.normalTexture.valid()) {
                warn(label + " has " + std::to_string(bad) + " TANGENT value(s) that are zero, not finite "
                     "or parallel to the normal; each is replaced by a vector orthogonal to the normal");
            }
        }
        const TextureRef* slots[] = {&m.baseColorTexture, &m.metallicRoughnessTexture, &m.normalTexture,
                                     &m.occlusionTexture, &m.emissiveTexture};
        const bool usesSet1 = std::any_of(std::begin(slots), std::end(slots), [](const TextureRef* r) {
            return r->valid() && r->texCoord == 1;
        });
        if (usesSet1 && !shading.uv1) {
            warn(label + " has no TEXCOORD_1, which its material (" + std::to_string(mesh.material) +
                 ") samples; TEXCOORD_0 is used instead");
            if (mesh.attributes.empty()) mesh.attributes.resize(count);
            for (size_t i = 0; i < count; ++i) mesh.attributes[i].uv1 = mesh.vertices[i].uv;
        }
        if (m.normalTexture.valid() && shading.tangents) {
            // TANGENT is dP/du of the untransformed set; the normal map is sampled through its
            // KHR_texture_transform, whose rotation and mirroring turn its frame (mesh_util.h).
            transformTangents(mesh, m.normalTexture.transform);
        } else if (m.normalTexture.valid()) {
            // Generated in the uv the normal map is sampled at (its set, after its transform).
            vertices_ += generateTangents(mesh, m.normalTexture.texCoord, m.normalTexture.transform);
        }
        // Tangent deltas only move the file's tangents (glTF 3.7.2.2); generated ones do not
        // follow the morph (the G-buffer re-orthogonalises them against the morphed normal).
        auto& deltas = mesh.deformation.targetTangents;
        const bool anyDeltas = std::any_of(deltas.begin(), deltas.end(), [](const auto& d) { return !d.empty(); });
        if (anyDeltas && !shading.tangents) {
            if (m.normalTexture.valid()) {
                warn(label + " has morph-target TANGENT deltas but no TANGENT; its tangents are "
                     "generated, and the deltas are ignored");
            }
            for (auto& d : deltas) d.clear();
        }
    }

    // JOINTS_0 / WEIGHTS_0 (skinning) and morph targets (POSITION / NORMAL / TANGENT deltas).
    void readDeformation(const tinygltf::Mesh& gmesh, const tinygltf::Primitive& prim, const std::string& label,
                         size_t vertexCount, const std::string& perVertex, MeshDeformation& d) const {
        // Every JOINTS_n / WEIGHTS_n pair (glTF 3.7.3.3: they come in pairs); beyond one set of
        // four, each vertex keeps its four largest influences, renormalised (as engines that skin
        // with four do), and the file is told how many vertices lost a weight.
        std::vector<std::vector<uint32_t>> jointSets;
        std::vector<std::vector<float>> weightSets;
        for (int n = 0;; ++n) {
            const std::string js = "JOINTS_" + std::to_string(n), ws = "WEIGHTS_" + std::to_string(n);
            auto joints = prim.attributes.find(js);
            auto weights = prim.attributes.find(ws);
            if (joints == prim.attributes.end() && weights == prim.attributes.end()) break;
            if (joints == prim.attributes.end() || weights == prim.attributes.end())
                throw error(label + " has " + (joints == prim.attributes.end() ? ws + " but no " + js : js + " but no " + ws) +
                            " (glTF pairs them)");
            accessorCount(joints->second, vertexCount, label + " " + js, perVertex);
            accessorCount(weights->second, vertexCount, label + " " + ws, perVertex);
            jointSets.push_back(readAccessor<uint32_t>(joints->second, 4, label + " " + js, true,
                                                       [](const uint8_t* p, int type, bool) {
                                                           return readComponentAsIndex(p, type);
                                                       }));
            weightSets.push_back(readFloats(weights->second, 4, label + " " + ws));
            requireCount(jointSets.back().size() / 4, vertexCount, label, js.c_str());
            requireCount(weightSets.back().size() / 4, vertexCount, label, ws.c_str());
        }
        if (!jointSets.empty()) {
            d.joints.resize(vertexCount);
            d.weights.resize(vertexCount);
            size_t truncated = 0;
            std::vector<std::pair<float, uint32_t>> influences;  // (weight, joint), largest first
            for (size_t v = 0; v < vertexCount; ++v) {
                influences.clear();
                for (size_t set = 0; set < jointSets.size(); ++set)
                    for (size_t k = 0; k < 4; ++k)
                        influences.emplace_back(std::max(weightSets[set][v * 4 + k], 0.0f), jointSets[set][v * 4 + k]);
                std::stable_sort(influences.begin(), influences.end(),
                                 [](const auto& a, const auto& b) { return a.first > b.first; });
                if (influences.size() > 4 && influences[4].first > 0.0f) ++truncated;
                glm::vec4 wv(0.0f);
                for (int k = 0; k < 4; ++k) {
                    wv[k] = influences[size_t(k)].first;
                    if (influences[size_t(k)].second > 0xFFFF) throw error(label + " has a joint index above 65535");
                    d.joints[v][k] = uint16_t(influences[size_t(k)].second);
                }
                const float sum = wv.x + wv.y + wv.z + wv.w;
                // Weights must sum to 1 (glTF 3.7.3.3); renormalise what quantisation left off.
                d.weights[v] = sum > 0.0f ? wv / sum : glm::vec4(1, 0, 0, 0);
            }
            if (truncated > 0)
                warn(label + " has " + std::to_string(truncated) + (truncated == 1 ? " vertex" : " vertices") +
                     " with more than 4 joint influences; Voltex skins each with its 4 largest, renormalised");
        }
        for (size_t t = 0; t < prim.targets.size(); ++t) {
            const std::string target = label + " morph target " + std::to_string(t);
            std::vector<glm::vec3> positions(vertexCount, glm::vec3(0.0f)), normals, tangents;
            if (auto it = prim.targets[t].find("POSITION"); it != prim.targets[t].end()) {
                accessorCount(it->second, vertexCount, target + " POSITION", perVertex);
                std::vector<float> v = readFloats(it->second, 3, target + " POSITION");
                requireCount(v.size() / 3, vertexCount, target, "POSITION");
                for (size_t i = 0; i < vertexCount; ++i) positions[i] = glm::make_vec3(&v[i * 3]);
            }
            if (auto it = prim.targets[t].find("NORMAL"); it != prim.targets[t].end()) {
                accessorCount(it->second, vertexCount, target + " NORMAL", perVertex);
                std::vector<float> v = readFloats(it->second, 3, target + " NORMAL");
                requireCount(v.size() / 3, vertexCount, target, "NORMAL");
                normals.resize(vertexCount);
                for (size_t i = 0; i < vertexCount; ++i) normals[i] = glm::make_vec3(&v[i * 3]);
            }
            if (auto it = prim.targets[t].find("TANGENT"); it != prim.targets[t].end()) {
                // vec3: a target moves the tangent's direction, never its handedness.
                accessorCount(it->second, vertexCount, target + " TANGENT", perVertex);
                std::vector<float> v = readFloats(it->second, 3, target + " TANGENT");
                requireCount(v.size() / 3, vertexCount, target, "TANGENT");
                tangents.resize(vertexCount);
                for (size_t i = 0; i < vertexCount; ++i) {
                    const glm::vec3 delta = glm::make_vec3(&v[i * 3]);
                    tangents[i] = std::isfinite(delta.x + delta.y + delta.z) ? delta : glm::vec3(0.0f);
                }
            }
            d.targetPositions.push_back(std::move(positions));
            d.targetNormals.push_back(std::move(normals));
            d.targetTangents.push_back(std::move(tangents));
        }
        if (!prim.targets.empty()) {
            d.defaultWeights.assign(prim.targets.size(), 0.0f);
            for (size_t t = 0; t < prim.targets.size() && t < gmesh.weights.size(); ++t)
                d.defaultWeights[t] = float(gmesh.weights[t]);
        }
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

    std::vector<int> rootNodes() const {
        std::vector<int> roots;
        if (!model_.scenes.empty()) {
            size_t s =
                (model_.defaultScene >= 0 && size_t(model_.defaultScene) < model_.scenes.size())
                    ? size_t(model_.defaultScene)
                    : 0;
            return model_.scenes[s].nodes;
        }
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
        return roots;
    }

    void checkNodeIndex(int index) const {
        if (index < 0 || size_t(index) >= model_.nodes.size()) {
            throw error("the node hierarchy refers to missing node " + std::to_string(index));
        }
    }

    // Before anything is expanded: checks every reference, finds cycles, and counts what the
    // expansion would make. glTF allows a node to be the child of one parent only, but files
    // break that, and a node listed twice by each of 23 nodes in a chain expands to 2^23
    // instances; the counts are per node (memoised, saturating), so a DAG costs its size here.
    void countHierarchy(const std::vector<int>& roots) const {
        struct Count {
            uint64_t instances = 0, visits = 0;
        };
        static constexpr uint64_t kSaturated = uint64_t(1) << 62;
        auto add = [](uint64_t a, uint64_t b) { return std::min(a + b, kSaturated); };
        enum : char { kNew, kOnPath, kDone };
        std::vector<char> state(model_.nodes.size(), kNew);
        std::vector<Count> count(model_.nodes.size());
        // Iterative post-order walk: (node, next child to look at).
        std::vector<std::pair<int, size_t>> stack;
        Count total;
        for (int root : roots) {
            checkNodeIndex(root);
            if (state[size_t(root)] == kNew) {
                state[size_t(root)] = kOnPath;
                stack.push_back({root, 0});
            }
            while (!stack.empty()) {
                auto& [index, next] = stack.back();
                const tinygltf::Node& node = model_.nodes[size_t(index)];
                if (next < node.children.size()) {
                    const int child = node.children[next++];
                    checkNodeIndex(child);
                    if (state[size_t(child)] == kOnPath) {
                        throw error("node " + std::to_string(child) +
                                    " is its own ancestor (the node hierarchy has a cycle)");
                    }
                    if (state[size_t(child)] == kNew) {
                        state[size_t(child)] = kOnPath;
                        stack.push_back({child, 0});
                    }
                    continue;
                }
                Count c;
                c.visits = 1;
                if (node.mesh >= 0 && size_t(node.mesh) < model_.meshes.size()) {
                    c.instances = model_.meshes[size_t(node.mesh)].primitives.size();
                }
                for (int child : node.children) {
                    c.instances = add(c.instances, count[size_t(child)].instances);
                    c.visits = add(c.visits, count[size_t(child)].visits);
                }
                count[size_t(index)] = c;
                state[size_t(index)] = kDone;
                stack.pop_back();
            }
            total.instances = add(total.instances, count[size_t(root)].instances);
            total.visits = add(total.visits, count[size_t(root)].visits);
        }
        if (total.instances > limits_.maxInstances) {
            throw error("the node hierarchy expands to " + countText(total.instances, kSaturated) +
                        " mesh instances, above the limit of " +
                        std::to_string(limits_.maxInstances));
        }
        if (total.visits > kMaxNodeVisits) {
            throw error("the node hierarchy expands to " + countText(total.visits, kSaturated) +
                        " nodes, above the limit of " + std::to_string(kMaxNodeVisits));
        }
    }

    static std::string countText(uint64_t count, uint64_t saturated) {
        return count >= saturated ? "more than 2^62" : std::to_string(count);
    }

    // Expands the hierarchy depth first with an explicit stack (a chain of 100,000 nodes is
    // valid glTF and must not need 100,000 stack frames). countHierarchy has bounded the work.
    void traverseScene() {
        const std::vector<int> roots = rootNodes();
        countHierarchy(roots);
        struct Pending {
            int index;
            glm::mat4 parent;
            int32_t parentVisit;
        };
        std::vector<Pending> stack;
        for (auto root = roots.rbegin(); root != roots.rend(); ++root) {
            stack.push_back({*root, glm::mat4(1.0f), -1});
        }
        while (!stack.empty()) {
            const Pending top = stack.back();
            stack.pop_back();
            const int32_t visit = recordNode(top.index, top.parentVisit);
            const glm::mat4 world = visitNode(top.index, top.parent, visit);
            const std::vector<int>& children = model_.nodes[size_t(top.index)].children;
            // Reversed so that children are visited in file order, as a recursive walk would.
            for (auto child = children.rbegin(); child != children.rend(); ++child) {
                stack.push_back({*child, world, visit});
            }
        }
        if (animated()) {
            convertSkins();
            convertAnimations();
        }
    }

    // Animated files keep their hierarchy (Scene::nodes, one entry per place a node appears).
    bool animated() const { return !model_.animations.empty() || !model_.skins.empty(); }

    int32_t recordNode(int index, int32_t parentVisit) {
        if (!animated()) return -1;
        const tinygltf::Node& n = model_.nodes[size_t(index)];
        Node node;
        node.parent = parentVisit;
        node.source = uint32_t(index);
        if (n.matrix.size() == 16) {
            node.matrix = localTransform(n, index);
        } else {
            if (n.translation.size() == 3)
                node.translation = glm::vec3(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]));
            if (n.rotation.size() == 4) {
                glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
                const float len = glm::length(q);
                if (len > 0.0f && std::isfinite(len)) node.rotation = q / len;
            }
            if (n.scale.size() == 3) node.scale = glm::vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2]));
        }
        if (firstVisit_.size() < model_.nodes.size()) firstVisit_.assign(model_.nodes.size(), -1);
        if (firstVisit_[size_t(index)] < 0) firstVisit_[size_t(index)] = int32_t(scene_.nodes.size());
        scene_.nodes.push_back(node);
        return int32_t(scene_.nodes.size() - 1);
    }

    void convertSkins() {
        for (size_t s = 0; s < model_.skins.size(); ++s) {
            const tinygltf::Skin& gskin = model_.skins[s];
            const std::string label = "skin " + std::to_string(s);
            Skin skin;
            for (int joint : gskin.joints) {
                checkNodeIndex(joint);
                if (firstVisit_[size_t(joint)] < 0)
                    throw error(label + " names joint node " + std::to_string(joint) + ", which no scene node reaches");
                skin.joints.push_back(uint32_t(firstVisit_[size_t(joint)]));
            }
            skin.inverseBind.assign(skin.joints.size(), glm::mat4(1.0f));
            if (gskin.inverseBindMatrices >= 0) {
                accessorCount(gskin.inverseBindMatrices, skin.joints.size(), label + " inverseBindMatrices",
                              "its " + std::to_string(skin.joints.size()) + " joints");
                std::vector<float> m = readFloats(gskin.inverseBindMatrices, 16, label + " inverseBindMatrices");
                requireCount(m.size() / 16, skin.joints.size(), label, "inverse bind matrix");
                for (size_t j = 0; j < skin.joints.size(); ++j) skin.inverseBind[j] = glm::make_mat4(&m[j * 16]);
            }
            scene_.skins.push_back(std::move(skin));
        }
        for (const Instance& inst : scene_.instances) {
            if (inst.skin < 0) continue;
            const MeshDeformation& d = scene_.meshes[inst.mesh].deformation;
            const size_t joints = scene_.skins[size_t(inst.skin)].joints.size();
            for (const glm::u16vec4& j : d.joints)
                for (int k = 0; k < 4; ++k)
                    if (j[k] >= joints)
                        throw error(scene_.meshes[inst.mesh].name + " uses joint " + std::to_string(j[k]) +
                                    " of skin " + std::to_string(inst.skin) + ", which has " +
                                    std::to_string(joints));
        }
    }

    void convertAnimations() {
        for (size_t a = 0; a < model_.animations.size(); ++a) {
            const tinygltf::Animation& ganim = model_.animations[a];
            const std::string label = "animation " + std::to_string(a);
            Animation anim;
            anim.name = ganim.name;
            for (size_t c = 0; c < ganim.channels.size(); ++c) {
                const tinygltf::AnimationChannel& gch = ganim.channels[c];
                const std::string chLabel = label + " channel " + std::to_string(c);
                AnimationChannel ch;
                if (gch.target_path == "translation") ch.path = AnimationPath::Translation;
                else if (gch.target_path == "rotation") ch.path = AnimationPath::Rotation;
                else if (gch.target_path == "scale") ch.path = AnimationPath::Scale;
                else if (gch.target_path == "weights") ch.path = AnimationPath::Weights;
                else {
                    warn(chLabel + " animates '" + gch.target_path + "', which Voltex ignores");
                    continue;
                }
                if (gch.target_node < 0) continue;  // glTF: no node = animates an extension's target
                checkNodeIndex(gch.target_node);
                if (gch.sampler < 0 || size_t(gch.sampler) >= ganim.samplers.size())
                    throw error(chLabel + " refers to missing sampler " + std::to_string(gch.sampler));
                ch.sourceNode = uint32_t(gch.target_node);
                ch.sampler = uint32_t(anim.samplers.size());
                anim.samplers.push_back(convertSampler(ganim.samplers[size_t(gch.sampler)], ch, chLabel));
                anim.duration = std::max(anim.duration, anim.samplers.back().times.back());
                anim.channels.push_back(ch);
            }
            scene_.animations.push_back(std::move(anim));
        }
    }

    AnimationSampler convertSampler(const tinygltf::AnimationSampler& gs, const AnimationChannel& ch,
                                    const std::string& label) const {
        AnimationSampler s;
        if (gs.interpolation == "STEP") s.interpolation = Interpolation::Step;
        else if (gs.interpolation == "CUBICSPLINE") s.interpolation = Interpolation::CubicSpline;
        else if (gs.interpolation.empty() || gs.interpolation == "LINEAR") s.interpolation = Interpolation::Linear;
        else throw error(label + " has unknown interpolation '" + gs.interpolation + "'");
        accessorCount(gs.input, kMaxAccessorElements, label + " input", "the accessor limit");
        s.times = readFloats(gs.input, 1, label + " input");
        if (s.times.empty()) throw error(label + " has no keyframes");
        for (size_t i = 0; i < s.times.size(); ++i)
            if (!std::isfinite(s.times[i]) || (i > 0 && !(s.times[i] > s.times[i - 1])))
                throw error(label + " has keyframe times that are not finite and strictly increasing");
        const size_t perKey = s.interpolation == Interpolation::CubicSpline ? 3 : 1;
        const int outIndex = gs.output;
        if (outIndex < 0 || size_t(outIndex) >= model_.accessors.size())
            throw error(label + " refers to missing accessor " + std::to_string(outIndex));
        const tinygltf::Accessor& out = model_.accessors[size_t(outIndex)];
        if (ch.path == AnimationPath::Weights) {
            const size_t values = out.count;
            if (values % (s.times.size() * perKey) != 0)
                throw error(label + " has " + std::to_string(values) + " weights for " +
                            std::to_string(s.times.size()) + " keys");
            s.components = uint32_t(values / (s.times.size() * perKey));
            accessorCount(outIndex, s.times.size() * perKey * s.components, label + " output", "its keys");
            s.values = readFloats(outIndex, 1, label + " output");
        } else {
            s.components = ch.path == AnimationPath::Rotation ? 4 : 3;
            accessorCount(outIndex, s.times.size() * perKey, label + " output", "its keys");
            s.values = readFloats(outIndex, int(s.components), label + " output");
            if (s.values.size() != s.times.size() * perKey * s.components)
                throw error(label + " has " + std::to_string(s.values.size() / s.components) + " values for " +
                            std::to_string(s.times.size()) + " keys");
        }
        for (float v : s.values)
            if (!std::isfinite(v)) throw error(label + " has a non-finite keyframe value");
        return s;
    }

    // Adds the node's instances, camera and light; returns its world transform.
    glm::mat4 visitNode(int index, const glm::mat4& parent, int32_t visit) {
        const tinygltf::Node& node = model_.nodes[size_t(index)];
        const glm::mat4 world = parent * localTransform(node, index);
        const std::string name = "node " + std::to_string(index);
        if (!isFiniteMatrix(world)) {
            throw error(name + "'s world transform overflows (the product of its ancestors' "
                        "transforms is not finite)");
        }

        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= model_.meshes.size()) {
                throw error(name + " refers to missing mesh " + std::to_string(node.mesh));
            }
            const size_t primitives = model_.meshes[size_t(node.mesh)].primitives.size();
            for (size_t p = 0; p < primitives; ++p) {
                int mesh = meshFor(node.mesh, int(p));
                if (mesh < 0) continue;
                Instance inst{uint32_t(mesh), world, visit, -1};
                const MeshDeformation& d = scene_.meshes[size_t(mesh)].deformation;
                if (visit >= 0 && node.skin >= 0 && d.skinned()) {
                    if (size_t(node.skin) >= model_.skins.size())
                        throw error(name + " refers to missing skin " + std::to_string(node.skin));
                    inst.skin = node.skin;
                    inst.transform = glm::mat4(1.0f);  // glTF: a skinned mesh ignores its node's transform
                    // (the bind-pose vertices are drawn as stored until a Pose deforms them)
                }
                // Each deforming instance gets its own mesh: the GPU deforms meshes, not instances.
                if (visit >= 0 && d.deforms() && !deformingUsed_.insert(uint32_t(mesh)).second) {
                    inst.mesh = uint32_t(scene_.meshes.size());
                    scene_.meshes.push_back(scene_.meshes[size_t(mesh)]);
                    deformingUsed_.insert(inst.mesh);
                }
                scene_.instances.push_back(inst);
            }
        }
        if (node.camera >= 0 && !scene_.hasCamera) takeCamera(node, world, name);
        takeLight(node, world, name, visit);
        return world;
    }

    void takeCamera(const tinygltf::Node& node, const glm::mat4& world, const std::string& name) {
        if (size_t(node.camera) >= model_.cameras.size()) {
            throw error(name + " refers to missing camera " + std::to_string(node.camera));
        }
        const tinygltf::Camera& cam = model_.cameras[size_t(node.camera)];
        const std::string camName = "camera " + std::to_string(node.camera);
        glm::vec3 forward = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
        glm::vec3 up = glm::mat3(world) * glm::vec3(0.0f, 1.0f, 0.0f);
        // A zero scale on the way to the camera leaves it no direction to look in.
        if (!(glm::length(forward) > 0.0f) || !(glm::length(up) > 0.0f) ||
            !(glm::length(glm::cross(forward, up)) > 0.0f)) {
            warn(name + " places " + camName + " with a zero-scale transform, so it has no "
                 "view direction; a camera is fitted to the scene instead");
            return;
        }
        Camera out;
        out.eye = glm::vec3(world[3]);
        out.target = out.eye + glm::normalize(forward);
        out.up = glm::normalize(up);
        if (cam.type == "orthographic") {  // tinygltf refuses any type but these two
            // The view's half extents, in the camera's own units (a scale on its node is not
            // applied, as for a perspective camera's field of view).
            const double xmag = cam.orthographic.xmag, ymag = cam.orthographic.ymag;
            if (!(std::isfinite(xmag) && std::isfinite(ymag) && xmag != 0.0 && ymag != 0.0)) {
                warn(camName + " is orthographic with xmag " + std::to_string(xmag) + " and ymag " +
                     std::to_string(ymag) + ", but both must be finite and non-zero; a camera is "
                     "fitted to the scene instead");
                return;
            }
            out.projection = Projection::Orthographic;
            out.xmag = float(std::abs(xmag));
            out.ymag = float(std::abs(ymag));
        } else {
            double yfov = cam.perspective.yfov;
            if (std::isfinite(yfov) && yfov > 0.0 && yfov < glm::pi<double>()) {
                out.yfov = float(yfov);
            } else {
                warn(camName + " has yfov " + std::to_string(yfov) + ", outside (0, pi); using " +
                     std::to_string(std::lround(glm::degrees(out.yfov))) + " degrees");
            }
        }
        scene_.camera = out;
        scene_.hasCamera = true;
    }

    // KHR_lights_punctual on a node: the first directional light is the sun (the renderer has
    // one); point and spot lights become Scene::localLights, one per node that references them.
    void takeLight(const tinygltf::Node& node, const glm::mat4& world, const std::string& name,
                   int32_t visit) {
        auto ext = node.extensions.find("KHR_lights_punctual");
        if (ext == node.extensions.end() || !ext->second.IsObject()) return;
        const tinygltf::Value& lightRef = ext->second.Get("light");
        if (!lightRef.IsNumber()) return;
        int index = lightRef.GetNumberAsInt();
        if (index < 0 || size_t(index) >= model_.lights.size()) {
            throw error(name + " refers to missing light " + std::to_string(index));
        }
        const tinygltf::Light& light = model_.lights[size_t(index)];
        const std::string label = "light " + std::to_string(index);
        if (light.type == "directional") {
            takeSun(light, world, name, label, visit);
        } else if (light.type == "point" || light.type == "spot") {
            takeLocalLight(light, world, name, label, visit);
        } else {
            warn(label + " has unknown type '" + light.type + "', which Voltex ignores");
        }
    }

    void takeSun(const tinygltf::Light& light, const glm::mat4& world, const std::string& name,
                 const std::string& label, int32_t visit) {
        if (sunTaken_) {
            warn(name + " places directional " + label + ", but Voltex renders only the first "
                 "directional light (the sun); it is ignored");
            return;
        }
        glm::vec3 dir = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
        if (!(glm::length(dir) > 0.0f)) {
            warn(name + " places " + label + " with a zero-scale transform, so it has no "
                 "direction; it is ignored");
            return;
        }
        scene_.light.direction = glm::normalize(dir);
        scene_.light.color = lightColor(light, scene_.light.color);
        scene_.light.intensity = mapLightIntensity(light.intensity);
        if (std::optional<double> deg = extrasNumber(light, "angularDiameter", label)) {
            if (std::isfinite(*deg) && *deg >= 0.0 && *deg <= DirectionalLight::kMaxAngularDiameterDegrees) {
                scene_.light.angularDiameter = float(glm::radians(*deg));
            } else {
                warn(label + " has extras.angularDiameter " + std::to_string(*deg) +
                     ", outside [0, " + std::to_string(int(DirectionalLight::kMaxAngularDiameterDegrees)) +
                     "] degrees; using the sun's 0.53");
            }
        }
        sunTaken_ = true;
        scene_.lightNode = visit;
    }

    void takeLocalLight(const tinygltf::Light& light, const glm::mat4& world,
                        const std::string& name, const std::string& label, int32_t visit) {
        if (scene_.localLights.size() >= limits_.maxLocalLights) {
            throw error("the node hierarchy expands to more than " +
                        std::to_string(limits_.maxLocalLights) + " point and spot lights, the limit");
        }
        LocalLight l;
        l.type = light.type == "spot" ? LocalLightType::Spot : LocalLightType::Point;
        l.name = light.name;
        l.node = visit;
        // The node's scale moves the light but, per the extension, scales none of its properties.
        l.position = glm::vec3(world[3]);
        glm::vec3 dir = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
        if (glm::length(dir) > 0.0f) {
            l.direction = glm::normalize(dir);
        } else if (l.type == LocalLightType::Spot) {
            warn(name + " places " + label + " with a zero-scale transform, so the spot has no "
                 "direction; it is ignored");
            return;
        }
        l.color = lightColor(light, l.color);
        if (std::isfinite(light.intensity) && light.intensity >= 0.0) {
            l.intensity = float(light.intensity);  // candela: the renderer divides by d^2 itself
        } else {
            warn(label + " has intensity " + std::to_string(light.intensity) + "; using 1 candela");
        }
        // tinygltf reads an absent range as 0, which is also how Voltex writes "infinite".
        if (std::isfinite(light.range) && light.range >= 0.0) {
            l.range = float(light.range);
        } else {
            warn(label + " has range " + std::to_string(light.range) +
                 ", not a positive distance; the light's range is infinite");
        }
        if (l.type == LocalLightType::Spot) {
            const double inner = light.spot.innerConeAngle, outer = light.spot.outerConeAngle;
            if (std::isfinite(inner) && std::isfinite(outer) && inner >= 0.0 && inner < outer &&
                outer <= glm::half_pi<double>()) {
                l.innerConeAngle = float(inner);
                l.outerConeAngle = float(outer);
            } else {
                warn(label + " has cone angles " + std::to_string(inner) + " and " +
                     std::to_string(outer) + ", not 0 <= inner < outer <= pi/2; using 0 and pi/4");
            }
        }
        if (std::optional<double> radius = extrasNumber(light, "radius", label)) {
            if (std::isfinite(*radius) && *radius >= 0.0) {
                l.radius = float(*radius);
            } else {
                warn(label + " has extras.radius " + std::to_string(*radius) +
                     ", not a size in metres; using 0 (hard shadows)");
            }
        }
        scene_.localLights.push_back(std::move(l));
    }

    // The light's colour, negative components clamped; `fallback` when it is not 3 finite numbers.
    static glm::vec3 lightColor(const tinygltf::Light& light, const glm::vec3& fallback) {
        if (light.color.size() != 3) return fallback;
        glm::vec3 color(float(light.color[0]), float(light.color[1]), float(light.color[2]));
        if (!std::isfinite(color.x + color.y + color.z)) return fallback;
        return glm::max(color, glm::vec3(0.0f));
    }

    // A light size from the light's extras (KHR_lights_punctual has none): nullopt when the
    // key is absent, or present but not a number (with a warning).
    std::optional<double> extrasNumber(const tinygltf::Light& light, const std::string& key,
                                       const std::string& label) const {
        if (!light.extras.IsObject() || !light.extras.Has(key)) return std::nullopt;
        const tinygltf::Value& v = light.extras.Get(key);
        if (!v.IsNumber()) {
            warn(label + " has a non-numeric extras." + key + "; it is ignored");
            return std::nullopt;
        }
        return v.GetNumberAsDouble();
    }

    std::filesystem::path path_;
    LoadLimits limits_;
    tinygltf::Model model_;
    CapturedImages images_;
    Scene scene_;
    std::map<std::pair<int, int>, int> meshOfPrimitive_;
    size_t undrawnPrimitives_ = 0;  // points and lines (convertPrimitive)
    std::string firstUndrawn_;
    std::map<std::pair<int, ColorSpace>, int32_t> textureOfImage_;  // (image, colour space)
    std::map<int, SamplerDesc> samplers_;
    int defaultMaterial_ = -1;
    std::vector<int32_t> firstVisit_;     // file node -> its first Scene::nodes entry
    std::set<uint32_t> deformingUsed_;    // deforming meshes already instanced
    bool sunTaken_ = false;               // the first directional light is the sun
    uint64_t vertices_ = 0;      // over the meshes converted so far
    uint64_t textureBytes_ = 0;  // decoded, over the textures so far
};

}  // namespace

Scene loadGltf(const std::filesystem::path& path, const LoadLimits& limits) {
    return GltfLoader(path, limits).load();
}

}  // namespace voltex
