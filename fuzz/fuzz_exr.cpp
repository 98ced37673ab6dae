// libFuzzer harness: arbitrary bytes as an OpenEXR environment map (the IBL's source).
#include <exception>

#include "fuzz_input.h"
#include "scene/exr_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        voltex::loadEquirectExr(voltex::fuzz::writeInput(data, size, ".exr").string(), 4096);
    } catch (const std::exception&) {
    }
    return 0;
}
