#include "app/demo.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/message_text.h"
#include "gpu/vk_check.h"
#include "scene/animation.h"
#include "scene/image_io.h"
#include "scene/output_paths.h"

namespace voltex {
namespace {

// The animation --animation names (-1 on a still scene); a bad name is a bad flag value.
int chosenAnimation(const Scene& scene, const DemoOptions& o) {
    if (!o.animation.empty() && scene.animations.empty())
        throw UserError(o.scene + ": --animation: the scene has no animations", 2);
    if (scene.nodes.empty()) return -1;
    try {
        return findAnimation(scene, o.animation);
    } catch (const SceneError& e) {
        throw UserError(std::string("--animation: ") + e.what(), 2);  // a bad flag value, as on a still scene
    }
}

}  // namespace

Scene prepareScene(const DemoOptions& o, std::optional<GroundPlane>* groundOut) {
    LoadLimits limits;
    limits.maxTriangles = o.maxTriangles;
    limits.ignoreRequiredExtensions = o.ignoreRequired;
    Scene scene = loadScene(o.scene, limits);
    if (scene.instances.empty() || scene.triangleCount() == 0)
        throw SceneError(o.scene + ": the scene contains no triangles");
    // Upright first, so that a fitted camera frames the model from its front-above.
    if (o.zUp) rotateZUpToYUp(scene);
    if (o.fov) {
        scene.camera.projection = Projection::Perspective;
        scene.camera.yfov = *o.fov;
    }
    if (o.autoFrame) scene.hasCamera = false;
    // Framed over the animation that will play (the loader framed its first).
    if (!scene.hasCamera) fitCameraToBounds(scene, chosenAnimation(scene, o));
    if (o.scale != 1.0f || o.translate != glm::vec3(0.0f)) transformScene(scene, o.scale, o.translate);
    if (o.camera) {
        scene.camera.eye = o.camera->first;
        scene.camera.target = o.camera->second;
        // The file's clip planes and aspect belong to the file's viewpoint, not this one.
        scene.camera.znear = scene.camera.zfar = scene.camera.aspectRatio = 0.0f;
    }
    if (o.lightDir) {
        scene.light.direction = *o.lightDir;
        scene.lightNode = -1;  // the flag wins over a sun that hangs on an (animated) node
    }
    if (o.sunAngle) scene.light.angularDiameter = glm::radians(*o.sunAngle);
    if (o.lightRadius)
        for (LocalLight& l : scene.localLights) l.radius = *o.lightRadius;
    if (o.sunIntensity) scene.light.intensity = *o.sunIntensity;
    std::optional<GroundPlane> ground;
    if (o.ground == DemoOptions::Ground::Auto) ground = autoGround(scene);
    if (o.ground == DemoOptions::Ground::On) ground = groundUnder(scene.bounds());
    if (ground) addGroundPlane(scene, *ground);
    if (groundOut) *groundOut = ground;
    return scene;
}

namespace {
// "%05d"-style frame numbering in a path: the path with `frame` in it, or "" if it has none.
std::string numbered(const std::string& pattern, uint32_t frame) {
    const size_t at = pattern.find('%');
    if (at == std::string::npos) return "";
    char buf[32];
    size_t end = at + 1;
    while (end < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[end]))) ++end;
    if (end >= pattern.size() || pattern[end] != 'd' || end - at > 3 ||
        pattern.find('%', end) != std::string::npos)
        throw UserError(pattern + ": only one %d or %0Nd (N up to 99) is understood", 2);
    snprintf(buf, sizeof buf, pattern.substr(at, end + 1 - at).c_str(), frame);
    return pattern.substr(0, at) + buf + pattern.substr(end + 1);
}

// The median of the GPU frame times so far (0 before any completed).
double medianMs(std::vector<double> ms) {
    if (ms.empty()) return 0.0;
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    return ms[ms.size() / 2];
}

void encodeVideo(const DemoOptions& o) {
    const std::string input = (std::filesystem::path(o.outDir) / "frame_%05d.png").string();
    const std::string cmd = "ffmpeg -y -loglevel error -framerate " + std::to_string(o.fps) + " -i '" + input +
                            "' -c:v libx264 -pix_fmt yuv420p '" + o.video + "'";
    if (std::system(cmd.c_str()) != 0) throw UserError(o.video + ": ffmpeg could not encode the frames");
}
}  // namespace

