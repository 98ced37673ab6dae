// The JSON types of a glTF's properties, checked against glTF 2.0's core schema before
// tinygltf converts the document.
//
// tinygltf skips a property of the wrong JSON type without a word, and the loader ignores a
// vector of the wrong length: `"pbrMetallicRoughness": ["not an object"]` drew a textured
// material plain white, a `translation` of two numbers left its node untranslated. These are
// broken files, so they are refused with the property's JSON path. Internal to voltex_scene
// (gltf_precheck.cpp calls it; tests).
#pragma once

#include <filesystem>

#include <nlohmann/json_fwd.hpp>

namespace voltex {

// Throws SceneError("PATH: WHERE is an array, but glTF 2.0 requires an object") for a property
// whose JSON type differs from the schema's (the first one met): every property of the
// core schema, and of the extensions Voltex reads (KHR_texture_transform, KHR_lights_punctual,
// KHR_materials_emissive_strength); fixed-size vectors (a node's matrix, translation, rotation and
// scale, colour factors, texture-transform offsets) must have their size; every `extensions`
// member must be an object, as the schema requires of extension data. Properties the schema does
// not name (glTF allows them), `extras` and the contents of extensions Voltex does not read are
// left alone.
void checkGltfSchemaTypes(const std::filesystem::path& path, const nlohmann::json& root);

}  // namespace voltex
