// Reading an HDR environment map (OpenEXR) into RGBA halves: scene-layer code with no GPU,
// so the fuzzer (fuzz/fuzz_exr.cpp) reaches it like every other file reader.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace voltex {

struct HalfImage {
    uint32_t width = 0, height = 0;
    std::vector<uint16_t> rgba;  // IEEE half floats, top row first
};

// An equirectangular OpenEXR map of at most maxDimension texels per side. NaN and negative
// radiance become 0, +inf the largest half. A missing, non-regular, non-EXR, oversized or
// damaged file is a UserError naming the file (exit 1).
HalfImage loadEquirectExr(const std::string& path, uint32_t maxDimension);

}  // namespace voltex
