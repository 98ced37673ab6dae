// PNG through stb, WebP through libwebp and PFM by hand. The stb implementations live in this
// translation unit only: the glTF and OBJ loaders decode their textures through
// decodeImageRgba8, so tinygltf is built without its own copy of stb_image.
#include "scene/image_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#define STB_IMAGE_IMPLEMENTATION
// glTF allows PNG and JPEG; OBJ material libraries also point at TGA and BMP. Leaving out the
// other decoders keeps this translation unit quicker to build.
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_ONLY_TGA
#define STBI_ONLY_BMP
#define STB_IMAGE_WRITE_IMPLEMENTATION
// stb copies a PNG's IDAT chunks with memcpy(z->idata + ioff, ..., length), and a zero-length
// first IDAT (valid PNG) makes that memcpy(NULL, p, 0): undefined behaviour that UBSan reports
// (found by fuzz_image; corpus case png_empty_first_idat.png). Inside stb only, memcpy skips
// empty copies.
#include <cstring>
namespace voltex::stb_detail {
inline void* memcpyNonEmpty(void* dst, const void* src, size_t n) {
    return n == 0 ? dst : std::memcpy(dst, src, n);
}
}  // namespace voltex::stb_detail
#define memcpy(dst, src, n) ::voltex::stb_detail::memcpyNonEmpty(dst, src, n)
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#undef memcpy

#include <webp/decode.h>

#include "scene/file_io.h"

