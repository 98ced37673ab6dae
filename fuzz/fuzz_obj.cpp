// libFuzzer harness: arbitrary bytes as a .obj scene. Any SceneError (or other std::exception
// with a message) is a correct refusal; a crash, hang, leak or sanitizer report is a bug.
#include <exception>

#include "fuzz_input.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        voltex::loadObj(voltex::fuzz::writeInput(data, size, ".obj"));
    } catch (const std::exception&) {
    }
    return 0;
}
