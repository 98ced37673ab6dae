// voltex_bench's workloads: the built-in scenes, any scene file, and the triangle-count series.
//
// The series ("tri10k", "tri100k", "tri1m", "tri10m", or any "tri<N>[k|m]") keeps everything but
// the triangle count fixed, so the RT pass's cost can be read against triangle count alone: the
// same camera, sun and layout, hence nearly the same covered pixels and the same rays. It is a
// tessellated heightfield (unique geometry, one big BLAS) carrying an 8x8 grid of instances of
// a real scanned model (the Stanford bunny from glmark2-data, simplified with meshoptimizer
// where the budget is below its 69,666 triangles): half the budget goes to the instances up to
// the model's full detail, the rest to the terrain.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "scene/scene.h"

namespace voltex::bench {

struct WorkloadSpec {
    std::string name;           // as given on the command line, e.g. "tri100k", "default"
    std::string sceneSpec;      // for loadScene: "builtin:default" or a path; empty for the series
    uint64_t seriesTriangles = 0;  // > 0 for the series: the triangle budget
    bool isSeries() const { return seriesTriangles > 0; }
};

// One --scenes item: a built-in scene name, "tri<N>[k|m]" (1k to 100m) or a scene file
// (.gltf, .glb, .obj). Throws UserError (exit 2) with one sentence for anything else.
WorkloadSpec parseWorkload(const std::string& item);

// The model the series instances: bin/../share/voltex_bench/bunny.obj (copied there by the
// build) or bin/../data/bunny.obj (scripts/gpu-bundle), so a carried tree has it; else
// glmark2-data's /usr/share/glmark2/models/bunny.obj.
std::filesystem::path defaultModelPath();

// Builds the scene, camera and light included. Throws SceneError (a loader's sentence) or
// UserError when the series' model file is missing.
Scene makeWorkload(const WorkloadSpec& spec, const std::filesystem::path& modelPath);

}  // namespace voltex::bench
