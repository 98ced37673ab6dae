// The Embree CPU comparison, run as a separate program.
//
// voltex_bench must run where only libvulkan.so.1 and a C++ runtime exist (the NVIDIA machine),
// and Embree is not installed there. So the binary never links Embree: the comparison lives in
// bin/voltex_bench_embree, which links voltex_reference (voltex::reference::EmbreeScene) and
// libembree3. voltex_bench writes the rays of a scene's resolutions to files, runs the tool once
// per scene (one BVH build), and reads back the timings and the per-ray occlusion. Where the
// tool cannot start (no libembree3.so.3) the comparison is skipped with the loader's sentence;
// --no-embree skips it without trying.
//
// A separate process rather than dlopen(): the static libraries are built as position-dependent
// code, which a shared module cannot take, and a process keeps Embree's memory and threads
// out of the GPU measurements.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "shaders/shared/rt_bare.h"

namespace voltex::bench {

// Files exchanged with the tool (little-endian, this machine's layout).
//   rays:   "VXRAYS1\0", uint64 count, count x gpu::BareRay
//   result: "VXEMBR1\0", double buildMs, uint32 threads, uint32 repeats, repeats x double
//           traceMs, uint64 count, count x uint8 occluded (1 = hit)
void writeRayFile(const std::filesystem::path& path, const std::vector<gpu::BareRay>& rays);
std::vector<gpu::BareRay> readRayFile(const std::filesystem::path& path);

struct EmbreeTrace {
    double buildMs = 0;  // the scene's build, wall clock (the same for every file of a run)
    uint32_t threads = 0;
    std::vector<double> traceMs;    // one per timed pass over all rays, wall clock
    std::vector<uint8_t> occluded;  // per ray
};
void writeResultFile(const std::filesystem::path& path, const EmbreeTrace& result);
EmbreeTrace readResultFile(const std::filesystem::path& path);

class EmbreeTool {
public:
    // bin/voltex_bench_embree beside the running binary. available() is false, with the
    // reason in note(), when it is missing or cannot start (probed once here).
    EmbreeTool();
    bool available() const { return available_; }
    const std::string& note() const { return note_; }

    // One run over one scene: traces every ray file, returns one result per file. Throws
    // std::runtime_error with the tool's own error line.
    std::vector<EmbreeTrace> run(const std::string& scene, const std::filesystem::path& model,
                                 const std::vector<std::filesystem::path>& rayFiles, uint32_t warmup,
                                 uint32_t repeats) const;

private:
    // Runs the tool with `args`; returns its exit status, the last line it printed in `last`.
    int spawn(const std::vector<std::string>& args, std::string& last) const;

    std::filesystem::path exe_;
    bool available_ = false;
    std::string note_;
};

}  // namespace voltex::bench
