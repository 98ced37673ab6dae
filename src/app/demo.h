// The deferred_demo flow as a library, so GPU tests drive exactly what users run:
// options -> scene -> backend choice -> one frame -> PNG and optional dump.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>

#include "app/cli.h"
#include "renderer/deferred_pipeline.h"
#include "scene/ground.h"

namespace voltex {

// Loads the scene named by the options and applies --scale/--translate, then the camera and
// light overrides (in the transformed space), then --ground auto's plane (scene/ground.h; after
// the camera is fitted, so a fitted camera frames the model, not the plane; `ground` gets it, or
// nothing when none was added). Throws SceneError.
Scene prepareScene(const DemoOptions& options, std::optional<GroundPlane>* ground = nullptr);

struct DemoFrame {
    Scene scene;
    std::optional<GroundPlane> ground;  // the plane --ground auto added (info.json "ground")
    BackendChoice choice;
    std::unique_ptr<DeferredPipeline> pipeline;
    FrameTimings timings;          // the last frame's
    int animation = -1;            // the animation played (animated scenes)
    float time = 0.0f;             // animation time of the last frame
    uint32_t frames = 0;           // rendered, continuously (--frames)
    double medianFrameMs = 0;      // GPU, over every frame
    double wallMsPerFrame = 0;     // host wall clock from the first submission to the last frame's end
    // Resident memory (MiB) after frame 10 and after the last (0 when fewer than 20 frames).
    double residentMiBAtFrame10 = 0, residentMiBAtEnd = 0;
};

// Renders options.frames frames through the continuous path (frames in flight).
DemoFrame renderDemoFrame(const GpuContext& ctx, const DemoOptions& options);

// The process's resident set size in MiB (Linux /proc/self/statm; 0 where unavailable).
double residentMiB();

// The dump contract: position.pfm, normal.pfm, shadow.png, final.png, visibility_<i>.png per
// light, info.json (docs/soft_shadows.md adds the lights).
void writeDump(const std::filesystem::path& dir, const DemoFrame& frame, const GpuContext& ctx,
               const DemoOptions& options);

// The apps' error policy: runs `body` and turns what a user can act on into one
// "error: ..." line on `err` and an exit code (UserError: its own; SceneError and anything
// else: 1). Never lets an exception escape main.
int runReportingErrors(std::ostream& err, const std::function<int()>& body);

// Options the scene or the chosen backend made do nothing (--light-radius with no point or
// spot light, --time on a still scene, --shadow-map-size on a ray-traced backend, more than one
// --shadow-rays on pcf), one warning sentence each: the image is not what they asked for.
// Those the command line alone shows are refused by parseDemoArgs().
std::vector<std::string> demoIgnoredOptions(const DemoOptions& o, const DemoFrame& f);

// 0, or 3 with one line on `err` when the validation layer reported anything.
int validationExitCode(const GpuContext& ctx, std::ostream& err);

// The whole program: parses, renders, writes, reports. Returns the exit code; every error is
// one line on `err`.
int demoMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace voltex