namespace voltex {
namespace {

std::runtime_error imageError(const std::filesystem::path& path, const std::string& reason) {
    return std::runtime_error(path.string() + ": " + reason);
}

// Caps what a header may claim before we allocate: 2^28 pixels is 3 GiB of vec3, far above any
// image this project writes, and it keeps width*height*channels*4 well inside size_t.
constexpr uint64_t kMaxPixels = uint64_t(1) << 28;

std::vector<uint8_t> readWholeFile(const std::filesystem::path& path) {
    FileContents file = readRegularFile(path, kMaxImageFileBytes);
    if (!file.ok()) throw imageError(path, file.problem);
    return std::move(file.bytes);
}

// stbi_failure_reason() is NULL when stb gives no reason (e.g. some paletted PNGs); the
// message must still be a sentence.
std::string stbReason() {
    const char* reason = stbi_failure_reason();
    return std::string("cannot decode image (") +
           (reason && *reason ? reason : "the decoder gave no reason") + ")";
}

// The header's size, checked before stb allocates the pixels: "W x H exceeds the LIMIT-texel
// limit per side" rather than whatever the allocation would do.
void checkDimensions(int w, int h, uint32_t maxDimension, const char* what,
                     const std::function<std::runtime_error(const std::string&)>& fail) {
    if (w <= 0 || h <= 0) throw fail(std::string(what) + " has an empty size");
    if (uint32_t(w) > maxDimension || uint32_t(h) > maxDimension) {
        throw fail(std::string(what) + " is " + std::to_string(w) + "x" + std::to_string(h) +
                   ", above the limit of " + std::to_string(maxDimension) + " texels per side");
    }
}

// TGA (RLE or raw) and BMP have no compressed stream for stb to run out of: past the end of
// the file it reads zeros and decodes every pixel the header claims, so a 25-byte TGA that
// says 6666x16130 took seconds and 430 MB (found by fuzz_image). An RLE packet holds at most
// 128 pixels in at least 2 bytes and a BMP pixel at least 1 bit, so a real file of either has
// fewer than 128 pixels per byte; more means the data is missing. PNG and JPEG stop at the
// end of their stream (and PNG's 1-bit rows after deflate can legitimately exceed this), but
// a PNG's chunks must fit in the file (checkPngChunkLengths).
// A JPEG as stb recognises one: 0xFF fill bytes, then SOI (0xD8).
bool looksLikeJpeg(const uint8_t* data, size_t size) {
    size_t i = 0;
    while (i < size && data[i] == 0xFF) ++i;
    return i > 0 && i < size && data[i] == 0xD8;
}

// A WebP file: "RIFF", the chunk size, "WEBP" (glTF's EXT_texture_webp, and any OBJ map).
bool looksLikeWebp(const uint8_t* data, size_t size) {
    return size >= 12 && std::memcmp(data, "RIFF", 4) == 0 && std::memcmp(data + 8, "WEBP", 4) == 0;
}

// stb's DHT reader (this Debian snapshot, 2022-09-08) writes a table's 16 code counts into a
// 257-entry size list and its symbols into a 256-entry array without checking that the counts
// add up to at most 256: a JPEG whose counts add up to 4080 writes past both (found by
// fuzz_image under UBSan, stb_image.h:1990). Later stb refuses such a table; here every
// DHT marker in the file (fill bytes allowed, as stb skips them) is checked before stb runs.
// Entropy-coded data cannot contain 0xFF 0xC4 (0xFF is stuffed as 0xFF 0x00), so a match
// elsewhere is in metadata at worst, and its table is checked the same way.
void checkJpegHuffmanTables(const uint8_t* data, size_t size) {
    for (size_t at = 0; at + 1 < size; ++at) {
        if (data[at] != 0xFF || data[at + 1] != 0xC4) continue;
        if (at + 4 > size) break;
        size_t length = size_t(data[at + 2]) << 8 | data[at + 3];
        // stb reads zeros past the end of the data, and so does this check.
        auto byteAt = [&](size_t i) -> unsigned { return i < size ? data[i] : 0u; };
        size_t pos = at + 4, end = std::min(size, at + 2 + length);
        while (pos < end) {
            unsigned q = byteAt(pos);
            if ((q >> 4) > 1 || (q & 15) > 3) break;  // stb refuses this header itself
            unsigned codes = 0;
            for (size_t i = 1; i <= 16; ++i) codes += byteAt(pos + i);
            if (codes > 256) {
                throw std::runtime_error("cannot decode image (a JPEG Huffman table defines " +
                                         std::to_string(codes) +
                                         " codes, more than the 256 allowed)");
            }
            pos += 17 + codes;
        }
    }
}

// stb's PNG reader grows its IDAT buffer to a chunk's declared length (doubling, up to 2 GiB
// for a length of 2^30, the most it allows) before it reads the chunk, so a 90-byte file whose
// third IDAT claims 1 GiB made it allocate 2 GiB (found by fuzz_image: out of memory). Every
// chunk's data up to IEND must fit in the bytes the file has.
void checkPngChunkLengths(const uint8_t* data, size_t size,
                          const std::function<std::runtime_error(const std::string&)>& fail) {
    size_t at = 8;  // past the signature
    while (at + 8 <= size) {
        const size_t length = size_t(data[at]) << 24 | size_t(data[at + 1]) << 16 |
                              size_t(data[at + 2]) << 8 | size_t(data[at + 3]);
        const std::string type(reinterpret_cast<const char*>(data + at + 4), 4);
        const size_t left = size - (at + 8);
        if (length > left) {  // stb reads a missing CRC as zeros, but not missing data
            std::string name;
            for (char c : type) name += std::isalpha(static_cast<unsigned char>(c)) ? c : '?';
            throw fail("cannot decode image (PNG chunk " + name + " claims " + std::to_string(length) +
                       " bytes, more than the " + std::to_string(left) +
                       " left in the file)");
        }
        if (type == "IEND") return;
        at += 12 + length;
    }
}

void checkDataCoversPixels(const uint8_t* data, size_t size, int w, int h,
                           const std::function<std::runtime_error(const std::string&)>& fail) {
    bool png = size >= 8 && std::memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0;
    if (png) return checkPngChunkLengths(data, size, fail);
    bool jpeg = looksLikeJpeg(data, size);
    if (jpeg || looksLikeWebp(data, size)) return;
    constexpr uint64_t kMaxPixelsPerByte = 128;
    if (uint64_t(w) * uint64_t(h) > kMaxPixelsPerByte * size) {
        throw fail("cannot decode image (the TGA/BMP header claims " + std::to_string(w) + "x" +
                   std::to_string(h) + " pixels, more than its " + std::to_string(size) +
                   " bytes can hold)");
    }
}

// What libwebp's status codes mean, for "cannot decode image (the WebP ...)".
const char* webpStatusText(VP8StatusCode status) {
    switch (status) {
        case VP8_STATUS_OUT_OF_MEMORY: return "the WebP decoder ran out of memory";
        case VP8_STATUS_INVALID_PARAM: return "the WebP decoder was given an invalid parameter";
        case VP8_STATUS_BITSTREAM_ERROR: return "the WebP bitstream is malformed";
        case VP8_STATUS_UNSUPPORTED_FEATURE: return "the WebP uses a feature libwebp does not support";
        case VP8_STATUS_SUSPENDED: return "the WebP decoder was suspended";
        case VP8_STATUS_USER_ABORT: return "the WebP decoder was aborted";
        case VP8_STATUS_NOT_ENOUGH_DATA: return "the WebP file is truncated";
        default: return "the WebP decoder gave no reason";
    }
}

// The header of a WebP, through WebPGetFeatures (which reads only the RIFF and VP8/VP8L/VP8X
// chunk headers). An animated WebP is refused here: libwebp's simple API decodes still
// images only, and the caller warns (and, in glTF, falls back to the texture's `source`).
ImageInfo probeWebp(const uint8_t* data, size_t size) {
    WebPBitstreamFeatures features;
    const VP8StatusCode status = WebPGetFeatures(data, size, &features);
    if (status != VP8_STATUS_OK) {
        throw std::runtime_error(std::string("cannot decode image (") + webpStatusText(status) + ")");
    }
    if (features.has_animation) {
        throw std::runtime_error("cannot decode image (the WebP is animated; Voltex decodes still WebP images "
                                 "only)");
    }
    if (features.width <= 0 || features.height <= 0) {
        throw std::runtime_error("cannot decode image (empty size)");
    }
    return ImageInfo{uint32_t(features.width), uint32_t(features.height), features.has_alpha ? 4u : 3u};
}

// Decodes a WebP whose header probeWebp accepted (and whose size the caller checked). libwebp
// allocates the pixels, as stb does, and they are copied only once decoded: a 40-byte file
// whose header claims 16383x16383 fails after touching a few rows, not after zeroing 1 GiB.
Image8 decodeWebpRgba8(const uint8_t* data, size_t size, const ImageInfo& info) {
    WebPDecoderConfig config;
    if (!WebPInitDecoderConfig(&config)) {
        throw std::runtime_error("cannot decode image (libwebp's version differs from its header's)");
    }
    config.output.colorspace = MODE_RGBA;  // straight (not premultiplied) alpha, as stb gives
    const VP8StatusCode status = WebPDecode(data, size, &config);
    struct FreeOutput {
        WebPDecBuffer* buffer;
        ~FreeOutput() { WebPFreeDecBuffer(buffer); }
    } freeOutput{&config.output};
    if (status != VP8_STATUS_OK) {
        throw std::runtime_error(std::string("cannot decode image (") + webpStatusText(status) + ")");
    }
    const WebPRGBABuffer& rgba = config.output.u.RGBA;
    if (uint32_t(config.output.width) != info.width || uint32_t(config.output.height) != info.height ||
        rgba.stride < int(info.width * 4) || !rgba.rgba) {
        throw std::runtime_error("cannot decode image (the WebP decoded to a size other than its header's)");
    }
    Image8 image;
    image.width = info.width;
    image.height = info.height;
    image.channels = 4;
    const size_t row = size_t(info.width) * 4;
    image.pixels.resize(row * info.height);
    for (uint32_t y = 0; y < info.height; ++y)
        std::memcpy(image.pixels.data() + row * y, rgba.rgba + size_t(rgba.stride) * y, row);
    return image;
}

uint32_t byteSwap32(uint32_t v) {
    return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

// Reads one whitespace-delimited token of the PFM header starting at `pos`.
std::string headerToken(const std::vector<uint8_t>& bytes, size_t& pos) {
    while (pos < bytes.size() && std::isspace(bytes[pos])) ++pos;
    size_t start = pos;
    while (pos < bytes.size() && !std::isspace(bytes[pos]) && pos - start < 64) ++pos;
    return std::string(bytes.begin() + ptrdiff_t(start), bytes.begin() + ptrdiff_t(pos));
}

bool parseDimension(const std::string& token, uint32_t& out) {
    if (token.empty() || token.size() > 9) return false;
    for (char c : token) {
        if (c < '0' || c > '9') return false;
    }
    out = uint32_t(std::stoul(token));
    return out > 0;
}

}  // namespace

void writePng(const std::filesystem::path& path, const Image8& image) {
    if (image.width == 0 || image.height == 0) {
        throw imageError(path, "cannot write an empty image");
    }
    if (image.channels < 1 || image.channels > 4) {
        throw imageError(path, "PNG needs 1 to 4 channels, got " + std::to_string(image.channels));
    }
    if (uint64_t(image.width) * image.height > kMaxPixels ||
        image.width > uint32_t(std::numeric_limits<int>::max() / 4)) {
        throw imageError(path, "image is too large for PNG");
    }
    size_t expected = size_t(image.width) * image.height * image.channels;
    if (image.pixels.size() != expected) {
        throw imageError(path, "pixel buffer holds " + std::to_string(image.pixels.size()) +
                                   " bytes, expected " + std::to_string(expected));
    }
    int stride = int(image.width * image.channels);
    // Encoded in memory and written here: stbi_write_png() reports only a failed open, not a
    // failed write (a full disk, /proc), which would leave a broken file reported as written.
    std::vector<char> encoded;
    auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<char>*>(context);
        out->insert(out->end(), static_cast<char*>(data), static_cast<char*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &encoded, int(image.width), int(image.height), int(image.channels),
                                image.pixels.data(), stride)) {
        throw imageError(path, "cannot encode the PNG");
    }
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw imageError(path, "cannot open file for writing");
    out.write(encoded.data(), std::streamsize(encoded.size()));
    out.close();
    if (!out) throw imageError(path, "write error");
}

Image8 readPng(const std::filesystem::path& path) {
    // Read the bytes ourselves so "file not found" is told apart from a decode failure.
    std::vector<uint8_t> bytes = readWholeFile(path);
    if (bytes.size() > size_t(std::numeric_limits<int>::max())) {
        throw imageError(path, "file too large");
    }
    int w = 0, h = 0, c = 0;
    if (looksLikeJpeg(bytes.data(), bytes.size())) {
        try {
            checkJpegHuffmanTables(bytes.data(), bytes.size());
        } catch (const std::runtime_error& e) {
            throw imageError(path, e.what());
        }
    }
    if (!stbi_info_from_memory(bytes.data(), int(bytes.size()), &w, &h, &c)) {
        throw imageError(path, stbReason());
    }
    checkDimensions(w, h, kMaxImageDimension, "the image",
                    [&](const std::string& reason) { return imageError(path, reason); });
    checkDataCoversPixels(bytes.data(), bytes.size(), w, h,
                          [&](const std::string& reason) { return imageError(path, reason); });
    // Gray+alpha is widened to RGBA so callers only ever see 1, 3 or 4 channels.
    int want = c == 2 ? 4 : c;
    stbi_uc* data = stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &c, want);
    if (!data) throw imageError(path, stbReason());
    Image8 image;
    image.width = uint32_t(w);
    image.height = uint32_t(h);
    image.channels = uint32_t(want);
    image.pixels.assign(data, data + size_t(w) * size_t(h) * size_t(want));
    stbi_image_free(data);
    return image;
}

