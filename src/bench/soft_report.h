// voltex_bench --soft's results (issue 10): one row per soft-shadow configuration, the figures
// issue 10's targets are stated in, and the table and JSON they are written as.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "bench/report.h"

namespace voltex::bench {

// One light setup x resolution x RT backend.
struct SoftRow {
    std::string scene;           // the sun's scene, or "room32"
    bool sun = true;             // false: room32's first `lights` local lights, no sun
    double sunAngleDegrees = 0;  // sun rows; 0 = the hard one-ray mask (rt_shadow)
    uint32_t lights = 1;         // shadowed lights
    uint32_t rays = 1;           // per light per pixel per frame (the hard mask traces 1)
    uint32_t width = 0, height = 0;
    std::string backend;         // "rayquery" or "pipeline"
    double setupMs = 0;          // CPU wall time to build the pipeline
    std::vector<PassStat> passes;  // every pass of the frame, GPU ms
    Stat shadows;                // per frame: rt_soft_shadow + shadow_denoise, or rt_shadow
    Stat frame;

    bool hard() const { return sun && sunAngleDegrees == 0; }
    std::string lightsLabel() const;  // "sun hard", "sun 0.53 deg", "8 local"
    std::string label() const;        // "room32 8 local, 4 rays"
    const Stat* pass(const std::string& name) const;
    // shadow_denoise's median over the lights it filters (0 for the hard mask).
    double denoisePerLightMs() const;
};

struct SoftReport {
    std::string device, driver, date, command;
    uint32_t warmup = 0, frames = 0;
    float orbitDegrees = 0.0f;  // --orbit: the camera's turn per frame (0: still)
    bool validation = false;
    double loadBefore = -1, loadAfter = -1;  // the host's 1-minute load average (lavapipe)
    std::vector<SoftRow> rows;
};

// A figure one of issue 10's targets is stated in, at one resolution x backend (the targets
// are an H100's at 1920x1080; elsewhere they are only the same arithmetic).
struct SoftFigure {
    std::string name;    // what it is, e.g. "soft sun 1 ray / hard: rt_soft_shadow / rt_shadow"
    std::string where;   // the rows it comes from
    uint32_t width = 0, height = 0;
    std::string backend;
    double value = 0;
    std::string unit;    // "x" or "ms"
    std::string target;  // e.g. "<= 1.3x"
};
// Per scene x resolution x backend: soft sun (1 ray) over the hard mask, rays alone and with
// the denoiser; per resolution x backend: the denoiser's worst ms per light over the soft
// rows; per ray count: rays + denoise of the 32-light row.
std::vector<SoftFigure> softFigures(const SoftReport& report);

void printSoftReport(const SoftReport& report, std::ostream& out);
void writeSoftJson(const SoftReport& report, const std::string& path);  // throws UserError

}  // namespace voltex::bench
