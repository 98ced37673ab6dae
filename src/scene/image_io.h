// Image files: PNG (stb) for 8-bit images and PFM for float images.
//
// PFM follows the common convention: header "PF" (3 channels) or "Pf" (1 channel), then
// "W H", then a scale whose sign gives the byte order (negative = little-endian), then the
// rows stored BOTTOM to top. In memory, every image here is stored top row first.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

namespace voltex {

struct Image8 {
    uint32_t width = 0, height = 0, channels = 0;  // channels: 1, 3 or 4
    std::vector<uint8_t> pixels;                   // top row first
};

struct ImageRgb32f {
    uint32_t width = 0, height = 0;
    std::vector<glm::vec3> pixels;  // top row first
};

// All throw std::runtime_error("PATH: reason") on failure.
void writePng(const std::filesystem::path& path, const Image8& image);
Image8 readPng(const std::filesystem::path& path);
void writePfm(const std::filesystem::path& path, const ImageRgb32f& image);
ImageRgb32f readPfm(const std::filesystem::path& path);

// Decodes PNG/JPEG bytes (glTF textures) to RGBA8. Throws std::runtime_error on failure.
Image8 decodeImageRgba8(const uint8_t* data, size_t size);

}  // namespace voltex
