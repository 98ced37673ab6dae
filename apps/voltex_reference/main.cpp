// voltex_reference: checks a renderer dump against the CPU (Embree) shadow reference.
//
//   voltex_reference --dump-dir DIR [--scene SPEC] [--scale S] [--translate x,y,z]
//                    [--light x,y,z] [--min-agreement 0.999] [--edge-radius 2]
//                    [--diff out.png] [--verbose]
//
// The scene spec, scale, translation and light direction come from DIR/info.json unless
// given on the command line. Prints one line:
//   agreement 99.97% (compared 812345 of 921600 px, 12345 edge-excluded, lit 60%, ...)
// Exit status: 0 agreement >= min, 1 below (or nothing to compare), 2 bad arguments or input.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/cli_parse.h"
#include "reference/embree_reference.h"
#include "scene/animation.h"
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
    "                        [--light x,y,z] [--min-agreement F] [--edge-radius N]\n"
    "                        [--diff out.png] [--verbose]\n";

struct Options {
    std::filesystem::path dumpDir;
    std::optional<std::string> scene;
    std::optional<double> scale;
    std::optional<glm::dvec3> translate;
    std::optional<glm::dvec3> light;
    double minAgreement = 0.999;
    int edgeRadius = 2;
    std::optional<std::filesystem::path> diff;
    bool verbose = false;
    bool help = false;
};

// The shared parsers (common/cli_parse.h) throw UserError; main() reports every error the same
// way, so their exit code 2 is this tool's too.
Options parseArguments(const std::vector<std::string>& args) {
    using namespace voltex::cli;
    Options o;
    CommandLine cl;
    cl.flag("--help,-h", [&] { o.help = true; });
    cl.option("--dump-dir", [&](const std::string& v) { o.dumpDir = parsePath("--dump-dir", v); });
    cl.option("--scene", [&](const std::string& v) { o.scene = parsePath("--scene", v); });
    cl.option("--scale", [&](const std::string& v) {
        o.scale = parseDouble("--scale", v);
        if (!(*o.scale > 0.0)) throw UsageError("--scale must be positive, not '" + v + "'.");
    });
    cl.option("--translate", [&](const std::string& v) { o.translate = parseDVec3("--translate", v); });
    cl.option("--light", [&](const std::string& v) { o.light = parseDVec3("--light", v); });
    cl.option("--min-agreement", [&](const std::string& v) {
        o.minAgreement = parseDouble("--min-agreement", v);
        if (o.minAgreement < 0.0 || o.minAgreement > 1.0)
            throw UsageError("--min-agreement must be a fraction between 0 and 1, not '" + v + "'.");
    });
    cl.option("--edge-radius", [&](const std::string& v) { o.edgeRadius = int(parseUint("--edge-radius", v, 0, 64)); });
    cl.option("--diff", [&](const std::string& v) { o.diff = parsePath("--diff", v); });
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

int run(const Options& o) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();

    std::error_code ec;
    if (!std::filesystem::is_directory(o.dumpDir, ec)) {
        throw UsageError(o.dumpDir.string() + ": the dump directory does not exist.");
    }
    const ref::DumpData dump = ref::readDump(o.dumpDir);

    // info.json is needed only for what the command line does not override.
    ref::DumpInfo info;
    const bool needInfo = !o.scene || !o.light || !o.scale || !o.translate;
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
    std::optional<glm::dvec3> light = o.light;
    if (!light && info.lightDirection) light = glm::dvec3(*info.lightDirection);
    if (!light) {
        throw UsageError("info.json has no \"light_direction\" and --light was not given.");
    }
    if (!(glm::length(*light) > 0.0)) throw UsageError("the light direction is a zero vector.");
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
    scene = voltex::sceneAtTime(scene, info.animation.value_or(""), float(info.time.value_or(0.0)));
    const auto t1 = Clock::now();
    const ref::EmbreeScene embree(scene);
    const auto t2 = Clock::now();
    const ref::ReferenceMask mask =
        ref::traceReference(embree, dump, glm::vec3(*light), embree.radius());
    const auto t3 = Clock::now();
    const ref::Agreement a = ref::compareMasks(dump.shadow, mask, o.edgeRadius);
    if (o.diff) ref::writeDiffImage(*o.diff, dump.shadow, mask, o.edgeRadius);

    if (o.verbose) {
        auto ms = [](auto d) {
            return std::chrono::duration<double, std::milli>(d).count();
        };
        std::fprintf(stderr,
                     "scene %s x%g +(%g,%g,%g): %zu triangles, radius %g; backend %s; light "
                     "(%g,%g,%g); load %.0f ms, build %.0f ms, trace %.0f ms\n",
                     spec->c_str(), scale, translate.x, translate.y, translate.z,
                     embree.triangleCount(), embree.radius(),
                     info.backend ? info.backend->c_str() : "unknown", light->x, light->y,
                     light->z, ms(t1 - t0), ms(t2 - t1), ms(t3 - t2));
    }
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
    return a.fraction() >= o.minAgreement ? kExitPass : kExitBelow;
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
