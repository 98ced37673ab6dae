#include "app/cli.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "common/cli_parse.h"
#include "common/message_text.h"
#include "gpu/gpu_context.h"
#include "gpu/vk_check.h"
#include "shaders/shared/frame.h"

namespace voltex {

namespace {

[[noreturn]] void bad(const std::string& msg) { throw UserError(msg, 2); }

// One component of --camera or --translate, within kMaxSceneCoordinate.
void checkCoordinate(const char* flag, float c, const std::string& text) {
    if (!(std::abs(c) <= kMaxSceneCoordinate))
        bad(std::string(flag) + " coordinates must be within 1e7 of the origin, not '" + text + "'");
}

// Indexed by VOLTEX_VIEW_*.
constexpr std::string_view kViewModes[] = {"final", "albedo", "normal", "position", "depth", "shadow", "ssgi", "ao"};
static_assert(std::size(kViewModes) == VOLTEX_VIEW_AO + 1);
}  // namespace

std::string_view viewModeName(uint32_t mode) { return mode < std::size(kViewModes) ? kViewModes[mode] : "unknown"; }

namespace {
static_assert(DirectionalLight::kMaxAngularDiameterDegrees == 20.0f, "--sun-angle's usage and message say 20");
constexpr std::string_view kUpAxes[] = {"y", "z"};
constexpr std::string_view kGroundModes[] = {"auto", "off", "on"};
constexpr std::string_view kAaModes[] = {"fxaa", "off"};

}  // namespace

std::string demoUsage() {
    return R"(usage: deferred_demo [options]
Renders a scene with the Voltex deferred renderer and writes a PNG (headless).

  --scene PATH|builtin:NAME   glTF (.gltf/.glb) or OBJ file, or a built-in scene:
                              default, instances, terrain, thin,
                              contact, room, room32               [builtin:default]
  --width N, --height N       image size                          [1280 x 720]
  --out PNG                   output image                        [out/deferred_demo.png]
  --shadows MODE              auto | rayquery | pipeline | pcf    [auto]
  --light-dir x,y,z           direction the sunlight travels      [the scene's]
  --sun-angle DEG             the sun's angular diameter, 0 to 20 (0 = hard) [the scene's]
  --light-radius M            radius of every point and spot light (0 = hard) [the scene's]
  --shadow-rays N             shadow rays per light per pixel per frame, 1 to 64 [1]
  --edge-fit                  the shadow denoiser's edge fit: sharper sub-pixel penumbrae
                              on the first frames and in motion, at a cost (docs/soft_shadows.md)
  --camera ex,ey,ez,tx,ty,tz  camera eye and target               [the scene's]
  --fov DEG                   vertical field of view, 1..179; an orthographic camera
                              becomes perspective                 [the scene's, else 50]
  --up y|z                    the scene's up axis; z rotates a Z-up model upright [y]
  --auto-frame                ignore the file's camera, fit one to the scene's bounds
  --ignore-required           load a glTF whose required extensions Voltex ignores
                              (drawn without them) instead of refusing it
  --scale S, --translate x,y,z  transform the whole scene (and camera) first
  --ibl on|off, --ssgi on|off image-based lighting, screen-space GI   [on, on]
  --env PATH|sky|constant:R,G,B  HDR environment (EXR) for IBL     [sky]
  --ground auto|off|on        a shadow-catcher plane under the scene: auto = only when it
                              has no floor of its own                 [auto]
  --exposure EV               manual exposure, EV100 (-10 to 30); default: automatic from
                              the frame's average log luminance
  --sun-intensity LUX         the sun's illuminance in lux, 0 to 1000000 (0 = no sun)
                              [the file's, else 100000]
  --aa fxaa|off               anti-aliasing of the final image (FXAA) [fxaa]
  --view MODE                 final | albedo | normal | position | depth | shadow | ssgi | ao
  --shadow-map-size N         PCF shadow map resolution           [2048]
  --frames N                  render N frames, write the last     [1]
  --orbit DEG                 turn the camera DEG degrees per frame (after the first) about
                              the vertical through its target (-45 to 45) [0]
  --max-triangles N           refuse scenes that draw more triangles [268435456]
  --time T --animation NAME|INDEX  animated glTF: seconds into which animation [0, the first]
  --fps F                     frames per second of animation time [30]
  --out-dir DIR               write every frame as DIR/frame_00000.png ...
  --video FILE.mp4            encode the --out-dir frames with ffmpeg (where installed)
  --dump-dir DIR              also write position.pfm, normal.pfm, shadow.png, final.png,
                              visibility_<i>.png per light, info.json
  --gpu SUBSTRING             pick the Vulkan device whose name contains SUBSTRING
  --mask-features LIST        pretend the device lacks: rayquery,pipeline,accel
                              (also VOLTEX_MASK_FEATURES=LIST)
  --validation                enable the Khronos validation layer
  --help                      this text
)";
}

DemoOptions parseDemoArgs(const std::vector<std::string>& args) {
    using namespace cli;
    DemoOptions o;
    CommandLine cl;
    cl.flag("--help,-h", [&] { o.help = true; });
    cl.option("--scene", [&](const std::string& v) { o.scene = parsePath("--scene", v); });
    cl.option("--width", [&](const std::string& v) { o.width = parseUint("--width", v, 1, 16384); });
    cl.option("--height", [&](const std::string& v) { o.height = parseUint("--height", v, 1, 16384); });
    cl.option("--out", [&](const std::string& v) {
        o.out = parsePath("--out", v);
        std::string ext = std::filesystem::path(v).extension().string();
        for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
        if (ext != ".png") bad("--out writes a PNG: it needs a .png file name, not '" + v + "'");
    });
    cl.option("--shadows", [&](const std::string& v) { o.shadows = parseShadowMode(v); });
    cl.option("--light-dir", [&](const std::string& v) {
        // Only the direction counts: normalized in double, over its largest component first,
        // so that 1e20,0,0 is +X rather than a NaN (float's square of 1e20 overflows).
        glm::dvec3 d = parseDVec3("--light-dir", v);
        const double largest = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
        if (largest == 0.0) bad("--light-dir must not be the zero vector");
        o.lightDir = glm::vec3(glm::normalize(d / largest));
    });
    cl.option("--sun-angle", [&](const std::string& v) {
        const float deg = parseFloat("--sun-angle", v);
        if (deg < 0.0f || deg > DirectionalLight::kMaxAngularDiameterDegrees)
            bad("--sun-angle must be from 0 to 20 degrees, not '" + v + "'");
        o.sunAngle = deg;
    });
    cl.option("--light-radius", [&](const std::string& v) {
        const float radius = parseFloat("--light-radius", v);
        if (radius < 0.0f) bad("--light-radius must not be negative, not '" + v + "'");
        o.lightRadius = radius;
    });
    bool raysGiven = false, envGiven = false, mapSizeGiven = false;
    cl.option("--shadow-rays", [&](const std::string& v) {
        o.shadowRays = parseUint("--shadow-rays", v, 1, 64);
        raysGiven = true;
    });
    cl.option("--camera", [&](const std::string& v) {
        const std::vector<float> f = parseFloats("--camera", v, 6);
        for (float c : f) checkCoordinate("--camera", c, v);
        const glm::vec3 eye{f[0], f[1], f[2]}, target{f[3], f[4], f[5]};
        if (glm::length(eye - target) < 1e-9f) bad("--camera eye and target must differ");
        o.camera = std::make_pair(eye, target);
    });
    cl.option("--fov", [&](const std::string& v) {
        const float degrees = parseFloat("--fov", v);
        if (!(degrees >= 1.0f && degrees <= 179.0f)) bad("--fov must be from 1 to 179 degrees, not '" + v + "'");
        o.fov = glm::radians(degrees);
    });
    cl.option("--up", [&](const std::string& v) { o.zUp = parseChoice("--up", v, kUpAxes) == 1; });
    cl.flag("--auto-frame", [&] { o.autoFrame = true; });
    bool edgeFitGiven = false;
    cl.flag("--edge-fit", [&] { o.edgeFit = edgeFitGiven = true; });
    cl.flag("--ignore-required", [&] { o.ignoreRequired = true; });
    cl.option("--gpu", [&](const std::string& v) {
        if (v.empty()) bad("--gpu needs (part of) a device's name, not ''");
        o.gpu = v;
    });
    cl.flag("--validation", [&] { o.validation = true; });
    cl.option("--mask-features", [&](const std::string& v) {
        (void)splitList("--mask-features", v);  // no empty list or item ("", "rayquery,,pipeline")
        o.maskedFeatures = parseFeatureMask(v);
    });
    cl.option("--dump-dir", [&](const std::string& v) { o.dumpDir = parsePath("--dump-dir", v); });
    cl.option("--scale", [&](const std::string& v) {
        o.scale = parseFloat("--scale", v);
        if (!(o.scale >= kMinSceneScale && o.scale <= kMaxSceneScale))
            bad("--scale must be from 0.0001 to 10000, not '" + v + "'");
    });
    cl.option("--translate", [&](const std::string& v) {
        o.translate = parseVec3("--translate", v);
        for (int i = 0; i < 3; ++i) checkCoordinate("--translate", o.translate[i], v);
    });
    cl.option("--ibl", [&](const std::string& v) { o.ibl = parseOnOff("--ibl", v); });
    cl.option("--ssgi", [&](const std::string& v) { o.ssgi = parseOnOff("--ssgi", v); });
    cl.option("--env", [&](const std::string& v) {
        o.env = parsePath("--env", v);
        envGiven = true;
    });
    cl.option("--view", [&](const std::string& v) { o.viewMode = uint32_t(parseChoice("--view", v, kViewModes)); });
    cl.option("--shadow-map-size", [&](const std::string& v) {
        o.shadowMapSize = parseUint("--shadow-map-size", v, 64, 16384);
        mapSizeGiven = true;
    });
    cl.option("--frames", [&](const std::string& v) { o.frames = parseUint("--frames", v, 1, 100000); });
    cl.option("--orbit", [&](const std::string& v) {
        o.orbitDegrees = parseFloat("--orbit", v);
        if (!(o.orbitDegrees >= -45.0f && o.orbitDegrees <= 45.0f))
            bad("--orbit must be from -45 to 45 degrees per frame, not '" + v + "'");
    });
    cl.option("--max-triangles", [&](const std::string& v) {
        o.maxTriangles = parseUint("--max-triangles", v, 1, std::numeric_limits<uint32_t>::max());
    });
    cl.option("--time", [&](const std::string& v) {
        o.time = parseFloat("--time", v);
        if (o.time < 0.0f) bad("--time must not be negative, not '" + v + "'");
    });
    cl.option("--animation", [&](const std::string& v) { o.animation = parsePath("--animation", v); });
    cl.option("--fps", [&](const std::string& v) {
        o.fps = parseFloat("--fps", v);
        if (!(o.fps > 0.0f) || o.fps > 1000.0f) bad("--fps must be in (0, 1000], not '" + v + "'");
    });
    cl.option("--out-dir", [&](const std::string& v) { o.outDir = parsePath("--out-dir", v); });
    cl.option("--video", [&](const std::string& v) { o.video = parsePath("--video", v); });
    cl.option("--ground", [&](const std::string& v) {
        o.ground = DemoOptions::Ground(parseChoice("--ground", v, kGroundModes));
    });
    cl.option("--exposure", [&](const std::string& v) {
        const float ev = parseFloat("--exposure", v);
        if (!(ev >= -10.0f && ev <= 30.0f)) bad("--exposure must be an EV100 from -10 to 30, not '" + v + "'");
        o.exposureEv100 = ev;
    });
    cl.option("--sun-intensity", [&](const std::string& v) {
        const float lux = parseFloat("--sun-intensity", v);
        if (!(lux >= 0.0f && lux <= 1.0e6f)) bad("--sun-intensity must be from 0 to 1000000 lux, not '" + v + "'");
        o.sunIntensity = lux;
    });
    cl.option("--aa", [&](const std::string& v) { o.fxaa = parseChoice("--aa", v, kAaModes) == 0; });
    cl.parse(args);
    if (!o.video.empty() && o.outDir.empty()) bad("--video needs --out-dir (the frames it encodes)");
    // Every frame's time, the last one's included, within what a dump may say (info.json's "time").
    if (const double last = double(o.time) + double(o.frames - 1) / o.fps; last > kMaxAnimationTime) {
        char when[32];
        std::snprintf(when, sizeof when, "%g", last);
        bad(std::string("--time: the last frame would be ") + when + " s into the animation; at most 1e9 s");
    }
    if (!o.dumpDir.empty() && !isUtf8(o.scene))
        bad("--dump-dir: the scene's path is not UTF-8, which info.json (JSON) cannot record: " + messageLine(o.scene));
    // Flags the rest of the line makes do nothing: refused, so that no one reads an image as
    // having done what it did not (demoIgnoredOptions() warns of those the scene or the
    // device decides).
    if (o.orbitDegrees != 0.0f && o.frames < 2)
        bad("--orbit turns the camera after the first frame: it needs --frames 2 or more");
    if (envGiven && !o.ibl) bad("--env does not go with --ibl off: the environment lights the scene only through IBL");
    if (raysGiven && o.shadows == ShadowMode::Pcf) bad("--shadow-rays does not go with --shadows pcf, which traces no rays");
    if (edgeFitGiven && o.shadows == ShadowMode::Pcf) bad("--edge-fit does not go with --shadows pcf, which has no denoiser");
    if (mapSizeGiven && (o.shadows == ShadowMode::RayQuery || o.shadows == ShadowMode::Pipeline))
        bad("--shadow-map-size does not go with a ray-traced --shadows mode: only pcf renders a shadow map");
    o.shadowMapSizeGiven = mapSizeGiven;
    return o;
}

}  // namespace voltex
