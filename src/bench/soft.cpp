#include "bench/soft.h"

#include <chrono>
#include <map>
#include <stdexcept>

#include "bench/format.h"
#include "gpu/vk_check.h"
#include "renderer/deferred_pipeline.h"

namespace voltex::bench {

namespace {

// Where the local-light cases take their lights from: 32 point and spot lights over one room.
constexpr const char* kLightsScene = "room32";

// The scene a case renders: the base scene reduced to the lights the case measures.
Scene caseScene(const Scene& base, const SoftCase& c) {
    Scene s = base;
    if (c.sun) {
        if (!s.light.enabled())
            throw UserError("--soft --scenes " + c.scene.name + ": the scene has no sun for the sun rows", 2);
        s.localLights.clear();
        s.light.angularDiameter = float(c.sunAngleDegrees * 3.14159265358979 / 180.0);
    } else {
        if (s.localLights.size() < c.lights)
            throw UserError("--lights " + std::to_string(c.lights) + ": " + kLightsScene + " has only " +
                                std::to_string(s.localLights.size()) + " lights",
                            2);
        s.localLights.resize(c.lights);
    }
    return s;
}

SoftRow measure(const GpuContext& ctx, const Scene& scene, const SoftCase& c, Resolution r, ShadowBackend backend,
                const BenchOptions& o) {
    SoftRow row;
    row.scene = c.scene.name;
    row.sun = c.sun;
    row.sunAngleDegrees = c.sunAngleDegrees;
    row.lights = c.lights;
    row.rays = c.rays;
    row.width = r.width;
    row.height = r.height;
    row.backend = backendName(backend);

    RenderSettings rs;
    rs.width = r.width;
    rs.height = r.height;
    rs.backend = backend;
    rs.ssgi = o.ssgi;
    rs.shadowRays = c.rays;
    rs.edgeFit = o.edgeFit;
    const auto setup = std::chrono::steady_clock::now();
    DeferredPipeline pipeline(ctx, scene, rs);
    row.setupMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - setup).count();

    // The continuous path, frames in flight; GPU timestamps bracket the passes only. The
    // warm-up also fills the denoiser's history, and that changes its cost: the spatial
    // footprint narrows as 1/sqrt(history) (shadow_spatial_common.glsl), so fewer taps run until the
    // history saturates at 32 frames. A run with fewer warm-up frames measures the denoiser
    // of a young history, an upper bound of the steady state's.
    // With --orbit every frame turns the camera: the history then holds what reprojection
    // keeps, as in the orbit test.
    auto turn = [&] {
        if (o.orbitDegrees != 0.0f) pipeline.update({.camera = pipeline.camera().orbited(o.orbitDegrees)});
    };
    for (uint32_t i = 0; i < o.warmup; ++i) {
        turn();
        pipeline.renderFrame();
    }
    for (uint32_t i = 0; i < o.frames; ++i) {
        turn();
        pipeline.submitFrame();
    }
    pipeline.finish();

    std::vector<std::string> order;
    std::map<std::string, std::vector<double>> samples;
    std::vector<double> shadows, frame;
    for (const FrameTimings& t : pipeline.takeCompletedTimings()) {
        for (const auto& [pass, ms] : t.passes) {
            if (!samples.count(pass)) order.push_back(pass);
            samples[pass].push_back(ms);
        }
        shadows.push_back(t.get("rt_shadow") + t.get("rt_soft_shadow") + t.get("shadow_denoise"));
        frame.push_back(t.frameMs);
    }
    for (const std::string& pass : order) row.passes.push_back({pass, summarize(samples[pass])});
    row.shadows = summarize(shadows);
    row.frame = summarize(frame);

    // A row under the wrong passes would compare the wrong things: the hard case must take the
    // one-ray mask, every other the soft path with its denoiser.
    const std::vector<const char*> must = row.hard() ? std::vector<const char*>{"rt_shadow"}
                                                     : std::vector<const char*>{"rt_soft_shadow", "shadow_denoise"};
    const char* mustNot = row.hard() ? "rt_soft_shadow" : "rt_shadow";
    for (const char* pass : must)
        if (!row.pass(pass)) throw std::runtime_error(row.label() + ": the frames have no " + pass + " pass");
    if (row.pass(mustNot)) throw std::runtime_error(row.label() + ": the frames ran " + mustNot);
    return row;
}

}  // namespace

std::vector<SoftCase> softCases(const BenchOptions& o) {
    std::vector<SoftCase> cases;
    for (const WorkloadSpec& scene : o.scenes) {
        cases.push_back({scene, true, 0.0, 1, 1});
        // The real sun's 0.53 deg, the renderer's default (DirectionalLight::kSunAngularDiameter).
        for (uint32_t rays : o.softRays) cases.push_back({scene, true, 0.53, 1, rays});
    }
    const WorkloadSpec room = parseWorkload(kLightsScene);
    for (uint32_t lights : o.softLights)
        for (uint32_t rays : o.softRays) cases.push_back({room, false, 0.0, lights, rays});
    return cases;
}

std::vector<SoftRow> runSoftBench(const GpuContext& ctx, const BenchOptions& o,
                                  const std::vector<ShadowBackend>& backends, std::ostream& err) {
    const std::vector<SoftCase> cases = softCases(o);
    const size_t total = cases.size() * o.resolutions.size() * backends.size();
    err << "voltex_bench --soft: " << ctx.deviceName() << " [" << ctx.driverInfo() << "]; " << total
        << " configurations, " << o.warmup << " warm-up + " << o.frames << " frames each\n";
    const std::filesystem::path model = o.modelPath.empty() ? defaultModelPath() : std::filesystem::path(o.modelPath);
    std::vector<SoftRow> rows;
    std::string builtName;  // cases come grouped by scene: each scene is made once
    Scene base;
    for (const SoftCase& c : cases) {
        if (c.scene.name != builtName) {
            base = makeWorkload(c.scene, model);
            builtName = c.scene.name;
        }
        const Scene scene = caseScene(base, c);
        for (const Resolution& r : o.resolutions)
            for (ShadowBackend b : backends) {
                SoftRow row = measure(ctx, scene, c, r, b, o);
                err << "[" << rows.size() + 1 << "/" << total << "] " << row.label() << " " << r.width << "x"
                    << r.height << " " << row.backend << ": frame " << ms(row.frame.median) << " ms, shadows "
                    << ms(row.shadows.median) << " ms (setup " << ms(row.setupMs / 1e3) << " s)\n";
                rows.push_back(std::move(row));
            }
    }
    return rows;
}

}  // namespace voltex::bench
