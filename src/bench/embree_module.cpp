// lib/libvoltex_bench_embree.so: voltex_bench's Embree comparison behind a C ABI (see
// embree_bridge.h for why it is a separate module). Every exception stops here.
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include "bench/embree_bridge.h"
#include "reference/embree_reference.h"

namespace {

void setError(char* error, size_t size, const char* what) {
    if (!error || size == 0) return;
    std::strncpy(error, what, size - 1);
    error[size - 1] = '\0';
}

void* createScene(const voltex::Scene* scene, char* error, size_t errorSize) {
    try {
        return new voltex::reference::EmbreeScene(*scene);
    } catch (const std::exception& e) {
        setError(error, errorSize, e.what());
    } catch (...) {
        setError(error, errorSize, "unknown exception while building the Embree scene");
    }
    return nullptr;
}

void destroyScene(void* scene) { delete static_cast<voltex::reference::EmbreeScene*>(scene); }

double trace(void* handle, const float* rays, size_t count, size_t stride, uint32_t threads, uint8_t* occluded,
             char* error, size_t errorSize) {
    try {
        const auto& scene = *static_cast<const voltex::reference::EmbreeScene*>(handle);
        // Work is handed out in chunks so the threads stay busy whatever the ray mix.
        constexpr size_t kChunk = 4096;
        std::atomic<size_t> next{0};
        auto worker = [&] {
            for (size_t begin; (begin = next.fetch_add(kChunk)) < count;) {
                const size_t end = std::min(count, begin + kChunk);
                for (size_t i = begin; i < end; ++i) {
                    const float* r = rays + i * stride;
                    occluded[i] = scene.occluded(glm::dvec3(r[0], r[1], r[2]), glm::dvec3(r[4], r[5], r[6])) ? 1 : 0;
                }
            }
        };
        const auto start = std::chrono::steady_clock::now();
        std::vector<std::thread> pool;
        for (uint32_t t = 1; t < std::max(threads, 1u); ++t) pool.emplace_back(worker);
        worker();
        for (std::thread& t : pool) t.join();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } catch (const std::exception& e) {
        setError(error, errorSize, e.what());
    } catch (...) {
        setError(error, errorSize, "unknown exception while tracing with Embree");
    }
    return -1.0;
}

const voltex::bench::VoltexBenchEmbreeApi kApi{voltex::bench::kEmbreeModuleAbi, createScene, destroyScene, trace};

}  // namespace

extern "C" __attribute__((visibility("default"))) const voltex::bench::VoltexBenchEmbreeApi*
voltex_bench_embree_api() {
    return &kApi;
}
