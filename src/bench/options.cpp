#include "bench/options.h"

#include <sstream>

#include "app/cli.h"
#include "gpu/gpu_context.h"
#include "gpu/vk_check.h"

namespace voltex::bench {

namespace {

[[noreturn]] void bad(const std::string& msg) { throw UserError(msg, 2); }

std::vector<std::string> splitList(const std::string& flag, const std::string& text) {
    std::vector<std::string> items;
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');) {
        if (item.empty()) bad(flag + " has an empty item in '" + text + "'");
        items.push_back(item);
    }
    if (items.empty()) bad(flag + " needs at least one item");
    return items;
}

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

void applyScenes(BenchOptions& o, const std::string& text) {
    o.scenes.clear();
    for (const std::string& item : splitList("--scenes", text)) o.scenes.push_back(parseWorkload(item));
}

void applyResolutions(BenchOptions& o, const std::string& text) {
    o.resolutions.clear();
    for (const std::string& item : splitList("--resolutions", text))
        o.resolutions.push_back(parseResolution("--resolutions", item));
}

void applyBackends(BenchOptions& o, const std::string& text) {
    o.backends.clear();
    if (text == "auto" || text == "all") {
        o.backendSelection = text == "auto" ? BackendSelection::Auto : BackendSelection::All;
        return;
    }
    o.backendSelection = BackendSelection::List;
    for (const std::string& item : splitList("--backends", text)) {
        ShadowBackend b;
        if (item == "rayquery") b = ShadowBackend::RayQuery;
        else if (item == "pipeline") b = ShadowBackend::Pipeline;
        else if (item == "pcf") b = ShadowBackend::Pcf;
        else bad("--backends must be auto, all or a list of rayquery, pipeline, pcf, not '" + item + "'");
        for (ShadowBackend seen : o.backends)
            if (seen == b) bad("--backends names " + item + " twice");
        o.backends.push_back(b);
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

    // Pass 1 finds the preset so that explicit flags override it wherever they stand.
    std::string preset;
    for (size_t i = 0; i < args.size(); ++i)
        if (args[i] == "--preset") {
            if (i + 1 >= args.size()) bad("--preset needs a value (ci, lavapipe or full)");
            preset = args[i + 1];
        }
    std::string scenes = "default", resolutions = "1280x720";
    if (!preset.empty()) {
        const Preset* p = nullptr;
        for (const Preset& candidate : kPresets)
            if (preset == candidate.name) p = &candidate;
        if (!p) bad("--preset must be ci, lavapipe or full, not '" + preset + "'");
        o.preset = preset;
        scenes = p->scenes;
        resolutions = p->resolutions;
        o.warmup = p->warmup;
        o.frames = p->frames;
    }
    applyScenes(o, scenes);
    applyResolutions(o, resolutions);

    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) bad(a + " needs a value");
            return args[++i];
        };
        if (a == "--help" || a == "-h") o.help = true;
        else if (a == "--preset") value();  // handled above
        else if (a == "--scenes") applyScenes(o, value());
        else if (a == "--resolutions") applyResolutions(o, value());
        else if (a == "--backends") applyBackends(o, value());
        else if (a == "--warmup") o.warmup = parseUint(a, value(), 0, 100000);
        else if (a == "--frames") o.frames = parseUint(a, value(), 1, 100000);
        else if (a == "--ssgi") o.ssgi = parseOnOff(a, value());
        else if (a == "--no-embree") o.embree = false;
        else if (a == "--validation") o.validation = true;
        else if (a == "--gpu") o.gpu = value();
        else if (a == "--mask-features") o.maskedFeatures = parseFeatureMask(value());
        else if (a == "--model") o.modelPath = value();
        else if (a == "--json") o.jsonPath = value();
        else if (a == "--plot") o.plotPath = value();
        else if (a == "--images") o.imagesDir = value();
        else if (a == "--from-json") o.fromJson = value();
        else bad("unknown option '" + a + "' (see --help)");
    }
    if (!o.plotPath.empty() && o.plotPath.size() < 5) bad("--plot expects a .png file name, got '" + o.plotPath + "'");
    if (!o.plotPath.empty() && o.plotPath.compare(o.plotPath.size() - 4, 4, ".png") != 0)
        bad("--plot expects a .png file name, got '" + o.plotPath + "'");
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