DemoFrame renderDemoFrame(const GpuContext& ctx, const DemoOptions& o) {
    DemoFrame f;
    f.scene = prepareScene(o, &f.ground);
    f.choice = chooseShadowBackend(o.shadows, ctx);
    const bool animated = !f.scene.nodes.empty();
    f.animation = chosenAnimation(f.scene, o);
    if (!o.video.empty() && std::system("command -v ffmpeg >/dev/null 2>&1") != 0)
        throw UserError("--video needs ffmpeg, which is not installed (Debian: apt-get install ffmpeg)");
    RenderSettings rs;
    rs.width = o.width;
    rs.height = o.height;
    rs.backend = f.choice.backend;
    rs.viewMode = o.viewMode;
    rs.ibl.enabled = o.ibl;
    rs.ibl.environment = o.env;
    rs.ssgi = o.ssgi;
    rs.shadowMapResolution = o.shadowMapSize;
    rs.shadowRays = o.shadowRays;
    rs.edgeFit = o.edgeFit;
    rs.exposureEv100 = o.exposureEv100;
    rs.fxaa = o.fxaa;
    if (animated) rs.animation = f.animation;
    rs.time = f.time = o.time;
    f.pipeline = std::make_unique<DeferredPipeline>(ctx, f.scene, rs);

    std::vector<double> frameMs;
    auto collect = [&](std::vector<FrameTimings> done) {
        for (FrameTimings& t : done) {
            frameMs.push_back(t.frameMs);
            f.timings = std::move(t);
        }
    };
    if (!o.outDir.empty()) createOutputDirectory("--out-dir", o.outDir);
    const bool perFrameDump = !numbered(o.dumpDir, 0).empty();
    const bool progress = o.frames > 1 && isatty(STDERR_FILENO);
    const auto start = std::chrono::steady_clock::now();
    for (uint32_t i = 0; i < o.frames; ++i) {
        f.time = o.time + float(i) / o.fps;
        if (animated && i > 0) {  // frame 0's pose is the pipeline's first
            SceneUpdate u;
            u.pose = evaluatePose(f.scene, f.animation, f.time);
            f.pipeline->update(u);
        }
        if (o.orbitDegrees != 0.0f && i > 0) f.pipeline->update({.camera = f.pipeline->camera().orbited(o.orbitDegrees)});
        f.pipeline->submitFrame();
        collect(f.pipeline->takeCompletedTimings());
        if (!o.outDir.empty() || perFrameDump) {  // each waits for its frame (readback)
            f.pipeline->finish();  // this frame's timings and counts, for the dump
            collect(f.pipeline->takeCompletedTimings());
            if (!o.outDir.empty()) {
                char name[32];
                snprintf(name, sizeof name, "frame_%05u.png", i);
                writePng(std::filesystem::path(o.outDir) / name, f.pipeline->readFinal());
            }
            if (perFrameDump) {  // its info.json says how many frames it holds
                f.frames = i + 1;
                f.medianFrameMs = medianMs(frameMs);
                writeDump(numbered(o.dumpDir, i), f, ctx, o);
            }
        }
        if (i + 1 == 10 && o.frames >= 20) f.residentMiBAtFrame10 = residentMiB();
        if (progress) fprintf(stderr, "\rframe %u/%u", i + 1, o.frames);
    }
    if (progress) fprintf(stderr, "\n");
    f.pipeline->finish();
    collect(f.pipeline->takeCompletedTimings());
    f.wallMsPerFrame = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / o.frames;
    if (o.frames >= 20) f.residentMiBAtEnd = residentMiB();
    f.frames = o.frames;
    f.medianFrameMs = medianMs(frameMs);
    if (!o.video.empty()) encodeVideo(o);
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
    // JSON has no NaN or infinity: a component that is one is written null (a reader refuses
    // the field instead of the whole file, "-nan" being no JSON at all).
    std::ostringstream s;
    s << std::setprecision(9) << "[";
    for (int i = 0; i < 3; ++i) {
        if (i) s << ", ";
        if (std::isfinite(v[i])) s << v[i];
        else s << "null";
    }
    s << "]";
    return s.str();
}
// A JSON string of UTF-8 `text` (deferred_demo refuses a --dump-dir run whose scene path is
// not UTF-8: JSON cannot hold it); control characters are escaped, not dropped.
std::string quoted(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04x", unsigned(c));
            out += escaped;
            continue;
        }
        out += c;
    }
    return out + "\"";
}

