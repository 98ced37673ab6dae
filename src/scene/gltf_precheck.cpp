#include "scene/gltf_precheck.h"

#include <cstdint>
#include <cstring>
#include <string>

#include <nlohmann/json.hpp>

#include "scene/mesh_util.h"

namespace voltex {
namespace {

using nlohmann::json;

// Required extensions Voltex reads (KHR_mesh_quantization: normalised integer attributes;
// KHR_lights_punctual: directional, point and spot lights) or may ignore without drawing the
// wrong surface (material and texture-transform extensions change shading only, and the
// fallback material is the core one). glTF 2.0 section 3.12: a required extension not in this list is an error.
const char* const kKnownRequiredExtensions[] = {
    "KHR_mesh_quantization",
    "KHR_lights_punctual",
    "KHR_materials_unlit",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_volume",
    "KHR_materials_clearcoat",
    "KHR_materials_sheen",
    "KHR_materials_iridescence",
    "KHR_materials_anisotropy",
    "KHR_materials_dispersion",
    "KHR_materials_variants",
    "KHR_materials_pbrSpecularGlossiness",
    "KHR_texture_transform",
    "KHR_xmp_json_ld",
};

// Properties whose value is an index into a top-level array (glTF 2.0's glTFid) when it is a
// number. "indices" is also the name of a sparse accessor's object, which is not a number.
const char* const kIndexKeys[] = {
    "bufferView", "buffer", "mesh",  "camera", "skin",     "material", "indices", "source",
    "sampler",    "node",   "scene", "index",  "texCoord", "light",    "skeleton", "input",
    "output",
};
// Arrays of indices, and objects whose every value is an index (vertex attributes).
const char* const kIndexArrayKeys[] = {"children", "nodes", "joints"};
const char* const kIndexMapKeys[] = {"attributes"};
// Byte counts and element counts.
const char* const kSizeKeys[] = {"byteOffset", "byteLength", "byteStride", "count"};

template <size_t N>
bool isOneOf(const std::string& key, const char* const (&names)[N]) {
    for (const char* name : names) {
        if (key == name) return true;
    }
    return false;
}

// glTF indices (glTFid) and sizes are integers >= 0. 2^53 is where a JSON number stops
// being an exact integer.
void checkInteger(const std::filesystem::path& path, const std::string& where, const json& value,
                  bool isIndex) {
    if (!value.is_number()) return;  // a string or object here is tinygltf's to report
    const double v = value.get<double>();
    const char* kind = isIndex ? "index" : "size";
    if (value.is_number_float() && v != double(int64_t(v))) {
        throw sceneError(path, where + " is " + value.dump() + ", but " + std::string(isIndex ? "an index" : "a size") +
                                   " must be an integer");
    }
    if (v < 0) {
        throw sceneError(path, where + " is " + value.dump() + ", but " +
                                   (isIndex ? "an index" : "a size") + " must not be negative");
    }
    // glTF indices are stored as int by tinygltf; sizes as size_t, exact up to 2^53.
    const int64_t limit = isIndex ? int64_t(INT32_MAX) : int64_t(1) << 53;
    if (v > double(limit)) {
        throw sceneError(path, where + " is " + value.dump() + ", above the largest " + kind +
                                   " Voltex reads (" + std::to_string(limit) + ")");
    }
}

void checkVersion(const std::filesystem::path& path, const json& root) {
    auto asset = root.find("asset");
    if (asset == root.end() || !asset->is_object()) {
        throw sceneError(path, "has no \"asset\" object, so it is not a glTF 2.0 file");
    }
    auto version = asset->find("version");
    if (version == asset->end() || !version->is_string()) {
        throw sceneError(path, "has no asset.version, so it is not a glTF 2.0 file");
    }
    const std::string text = version->get<std::string>();
    if (text.rfind("1.", 0) == 0 || text == "1") {
        throw sceneError(path, "is glTF " + text +
                                   ", which is not supported (Voltex reads glTF 2.0 only)");
    }
    // "2.0", "2.1", ...: minor versions are backwards compatible (glTF 2.0 section 3.2).
    bool twoPointX = text.size() > 2 && text.compare(0, 2, "2.") == 0 &&
                     text.find_first_not_of("0123456789", 2) == std::string::npos;
    if (!twoPointX) {
        throw sceneError(path, "has asset.version \"" + text +
                                   "\", but Voltex reads glTF 2.x only");
    }
}

void checkRequiredExtensions(const std::filesystem::path& path, const json& root) {
    auto required = root.find("extensionsRequired");
    if (required == root.end()) return;
    if (!required->is_array()) throw sceneError(path, "extensionsRequired is not an array");
    for (const json& ext : *required) {
        if (!ext.is_string()) throw sceneError(path, "extensionsRequired holds a non-string");
        const std::string name = ext.get<std::string>();
        if (!isOneOf(name, kKnownRequiredExtensions)) {
            throw sceneError(path, "requires extension " + name +
                                       ", which Voltex does not support");
        }
    }
}

// Walks the whole document with an explicit stack (the depth is bounded already, but the
// walk need not rely on it) and checks every index and size property.
void checkIndicesAndSizes(const std::filesystem::path& path, const json& root) {
    struct Pending {
        const json* value;
        std::string where;  // JSON path for messages, e.g. "accessors[2].sparse"
    };
    std::vector<Pending> stack{{&root, ""}};
    while (!stack.empty()) {
        Pending top = std::move(stack.back());
        stack.pop_back();
        const json& value = *top.value;
        if (value.is_array()) {
            for (size_t i = 0; i < value.size(); ++i) {
                if (value[i].is_structured()) {
                    stack.push_back({&value[i], top.where + "[" + std::to_string(i) + "]"});
                }
            }
            continue;
        }
        if (!value.is_object()) continue;
        for (auto it = value.begin(); it != value.end(); ++it) {
            const std::string& key = it.key();
            if (key == "extras") continue;  // application data: any numbers are allowed
            const std::string where = top.where.empty() ? key : top.where + "." + key;
            const json& member = it.value();
            if (isOneOf(key, kIndexKeys)) {
                checkInteger(path, where, member, true);
            } else if (isOneOf(key, kSizeKeys)) {
                checkInteger(path, where, member, false);
            } else if (isOneOf(key, kIndexArrayKeys) && member.is_array()) {
                for (size_t i = 0; i < member.size(); ++i) {
                    checkInteger(path, where + "[" + std::to_string(i) + "]", member[i], true);
                }
            } else if (isOneOf(key, kIndexMapKeys) && member.is_object()) {
                for (auto a = member.begin(); a != member.end(); ++a) {
                    checkInteger(path, where + "." + a.key(), a.value(), true);
                }
            }
            if (member.is_structured()) stack.push_back({&member, where});
        }
    }
}

uint32_t readU32(const std::vector<uint8_t>& bytes, size_t offset) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + offset, 4);  // GLB is little-endian, as is every host here
    return v;
}

}  // namespace

