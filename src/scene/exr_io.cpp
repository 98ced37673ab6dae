#include "scene/exr_io.h"

#include <cstdint>
#include <filesystem>

#include <ImfRgbaFile.h>
#include <ImfTestFile.h>

#include "common/errors.h"

namespace voltex {

namespace {

// OpenEXR's messages read "Error reading pixel data from image file "X". Early end of file:
// read 1784 out of 88847 requested bytes."; keep the part after the file name, one line, no
// final period, so the whole error stays one sentence.
std::string exrReason(const std::string& what) {
    std::string text = what.substr(0, what.find('\n'));
    size_t cut = text.find("\". ");
    if (cut != std::string::npos) text = text.substr(cut + 3);
    while (!text.empty() && (text.back() == '.' || text.back() == ' ')) text.pop_back();
    return text.empty() ? "unknown error" : text;
}

}  // namespace

// Reads an OpenEXR file through the RGBA interface (which also converts luminance/chroma
// files) into RGBA halves. Non-finite and negative radiance would poison every convolution
// downstream, so NaN and negatives become 0 and +inf the largest half.
HalfImage loadEquirectExr(const std::string& path, uint32_t maxDimension) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) throw UserError("environment map " + path + " does not exist");
    if (!fs::is_regular_file(path, ec)) throw UserError("environment map " + path + " is not a regular file");
    if (!Imf::isOpenExrFile(path.c_str()))
        throw UserError("environment map " + path + " is not an OpenEXR file");
    try {
        Imf::RgbaInputFile file(path.c_str());
        const Imath::Box2i dw = file.dataWindow();
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
        if (w < 2 || h < 2 || w > int64_t(maxDimension) || h > int64_t(maxDimension))
            throw UserError("environment map " + path + " is " + std::to_string(w) + "x" + std::to_string(h) +
                            ", outside 2.." + std::to_string(maxDimension) + " texels per side");
        std::vector<Imf::Rgba> pixels(size_t(w * h));
        // The frame buffer is addressed with data-window coordinates (OpenEXR's idiom).
        file.setFrameBuffer(pixels.data() - dw.min.x - int64_t(dw.min.y) * w, 1, size_t(w));
        file.readPixels(dw.min.y, dw.max.y);

        HalfImage out{uint32_t(w), uint32_t(h), std::vector<uint16_t>(pixels.size() * 4)};
        const uint16_t kOne = 0x3C00, kMaxHalf = 0x7BFF;
        for (size_t i = 0; i < pixels.size(); ++i) {
            const half c[3] = {pixels[i].r, pixels[i].g, pixels[i].b};
            for (int k = 0; k < 3; ++k) {
                uint16_t bits = c[k].bits();
                if (c[k].isNan() || c[k].isNegative()) bits = 0;
                else if (c[k].isInfinity()) bits = kMaxHalf;
                out.rgba[4 * i + k] = bits;
            }
            out.rgba[4 * i + 3] = kOne;
        }
        return out;
    } catch (const UserError&) {
        throw;
    } catch (const std::exception& e) {
        throw UserError("environment map " + path + " is a damaged OpenEXR file (" + exrReason(e.what()) + ")");
    }
}

}  // namespace voltex