// The dump's light order (docs/soft_shadows.md): the sun when it is enabled, then the local
// lights, as the pipeline posed them for the dumped frame.
std::string lightsJson(const DeferredPipeline& p) {
    std::ostringstream s;
    s << std::setprecision(9) << "[";
    const char* sep = "\n    ";
    if (const DirectionalLight& sun = p.light(); sun.enabled()) {
        s << sep << "{\"type\": \"directional\", \"direction\": " << json(glm::normalize(sun.direction))
          << ", \"color\": " << json(sun.color) << ", \"intensity\": " << sun.intensity
          << ", \"angular_diameter_degrees\": " << glm::degrees(sun.angularDiameter)
          << ", \"shadowed\": " << (p.lightShadowed(0) ? "true" : "false") << "}";
        sep = ",\n    ";
    }
    uint32_t index = p.light().enabled() ? 1u : 0u;
    for (const LocalLight& l : p.localLights()) {
        const bool spot = l.type == LocalLightType::Spot;
        s << sep << "{\"type\": " << (spot ? "\"spot\"" : "\"point\"") << ", \"position\": " << json(l.position);
        if (spot) s << ", \"direction\": " << json(glm::normalize(l.direction));
        s << ", \"color\": " << json(l.color) << ", \"intensity\": " << l.intensity << ", \"range\": " << l.range
          << ", \"radius\": " << l.radius;
        if (spot)
            s << ", \"inner_cone_angle\": " << l.innerConeAngle << ", \"outer_cone_angle\": " << l.outerConeAngle;
        s << ", \"shadowed\": " << (p.lightShadowed(index++) ? "true" : "false") << "}";
        sep = ",\n    ";
    }
    s << (p.lightCount() > 0 ? "\n  ]" : "]");
    return s.str();
}
}  // namespace

