// voltex_reference: checks a renderer dump against the CPU (Embree) shadow reference.
//
//   voltex_reference --dump-dir DIR [--scene SPEC] [--scale S] [--translate x,y,z]
//                    [--edge-radius 2] [--verbose]
//                    hard: [--light x,y,z] [--min-agreement 0.999] [--diff out.png]
//                    soft: [--soft] [--samples 512] [--only-light I] [--images DIR]
//                          [--max-rmse F] [--max-penumbra-rmse 0.05] [--max-leaks 0.001]
//                          [--max-false-shadow 0.001]
//
// The scene spec, scale, translation and lights come from DIR/info.json unless given on the
// command line. The mode follows the dump: soft when info.json has a "lights" array with a
// sized light (angular diameter or radius > 0) or any point or spot light, or with --soft;
// hard otherwise (the one-ray sun mask, unchanged). Each mode's own flags are refused in the
// other, so a script never believes a threshold was checked that was not.
//
// Hard mode prints one line:
//   agreement 99.97% (compared 812345 of 921600 px, 12345 edge-excluded, lit 60%, ...)
// Soft mode (docs/soft_shadows.md) traces each light of the array (or --only-light I) with
// --samples stratified rays per pixel, compares it with DIR/visibility_<i>.png and prints
// one line per light:
//   light 0 (directional 0.53 deg): rmse 0.031, penumbra rmse 0.047 (1234 px), leaks 0.00%
//   of 50000 umbra px, false shadow 0.02% of 80000 lit px, 2345 edge-excluded
// (on one line; a local light reads "point radius 0.1" or "spot radius 0.05"). Figures are
// rounded up, so a printed value at or below its limit passed. --images DIR writes
// reference_<i>.png, error_<i>.png and side_by_side_<i>.png (GPU, reference, error).
// Exit status: 0 every check passes, 1 one fails (or nothing to compare), 2 bad arguments or
// input.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/constants.hpp>

#include "common/cli_parse.h"
#include "reference/embree_reference.h"
#include "reference/soft_compare.h"
#include "reference/soft_reference.h"
#include "scene/animation.h"
#include "scene/output_paths.h"
#include "scene/scene.h"

namespace {

namespace ref = voltex::reference;

constexpr int kExitPass = 0;
constexpr int kExitBelow = 1;
constexpr int kExitBadInput = 2;

// Bad arguments and bad input end the run the same way: one sentence, status 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const char* kUsage =
    "usage: voltex_reference --dump-dir DIR [--scene SPEC] [--scale S] [--translate x,y,z]\n"
    "                        [--edge-radius N] [--verbose]\n"
    "  hard mode (info.json has no sized or local lights):\n"
    "                        [--light x,y,z] [--min-agreement F] [--diff out.png]\n"
    "  soft mode (a sized or local light in info.json's \"lights\", or --soft):\n"
    "                        [--soft] [--samples N] [--only-light I] [--images DIR]\n"
    "                        [--max-rmse F] [--max-penumbra-rmse F] [--max-leaks F]\n"
    "                        [--max-false-shadow F]\n"
    "  --samples N           stratified rays per pixel per light (default 512)\n"
    "  --max-penumbra-rmse F default 0.05; --max-leaks F, --max-false-shadow F: fractions of\n"
    "                        the umbra / lit pixels, default 0.001; --max-rmse F: no default\n"
    "  --images DIR          writes reference_<i>.png, error_<i>.png, side_by_side_<i>.png\n";

struct Options {
    std::filesystem::path dumpDir;
    std::optional<std::string> scene;
    std::optional<double> scale;
    std::optional<glm::dvec3> translate;
    int edgeRadius = 2;
    bool verbose = false;
    bool help = false;
    // Hard mode.
    std::optional<glm::dvec3> light;
    std::optional<double> minAgreement;  // default 0.999
    std::optional<std::filesystem::path> diff;
    // Soft mode. The limits default to the 16-frame targets.
    bool soft = false;
    std::optional<uint32_t> samples;  // default 512
    std::optional<uint32_t> onlyLight;
    std::optional<std::filesystem::path> images;
    std::optional<double> maxRmse;             // default: none
    std::optional<double> maxPenumbraRmse;     // default 0.05
    std::optional<double> maxLeaks;            // default 0.001
    std::optional<double> maxFalseShadow;      // default 0.001

