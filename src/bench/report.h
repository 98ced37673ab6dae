// voltex_bench's results: what one run measured, the derived comparisons, and the three ways
// out (human table, JSON, gnuplot chart). The JSON can be read back (--from-json), so a run
// made on a machine without gnuplot is tabulated and charted elsewhere.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace voltex::bench {

// Nearest-rank statistics of a sample (p95 = the smallest value >= 95% of the samples).
struct Stat {
    double median = 0, p95 = 0, min = 0, max = 0;
    uint32_t samples = 0;
};
Stat summarize(std::vector<double> samples);

struct PassStat {
    std::string name;  // a FrameTimings pass: "gbuffer", "shadow_map", "ssgi", "rt_shadow", "lighting", ...
    Stat ms;
};

struct AccelResult {
    uint32_t blasCount = 0, instanceCount = 0;
    uint64_t blasBytes = 0, blasCompactedBytes = 0, tlasBytes = 0, scratchBytes = 0;
    double blasBuildMs = 0, blasCompactMs = 0, tlasBuildMs = 0;  // GPU timestamps
};

// One scene x resolution x backend.
struct ConfigResult {
    std::string scene;
    uint64_t triangles = 0;  // instanced, as traced
    uint32_t instances = 0;
    uint32_t width = 0, height = 0;
    std::string backend;  // "rayquery", "pipeline", "pcf"
    double setupMs = 0;   // CPU wall time to build the pipeline: upload, BVH builds, pipelines
    std::vector<PassStat> passes;
    Stat frame;
    // RT backends only.
    bool rt = false;
    uint64_t coveredPixels = 0;
    uint64_t rays = 0;      // traced per frame: covered pixels whose geometric normal faces the sun
    uint64_t occluded = 0;  // of those, rays that hit something (from the bare kernel)
    AccelResult accel;
    Stat bareMs;            // the bare kernel on the same rays, same TLAS
    Stat bareDenseMs;       // the same kernel over every pixel in the pass's order (see bare_kernel.h)
    uint64_t bareMismatches = 0;  // rays where the bare kernel and the pass's mask disagree

    const Stat* pass(const std::string& name) const;
    double rtRaysPerSecond() const;    // rays / median rt_shadow
    double bareRaysPerSecond() const;  // rays / median bare
};

// Embree on the CPU, on the rays of one scene x resolution (the first RT backend's).
struct EmbreeResult {
    std::string scene;
    uint32_t width = 0, height = 0;
    uint64_t rays = 0;
    uint32_t threads = 0;
    double buildMs = 0;  // wall time, once per scene
    Stat traceMs;        // wall time per pass over all rays
    double agreement = 0;  // fraction of rays whose occlusion matches the GPU bare kernel
    double raysPerSecond() const;
};

struct BenchReport {
    std::string device, driver, date, command;
    uint32_t warmup = 0, frames = 0;
    bool validation = false;
    // The host's 1-minute load average before and after: on a CPU driver (lavapipe) every
    // other process competes with the "GPU", so a loaded host explains noisy numbers.
    double loadBefore = -1, loadAfter = -1;
    std::string embreeNote;  // why the Embree comparison is absent, if it is
    std::vector<ConfigResult> configs;
    std::vector<EmbreeResult> embree;
};

// The RT shadow pass against the PCF shadow path on one scene x resolution: the PCF path's
// cost is its shadow-map render plus what its filtering adds to the lighting pass, measured as
// lighting(pcf) - lighting(rt). Everything else in the two frames is the same work, so
// rt_shadow < shadowMap + filter means the RT frame is cheaper by the difference.
struct ShadowComparison {
    std::string scene, rtBackend;
    uint32_t width = 0, height = 0;
    double rtShadowMs = 0, shadowMapMs = 0, filterMs = 0, rtFrameMs = 0, pcfFrameMs = 0;
    double pcfPathMs() const { return shadowMapMs + filterMs; }
};
std::vector<ShadowComparison> compareShadowPaths(const BenchReport& report);

void printReport(const BenchReport& report, std::ostream& out);
void writeJson(const BenchReport& report, const std::string& path);  // throws UserError
BenchReport readJson(const std::string& path);                       // throws UserError

// True if a gnuplot executable is on PATH.
bool gnuplotAvailable();
// RT shadow ms against triangle count (log-log), one panel per resolution, one line per
// backend (the PCF path and the bare kernels too). Throws UserError.
void writePlot(const BenchReport& report, const std::string& pngPath);

}  // namespace voltex::bench