void writePfm(const std::filesystem::path& path, const ImageRgb32f& image) {
    if (image.width == 0 || image.height == 0) {
        throw imageError(path, "cannot write an empty image");
    }
    if (uint64_t(image.width) * image.height > kMaxPixels) {
        throw imageError(path, "image too large");
    }
    if (image.pixels.size() != size_t(image.width) * image.height) {
        throw imageError(path, "pixel buffer holds " + std::to_string(image.pixels.size()) +
                                   " pixels, expected " +
                                   std::to_string(size_t(image.width) * image.height));
    }
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw imageError(path, "cannot open file for writing");
    // Always little-endian (negative scale), whatever the host, so files compare byte for byte.
    out << "PF\n" << image.width << " " << image.height << "\n-1.0\n";
    std::vector<uint32_t> row(size_t(image.width) * 3);
    for (uint32_t y = image.height; y-- > 0;) {  // the file stores the bottom row first
        const glm::vec3* src = image.pixels.data() + size_t(y) * image.width;
        for (uint32_t x = 0; x < image.width; ++x) {
            for (int c = 0; c < 3; ++c) {
                uint32_t bits = std::bit_cast<uint32_t>(src[x][c]);
                if constexpr (std::endian::native == std::endian::big) bits = byteSwap32(bits);
                row[size_t(x) * 3 + size_t(c)] = bits;
            }
        }
        out.write(reinterpret_cast<const char*>(row.data()), std::streamsize(row.size() * 4));
    }
    out.flush();
    if (!out) throw imageError(path, "write error");
}

