#include "bench/embree_bridge.h"

#include <dlfcn.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

namespace voltex::bench {

namespace fs = std::filesystem;

std::unique_ptr<EmbreeBridge> EmbreeBridge::load(std::string& why) {
    // The build puts the module in lib/ beside bin/ (CMAKE_LIBRARY_OUTPUT_DIRECTORY), the same
    // place the binary's RUNPATH names; look there explicitly rather than trusting the search
    // path, so the binary finds its own module and no other.
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) {
        why = "cannot locate the running binary (" + ec.message() + ")";
        return nullptr;
    }
    fs::path path = exe.parent_path().parent_path() / "lib" / "libvoltex_bench_embree.so";
    if (!fs::exists(path, ec)) {
        why = path.string() + " is missing";
        return nullptr;
    }
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) {
        why = dlerror();  // e.g. "libembree3.so.3: cannot open shared object file: ..."
        return nullptr;
    }
    using Entry = const VoltexBenchEmbreeApi* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(module, kEmbreeModuleSymbol));
    const VoltexBenchEmbreeApi* api = entry ? entry() : nullptr;
    if (!api || api->abi != kEmbreeModuleAbi) {
        why = path.string() + " is not this build's Embree module (rebuild voltex_bench)";
        dlclose(module);
        return nullptr;
    }
    std::unique_ptr<EmbreeBridge> bridge(new EmbreeBridge());
    bridge->module_ = module;
    bridge->api_ = api;
    return bridge;
}

EmbreeBridge::~EmbreeBridge() {
    if (scene_) api_->destroyScene(scene_);
    if (module_) dlclose(module_);
}

double EmbreeBridge::setScene(const voltex::Scene& scene) {
    if (sceneKey_ == &scene && scene_) return 0.0;
    if (scene_) api_->destroyScene(scene_);
    scene_ = nullptr;
    sceneKey_ = nullptr;
    char error[512] = "";
    const auto start = std::chrono::steady_clock::now();
    scene_ = api_->createScene(&scene, error, sizeof error);
    if (!scene_) throw std::runtime_error(std::string("Embree: ") + error);
    sceneKey_ = &scene;
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

double EmbreeBridge::trace(const float* rays, size_t count, size_t strideFloats, uint32_t threads,
                           std::vector<uint8_t>& occluded) {
    if (!scene_) throw std::logic_error("EmbreeBridge::trace before setScene");
    occluded.assign(count, 0);
    char error[512] = "";
    double seconds = api_->trace(scene_, rays, count, strideFloats, threads, occluded.data(), error, sizeof error);
    if (seconds < 0) throw std::runtime_error(std::string("Embree: ") + error);
    return seconds;
}

}  // namespace voltex::bench
