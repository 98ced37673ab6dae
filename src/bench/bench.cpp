#include "bench/bench.h"

#include "app/demo.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "bench/bare_kernel.h"
#include "bench/dynamic.h"
#include "bench/embree_tool.h"
#include "bench/options.h"
#include "bench/report.h"
#include "bench/soft.h"
#include "gpu/vk_check.h"
#include "renderer/deferred_pipeline.h"
#include "scene/image_io.h"
#include "scene/output_paths.h"

namespace voltex::bench {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string utcNow() {
    std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
    return buf;
}

double loadAverage() {
    double load[1];
    return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

std::string rate(double perSecond) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(perSecond >= 1e9 ? 2 : 1);
    if (perSecond >= 1e9) s << perSecond / 1e9 << "G";
    else s << perSecond / 1e6 << "M";
    return s.str();
}

std::vector<ShadowBackend> resolveBackends(const BenchOptions& o, const GpuContext& ctx) {
    const GpuFeatures& f = ctx.features();
    auto require = [&](ShadowBackend b) {
        const bool have = b == ShadowBackend::RayQuery ? f.rayQuery : b == ShadowBackend::Pipeline ? f.rayTracingPipeline : true;
        if (!have)
            throw UserError(std::string("--backends ") + backendName(b) + ": " + ctx.deviceName() + " has no usable " +
                                (b == ShadowBackend::RayQuery ? "VK_KHR_ray_query" : "VK_KHR_ray_tracing_pipeline") +
                                " (" + ctx.featureReport() + ")",
                            2);
    };
    switch (o.backendSelection) {
        case BackendSelection::Auto: {
            std::vector<ShadowBackend> list;
            if (f.rayQuery) list.push_back(ShadowBackend::RayQuery);
            if (f.rayTracingPipeline) list.push_back(ShadowBackend::Pipeline);
            list.push_back(ShadowBackend::Pcf);
            return list;
        }
        case BackendSelection::All:
            for (ShadowBackend b : {ShadowBackend::RayQuery, ShadowBackend::Pipeline}) require(b);
            return {ShadowBackend::RayQuery, ShadowBackend::Pipeline, ShadowBackend::Pcf};
        case BackendSelection::List:
            for (ShadowBackend b : o.backends) require(b);
            return o.backends;
    }
    return {};
}

// What one RT configuration hands to the Embree comparison.
struct TracedRays {
    ShadowRays rays;
    std::vector<uint32_t> hits;  // the bare kernel's, 1 = occluded
};

ConfigResult runConfig(const GpuContext& ctx, const Scene& scene, const std::string& name, Resolution r,
                       ShadowBackend backend, const BenchOptions& o, TracedRays* traced) {
    ConfigResult c;
    c.scene = name;
    c.triangles = scene.triangleCount();
    c.instances = uint32_t(scene.instances.size());
    c.width = r.width;
    c.height = r.height;
    c.backend = backendName(backend);
    c.rt = backend != ShadowBackend::Pcf;

    RenderSettings rs;
    rs.width = r.width;
    rs.height = r.height;
    rs.backend = backend;
    rs.ssgi = o.ssgi;
    const Clock::time_point setup = Clock::now();
    DeferredPipeline pipeline(ctx, scene, rs);
    c.setupMs = msSince(setup);

    // Frames go through the continuous path the demo uses (frames in flight, no wait per
    // frame); the GPU timestamps bracket each pass only, so the host's part never enters a
    // measured number. At least one frame runs before measuring: the RT backends take their
    // rays from it.
    for (uint32_t i = 0; i < std::max(o.warmup, c.rt ? 1u : 0u); ++i) pipeline.renderFrame();

    // The bare kernels trace the rays of that frame (the camera is static, so every frame's
    // G-buffer and rays are the same) through the same TLAS. They run interleaved with the
    // frames, frame - dense - compact, so that whatever else loads the device (on lavapipe:
    // every other process on the CPU) weighs on the pass and the kernels alike and their
    // ratios stay meaningful.
    ShadowRays rays;
    std::unique_ptr<BareShadowKernel> dense, bare;
    if (c.rt) {
        rays = generateShadowRays(ctx, pipeline);
        c.coveredPixels = rays.coveredPixels;
        c.rays = rays.rays.size();
        const RtShadowVariant variant =
            backend == ShadowBackend::RayQuery ? RtShadowVariant::RayQuery : RtShadowVariant::Pipeline;
        dense = std::make_unique<BareShadowKernel>(ctx, variant, *pipeline.rtAccel(), rays.dense);
        bare = std::make_unique<BareShadowKernel>(ctx, variant, *pipeline.rtAccel(), rays.rays);
        for (uint32_t i = 0; i < o.warmup; ++i) {
            dense->trace();
            bare->trace();
        }
    }
    std::vector<std::string> order;
    std::map<std::string, std::vector<double>> samples;
    std::vector<double> frame, denseMs, bareMs;
    for (uint32_t i = 0; i < o.frames; ++i) {
        pipeline.submitFrame();
        if (c.rt) {  // queued behind the frame, so they trace the same TLAS state
            denseMs.push_back(dense->trace());
            bareMs.push_back(bare->trace());
        }
    }
    pipeline.finish();
    for (const FrameTimings& t : pipeline.takeCompletedTimings()) {
        for (const auto& [pass, ms] : t.passes) {
            if (!samples.count(pass)) order.push_back(pass);
            samples[pass].push_back(ms);
        }
        frame.push_back(t.frameMs);
    }
    for (const std::string& pass : order) c.passes.push_back({pass, summarize(samples[pass])});
    c.frame = summarize(frame);
    if (!o.imagesDir.empty()) {
        std::string file = name + "_" + std::to_string(r.width) + "x" + std::to_string(r.height) + "_" + c.backend + ".png";
        for (char& ch : file)
            if (ch == '/' || ch == ' ') ch = '_';  // a scene given as a path
        writePng(std::filesystem::path(o.imagesDir) / file, pipeline.readFinal());
    }
    if (!c.rt) return c;
    c.bareDenseMs = summarize(denseMs);
    c.bareMs = summarize(bareMs);
    dense.reset();

    const RtAccelStats& a = *pipeline.accelStats();
    c.accel = {a.blasCount, a.instanceCount, a.blasBytes, a.blasCompactedBytes, a.tlasBytes,
               a.scratchBytes, a.blasBuildMs, a.blasCompactMs, a.tlasBuildMs};

    // Cross-check: the bare kernel must reproduce the pass's mask ray for ray.
    std::vector<uint32_t> hits = bare->readHits();
    std::vector<uint8_t> mask = readbackImage(ctx, pipeline.rtShadowResources()->shadow_texture);
    for (size_t i = 0; i < hits.size(); ++i) {
        c.occluded += hits[i];
        const bool passLit = mask[rays.pixels[i]] >= 128;
        if (passLit == (hits[i] != 0)) ++c.bareMismatches;
    }
    if (traced) *traced = {std::move(rays), std::move(hits)};
    return c;
}

// A scratch directory for the ray files, removed with everything in it.
class ScratchDir {
public:
    ScratchDir() : path_(std::filesystem::temp_directory_path() / ("voltex_bench." + std::to_string(getpid()))) {
        std::filesystem::create_directories(path_);
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

// The rays of one scene x resolution waiting for the Embree run at the end of the scene.
struct PendingEmbree {
    Resolution resolution;
    std::filesystem::path rayFile;
    std::vector<uint8_t> gpuHits;  // the bare kernel's verdicts, for the agreement
};

}  // namespace

int benchMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
    return runReportingErrors(err, [&]() -> int {
        BenchOptions o = parseBenchArgs(args);
        if (o.help) {
            out << benchUsage();
            return 0;
        }
        // Before any measuring: where the results go, made ready, and a missing gnuplot must
        // not cost a long run.
        if (!o.jsonPath.empty()) prepareOutputFile("--json", o.jsonPath);
        if (!o.plotPath.empty()) prepareOutputFile("--plot", o.plotPath);
        if (!o.imagesDir.empty()) createOutputDirectory("--images", o.imagesDir);
        if (!o.plotPath.empty() && !gnuplotAvailable())
            throw UserError("--plot needs gnuplot, which is not on PATH (install gnuplot-nox; scripts/setup does)");
        if (!o.fromJson.empty()) {
            BenchReport report = readJson(o.fromJson);
            printReport(report, out);
            if (!o.jsonPath.empty()) writeJson(report, o.jsonPath);
            if (!o.plotPath.empty()) writePlot(report, o.plotPath);
            return 0;
        }

        GpuContextOptions co;
        co.validation = o.validation;
        co.gpuFilter = o.gpu;
        co.maskedFeatures = o.maskedFeatures;
        GpuContext ctx(co);
        const std::vector<ShadowBackend> backends = resolveBackends(o, ctx);
        if (!o.plotPath.empty() &&
            std::none_of(backends.begin(), backends.end(), [](ShadowBackend b) { return b != ShadowBackend::Pcf; }))
            throw UserError("--plot draws RT shadow timings, and this run has none: its only backend is pcf (" +
                            ctx.featureReport() + ")");
        if (o.dynamic) {
            DynamicOptions d;
            // The first ray-tracing backend of the run (parseBenchArgs refused pcf and lists).
            const auto rt = std::find_if(backends.begin(), backends.end(), [](ShadowBackend b) { return b != ShadowBackend::Pcf; });
            if (rt == backends.end()) throw UserError("--dynamic needs ray tracing: " + ctx.featureReport(), 2);
            d.backend = *rt;
            d.frames = o.frames;  // --frames, else the preset's (ci: 3)
            if (o.preset == "ci") {  // seconds on lavapipe: the path, not the numbers
                d.instanceCounts = {1000};
                d.skinnedTriangles = {20000};
                d.refits = 10;
                d.width = 160;
                d.height = 90;
            }
            if (o.dynamicResolution) {
                d.width = o.dynamicResolution->width;
                d.height = o.dynamicResolution->height;
            }
            if (!o.dynamicInstances.empty()) d.instanceCounts = o.dynamicInstances;
            if (!o.dynamicTriangles.empty()) d.skinnedTriangles = o.dynamicTriangles;
            runDynamicBench(ctx, d, out);
            return validationExitCode(ctx, err);
        }
        if (o.soft) {
            std::vector<ShadowBackend> rt;
            for (ShadowBackend b : backends)
                if (b != ShadowBackend::Pcf) rt.push_back(b);
            if (rt.empty()) throw UserError("--soft needs ray tracing: " + ctx.featureReport());
            SoftReport report;
            report.device = ctx.deviceName();
            report.driver = ctx.driverInfo();
            report.date = utcNow();
            report.command = "voltex_bench " + o.commandLine;
            report.warmup = o.warmup;
            report.frames = o.frames;
            report.orbitDegrees = o.orbitDegrees;
            report.validation = o.validation;
            report.loadBefore = loadAverage();
            report.rows = runSoftBench(ctx, o, rt, err);
            report.loadAfter = loadAverage();
            printSoftReport(report, out);
            if (!o.jsonPath.empty()) writeSoftJson(report, o.jsonPath);
            return validationExitCode(ctx, err);
        }

        BenchReport report;
        std::unique_ptr<EmbreeTool> embree;
        if (o.embree) {
            embree = std::make_unique<EmbreeTool>();
            if (!embree->available()) {
                report.embreeNote = embree->note();
                embree.reset();
            }
        } else {
            report.embreeNote = "--no-embree";
        }
        report.device = ctx.deviceName();
        report.driver = ctx.driverInfo();
        report.date = utcNow();
        report.command = "voltex_bench" + (o.commandLine.empty() ? "" : " " + o.commandLine);
        report.warmup = o.warmup;
        report.frames = o.frames;
        report.validation = o.validation;
        report.loadBefore = loadAverage();

        const size_t total = o.scenes.size() * o.resolutions.size() * backends.size();
        err << "voltex_bench: " << ctx.deviceName() << " [" << ctx.driverInfo() << "]; backends";
        for (ShadowBackend b : backends) err << " " << backendName(b);
        err << "; " << total << " configurations, " << o.warmup << " warm-up + " << o.frames << " frames each\n";
        if (o.embree && !embree) err << "voltex_bench: Embree comparison skipped: " << report.embreeNote << "\n";

        const std::filesystem::path model = o.modelPath.empty() ? defaultModelPath() : std::filesystem::path(o.modelPath);
        std::unique_ptr<ScratchDir> scratch;
        if (embree) scratch = std::make_unique<ScratchDir>();
        size_t done = 0;
        for (const WorkloadSpec& spec : o.scenes) {
            const Clock::time_point built = Clock::now();
            Scene scene = makeWorkload(spec, model);
            // These tables are of the spec's one-ray mask (rt_shadow, the bare kernels and Embree
            // trace its rays): the sun is pinned hard, soft shadows being the default since issue
            // 10 (--soft measures those).
            scene.light.angularDiameter = 0.0f;
            scene.localLights.clear();
            err << "scene " << spec.name << ": " << scene.triangleCount() << " triangles, " << scene.instances.size()
                << " instances (made in " << std::fixed << std::setprecision(2) << msSince(built) / 1e3 << " s)\n";
            std::vector<PendingEmbree> pending;
            for (const Resolution& r : o.resolutions) {
                for (ShadowBackend b : backends) {
                    TracedRays traced;
                    ConfigResult c = runConfig(ctx, scene, spec.name, r, b, o, &traced);
                    err << "[" << ++done << "/" << total << "] " << spec.name << " " << r.width << "x" << r.height
                        << " " << c.backend << ": frame " << std::setprecision(3) << c.frame.median << " ms";
                    if (c.rt)
                        err << ", rt_shadow " << c.pass("rt_shadow")->median << " ms = " << rate(c.rtRaysPerSecond())
                            << " rays/s, bare " << c.bareMs.median << " ms = " << rate(c.bareRaysPerSecond())
                            << " rays/s, " << c.rays << " rays"
                            << (c.bareMismatches ? ", " + std::to_string(c.bareMismatches) +
                                                       " rays where the bare kernel disagrees with the pass's mask"
                                                 : "");
                    else if (const Stat* sm = c.pass("shadow_map"))
                        err << ", shadow_map " << sm->median << " ms";
                    err << " (setup " << std::setprecision(2) << c.setupMs / 1e3 << " s)\n";
                    // Embree gets the first RT backend's rays of each resolution (all RT backends
                    // trace the same rays).
                    const bool first = pending.empty() || pending.back().resolution.width != r.width ||
                                       pending.back().resolution.height != r.height;
                    if (c.rt && embree && first && !traced.rays.rays.empty()) {
                        PendingEmbree p{r, scratch->path() / (std::to_string(pending.size()) + ".rays"), {}};
                        writeRayFile(p.rayFile, traced.rays.rays);
                        p.gpuHits.assign(traced.hits.begin(), traced.hits.end());
                        pending.push_back(std::move(p));
                    }
                    report.configs.push_back(std::move(c));
                }
            }
            if (pending.empty()) continue;
            // One tool run per scene: one BVH build, every resolution's rays. One warm-up pass
            // (page faults, thread start-up), then up to 5 timed: the CPU is slow, and steady.
            std::vector<std::filesystem::path> files;
            for (const PendingEmbree& p : pending) files.push_back(p.rayFile);
            std::vector<EmbreeTrace> results =
                embree->run(spec.name, model, files, o.warmup > 0 ? 1 : 0, std::min(o.frames, 5u));
            for (size_t i = 0; i < pending.size(); ++i) {
                const EmbreeTrace& t = results[i];
                EmbreeResult e;
                e.scene = spec.name;
                e.width = pending[i].resolution.width;
                e.height = pending[i].resolution.height;
                e.rays = t.occluded.size();
                e.threads = t.threads;
                e.buildMs = t.buildMs;
                e.traceMs = summarize(t.traceMs);
                size_t agree = 0;
                for (size_t k = 0; k < t.occluded.size() && k < pending[i].gpuHits.size(); ++k)
                    agree += (t.occluded[k] != 0) == (pending[i].gpuHits[k] != 0);
                e.agreement = e.rays ? double(agree) / double(e.rays) : 1.0;
                err << "        embree " << spec.name << " " << e.width << "x" << e.height << ": " << e.rays
                    << " rays in " << std::setprecision(3) << e.traceMs.median << " ms = " << rate(e.raysPerSecond())
                    << " rays/s on " << e.threads << " threads (build " << e.buildMs << " ms), "
                    << std::setprecision(4) << 100.0 * e.agreement << "% agree with the GPU\n";
                report.embree.push_back(e);
            }
        }

        report.loadAfter = loadAverage();
        printReport(report, out);
        if (!o.jsonPath.empty()) writeJson(report, o.jsonPath);
        if (!o.plotPath.empty()) writePlot(report, o.plotPath);

        return validationExitCode(ctx, err);
    });
}

}  // namespace voltex::bench
