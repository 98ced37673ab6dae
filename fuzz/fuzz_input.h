// Shared by the libFuzzer harnesses: the loaders take paths (they also read the files a scene
// names), so each input is written to a per-process scratch file first.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace voltex::fuzz {

inline std::filesystem::path writeInput(const uint8_t* data, size_t size, const char* extension) {
    static const std::filesystem::path path =
        std::filesystem::temp_directory_path() /
        ("voltex_fuzz_" + std::to_string(getpid()) + extension);
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path;
}

}  // namespace voltex::fuzz