ImageRgb32f readPfm(const std::filesystem::path& path) {
    std::vector<uint8_t> bytes = readWholeFile(path);
    size_t pos = 0;
    std::string magic = headerToken(bytes, pos);
    uint32_t channels = 0;
    if (magic == "PF") {
        channels = 3;
    } else if (magic == "Pf") {
        channels = 1;
    } else {
        throw imageError(path, "not a PFM file (header must start with PF or Pf)");
    }
    ImageRgb32f image;
    if (!parseDimension(headerToken(bytes, pos), image.width) ||
        !parseDimension(headerToken(bytes, pos), image.height)) {
        throw imageError(path, "malformed PFM header (width and height must be positive integers)");
    }
    std::string scaleToken = headerToken(bytes, pos);
    double scale = 0.0;
    try {
        size_t used = 0;
        scale = std::stod(scaleToken, &used);
        if (used != scaleToken.size()) scale = 0.0;
    } catch (const std::exception&) {
        scale = 0.0;
    }
    if (scale == 0.0 || !std::isfinite(scale)) {
        throw imageError(path, "malformed PFM header (scale must be a non-zero number)");
    }
    // Exactly one whitespace byte separates the header from the raster.
    if (pos >= bytes.size() || !std::isspace(bytes[pos])) {
        throw imageError(path, "malformed PFM header (no raster after the scale)");
    }
    ++pos;
    if (uint64_t(image.width) * image.height > kMaxPixels) {
        throw imageError(path, "PFM header claims " + std::to_string(image.width) + "x" +
                                   std::to_string(image.height) + " pixels, above the limit of " +
                                   std::to_string(kMaxPixels) + " pixels");
    }
    size_t floats = size_t(image.width) * image.height * channels;
    if (bytes.size() - pos != floats * 4) {
        // Shorter: cut off. Longer: trailing data, or a header that does not describe it (Pf
        // over three channels' data).
        throw imageError(path, std::string(bytes.size() - pos < floats * 4 ? "raster is truncated (" : "raster is longer than its header says (") +
                                   std::to_string(bytes.size() - pos) + " bytes, expected " +
                                   std::to_string(floats * 4) + ")");
    }
    bool fileLittle = scale < 0.0;
    bool swap = fileLittle != (std::endian::native == std::endian::little);
    image.pixels.resize(size_t(image.width) * image.height);
    const uint8_t* src = bytes.data() + pos;
    for (uint32_t fileRow = 0; fileRow < image.height; ++fileRow) {
        uint32_t y = image.height - 1 - fileRow;  // bottom row first in the file
        glm::vec3* dst = image.pixels.data() + size_t(y) * image.width;
        for (uint32_t x = 0; x < image.width; ++x) {
            float v[3];
            for (uint32_t c = 0; c < channels; ++c) {
                uint32_t bits;
                std::memcpy(&bits, src, 4);
                src += 4;
                if (swap) bits = byteSwap32(bits);
                v[c] = std::bit_cast<float>(bits);
            }
            dst[x] = channels == 3 ? glm::vec3(v[0], v[1], v[2]) : glm::vec3(v[0]);
        }
    }
    return image;
}

