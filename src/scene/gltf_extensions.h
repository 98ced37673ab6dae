// The glTF extensions Voltex knows, and what it does about each one a file uses.
//
// One table says which extensions are read, which are ignored (and what is lost then), and
// which carry data Voltex cannot decode. From it a file's extensionsUsed and
// extensionsRequired become warnings and refusals. Internal to voltex_scene (and its tests).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace voltex {

enum class ExtensionSupport {
    Read,        // implemented
    Cosmetic,    // ignored, and the file looks as written without it (metadata)
    Appearance,  // ignored, and the file looks different without it
    Undecodable, // data Voltex cannot decode (compressed geometry or images)
};

// How Voltex treats `name`; an extension it does not know counts as Appearance (whatever it
// adds is lost). `lost` is what drawing the file without it loses, for the warning.
struct ExtensionInfo {
    ExtensionSupport support = ExtensionSupport::Appearance;
    std::string lost;
};
ExtensionInfo gltfExtensionInfo(const std::string& name);

// Checks the document's extensionsUsed and extensionsRequired against the table:
//  - each used extension that is not read gets one call of `warn` (without the "warning: PATH:"
//    prefix): "uses extension X, which Voltex ignores: WHAT IS LOST (at JSON PATH, and N more
//    places)", the places being the objects whose "extensions" name it (none: no parenthesis);
//  - so does each extension an object names but extensionsUsed does not list, unless it is
//    read: "uses extension X (at ...) without listing it in extensionsUsed; Voltex ignores
//    it: WHAT IS LOST";
//  - a required Undecodable one is a SceneError; a required Appearance one too, unless
//    `ignoreRequired` (then it is only warned about). glTF 2.0 section 3.12: a loader refuses a
//    file whose required extension it does not support, so ignoring one is the user's choice.
void checkGltfExtensions(const std::filesystem::path& path, const nlohmann::json& root, bool ignoreRequired,
                         const std::function<void(const std::string&)>& warn);

}  // namespace voltex