    // The first flag given of each mode's own, for the message that refuses it in the other.
    const char* hardFlag() const {
        return light ? "--light" : minAgreement ? "--min-agreement" : diff ? "--diff" : nullptr;
    }
    const char* softFlag() const {
        return samples           ? "--samples"
               : onlyLight       ? "--only-light"
               : images          ? "--images"
               : maxRmse         ? "--max-rmse"
               : maxPenumbraRmse ? "--max-penumbra-rmse"
               : maxLeaks        ? "--max-leaks"
               : maxFalseShadow  ? "--max-false-shadow"
                                 : nullptr;
    }
};

// The shared parsers (common/cli_parse.h) throw UserError; main() reports every error the same
// way, so their exit code 2 is this tool's too.
Options parseArguments(const std::vector<std::string>& args) {
    using namespace voltex::cli;
    Options o;
    CommandLine cl;
    auto fraction = [](const char* flag, const std::string& v) {
        const double f = parseDouble(flag, v);
        if (f < 0.0 || f > 1.0)
            throw UsageError(std::string(flag) + " must be a fraction between 0 and 1, not '" + v + "'.");
        return f;
    };
    cl.flag("--help,-h", [&] { o.help = true; });
    cl.option("--dump-dir", [&](const std::string& v) { o.dumpDir = parsePath("--dump-dir", v); });
    cl.option("--scene", [&](const std::string& v) { o.scene = parsePath("--scene", v); });
    cl.option("--scale", [&](const std::string& v) {
        o.scale = parseDouble("--scale", v);
        if (!(*o.scale >= voltex::kMinSceneScale && *o.scale <= voltex::kMaxSceneScale))
            throw UsageError("--scale must be from 0.0001 to 10000 (deferred_demo's range), not '" + v + "'.");
    });
    cl.option("--translate", [&](const std::string& v) {
        o.translate = parseDVec3("--translate", v);
        for (int i = 0; i < 3; ++i)
            if (!(std::abs((*o.translate)[i]) <= voltex::kMaxSceneCoordinate))
                throw UsageError("--translate coordinates must be within 1e7 of the origin, not '" + v + "'.");
    });
    cl.option("--light", [&](const std::string& v) { o.light = parseDVec3("--light", v); });
    cl.option("--min-agreement", [&](const std::string& v) { o.minAgreement = fraction("--min-agreement", v); });
    cl.option("--edge-radius", [&](const std::string& v) { o.edgeRadius = int(parseUint("--edge-radius", v, 0, 64)); });
    cl.option("--diff", [&](const std::string& v) { o.diff = parsePath("--diff", v); });
    cl.flag("--soft", [&] { o.soft = true; });
    cl.option("--samples", [&](const std::string& v) { o.samples = parseUint("--samples", v, 1, 1u << 20); });
    cl.option("--only-light", [&](const std::string& v) {
        o.onlyLight = parseUint("--only-light", v, 0, std::numeric_limits<uint32_t>::max());
    });
    cl.option("--images", [&](const std::string& v) { o.images = parsePath("--images", v); });
    cl.option("--max-rmse", [&](const std::string& v) { o.maxRmse = fraction("--max-rmse", v); });
    cl.option("--max-penumbra-rmse", [&](const std::string& v) { o.maxPenumbraRmse = fraction("--max-penumbra-rmse", v); });
    cl.option("--max-leaks", [&](const std::string& v) { o.maxLeaks = fraction("--max-leaks", v); });
    cl.option("--max-false-shadow", [&](const std::string& v) { o.maxFalseShadow = fraction("--max-false-shadow", v); });
    cl.flag("--verbose,-v", [&] { o.verbose = true; });
    cl.parse(args);
    if (o.dumpDir.empty() && !o.help) throw UsageError("--dump-dir DIR is required (see --help).");
    return o;
}

// Percentages in the summary never round up to a pass: 99.9996% prints as 99.99%, not 100.00%.
double truncatedPercent(double fraction) { return std::floor(fraction * 10000.0) / 100.0; }

double percentOf(size_t part, size_t whole) {
    return whole ? 100.0 * double(part) / double(whole) : 0.0;
}

// A figure printed rounded UP to `decimals`, so that a printed value at or below a limit of
// that precision means the check passed (the 1e-9 keeps 0.031 from printing as 0.032).
double roundedUp(double value, int decimals) {
    const double scale = std::pow(10.0, decimals);
    return std::max(0.0, std::ceil(value * scale - 1e-9) / scale);  // never "-0.000"
}

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Soft mode (see the header comment): a sized or local light in the dump, or --soft.
bool wantsSoft(const Options& o, const ref::DumpInfo& info) {
    if (o.soft) {
        if (!info.lights) {
            throw UsageError("--soft needs the \"lights\" array of info.json, which this dump "
                             "lacks.");
        }
        return true;
    }
    if (!info.lights) return false;
    for (const ref::DumpLight& l : *info.lights) {
        if (l.sized() || l.type != ref::DumpLightType::Directional) return true;
    }
    return false;
}

std::string describe(const ref::DumpLight& l) {
    char text[96];
    if (l.type == ref::DumpLightType::Directional) {
        std::snprintf(text, sizeof text, "directional %.2f deg", l.angularDiameter * 180.0 / glm::pi<double>());
    } else {
        std::snprintf(text, sizeof text, "%s radius %g",
                      l.type == ref::DumpLightType::Point ? "point" : "spot", l.radius);
    }
    return text;
}

int runHard(const Options& o, const ref::DumpData& dump, const ref::EmbreeScene& embree,
            glm::dvec3 light) {
    if (o.diff) voltex::prepareOutputFile("--diff", *o.diff);  // before the trace
    const auto t0 = Clock::now();
    const ref::ReferenceMask mask =
        ref::traceReference(embree, dump, glm::vec3(light), embree.radius());
    if (o.verbose) std::fprintf(stderr, "trace %.0f ms\n", msSince(t0));
    const ref::Agreement a = ref::compareMasks(dump.shadow, mask, o.edgeRadius);
    if (o.diff) ref::writeDiffImage(*o.diff, dump.shadow, mask, o.edgeRadius);
    std::printf("agreement %.2f%% (compared %zu of %zu px, %zu edge-excluded, lit %.0f%%, "
                "occluded %.0f%%, %zu light leaks, %zu acne)\n",
                truncatedPercent(a.fraction()), a.compared, a.total, a.edgeExcluded,
                percentOf(a.refLit, a.compared), percentOf(a.refOccluded, a.compared),
                a.lightLeaks, a.acne);
    if (a.compared == 0) {
        std::fprintf(stderr, "voltex_reference: no pixel was far enough from an edge to be "
                             "compared.\n");
        return kExitBelow;
    }
    return a.fraction() >= o.minAgreement.value_or(0.999) ? kExitPass : kExitBelow;
}

int runSoft(const Options& o, const ref::DumpData& dump, const ref::EmbreeScene& embree,
            const std::vector<ref::DumpLight>& lights) {
    if (o.onlyLight && *o.onlyLight >= lights.size()) {
        throw UsageError("--only-light " + std::to_string(*o.onlyLight) + " is not a light of "
                         "this dump, which has " + std::to_string(lights.size()) + ".");
    }
    if (lights.empty()) {
        std::fprintf(stderr, "voltex_reference: info.json's \"lights\" array is empty: nothing "
                             "to compare.\n");
        return kExitBelow;
    }
    const uint32_t samples = o.samples.value_or(512);
    const double maxRmse = o.maxRmse.value_or(1.0);  // RMSE of values in [0, 1] is <= 1
    const double maxPenumbraRmse = o.maxPenumbraRmse.value_or(0.05);
    const double maxLeaks = o.maxLeaks.value_or(0.001);
    const double maxFalseShadow = o.maxFalseShadow.value_or(0.001);
    if (o.images) voltex::createOutputDirectory("--images", *o.images);
    // The edges depend on the geometry only: one mask serves every light.
    const std::vector<uint8_t> edges = ref::geometricEdges(dump, o.edgeRadius);

    int status = kExitPass;
    const size_t first = o.onlyLight.value_or(0);
    const size_t last = o.onlyLight ? first + 1 : lights.size();
    size_t compared = 0;
    for (size_t i = first; i < last; ++i) {
        if (!lights[i].shadowed) {
            std::printf("light %zu (%s): not shadowed in this dump (\"shadowed\": false: its backend lit it unoccluded, or it is dark), "
                        "not compared\n", i, describe(lights[i]).c_str());
            continue;
        }
        ++compared;
        // Read before tracing, so a missing image is reported without the wait.
        const voltex::Image8 gpu = ref::readVisibility(o.dumpDir, i, dump.width, dump.height);
        const auto t0 = Clock::now();
        const ref::SoftReference reference = ref::traceSoftReference(embree, dump, lights[i], samples);
        if (o.verbose) {
            std::fprintf(stderr, "light %zu: %u samples per pixel, trace %.0f ms\n", i, samples,
                         msSince(t0));
        }
        const ref::SoftMetrics m = ref::compareSoft(gpu, reference, edges);
        std::printf("light %zu (%s): rmse %.3f, penumbra rmse %.3f (%zu px), leaks %.2f%% of %zu "
                    "umbra px, false shadow %.2f%% of %zu lit px, %zu edge-excluded\n",
                    i, describe(lights[i]).c_str(), roundedUp(m.rmse, 3),
                    roundedUp(m.penumbraRmse, 3), m.penumbra, roundedUp(100.0 * m.leakShare(), 2),
                    m.umbra, roundedUp(100.0 * m.falseShadowShare(), 2), m.lit, m.edgeExcluded);
        if (o.images) {
            const voltex::Image8 refImage = ref::makeReferenceImage(reference);
            const voltex::Image8 errImage = ref::makeErrorImage(gpu, reference, edges);
            const std::string n = std::to_string(i);
            voltex::writePng(*o.images / ("reference_" + n + ".png"), refImage);
            voltex::writePng(*o.images / ("error_" + n + ".png"), errImage);
            const voltex::Image8 row[] = {gpu, refImage, errImage};
            voltex::writePng(*o.images / ("side_by_side_" + n + ".png"), ref::sideBySide(row));
        }
        auto fail = [&](const char* what, double value, double limit) {
            std::fprintf(stderr, "voltex_reference: light %zu: %s %g is above %g.\n", i, what,
                         value, limit);
            status = kExitBelow;
        };
        if (m.compared == 0) {
            std::fprintf(stderr, "voltex_reference: light %zu: no pixel was far enough from a "
                                 "geometric edge to be compared.\n", i);
            status = kExitBelow;
            continue;
        }
        if (m.rmse > maxRmse) fail("rmse", m.rmse, maxRmse);
        if (m.penumbraRmse > maxPenumbraRmse) fail("penumbra rmse", m.penumbraRmse, maxPenumbraRmse);
        if (m.leakShare() > maxLeaks) fail("the leak share", m.leakShare(), maxLeaks);
        if (m.falseShadowShare() > maxFalseShadow) {
            fail("the false-shadow share", m.falseShadowShare(), maxFalseShadow);
        }
    }
    if (compared == 0) {
        std::fprintf(stderr, "voltex_reference: no light of this dump is shadowed: nothing to compare.\n");
        return kExitBelow;
    }
    return status;
}

int run(const Options& o) {
    const auto t0 = Clock::now();

    std::error_code ec;
    if (!std::filesystem::is_directory(o.dumpDir, ec)) {
        throw UsageError(o.dumpDir.string() + ": the dump directory does not exist.");
    }
    const ref::DumpData dump = ref::readDump(o.dumpDir);

    // info.json is needed for what the command line does not override, and for the lights
    // whenever soft mode may be asked for.
    ref::DumpInfo info;
    const bool needInfo =
        !o.scene || !o.light || !o.scale || !o.translate || o.soft || o.softFlag();
    if (needInfo) {
        if (std::filesystem::exists(o.dumpDir / "info.json", ec)) {
            info = ref::readDumpInfo(o.dumpDir);
        } else if (!o.scene || !o.light) {
            throw UsageError((o.dumpDir / "info.json").string() +
                             ": the file is missing; pass --scene and --light instead.");
        }
    }
    const std::optional<std::string> spec = o.scene ? o.scene : info.scene;
    if (!spec) throw UsageError("info.json has no \"scene\" and --scene was not given.");
    const bool soft = wantsSoft(o, info);
    if (soft && o.hardFlag()) {
        throw UsageError(std::string(o.hardFlag()) + " applies to hard mode only, and this dump "
                         "is checked in soft mode (info.json's \"lights\" has a sized or local "
                         "light, or --soft was given).");
    }
    if (!soft && o.softFlag()) {
        throw UsageError(std::string(o.softFlag()) + " applies to soft mode only; this dump has "
                         "no sized or local light (pass --soft to check it in soft mode).");
    }
    std::optional<glm::dvec3> light = o.light;
    if (!soft) {
        if (!light && info.lightDirection) light = glm::dvec3(*info.lightDirection);
        if (!light) {
            throw UsageError("info.json has no \"light_direction\" and --light was not given.");
        }
        if (!(glm::length(*light) > 0.0)) throw UsageError("the light direction is a zero vector.");
    }
    const double scale = o.scale ? *o.scale : info.scale.value_or(1.0);
    const glm::dvec3 translate =
        o.translate ? *o.translate : info.translate.value_or(glm::dvec3(0.0));
    if (!(scale > 0.0) || !std::isfinite(scale)) {
        throw UsageError("the scene scale must be positive.");
    }

    // The same float transform the renderer applied (transformScene takes float arguments).
    voltex::LoadLimits limits;
    limits.ignoreRequiredExtensions = info.ignoreRequired.value_or(false);
    voltex::Scene scene = voltex::loadScene(*spec, limits);
    if (info.up.value_or("y") == "z") voltex::rotateZUpToYUp(scene);  // as prepareScene did
    voltex::transformScene(scene, float(scale), glm::vec3(translate));
    // An animated scene is traced as it was at the dump's time (the renderer's pose, on the CPU).
    scene = ref::posedForDump(scene, info);
    // The shadow-catcher ground the renderer added (--ground auto), the same triangles.
    if (info.ground) voltex::addGroundPlane(scene, *info.ground);
    const double loadMs = msSince(t0);
    const auto t1 = Clock::now();
    const ref::EmbreeScene embree(scene);
    if (o.verbose) {
        std::fprintf(stderr,
                     "scene %s x%g +(%g,%g,%g): %zu triangles, radius %g; backend %s; %s mode",
                     spec->c_str(), scale, translate.x, translate.y, translate.z,
                     embree.triangleCount(), embree.radius(),
                     info.backend ? info.backend->c_str() : "unknown", soft ? "soft" : "hard");
        if (light) std::fprintf(stderr, ", light (%g,%g,%g)", light->x, light->y, light->z);
        if (soft && info.shadowRays) {
            std::fprintf(stderr, ", %u shadow rays per frame", *info.shadowRays);
        }
        std::fprintf(stderr, "; load %.0f ms, build %.0f ms\n", loadMs, msSince(t1));
    }
    return soft ? runSoft(o, dump, embree, *info.lights) : runHard(o, dump, embree, *light);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options options = parseArguments({argv + 1, argv + argc});
        if (options.help) {
            std::fputs(kUsage, stdout);
            return kExitPass;
        }
        return run(options);
    } catch (const std::exception& e) {
        // Usage errors and loader, image and Embree errors are all one sentence that names
        // the argument or file and the reason.
        std::fprintf(stderr, "voltex_reference: %s\n", e.what());
    }
    return kExitBadInput;
}
