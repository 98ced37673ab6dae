#include "app/demo.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "gpu/vk_check.h"
#include "scene/image_io.h"

namespace voltex {

Scene prepareScene(const DemoOptions& o) {
    LoadLimits limits;
    limits.maxTriangles = o.maxTriangles;
    Scene scene = loadScene(o.scene, limits);
    if (scene.instances.empty() || scene.triangleCount() == 0)
        throw SceneError(o.scene + ": the scene contains no triangles");
    if (!scene.hasCamera) fitCameraToBounds(scene);
    if (o.scale != 1.0f || o.translate != glm::vec3(0.0f)) transformScene(scene, o.scale, o.translate);
    if (o.camera) {
        scene.camera.eye = o.camera->first;
        scene.camera.target = o.camera->second;
    }
    if (o.lightDir) scene.light.direction = *o.lightDir;
    return scene;
}

DemoFrame renderDemoFrame(const GpuContext& ctx, const DemoOptions& o) {
    DemoFrame f;
    f.scene = prepareScene(o);
    f.choice = chooseShadowBackend(o.shadows, ctx);
    RenderSettings rs;
    rs.width = o.width;
    rs.height = o.height;
    rs.backend = f.choice.backend;
    rs.viewMode = o.viewMode;
    rs.ibl.enabled = o.ibl;
    rs.ibl.environment = o.env;
    rs.ssgi = o.ssgi;
    rs.shadowMapResolution = o.shadowMapSize;
    f.pipeline = std::make_unique<DeferredPipeline>(ctx, f.scene, rs);

    std::vector<double> frameMs;
    auto collect = [&](std::vector<FrameTimings> done) {
        for (FrameTimings& t : done) {
            frameMs.push_back(t.frameMs);
            f.timings = std::move(t);
        }
    };
    const auto start = std::chrono::steady_clock::now();
    for (uint32_t i = 0; i < o.frames; ++i) {
        f.pipeline->submitFrame();
        collect(f.pipeline->takeCompletedTimings());
        if (i + 1 == 10 && o.frames >= 20) f.residentMiBAtFrame10 = residentMiB();
    }
    f.pipeline->finish();
    collect(f.pipeline->takeCompletedTimings());
    f.wallMsPerFrame = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / o.frames;
    if (o.frames >= 20) f.residentMiBAtEnd = residentMiB();
    f.frames = o.frames;
    std::sort(frameMs.begin(), frameMs.end());
    if (!frameMs.empty()) f.medianFrameMs = frameMs[frameMs.size() / 2];
    return f;
}

double residentMiB() {
    std::ifstream statm("/proc/self/statm");
    size_t pages = 0, resident = 0;
    if (!(statm >> pages >> resident)) return 0.0;
    return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

namespace {
std::string json(const glm::vec3& v) {
    std::ostringstream s;
    s << std::setprecision(9) << "[" << v.x << ", " << v.y << ", " << v.z << "]";
    return s.str();
}
std::string quoted(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) continue;
        out += c;
    }
    return out + "\"";
}
}  // namespace

void writeDump(const std::filesystem::path& dir, const DemoFrame& f, const GpuContext& ctx,
               const DemoOptions& o) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw UserError(dir.string() + ": cannot create the dump directory (" + ec.message() + ")");
    const DeferredPipeline& p = *f.pipeline;
    writePfm(dir / "position.pfm", p.readPositions());
    writePfm(dir / "normal.pfm", p.readNormals());
    writePng(dir / "shadow.png", p.readShadowFactor());
    writePng(dir / "final.png", p.readFinal());

    std::ofstream js(dir / "info.json");
    js << std::setprecision(9);
    js << "{\n";
    js << "  \"backend\": " << quoted(backendName(f.choice.backend)) << ",\n";
    js << "  \"backend_reason\": " << quoted(f.choice.reason) << ",\n";
    js << "  \"device\": " << quoted(ctx.deviceName()) << ",\n";
    js << "  \"driver\": " << quoted(ctx.driverInfo()) << ",\n";
    js << "  \"scene\": " << quoted(o.scene) << ",\n";
    js << "  \"scale\": " << o.scale << ",\n";
    js << "  \"translate\": " << json(o.translate) << ",\n";
    js << "  \"width\": " << o.width << ",\n  \"height\": " << o.height << ",\n";
    js << "  \"light_direction\": " << json(glm::normalize(p.light().direction)) << ",\n";
    js << "  \"camera\": {\"eye\": " << json(p.camera().eye) << ", \"target\": " << json(p.camera().target)
       << ", \"up\": " << json(p.camera().up) << ", \"yfov_radians\": " << p.camera().yfov << "},\n";
    js << "  \"triangles\": " << p.gpuScene().triangleCount() << ",\n";
    if (const RtAccelStats* a = p.accelStats()) {
        js << "  \"accel\": {\"blas_count\": " << a->blasCount << ", \"instances\": " << a->instanceCount
           << ", \"blas_bytes\": " << a->blasBytes << ", \"blas_compacted_bytes\": " << a->blasCompactedBytes
           << ", \"tlas_bytes\": " << a->tlasBytes << ", \"blas_build_ms\": " << a->blasBuildMs
           << ", \"blas_compact_ms\": " << a->blasCompactMs << ", \"tlas_build_ms\": " << a->tlasBuildMs
           << "},\n";
    }
    js << "  \"ibl\": " << (p.ibl().enabled() ? "true" : "false") << ",\n";
    js << "  \"ssgi\": " << (p.settings().ssgi ? "true" : "false") << ",\n";
    if (p.ibl().enabled()) js << "  \"ibl_precompute_ms\": " << p.ibl().precomputeMs() << ",\n";
    js << "  \"gpu_ms\": {";
    for (size_t i = 0; i < f.timings.passes.size(); ++i)
        js << (i ? ", " : "") << quoted(f.timings.passes[i].first) << ": " << f.timings.passes[i].second;
    js << (f.timings.passes.empty() ? "" : ", ") << "\"frame\": " << f.timings.frameMs << "},\n";
    js << "  \"frames\": " << f.frames << ",\n";
    js << "  \"median_frame_ms\": " << f.medianFrameMs << "\n";
    js << "}\n";
    if (!js) throw UserError((dir / "info.json").string() + ": cannot write");
}

