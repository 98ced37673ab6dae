#include "scene/gltf_extensions.h"

#include <algorithm>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/mesh_util.h"

namespace voltex {
namespace {

using nlohmann::json;

struct KnownExtension {
    const char* name;
    ExtensionSupport support;
    const char* lost;  // what a file drawn without it loses ("" for Read)
};

// Every extension Voltex knows. When a feature lands, its row becomes Read: this table is
// the only place that says what the loaders implement.
constexpr KnownExtension kExtensions[] = {
    // Read: normalised integer attributes (gltf_loader's readComponentAsFloat), the lights,
    // texture transforms (TextureRef::transform, with their texCoord override) and emissive
    // strength (Material::emissiveStrength).
    {"KHR_mesh_quantization", ExtensionSupport::Read, ""},
    {"KHR_lights_punctual", ExtensionSupport::Read, ""},
    {"KHR_texture_transform", ExtensionSupport::Read, ""},
    {"KHR_materials_emissive_strength", ExtensionSupport::Read, ""},
    // Ignored, invisible.
    {"KHR_xmp_json_ld", ExtensionSupport::Cosmetic, "XMP metadata (not shown)"},
    {"KHR_materials_variants", ExtensionSupport::Cosmetic, "the alternative material sets (the default ones are drawn)"},
    // Ignored, visible: each is drawn with the core metallic-roughness material.
    {"KHR_materials_unlit", ExtensionSupport::Appearance, "unlit shading (the surfaces are lit)"},
    {"KHR_materials_ior", ExtensionSupport::Appearance, "the index of refraction (1.5 is used)"},
    {"KHR_materials_specular", ExtensionSupport::Appearance, "specular strength and colour"},
    {"KHR_materials_transmission", ExtensionSupport::Appearance, "transmission (the surfaces are opaque)"},
    {"KHR_materials_volume", ExtensionSupport::Appearance, "volume thickness and attenuation"},
    {"KHR_materials_clearcoat", ExtensionSupport::Appearance, "the clear-coat layer"},
    {"KHR_materials_sheen", ExtensionSupport::Appearance, "the sheen layer"},
    {"KHR_materials_iridescence", ExtensionSupport::Appearance, "iridescence"},
    {"KHR_materials_anisotropy", ExtensionSupport::Appearance, "anisotropic highlights"},
    {"KHR_materials_dispersion", ExtensionSupport::Appearance, "dispersion"},
    {"KHR_materials_pbrSpecularGlossiness", ExtensionSupport::Appearance,
     "specular-glossiness materials (the metallic-roughness fallback, if any, is drawn)"},
    {"KHR_technique_webgl", ExtensionSupport::Appearance,
     "the file's own GLSL shading (its metallic-roughness materials are drawn)"},
    {"KHR_animation_pointer", ExtensionSupport::Appearance,
     "animations of material, light and camera properties"},
    {"EXT_lights_image_based", ExtensionSupport::Appearance, "its image-based lights (--env lights the scene)"},
    {"EXT_mesh_gpu_instancing", ExtensionSupport::Appearance,
     "the instances (each node is drawn once, at its own transform)"},
    {"MSFT_lod", ExtensionSupport::Appearance, "levels of detail (the full-detail meshes are drawn)"},
    // Data Voltex cannot decode. A file may carry an uncompressed fallback; one that requires
    // the extension has none, and drawing it without its geometry or images draws nothing.
    {"KHR_draco_mesh_compression", ExtensionSupport::Undecodable,
     "Draco-compressed geometry (the uncompressed fallback is read)"},
    {"EXT_meshopt_compression", ExtensionSupport::Undecodable,
     "meshopt-compressed buffers (the uncompressed fallback is read)"},
    {"KHR_texture_basisu", ExtensionSupport::Undecodable, "KTX2 textures (the fallback images are read)"},
    {"EXT_texture_webp", ExtensionSupport::Undecodable, "WebP textures (the fallback images are read)"},
    {"EXT_texture_avif", ExtensionSupport::Undecodable, "AVIF textures (the fallback images are read)"},
};

constexpr const char* kUnknownLoss = "whatever it adds (an extension Voltex does not know)";

// The names in root[key], an array of strings (absent = none), in order.
std::vector<std::string> nameList(const std::filesystem::path& path, const json& root, const char* key) {
    std::vector<std::string> names;
    auto list = root.find(key);
    if (list == root.end()) return names;
    if (!list->is_array()) throw sceneError(path, std::string(key) + " is not an array");
    for (const json& name : *list) {
        if (!name.is_string()) throw sceneError(path, std::string(key) + " holds a non-string");
        names.push_back(name.get<std::string>());
    }
    return names;
}

}  // namespace

ExtensionInfo gltfExtensionInfo(const std::string& name) {
    for (const KnownExtension& e : kExtensions)
        if (name == e.name) return {e.support, e.lost};
    return {ExtensionSupport::Appearance, kUnknownLoss};
}

void checkGltfExtensions(const std::filesystem::path& path, const json& root, bool ignoreRequired,
                         const std::function<void(const std::string&)>& warn) {
    const std::vector<std::string> used = nameList(path, root, "extensionsUsed");
    const std::vector<std::string> required = nameList(path, root, "extensionsRequired");
    for (const std::string& name : required) {
        const ExtensionInfo info = gltfExtensionInfo(name);
        if (info.support == ExtensionSupport::Undecodable)
            throw sceneError(path, "requires extension " + name + ", which Voltex does not support (it cannot "
                                   "decode " + info.lost.substr(0, info.lost.find(" (")) + ")");
        if (info.support == ExtensionSupport::Appearance && !ignoreRequired)
            throw sceneError(path, "requires extension " + name +
                                   (info.lost == kUnknownLoss ? ", which Voltex does not know"
                                                              : ", which Voltex ignores: " + info.lost) +
                                   "; pass --ignore-required to draw the file without it");
    }
    // Required ones must be listed as used too (glTF 2.0 section 3.12); a file that forgets
    // still gets its warning.
    std::vector<std::string> all = used;
    for (const std::string& name : required)
        if (std::find(used.begin(), used.end(), name) == used.end()) all.push_back(name);
    std::set<std::string> warned;
    for (const std::string& name : all) {
        const ExtensionInfo info = gltfExtensionInfo(name);
        if (info.support == ExtensionSupport::Read || !warned.insert(name).second) continue;
        warn("uses extension " + name + ", which Voltex ignores: " + info.lost);
    }
}

}  // namespace voltex
