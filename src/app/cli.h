// deferred_demo's command line, parsed into DemoOptions (unit-tested without a GPU).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "renderer/shadow_backend.h"
#include "scene/scene.h"

namespace voltex {

struct DemoOptions {
    std::string scene = "builtin:default";
    uint32_t width = 1280;
    uint32_t height = 720;
    std::string out = "out/deferred_demo.png";
    ShadowMode shadows = ShadowMode::Auto;
    std::optional<glm::vec3> lightDir;  // direction light travels
    // Soft shadows (docs/soft_shadows.md): light sizes that replace the scene's, and rays.
    std::optional<float> sunAngle;      // the sun's angular diameter, degrees
    std::optional<float> lightRadius;   // every point and spot light's radius, world units
    uint32_t shadowRays = 1;            // per light per pixel per frame
    bool edgeFit = false;               // the denoiser's edge fit (RenderSettings::edgeFit)
    std::optional<std::pair<glm::vec3, glm::vec3>> camera;  // eye, target
    std::optional<float> fov;  // vertical, radians: makes the camera perspective
    bool zUp = false;          // --up z: the file's +Z is up (rotated to the renderer's +Y)
    bool autoFrame = false;    // ignore the file's camera and fit one to the bounds
    bool ignoreRequired = false;  // load files whose required extensions Voltex ignores
    std::string gpu;
    bool validation = false;
    uint32_t maskedFeatures = 0;
    std::string dumpDir;  // with %05d (or %0Nd) in it: one dump per frame, numbered
    float scale = 1.0f;
    glm::vec3 translate{0.0f};
    bool ibl = true;   // the demo shows the whole engine by default
    bool ssgi = true;
    std::string env = "sky";
    uint32_t viewMode = 0;
    uint32_t shadowMapSize = 2048;
    bool shadowMapSizeGiven = false;  // --shadow-map-size was given (demoIgnoredOptions())
    uint32_t frames = 1;  // render this many frames, write the last
    float orbitDegrees = 0.0f;  // --orbit DEG: each frame after the first turns the camera by
                                // this much about the vertical through its target
    uint64_t maxTriangles = LoadLimits{}.maxTriangles;  // drawn triangles a scene may have
    float time = 0.0f;        // animated scenes: seconds into the animation of the first frame
    std::string animation;    // its name or index; empty = the first
    float fps = 30.0f;        // animation time between frames
    std::string outDir;       // every frame as frame_%05d.png
    std::string video;        // ffmpeg-encoded --out-dir frames
    bool help = false;
    // Images where the shadows show (docs/images.md).
    // --ground auto|off|on: a shadow-catcher plane if the scene has no floor / never / always.
    enum class Ground { Auto, Off, On } ground = Ground::Auto;
    std::optional<float> exposureEv100;   // --exposure EV: manual EV100; empty = automatic
    std::optional<float> sunIntensity;    // --sun-intensity LUX: replaces the scene's sun
    bool fxaa = true;                     // --aa fxaa|off
};

// Throws UserError with exit code 2 and one sentence for an unknown flag or a bad value
// (common/cli_parse.h says what a bad value is).
DemoOptions parseDemoArgs(const std::vector<std::string>& args);
// --view's name of a VOLTEX_VIEW_* mode ("final", "albedo", ...).
std::string_view viewModeName(uint32_t mode);
std::string demoUsage();

}  // namespace voltex
