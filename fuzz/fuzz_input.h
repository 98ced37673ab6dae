// Shared by the libFuzzer harnesses: the loaders take paths (they also read the files a scene
// names), so each input is written to a per-process scratch file first. VOLTEX_FUZZ_SCRATCH
// names a fixed one instead (scripts/fuzz --ci, one harness at a time): the path's text takes
// part in the comparisons libFuzzer learns from, so a process ID in it would make two runs of
// the same inputs explore differently.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace voltex::fuzz {

inline std::filesystem::path writeInput(const uint8_t* data, size_t size, const char* extension) {
    static const char* const scratch = std::getenv("VOLTEX_FUZZ_SCRATCH");
    static const std::filesystem::path path =
        scratch ? std::filesystem::path(scratch + std::string(extension))
                : std::filesystem::temp_directory_path() / ("voltex_fuzz_" + std::to_string(getpid()) + extension);
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return path;
}

}  // namespace voltex::fuzz
