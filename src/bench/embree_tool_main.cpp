// bin/voltex_bench_embree: the Embree side of voltex_bench (see embree_tool.h).
//
//   voltex_bench_embree --probe
//   voltex_bench_embree --scene NAME --model FILE --warmup W --repeat K RAYS...
//
// Rebuilds the scene exactly as voltex_bench did (the same deterministic workload code),
// builds voltex::reference::EmbreeScene once, traces every RAYS file on all hardware threads
// (W untimed passes, then K timed ones) and writes RAYS.result beside it.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>

#include "bench/embree_tool.h"
#include "bench/workloads.h"
#include "gpu/vk_check.h"
#include "reference/embree_reference.h"

namespace {

using voltex::bench::EmbreeTrace;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// One pass over every ray, chunks handed out by an atomic counter so the threads stay busy
// whatever the mix of short (occluded) and long (lit) rays.
void traceAll(const voltex::reference::EmbreeScene& scene, const std::vector<voltex::gpu::BareRay>& rays,
              uint32_t threads, std::vector<uint8_t>& occluded) {
    constexpr size_t kChunk = 4096;
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t begin; (begin = next.fetch_add(kChunk)) < rays.size();)
            for (size_t i = begin; i < std::min(rays.size(), begin + kChunk); ++i) {
                const auto& r = rays[i];
                occluded[i] = scene.occluded(glm::dvec3(glm::vec3(r.origin)), glm::dvec3(glm::vec3(r.direction))) ? 1 : 0;
            }
    };
    std::vector<std::thread> pool;
    for (uint32_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
}

int run(const std::vector<std::string>& args) {
    std::string scene, model;
    uint32_t warmup = 1, repeats = 3;
    std::vector<std::string> files;
    for (size_t i = 0; i < args.size(); ++i) {
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw voltex::UserError(args[i] + " needs a value", 2);
            return args[++i];
        };
        if (args[i] == "--probe") return 0;  // started, so the libraries load
        if (args[i] == "--scene") scene = value();
        else if (args[i] == "--model") model = value();
        else if (args[i] == "--warmup") warmup = uint32_t(std::stoul(value()));
        else if (args[i] == "--repeat") repeats = std::max(1u, uint32_t(std::stoul(value())));
        else if (args[i].rfind("--", 0) == 0) throw voltex::UserError("unknown option '" + args[i] + "'", 2);
        else files.push_back(args[i]);
    }
    if (scene.empty() || files.empty()) throw voltex::UserError("usage: voltex_bench_embree --scene NAME RAYS...", 2);

    const voltex::Scene s = voltex::bench::makeWorkload(voltex::bench::parseWorkload(scene), model);
    const Clock::time_point built = Clock::now();
    const voltex::reference::EmbreeScene embree(s);
    const double buildMs = msSince(built);
    const uint32_t threads = std::max(1u, std::thread::hardware_concurrency());
    for (const std::string& file : files) {
        const std::vector<voltex::gpu::BareRay> rays = voltex::bench::readRayFile(file);
        EmbreeTrace result;
        result.buildMs = buildMs;
        result.threads = threads;
        result.occluded.resize(rays.size());
        for (uint32_t i = 0; i < warmup; ++i) traceAll(embree, rays, threads, result.occluded);
        for (uint32_t i = 0; i < repeats; ++i) {
            const Clock::time_point t = Clock::now();
            traceAll(embree, rays, threads, result.occluded);
            result.traceMs.push_back(msSince(t));
        }
        voltex::bench::writeResultFile(file + ".result", result);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run({argv + 1, argv + argc});
    } catch (const voltex::UserError& e) {
        std::cerr << "voltex_bench_embree: " << e.what() << "\n";
        return e.exitCode;
    } catch (const std::exception& e) {
        std::cerr << "voltex_bench_embree: " << e.what() << "\n";
        return 1;
    }
}
