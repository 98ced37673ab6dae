// voltex_bench --soft: what the soft-shadow path costs (issue 10, docs/soft_shadows.md).
//
//   sun     each --scenes scene under its sun: hard (angular diameter 0, the spec's one-ray
//           mask, pass rt_shadow) and 0.53 deg (rt_soft_shadow + shadow_denoise) at every
//           --rays count
//   local   builtin room32's first N point and spot lights, no sun, for every --lights N at
//           every --rays count
// over every resolution x RT backend. Each configuration is a fresh DeferredPipeline, W
// warm-up and M measured frames through the continuous frame path, GPU timestamps per pass.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "bench/options.h"
#include "bench/soft_report.h"
#include "gpu/gpu_context.h"

namespace voltex::bench {

// One light setup, before resolution and backend.
struct SoftCase {
    WorkloadSpec scene;
    bool sun = true;             // false: room32's first `lights` local lights
    double sunAngleDegrees = 0;  // sun cases: 0 = hard
    uint32_t lights = 1;
    uint32_t rays = 1;
};

// The cases `options` asks for, in table order: per scene the hard sun (1 ray: the mask
// has no other), then the sized sun at each ray count; then each light count at each ray count.
std::vector<SoftCase> softCases(const BenchOptions& options);

// Measures every case x resolution x backend (RT backends only), one row each; progress on
// `err`. A sun case shadows the sun alone (a file's point and spot lights are dropped). Throws
// UserError (exit 2) for a sun case on a scene without a sun, std::runtime_error when a
// configuration's frames lack the passes its case must run (the soft path did not engage).
std::vector<SoftRow> runSoftBench(const GpuContext& ctx, const BenchOptions& options,
                        const std::vector<ShadowBackend>& backends, std::ostream& err);

}  // namespace voltex::bench
