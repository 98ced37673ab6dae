#include "bench/options.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

#include "common/cli_parse.h"
#include "gpu/gpu_context.h"
#include "gpu/vk_check.h"

namespace voltex::bench {

namespace {

using namespace cli;

[[noreturn]] void bad(const std::string& msg) { throw UserError(msg, 2); }

struct Preset {
    const char* name;
    const char* scenes;
    const char* resolutions;
    uint32_t warmup, frames;
};

// ci: seconds on lavapipe with validation on. lavapipe: what finishes in a few minutes on
// this 2-core machine. full: everything, for a real GPU.
constexpr Preset kPresets[] = {
    {"ci", "default,tri10k", "320x180", 2, 3},
    {"lavapipe", "default,tri10k,tri100k,tri1m", "640x360,1280x720", 2, 5},
    {"full", "default,tri10k,tri100k,tri1m,tri10m", "1280x720,1920x1080,3840x2160", 10, 100},
};

std::vector<WorkloadSpec> parseScenes(const std::string& text) {
    const std::vector<std::string> items = splitList("--scenes", text);
    std::vector<WorkloadSpec> scenes;
    for (const std::string& item : items) scenes.push_back(parseWorkload(item));
    // The same scene however it is spelled ("default" and "builtin:default", "tri1m" and
    // "tri1000k"): what is measured, not the text.
    std::vector<std::string> measured;
    for (const WorkloadSpec& w : scenes)
        measured.push_back(w.isSeries() ? "the series at " + std::to_string(w.seriesTriangles) + " triangles"
                                        : w.sceneSpec);
    for (size_t i = 0; i < scenes.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (measured[i] == measured[j])
                bad("--scenes names " + measured[i] + " twice ('" + items[j] + "' and '" + items[i] + "')");
    return scenes;
}

std::vector<Resolution> parseResolutions(const std::string& text) {
    const std::vector<std::string> items = splitList("--resolutions", text);
    std::vector<Resolution> resolutions;
    for (const std::string& item : items) resolutions.push_back(parseResolution("--resolutions", item));
    for (size_t i = 0; i < resolutions.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (resolutions[i].width == resolutions[j].width && resolutions[i].height == resolutions[j].height)
                bad("--resolutions names " + items[i] + " twice");
    return resolutions;
}

void applyBackends(BenchOptions& o, const std::string& text) {
    constexpr std::string_view kNames[] = {"auto", "all", "rayquery", "pipeline", "pcf"};
    constexpr ShadowBackend kListed[] = {ShadowBackend::RayQuery, ShadowBackend::Pipeline, ShadowBackend::Pcf};
    const std::vector<std::string> items = splitList("--backends", text);
    o.backends.clear();
    o.backendSelection = BackendSelection::List;
    for (const std::string& item : items) {
        const size_t choice = parseChoice("--backends", item, kNames);
        if (choice < 2) {
            if (items.size() > 1) bad("--backends takes " + item + " alone, not in a list: '" + text + "'");
            o.backendSelection = choice == 0 ? BackendSelection::Auto : BackendSelection::All;
            return;
        }
        // A list item given twice would measure the same configuration twice, as if it were two.
        if (std::find(o.backends.begin(), o.backends.end(), kListed[choice - 2]) != o.backends.end())
            bad("--backends names " + item + " twice");
        o.backends.push_back(kListed[choice - 2]);
    }
}

}  // namespace

Resolution parseResolution(const std::string& flag, const std::string& text) {
    const size_t x = text.find('x');
    if (x == std::string::npos || x == 0 || x + 1 >= text.size())
        bad(flag + " expects WIDTHxHEIGHT such as 1920x1080, got '" + text + "'");
    Resolution r;
    r.width = parseUint(flag + " width", text.substr(0, x), 8, 16384);
    r.height = parseUint(flag + " height", text.substr(x + 1), 8, 16384);
    return r;
}

BenchOptions parseBenchArgs(const std::vector<std::string>& args) {
    BenchOptions o;
    for (const std::string& a : args) o.commandLine += (o.commandLine.empty() ? "" : " ") + a;

    // A preset fills in what the flags below leave unset, wherever on the line it stands, so
    // those are kept apart until the whole line is read.
    const Preset* preset = nullptr;
    std::optional<std::vector<WorkloadSpec>> scenes;
    std::optional<std::vector<Resolution>> resolutions;
    std::optional<uint32_t> warmup, frames;
    CommandLine cl;
    cl.flag("--help,-h", [&] { o.help = true; });
    cl.option("--preset", [&](const std::string& v) {
        std::array<std::string_view, std::size(kPresets)> names;
        for (size_t i = 0; i < names.size(); ++i) names[i] = kPresets[i].name;
        preset = &kPresets[parseChoice("--preset", v, names)];
    });
    cl.option("--scenes", [&](const std::string& v) { scenes = parseScenes(v); });
    cl.option("--resolutions", [&](const std::string& v) { resolutions = parseResolutions(v); });
    cl.option("--backends", [&](const std::string& v) { applyBackends(o, v); });
    cl.option("--warmup", [&](const std::string& v) { warmup = parseUint("--warmup", v, 0, 100000); });
    cl.option("--frames", [&](const std::string& v) { frames = parseUint("--frames", v, 1, 100000); });
    bool ssgiGiven = false;
    cl.option("--ssgi", [&](const std::string& v) {
        o.ssgi = parseOnOff("--ssgi", v);
        ssgiGiven = true;
    });
    cl.flag("--no-embree", [&] { o.embree = false; });
    cl.flag("--dynamic", [&] { o.dynamic = true; });
    auto counts = [&](const char* flag, const std::string& v, uint32_t max) {
        std::vector<uint32_t> out;
        for (const std::string& item : splitList(flag, v)) {
            const uint32_t n = parseUint(flag, item, 1, max);
            if (std::find(out.begin(), out.end(), n) != out.end())
                bad(std::string(flag) + " names " + std::to_string(n) + " twice");
            out.push_back(n);
        }
        return out;
    };
    cl.option("--instances", [&](const std::string& v) { o.dynamicInstances = counts("--instances", v, 1000000); });
    cl.option("--skinned", [&](const std::string& v) { o.dynamicTriangles = counts("--skinned", v, 10000000); });
    cl.flag("--soft", [&] { o.soft = true; });
    // The renderer's own limit on --shadow-rays; room32 has 32 lights.
    std::optional<std::vector<uint32_t>> softRays, softLights;
    cl.option("--rays", [&](const std::string& v) { softRays = counts("--rays", v, 64); });
    cl.option("--lights", [&](const std::string& v) { softLights = counts("--lights", v, 32); });
    bool edgeFitGiven = false;
    cl.flag("--edge-fit", [&] { o.edgeFit = edgeFitGiven = true; });
    bool orbitGiven = false;
    cl.option("--orbit", [&](const std::string& v) {
        o.orbitDegrees = parseFloat("--orbit", v);
        if (!(std::abs(o.orbitDegrees) > 0.0f && std::abs(o.orbitDegrees) <= 90.0f))
            bad("--orbit expects degrees per frame, not 0, within -90..90, got '" + v + "'");
        orbitGiven = true;
    });
    cl.flag("--validation", [&] { o.validation = true; });
    cl.option("--gpu", [&](const std::string& v) {
        if (v.empty()) bad("--gpu needs (part of) a device's name, not ''");
        o.gpu = v;
    });
    cl.option("--mask-features", [&](const std::string& v) {
        (void)splitList("--mask-features", v);  // no empty list or item ("", "rayquery,,pipeline")
        o.maskedFeatures = parseFeatureMask(v);
    });
    cl.option("--model", [&](const std::string& v) { o.modelPath = parsePath("--model", v); });
    cl.option("--json", [&](const std::string& v) { o.jsonPath = parsePath("--json", v); });
    cl.option("--plot", [&](const std::string& v) {
        if (v.size() < 5 || !v.ends_with(".png")) bad("--plot expects a .png file name, got '" + v + "'");
        o.plotPath = v;
    });
    cl.option("--images", [&](const std::string& v) { o.imagesDir = parsePath("--images", v); });
    cl.option("--from-json", [&](const std::string& v) { o.fromJson = parsePath("--from-json", v); });
    cl.parse(args);

    if (edgeFitGiven && !o.soft) bad("--edge-fit belongs to --soft, which is not given");
    if (orbitGiven && !o.soft) bad("--orbit belongs to --soft, which is not given");
    if (softRays || softLights) {
        if (!o.soft) bad(std::string(softRays ? "--rays" : "--lights") + " belongs to --soft, which is not given");
        if (softRays) o.softRays = *softRays;
        if (softLights) o.softLights = *softLights;
    }
    if (o.soft) {
        // Flags that would do nothing in --soft mode: refused, so that no one reads a run as
        // having done what it did not.
        const std::pair<bool, const char*> unused[] = {
            {o.dynamic, "--dynamic"}, {!o.fromJson.empty(), "--from-json"}, {!o.plotPath.empty(), "--plot"},
            {!o.imagesDir.empty(), "--images"}, {!o.embree, "--no-embree"}};
        for (const auto& [given, flag] : unused)
            if (given) bad(std::string(flag) + " does not go with --soft");
        for (ShadowBackend b : o.backends)
            if (b == ShadowBackend::Pcf) bad("--backends pcf does not go with --soft: the soft path is ray traced");
    }

    if (o.dynamic) {
        // --dynamic measures its own moving scenes at one size, with no CPU comparison, report
        // or images: what it would not use is refused, as for --soft.
        const std::pair<bool, const char*> unused[] = {
            {scenes.has_value(), "--scenes"},    {warmup.has_value(), "--warmup"},
            {ssgiGiven, "--ssgi"},               {!o.embree, "--no-embree"},
            {!o.modelPath.empty(), "--model"},   {!o.jsonPath.empty(), "--json"},
            {!o.plotPath.empty(), "--plot"},     {!o.imagesDir.empty(), "--images"},
            {!o.fromJson.empty(), "--from-json"}};
        for (const auto& [given, flag] : unused)
            if (given) bad(std::string(flag) + " does not go with --dynamic");
        // One RT backend: the auto choice, or the one named.
        if (o.backendSelection == BackendSelection::All) bad("--backends all does not go with --dynamic, which measures one backend");
        if (o.backendSelection == BackendSelection::List &&
            (o.backends.size() != 1 || o.backends.front() == ShadowBackend::Pcf))
            bad("--backends: --dynamic measures one ray-tracing backend, rayquery or pipeline");
        if (resolutions) {
            if (resolutions->size() != 1) bad("--dynamic measures at one --resolutions size, not a list");
            o.dynamicResolution = resolutions->front();
        }
    } else if (!o.dynamicInstances.empty() || !o.dynamicTriangles.empty()) {
        bad(std::string(o.dynamicInstances.empty() ? "--skinned" : "--instances") +
            " belongs to --dynamic, which is not given");
    }
    if (!o.fromJson.empty()) {
        // A saved report is printed (and re-written, re-plotted) as it is: nothing is measured.
        const std::pair<bool, const char*> unused[] = {
            {preset != nullptr, "--preset"},   {scenes.has_value(), "--scenes"},
            {resolutions.has_value(), "--resolutions"}, {o.backendSelection != BackendSelection::Auto, "--backends"},
            {warmup.has_value(), "--warmup"},  {frames.has_value(), "--frames"},
            {ssgiGiven, "--ssgi"},             {!o.embree, "--no-embree"},
            {!o.modelPath.empty(), "--model"}, {!o.imagesDir.empty(), "--images"},
            {o.validation, "--validation"},    {!o.gpu.empty(), "--gpu"},
            {o.maskedFeatures != 0, "--mask-features"}};
        for (const auto& [given, flag] : unused)
            if (given) bad(std::string(flag) + " does not go with --from-json, which measures nothing");
    }

    if (preset) o.preset = preset->name;
    // A preset's scene list is the hard-shadow series; --soft's sun rows are the default
    // scene's unless --scenes says otherwise.
    o.scenes = scenes ? *scenes : parseScenes(preset && !o.soft ? preset->scenes : "default");
    o.resolutions = resolutions ? *resolutions : parseResolutions(preset ? preset->resolutions : "1280x720");
    o.warmup = warmup.value_or(preset ? preset->warmup : o.warmup);
    o.frames = frames.value_or(preset ? preset->frames : o.frames);
    return o;
}

std::string benchUsage() {
    return R"(usage: voltex_bench [options]
Measures the Voltex renderer per pass with GPU timestamps: W warm-up frames, then M measured
frames per configuration (scene x resolution x shadow backend), medians and p95. For the RT
backends also rays/s, a bare shadow-ray kernel on the same rays, and Embree on the CPU.

  --preset ci|lavapipe|full   ci: default,tri10k at 320x180, 2+3 frames (seconds on lavapipe)
                              lavapipe: up to tri1m and 1280x720, 2+5 frames (minutes)
                              full: up to tri10m and 3840x2160, 10+100 frames (a real GPU)
  --scenes LIST               default, instances, terrain, thin, tri<N>[k|m] (the triangle
                              series: tri10k, tri100k, tri1m, tri10m), or .gltf/.glb/.obj files
                                                                  [default]
  --resolutions LIST          e.g. 1280x720,1920x1080,3840x2160   [1280x720]
  --backends auto|all|LIST    LIST of rayquery, pipeline, pcf; auto = every one the device
                              has, all = all three or fail        [auto]
  --warmup W, --frames M      frames per configuration            [3, 20]
  --ssgi on|off               include the SSGI pass               [off]
  --dynamic                   per-frame cost of moving scenes instead: TLAS rebuild vs update
                              (1k/10k/100k instances), skinned BLAS refit vs rebuild
                              (100k/1M triangles), RT pass after 100 refits (--preset ci: small),
                              at 640x360 or one --resolutions size; takes --backends, --frames
  --instances N,.. --skinned T,..  with --dynamic: the instance counts and skinned triangle counts
  --soft                      the soft-shadow path instead (RT backends only): per --scenes
                              scene the hard sun (the one-ray mask) and the 0.53 deg sun, and
                              room32's first N local lights (no sun), each at every --rays
                              count; rt_soft_shadow, shadow_denoise (also per light), lighting,
                              frame, and the ratios of issue 10's targets
  --rays N,.. --lights N,..   with --soft: rays per light per pixel (1-64)   [1,4]
                              and local-light counts (1-32)                   [1,8,32]
  --edge-fit                  with --soft: the denoiser's edge fit on (docs/soft_shadows.md)
  --orbit DEG                 with --soft: the camera turns DEG a frame about the scene's
                              vertical, warm-up included (still by default)
  --no-embree                 skip the Embree CPU comparison (it is skipped anyway, with a
                              note, where lib/libvoltex_bench_embree.so or Embree is missing)
  --model FILE.obj            the model the tri* series instances
                              [build's share/voltex_bench/bunny.obj, else glmark2-data's]
  --json FILE                 write every number for machines
  --plot FILE.png             draw RT pass ms vs triangle count per backend (needs gnuplot)
  --images DIR                write each configuration's last frame to DIR/SCENE_WxH_BACKEND.png
  --from-json FILE            no GPU: print the table of a saved --json run (and --plot it)
  --gpu SUBSTRING             pick the Vulkan device whose name contains SUBSTRING
  --mask-features LIST        pretend the device lacks: rayquery,pipeline,accel
  --validation                Khronos validation on; any message fails the run (exit 3)
  --help                      this text

Progress goes to stderr, one line per configuration; the table goes to stdout.
Exit codes: 0 done, 1 runtime error, 2 bad usage, 3 validation messages.
)";
}

}  // namespace voltex::bench