ImageInfo probeImage(const uint8_t* data, size_t size) {
    if (!data || size == 0) throw std::runtime_error("cannot decode image (no data)");
    if (size > size_t(std::numeric_limits<int>::max())) {
        throw std::runtime_error("cannot decode image (larger than 2 GiB)");
    }
    if (looksLikeWebp(data, size)) return probeWebp(data, size);
    int w = 0, h = 0, c = 0;
    if (looksLikeJpeg(data, size)) checkJpegHuffmanTables(data, size);
    if (!stbi_info_from_memory(data, int(size), &w, &h, &c)) throw std::runtime_error(stbReason());
    if (w <= 0 || h <= 0) throw std::runtime_error("cannot decode image (empty size)");
    return ImageInfo{uint32_t(w), uint32_t(h), uint32_t(std::clamp(c, 0, 4))};
}

Image8 decodeImageRgba8(const uint8_t* data, size_t size, uint32_t maxDimension) {
    ImageInfo info = probeImage(data, size);
    checkDimensions(int(info.width), int(info.height), std::min(maxDimension, kMaxImageDimension),
                    "the image", [](const std::string& reason) { return std::runtime_error(reason); });
    if (looksLikeWebp(data, size)) return decodeWebpRgba8(data, size, info);
    checkDataCoversPixels(data, size, int(info.width), int(info.height),
                          [](const std::string& reason) { return std::runtime_error(reason); });
    int w = 0, h = 0, c = 0;
    stbi_uc* pixels = stbi_load_from_memory(data, int(size), &w, &h, &c, 4);
    if (!pixels) throw std::runtime_error(stbReason());
    Image8 image;
    image.width = uint32_t(w);
    image.height = uint32_t(h);
    image.channels = 4;
    image.pixels.assign(pixels, pixels + size_t(w) * size_t(h) * 4);
    stbi_image_free(pixels);
    return image;
}

