// The Embree CPU comparison, loaded at run time.
//
// voltex_bench must run where only libvulkan.so.1 and a C++ runtime exist (the NVIDIA machine),
// and Embree is not there. So the binary never links Embree: the comparison lives in a small
// module, lib/libvoltex_bench_embree.so (next to bin/ as the build lays it out), which links
// voltex_reference and libembree3, and is dlopen()ed when wanted. Where the module or Embree
// is missing, load() says why in one sentence and the bench skips the comparison; --no-embree
// skips it without trying.
//
// The boundary is a C struct of function pointers (kEmbreeModuleAbi): the module links its own
// C++ runtime (the one Embree uses), the binary a static one, so no exception, allocation or
// std:: object crosses it except a read-only voltex::Scene, whose layout both sides compile
// from the same headers in the same build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace voltex::bench {

inline constexpr uint32_t kEmbreeModuleAbi = 1;
// The module exports one C function of this name: const VoltexBenchEmbreeApi* (void).
inline constexpr const char* kEmbreeModuleSymbol = "voltex_bench_embree_api";

struct VoltexBenchEmbreeApi {
    uint32_t abi;  // kEmbreeModuleAbi
    // Builds an EmbreeScene (every instance flattened, RTC_BUILD_QUALITY_HIGH). Null on failure,
    // with the reason in error.
    void* (*createScene)(const voltex::Scene* scene, char* error, size_t errorSize);
    void (*destroyScene)(void* scene);
    // Traces `count` rays, ray i at rays + i * strideFloats (origin xyz at 0, direction xyz at
    // 4, the layout of gpu::BareRay), on `threads` threads; occluded[i] = 1 for a hit. Returns
    // the wall-clock seconds of the trace, or a negative number with the reason in error.
    double (*trace)(void* scene, const float* rays, size_t count, size_t strideFloats, uint32_t threads,
                    uint8_t* occluded, char* error, size_t errorSize);
};

class EmbreeBridge {
public:
    // Null when the module or Embree cannot be loaded, with the reason in `why`.
    static std::unique_ptr<EmbreeBridge> load(std::string& why);
    ~EmbreeBridge();
    EmbreeBridge(const EmbreeBridge&) = delete;
    EmbreeBridge& operator=(const EmbreeBridge&) = delete;

    // Builds the scene once; later calls with the same scene object are free. Returns the
    // build's wall-clock ms. Throws std::runtime_error with Embree's reason.
    double setScene(const voltex::Scene& scene);
    // Wall-clock seconds; throws std::runtime_error.
    double trace(const float* rays, size_t count, size_t strideFloats, uint32_t threads,
                 std::vector<uint8_t>& occluded);

private:
    EmbreeBridge() = default;
    void* module_ = nullptr;
    const VoltexBenchEmbreeApi* api_ = nullptr;
    void* scene_ = nullptr;
    const voltex::Scene* sceneKey_ = nullptr;
};

}  // namespace voltex::bench
