// Reading files that users name, or that other files name (a glTF's buffers and images, an
// OBJ's mtllib and map_Kd): only regular files are read, and never more than a stated size.
//
// A path may lead to /dev/zero, a FIFO, a directory or a symbolic link to any of them; reading
// such a "file" to its end never finishes or exhausts memory, so the type and size are checked
// on the opened descriptor (which also closes the race between a stat and the open) before a
// single byte is read. Internal to voltex_scene.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace voltex {

// Size caps. Scene files and the buffers they name may be large; tinygltf and stb take their
// sizes as 32-bit ints, so 2 GiB is also the most they can be handed.
constexpr uint64_t kMaxSceneFileBytes = uint64_t(2) << 30;
constexpr uint64_t kMaxMaterialFileBytes = uint64_t(64) << 20;  // an OBJ's MTL (text)
constexpr uint64_t kMaxImageFileBytes = uint64_t(512) << 20;    // one encoded image / PFM

struct FileContents {
    std::vector<uint8_t> bytes;
    std::string problem;  // empty on success, else a reason such as "is a directory, not a file"
    bool ok() const { return problem.empty(); }
};

// Reads the whole of `path` if it is (or links to) a regular file of at most `maxBytes` bytes.
// Never throws for a file problem: the caller decides whether it is an error or a warning.
FileContents readRegularFile(const std::filesystem::path& path, uint64_t maxBytes);

// As above, but a problem is a SceneError "PATH: reason".
std::vector<uint8_t> readRegularFileOrThrow(const std::filesystem::path& path, uint64_t maxBytes);

// "2 GiB", "64 MiB", "300 bytes": for limits in messages.
std::string describeBytes(uint64_t bytes);

}  // namespace voltex