bool looksLikeNormalMap(const Image8& rgba) {
    const size_t texels = size_t(rgba.width) * rgba.height;
    if (texels == 0 || rgba.pixels.size() < texels * 4) return false;
    double sum[3] = {0.0, 0.0, 0.0};
    for (size_t i = 0; i < texels; ++i)
        for (int c = 0; c < 3; ++c) sum[c] += rgba.pixels[i * 4 + size_t(c)];
    const double r = sum[0] / (double(texels) * 255.0), g = sum[1] / (double(texels) * 255.0),
                 b = sum[2] / (double(texels) * 255.0);
    return b > 0.7 && std::abs(r - 0.5) < 0.15 && std::abs(g - 0.5) < 0.15;
}

Image8 heightToNormalMap(const Image8& rgba, float multiplier) {
    const int64_t w = rgba.width, h = rgba.height;
    Image8 out{rgba.width, rgba.height, 4, std::vector<uint8_t>(size_t(w * h) * 4, 255)};
    if (w == 0 || h == 0 || rgba.pixels.size() < size_t(w * h) * 4) return out;
    auto at = [&](int64_t x, int64_t y) {
        x = (x % w + w) % w;
        y = (y % h + h) % h;
        const uint8_t* p = &rgba.pixels[size_t(y * w + x) * 4];
        return (float(p[0]) + float(p[1]) + float(p[2])) / (3.0f * 255.0f);
    };
    const float k = 0.05f * (std::isfinite(multiplier) ? multiplier : 1.0f);
    for (int64_t y = 0; y < h; ++y) {
        for (int64_t x = 0; x < w; ++x) {
            const float dhdu = (at(x + 1, y) - at(x - 1, y)) * 0.5f * float(w);
            const float dhdup = (at(x, y - 1) - at(x, y + 1)) * 0.5f * float(h);
            const glm::vec3 n = glm::normalize(glm::vec3(-k * dhdu, -k * dhdup, 1.0f));
            uint8_t* o = &out.pixels[size_t(y * w + x) * 4];
            for (int c = 0; c < 3; ++c) o[c] = uint8_t(std::lround((n[c] * 0.5f + 0.5f) * 255.0f));
        }
    }
    return out;
}

}  // namespace voltex