int runReportingErrors(std::ostream& err, const std::function<int()>& body) {
    try {
        return body();
    } catch (const UserError& e) {
        err << "error: " << e.what() << "\n";
        return e.exitCode;
    } catch (const std::exception& e) {  // SceneError, VulkanError, I/O
        err << "error: " << e.what() << "\n";
        return 1;
    }
}

int validationExitCode(const GpuContext& ctx, std::ostream& err) {
    if (!ctx.validationEnabled() || ctx.validationCounters().total() == 0) return 0;
    err << "error: " << ctx.validationCounters().errors << " validation errors and "
        << ctx.validationCounters().warnings << " warnings\n";
    return 3;
}

int demoMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
    return runReportingErrors(err, [&]() -> int {
        DemoOptions o = parseDemoArgs(args);
        if (o.help) {
            out << demoUsage();
            return 0;
        }
        GpuContextOptions co;
        co.validation = o.validation;
        co.gpuFilter = o.gpu;
        co.maskedFeatures = o.maskedFeatures;
        GpuContext ctx(co);
        DemoFrame f = renderDemoFrame(ctx, o);

        std::filesystem::path outPath(o.out);
        if (outPath.has_parent_path()) std::filesystem::create_directories(outPath.parent_path());
        writePng(outPath, f.pipeline->readFinal());
        if (!o.dumpDir.empty()) writeDump(o.dumpDir, f, ctx, o);

        out << "wrote " << outPath.string() << " (" << o.width << "x" << o.height << ")\n";
        out << "gpu: " << ctx.deviceName() << " [" << ctx.driverInfo() << "]\n";
        out << "shadows: " << backendName(f.choice.backend) << " (" << f.choice.reason << ")\n";
        if (const RtAccelStats* a = f.pipeline->accelStats())
            out << std::fixed << std::setprecision(2) << "accel: " << a->blasCount << " BLAS "
                << a->blasBytes / 1024.0 << " KiB -> " << a->blasCompactedBytes / 1024.0
                << " KiB compacted, TLAS " << a->tlasBytes / 1024.0 << " KiB (" << a->instanceCount
                << " instances); build " << a->blasBuildMs << " + " << a->blasCompactMs << " + "
                << a->tlasBuildMs << " ms\n";
        if (f.pipeline->ibl().enabled())
            out << std::fixed << std::setprecision(2) << "ibl: " << o.env << ", precomputed in "
                << f.pipeline->ibl().precomputeMs() << " ms (GPU)\n";
        out << std::fixed << std::setprecision(3) << "gpu ms:";
        for (const auto& [name, ms] : f.timings.passes) out << " " << name << "=" << ms;
        out << " frame=" << f.timings.frameMs << "\n";
        if (f.frames > 1)
            out << "frames: " << f.frames << ", median " << f.medianFrameMs << " ms GPU, "
                << f.wallMsPerFrame << " ms wall per frame\n";
        if (f.residentMiBAtEnd > 0)
            out << std::setprecision(1) << "memory: resident " << f.residentMiBAtFrame10 << " MiB after frame 10, "
                << f.residentMiBAtEnd << " MiB after frame " << f.frames << "\n";
        if (!o.dumpDir.empty()) out << "dump: " << o.dumpDir << "\n";
        return validationExitCode(ctx, err);
    });
}

}  // namespace voltex