void writeDump(const std::filesystem::path& dir, const DemoFrame& f, const GpuContext& ctx,
               const DemoOptions& o) {
    createOutputDirectory("--dump-dir", dir);
    const DeferredPipeline& p = *f.pipeline;
    writePfm(dir / "position.pfm", p.readPositions());
    writePfm(dir / "normal.pfm", p.readNormals());
    // Light 0's visibility. Without the soft path readVisibility(0) is the sun's shadow factor
    // where there is a sun, and a lit image for a first local light PCF does not shadow (as
    // for a dark light 0, which no ray traced).
    writePng(dir / "shadow.png",
             p.lightCount() > 0 && (!p.localLightsShadowed() || !p.lightShadowed(0)) ? p.readVisibility(0)
                                                                                    : p.readShadowFactor());
    writePng(dir / "final.png", p.readFinal());
    for (uint32_t i = 0; i < p.lightCount(); ++i)
        writePng(dir / ("visibility_" + std::to_string(i) + ".png"), p.readVisibility(i));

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
    js << "  \"up\": " << (o.zUp ? "\"z\"" : "\"y\"") << ",\n";
    js << "  \"ignore_required\": " << (o.ignoreRequired ? "true" : "false") << ",\n";
    // The plane --ground auto added, in world space after scale/translate (the reference adds
    // the same one: scene/ground.h's addGroundPlane); null when none was.
    if (f.ground)
        js << "  \"ground\": {\"center\": " << json(f.ground->center) << ", \"half_size\": " << f.ground->halfSize
           << "},\n";
    else
        js << "  \"ground\": null,\n";
    // What final.png shows (--view), and how: a debug view is neither exposed nor anti-aliased.
    const bool finalView = p.settings().viewMode == VOLTEX_VIEW_FINAL;
    js << "  \"view\": " << quoted(std::string(viewModeName(p.settings().viewMode))) << ",\n";
    if (finalView) {
        const ExposureInfo e = p.readExposure();
        js << "  \"exposure\": {\"mode\": " << (e.automatic ? "\"auto\"" : "\"manual\"") << ", \"ev100\": " << e.ev100
           << ", \"average_luminance_nits\": " << e.averageLuminanceNits << "},\n";
    } else {
        js << "  \"exposure\": null,\n";
    }
    js << "  \"aa\": " << (p.fxaaActive() ? "\"fxaa\"" : "\"off\"") << ",\n";
    js << "  \"width\": " << o.width << ",\n  \"height\": " << o.height << ",\n";
    js << "  \"light_direction\": " << json(glm::normalize(p.light().direction)) << ",\n";
    js << "  \"lights\": " << lightsJson(p) << ",\n";
    // The rays traced per light per pixel this frame: --shadow-rays on the soft path, one for
    // the hard mask of a sun alone, none (the field left out) for PCF.
    if (p.settings().backend != ShadowBackend::Pcf) {
        js << "  \"shadow_rays\": " << (p.localLightsShadowed() ? p.settings().shadowRays : 1u) << ",\n";
        js << "  \"edge_fit\": " << (p.settings().edgeFit ? "true" : "false") << ",\n";
    }
    js << "  \"camera\": {\"eye\": " << json(p.camera().eye) << ", \"target\": " << json(p.camera().target)
       << ", \"up\": " << json(p.camera().up) << ", \"yfov_radians\": " << p.camera().yfov
       << ", \"projection\": "
       << (p.camera().projection == Projection::Orthographic ? "\"orthographic\"" : "\"perspective\"")
       << ", \"ymag\": " << p.camera().ymag << "},\n";
    js << "  \"triangles\": " << p.gpuScene().triangleCount() << ",\n";
    if (const RtAccelStats* a = p.accelStats()) {
        js << "  \"accel\": {\"blas_count\": " << a->blasCount << ", \"instances\": " << a->instanceCount
           << ", \"blas_bytes\": " << a->blasBytes << ", \"blas_compacted_bytes\": " << a->blasCompactedBytes
           << ", \"tlas_bytes\": " << a->tlasBytes << ", \"blas_build_ms\": " << a->blasBuildMs
           << ", \"blas_compact_ms\": " << a->blasCompactMs << ", \"tlas_build_ms\": " << a->tlasBuildMs
           << "},\n";
    }
    // The most pixels of any frame so far that left blended surfaces undrawn (the demo's
    // warning; 0 without a transparent pass).
    js << "  \"blended_pixels_dropped\": " << p.blendedPixelsDropped() << ",\n";
    js << "  \"ibl\": " << (p.ibl().enabled() ? "true" : "false") << ",\n";
    js << "  \"ssgi\": " << (p.settings().ssgi ? "true" : "false") << ",\n";
    if (p.ibl().enabled()) js << "  \"ibl_precompute_ms\": " << p.ibl().precomputeMs() << ",\n";
    js << "  \"gpu_ms\": {";
    for (size_t i = 0; i < f.timings.passes.size(); ++i)
        js << (i ? ", " : "") << quoted(f.timings.passes[i].first) << ": " << f.timings.passes[i].second;
    js << (f.timings.passes.empty() ? "" : ", ") << "\"frame\": " << f.timings.frameMs << "},\n";
    js << "  \"frames\": " << f.frames << ",\n";
    // The pose: the time, and the animation's index (a number: a name may be digits too) and
    // name where one was played; a scene with nodes but no animation is at rest.
    if (f.animation >= 0 || !f.scene.nodes.empty()) js << "  \"time\": " << f.time << ",\n";
    if (f.animation >= 0)
        js << "  \"animation\": " << f.animation << ",\n  \"animation_name\": "
           << quoted(f.scene.animations[size_t(f.animation)].name) << ",\n";
    js << "  \"median_frame_ms\": " << f.medianFrameMs << "\n";
    js << "}\n";
    if (!js) throw UserError((dir / "info.json").string() + ": cannot write");
}

int runReportingErrors(std::ostream& err, const std::function<int()>& body) {
    try {
        return body();
    } catch (const UserError& e) {
        err << "error: " << messageLine(e.what(), 1000) << "\n";
        return e.exitCode;
    } catch (const std::exception& e) {  // SceneError, VulkanError, I/O
        err << "error: " << messageLine(e.what(), 1000) << "\n";
        return 1;
    }
}

