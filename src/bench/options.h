// voltex_bench's command line (no GPU needed to parse it).
//
// A preset fills in scenes, resolutions and frame counts; explicit flags override it whatever
// their order. Every bad flag or value is one sentence and exit code 2 (UserError).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench/workloads.h"
#include "renderer/shadow_backend.h"

namespace voltex::bench {

struct Resolution {
    uint32_t width = 0, height = 0;
};

enum class BackendSelection { Auto, All, List };

struct BenchOptions {
    std::string preset;  // "", "ci", "lavapipe" or "full"
    std::vector<WorkloadSpec> scenes;
    std::vector<Resolution> resolutions;
    BackendSelection backendSelection = BackendSelection::Auto;
    std::vector<ShadowBackend> backends;  // BackendSelection::List only
    uint32_t warmup = 3;
    uint32_t frames = 20;
    bool ssgi = false;
    bool embree = true;  // --no-embree turns the CPU comparison off
    bool dynamic = false;  // --dynamic: the moving-scene costs (bench/dynamic.h) instead
    std::vector<uint32_t> dynamicInstances, dynamicTriangles;  // empty: bench/dynamic.h's defaults
    std::optional<Resolution> dynamicResolution;               // --resolutions WxH with --dynamic
    // --soft: the soft-shadow configurations (bench/soft.h) instead: the sun of each --scenes
    // scene hard and sized, and room32's first N local lights, at each ray count.
    bool soft = false;
    std::vector<uint32_t> softRays{1, 4};        // --rays: per light per pixel per frame
    std::vector<uint32_t> softLights{1, 8, 32};  // --lights: how many of room32's lights
    bool edgeFit = false;                        // --edge-fit: RenderSettings::edgeFit
    // --orbit: the camera turns this many degrees a frame, warm-up included (the denoiser's
    // history under motion, as the orbit test); 0: still.
    float orbitDegrees = 0.0f;
    bool validation = false;
    std::string gpu;
    uint32_t maskedFeatures = 0;
    std::string modelPath;  // empty: defaultModelPath()
    std::string jsonPath;
    std::string plotPath;
    std::string imagesDir;  // --images: the last frame of every configuration as PNG
    std::string fromJson;  // re-report a saved run instead of measuring
    std::string commandLine;  // as typed, for the report
    bool help = false;
};

BenchOptions parseBenchArgs(const std::vector<std::string>& args);
std::string benchUsage();

// "1280x720" -> {1280, 720}; throws UserError (exit 2).
Resolution parseResolution(const std::string& flag, const std::string& text);

}  // namespace voltex::bench
