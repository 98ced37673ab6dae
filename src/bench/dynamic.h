// voltex_bench --dynamic: what following a moving scene costs per frame (issue 12).
//
//   TLAS    N instances of a cube (1k, 10k, 100k), every instance moved every frame:
//           rebuilt (MODE_BUILD) vs updated in place (ALLOW_UPDATE + MODE_UPDATE)
//   BLAS    a skinned grid of T triangles (100k, 1M) bending on two joints: skinning, then
//           refit (MODE_UPDATE) vs rebuild, per frame
//   decay   the RT shadow pass after 100 refits of that walk, vs the same pose right after a
//           rebuild (refits keep the tree built for the first pose)
// All numbers are GPU timestamps of the frame's own passes, medians over the measured
// frames, through the same continuous frame path as the demo.
#pragma once

#include <ostream>
#include <vector>

#include "gpu/gpu_context.h"
#include "renderer/shadow_backend.h"

namespace voltex::bench {

struct DynamicOptions {
    std::vector<uint32_t> instanceCounts{1000, 10000, 100000};
    std::vector<uint32_t> skinnedTriangles{100000, 1000000};
    uint32_t frames = 20;
    uint32_t refits = 100;  // for the decay measurement
    uint32_t width = 640, height = 360;
    ShadowBackend backend = ShadowBackend::RayQuery;
};

// Prints one table; returns nothing to assert (no timing is a test).
void runDynamicBench(const GpuContext& ctx, const DynamicOptions& options, std::ostream& out);

}  // namespace voltex::bench