std::string_view gltfJsonText(const std::filesystem::path& path, const std::vector<uint8_t>& bytes,
                              bool binary) {
    const char* text = reinterpret_cast<const char*>(bytes.data());
    if (!binary) return std::string_view(text, bytes.size());
    // glTF 2.0 section 4.4: magic "glTF", uint32 version, uint32 total length; then chunk 0
    // (uint32 length, uint32 type "JSON", payload).
    if (bytes.size() < 20) {
        throw sceneError(path, "is a GLB file of " + std::to_string(bytes.size()) +
                                   " bytes, shorter than its 20-byte header");
    }
    const uint32_t version = readU32(bytes, 4);
    if (version != 2) {
        throw sceneError(path, "is a GLB container of version " + std::to_string(version) +
                                   ", but Voltex reads version 2 only (glTF 2.0)");
    }
    const uint32_t length = readU32(bytes, 8);
    if (length < 20) {  // found by fuzz_gltf: length - 20 below must not wrap
        throw sceneError(path, "GLB header says " + std::to_string(length) +
                                   " bytes, less than the 20-byte header itself");
    }
    if (length > bytes.size()) {
        throw sceneError(path, "GLB header says " + std::to_string(length) +
                                   " bytes, but the file has " + std::to_string(bytes.size()));
    }
    const uint32_t jsonLength = readU32(bytes, 12);
    if (std::memcmp(bytes.data() + 16, "JSON", 4) != 0) {
        throw sceneError(path, "GLB's first chunk is not JSON");
    }
    if (jsonLength > length - 20) {
        throw sceneError(path, "GLB's JSON chunk of " + std::to_string(jsonLength) +
                                   " bytes runs past the end of the file");
    }
    return std::string_view(text + 20, jsonLength);
}

void checkJsonDepth(const std::filesystem::path& path, std::string_view json, int maxDepth) {
    int depth = 0;
    bool inString = false;
    for (size_t i = 0; i < json.size(); ++i) {
        const char c = json[i];
        if (inString) {
            if (c == '\\') {
                ++i;  // the escaped character cannot end the string
            } else if (c == '"') {
                inString = false;
            }
            continue;
        }
        if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > maxDepth) {
                throw sceneError(path, "nests JSON arrays and objects deeper than " +
                                           std::to_string(maxDepth) + " levels");
            }
        } else if (c == ']' || c == '}') {
            --depth;  // unbalanced brackets are the parser's to report
        }
    }
}

void checkGltfJson(const std::filesystem::path& path, std::string_view text) {
    json root = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
    if (root.is_discarded()) return;  // tinygltf reports malformed JSON with its position
    if (!root.is_object()) throw sceneError(path, "is not a glTF file (its JSON is not an object)");
    checkVersion(path, root);
    checkRequiredExtensions(path, root);
    checkIndicesAndSizes(path, root);
}

}  // namespace voltex
