// libFuzzer harness: arbitrary bytes through the texture decoder (PNG/JPEG/TGA/BMP via stb)
// and, as a file, through the PFM reader.
#include <exception>

#include "fuzz_input.h"
#include "scene/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        voltex::decodeImageRgba8(data, size);
    } catch (const std::exception&) {
    }
    try {
        voltex::readPfm(voltex::fuzz::writeInput(data, size, ".pfm"));
    } catch (const std::exception&) {
    }
    return 0;
}