int validationExitCode(const GpuContext& ctx, std::ostream& err) {
    if (!ctx.validationEnabled() || ctx.validationCounters().total() == 0) return 0;
    err << "error: " << ctx.validationCounters().errors << " validation errors and "
        << ctx.validationCounters().warnings << " warnings\n";
    return 3;
}

std::vector<std::string> demoIgnoredOptions(const DemoOptions& o, const DemoFrame& f) {
    std::vector<std::string> w;
    if (o.lightRadius && f.scene.localLights.empty())
        w.push_back("--light-radius: " + o.scene + " has no point or spot lights; it changes nothing");
    if (o.time != 0.0f && f.scene.animations.empty())
        w.push_back("--time: " + o.scene + " has no animation; it changes nothing");
    if (o.shadowMapSizeGiven && f.choice.backend != ShadowBackend::Pcf)
        w.push_back("--shadow-map-size: the " + std::string(backendName(f.choice.backend)) +
                    " backend renders no shadow map; it changes nothing");
    // f.scene is the scene as drawn: --sun-intensity may have given it a sun, --light-radius
    // its lights a size.
    const DirectionalLight& sun = f.scene.light;
    if (o.lightDir && !sun.enabled())
        w.push_back("--light-dir: " + o.scene + " has no sun; it changes nothing");
    if (o.sunAngle && !sun.enabled())
        w.push_back("--sun-angle: " + o.scene + " has no sun; it changes nothing");
    if (o.shadowRays > 1 && f.choice.backend == ShadowBackend::Pcf) {
        w.push_back("--shadow-rays: the pcf backend traces no rays; it changes nothing");
    } else if (o.shadowRays > 1) {
        // Every ray towards a point light or a sun of angle 0 takes the same path.
        bool sized = sun.enabled() && sun.angularDiameter > 0.0f;
        for (const LocalLight& l : f.scene.localLights) sized = sized || l.radius > 0.0f;
        if (!sized)
            w.push_back("--shadow-rays: no light of " + o.scene +
                        " has a size (the sun's angle and every point or spot light's radius are 0), so "
                        "every ray finds the same shadow; it changes nothing");
    }
    if (o.edgeFit && f.choice.backend == ShadowBackend::Pcf)
        w.push_back("--edge-fit: the pcf backend has no shadow denoiser; it changes nothing");
    else if (o.edgeFit && o.shadowRays > 1)
        w.push_back("--edge-fit: the fit reads one ray per light per pixel, not --shadow-rays " +
                    std::to_string(o.shadowRays) + "; it changes nothing");
    return w;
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
        const std::filesystem::path outPath(o.out);
        prepareOutputFile("--out", outPath);  // before the frames: a bad path costs no render
        if (!o.dumpDir.empty() && o.dumpDir.find('%') == std::string::npos) createOutputDirectory("--dump-dir", o.dumpDir);
        DemoFrame f = renderDemoFrame(ctx, o);
        writePng(outPath, f.pipeline->readFinal());
        const bool perFrameDump = o.dumpDir.find('%') != std::string::npos;  // written per frame
        if (!o.dumpDir.empty() && !perFrameDump) writeDump(o.dumpDir, f, ctx, o);

        out << "wrote " << outPath.string() << " (" << o.width << "x" << o.height << ")\n";
        out << "gpu: " << ctx.deviceName() << " [" << ctx.driverInfo() << "]\n";
        out << "shadows: " << backendName(f.choice.backend) << " (" << f.choice.reason << ")\n";
        if (f.scene.hasCamera)
            for (const std::string& w : cameraWarnings(f.scene.camera, f.scene.bounds(), o.width, o.height))
                err << "warning: " << o.scene << ": " << w << "\n";
        if (const std::string w = unshadowedLights(f.choice.backend, f.scene.localLights.size()); !w.empty())
            err << "warning: " << w << "\n";
        if (const std::string w = droppedBlendedLayersWarning(f.pipeline->blendedPixelsDropped()); !w.empty())
            err << "warning: " << w << "\n";
        for (const std::string& w : demoIgnoredOptions(o, f)) err << "warning: " << w << "\n";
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
