#include "bench/dynamic.h"

#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <iomanip>

#include <glm/gtc/matrix_transform.hpp>

#include "bench/report.h"
#include "renderer/deferred_pipeline.h"
#include "scene/animation.h"

namespace voltex::bench {

namespace {


Mesh cube() {
    Mesh m;
    for (int f = 0; f < 6; ++f) {
        const int axis = f / 2;
        const float s = (f % 2) ? 1.0f : -1.0f;
        glm::vec3 n(0.0f), u(0.0f), v(0.0f);
        n[axis] = s;
        u[(axis + 1) % 3] = 1.0f;
        v[(axis + 2) % 3] = s;
        const uint32_t base = uint32_t(m.vertices.size());
        for (int c = 0; c < 4; ++c) {
            const glm::vec3 p = 0.5f * (n + ((c & 1) ? u : -u) + ((c & 2) ? v : -v));
            m.vertices.push_back({p, n, {}});
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 3, base, base + 3, base + 2});
    }
    return m;
}

Mesh ground(float half) {
    Mesh m;
    m.vertices = {{{-half, 0, -half}, {0, 1, 0}, {}}, {{half, 0, -half}, {0, 1, 0}, {}},
                  {{half, 0, half}, {0, 1, 0}, {}}, {{-half, 0, half}, {0, 1, 0}, {}}};
    m.indices = {0, 2, 1, 0, 3, 2};
    return m;
}

// A grid of cubes on a ground plane, seen from above at an angle.
Scene instanceScene(uint32_t count) {
    Scene s;
    s.name = "instances" + std::to_string(count);
    // The hard sun: the spec's one-ray pass (rt_shadow) is what the refit-quality and
    // TLAS columns time; the default 0.53-degree sun would run the soft pass instead.
    s.light.angularDiameter = 0.0f;
    s.materials.push_back({});
    const uint32_t side = uint32_t(std::ceil(std::sqrt(double(count))));
    const float spacing = 2.0f, half = side * spacing * 0.5f + 2.0f;
    s.meshes.push_back(ground(half));
    s.meshes.push_back(cube());
    s.instances.push_back({0, glm::mat4(1.0f)});
    for (uint32_t i = 0; i < count; ++i) {
        const glm::vec3 p((float(i % side) - side * 0.5f) * spacing, 0.5f, (float(i / side) - side * 0.5f) * spacing);
        s.instances.push_back({1, glm::translate(glm::mat4(1.0f), p)});
    }
    s.camera.target = glm::vec3(0.0f);
    s.camera.eye = glm::vec3(0.0f, half * 1.2f, half * 1.4f);
    s.light.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.3f));
    return s;
}

// A vertical sheet of about `triangles` triangles skinned to two joints, bending about z.
Scene skinnedScene(uint32_t triangles) {
    Scene s;
    s.name = "skinned" + std::to_string(triangles);
    s.light.angularDiameter = 0.0f;  // the hard pass, as in instanceScene
    s.materials.push_back({});
    s.meshes.push_back(ground(6.0f));
    s.instances.push_back({0, glm::mat4(1.0f)});
    const uint32_t n = uint32_t(std::sqrt(triangles / 2.0)) + 1;  // n x n quads
    Mesh sheet;
    MeshDeformation& d = sheet.deformation;
    for (uint32_t y = 0; y <= n; ++y)
        for (uint32_t x = 0; x <= n; ++x) {
            const glm::vec3 p(-1.0f + 2.0f * x / n, 4.0f * y / n, 0.0f);
            sheet.vertices.push_back({p, {0, 0, 1}, {}});
            const float w = std::clamp((p.y - 1.5f) / 1.0f, 0.0f, 1.0f);  // blend around 2 m
            d.joints.push_back({0, 1, 0, 0});
            d.weights.push_back({1.0f - w, w, 0.0f, 0.0f});
        }
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x) {
            const uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, e = c + 1;
            sheet.indices.insert(sheet.indices.end(), {a, b, e, a, e, c});
        }
    s.meshes.push_back(std::move(sheet));
    // Joint 0 at the origin, joint 1 at 2 m bending; the sheet's own node carries the skin.
    s.nodes.push_back(Node{-1, 0});
    Node j1{0, 1};
    j1.translation = {0.0f, 2.0f, 0.0f};
    s.nodes.push_back(j1);
    s.nodes.push_back(Node{-1, 2});
    s.skins.push_back({{0, 1}, {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -2.0f, 0.0f))}});
    s.instances.push_back({1, glm::mat4(1.0f), 2, 0});
    Animation walk;
    walk.name = "bend";
    AnimationSampler sampler;
    sampler.components = 4;
    for (int k = 0; k <= 4; ++k) {
        sampler.times.push_back(float(k));
        const glm::quat q = glm::angleAxis(glm::radians(k % 2 ? 60.0f : -60.0f), glm::vec3(0, 0, 1));
        sampler.values.insert(sampler.values.end(), {q.x, q.y, q.z, q.w});
    }
    walk.samplers.push_back(sampler);
    walk.channels.push_back({1, AnimationPath::Rotation, 0});
    walk.duration = 4.0f;
    s.animations.push_back(walk);
    s.camera.eye = glm::vec3(0.0f, 4.0f, 9.0f);
    s.camera.target = glm::vec3(0.0f, 2.0f, 0.0f);
    s.light.direction = glm::normalize(glm::vec3(-0.6f, -0.8f, -0.5f));
    return s;
}

struct Measured {
    std::vector<std::pair<std::string, std::vector<double>>> passes;
    void add(const FrameTimings& t) {
        for (const auto& [name, ms] : t.passes) {
            auto it = std::find_if(passes.begin(), passes.end(), [&](const auto& p) { return p.first == name; });
            if (it == passes.end()) passes.push_back({name, {ms}});
            else it->second.push_back(ms);
        }
    }
    double get(const std::string& name) const {
        for (const auto& [n, v] : passes)
            if (n == name) return summarize(v).median;  // as every table of the bench takes it
        return 0.0;
    }
};

// A pass the table needs but the frame did not run is a bench bug, not a 0 ms result.
double requirePass(const Measured& m, const std::string& name) {
    const double ms = m.get(name);
    if (ms <= 0.0) throw std::logic_error("voltex_bench --dynamic: the frame ran no " + name + " pass");
    return ms;
}

RenderSettings settingsFor(const DynamicOptions& o) {
    RenderSettings rs;
    rs.width = o.width;
    rs.height = o.height;
    rs.backend = o.backend;
    return rs;
}

}  // namespace

void runDynamicBench(const GpuContext& ctx, const DynamicOptions& o, std::ostream& out) {
    out << std::fixed << std::setprecision(3);
    out << "voltex_bench --dynamic: " << ctx.deviceName() << ", " << backendName(o.backend) << ", " << o.width << "x"
        << o.height << ", median of " << o.frames << " frames, GPU ms per frame\n";
    out << "TLAS       instances   rebuild   update   rt_shadow(rebuild)  rt_shadow(update)\n";
    for (uint32_t count : o.instanceCounts) {
        const Scene scene = instanceScene(count);
        double ms[2] = {}, rt[2] = {};
        for (int update = 0; update < 2; ++update) {
            RenderSettings rs = settingsFor(o);
            rs.tlasUpdates = update != 0;
            DeferredPipeline p(ctx, scene, rs);
            Measured m;
            for (uint32_t f = 0; f < o.frames; ++f) {
                SceneUpdate u;  // every cube bobs and turns: all instances move every frame
                for (uint32_t i = 1; i < scene.instances.size(); ++i) {
                    const float phase = 0.3f * f + 0.1f * i;
                    u.instanceTransforms.push_back(
                        {i, scene.instances[i].transform * glm::translate(glm::mat4(1.0f), glm::vec3(0, 0.3f * std::sin(phase), 0)) *
                                glm::rotate(glm::mat4(1.0f), phase, glm::vec3(0, 1, 0))});
                }
                p.update(u);
                p.submitFrame();
                for (const FrameTimings& t : p.takeCompletedTimings()) m.add(t);
            }
            p.finish();
            for (const FrameTimings& t : p.takeCompletedTimings()) m.add(t);
            ms[update] = m.get(update ? "tlas_update" : "tlas_build");
            rt[update] = requirePass(m, "rt_shadow");
        }
        out << "           " << std::setw(9) << count << std::setw(10) << ms[0] << std::setw(9) << ms[1] << std::setw(20)
            << rt[0] << std::setw(19) << rt[1] << std::endl;  // each row as soon as it is measured
    }

    // The refit mode's first frame builds the BLAS (there is nothing to refit), so it renders
    // one frame more than the refits it reports.
    const uint32_t refitFrames = std::max(o.frames, o.refits + 1);
    out << "BLAS       triangles  skinning   refit   rebuild   rt_shadow: after " << refitFrames - 1
        << " refits / after a rebuild (same pose)\n";
    for (uint32_t triangles : o.skinnedTriangles) {
        const Scene scene = skinnedScene(triangles);
        const int anim = 0;
        double refit = 0, rebuild = 0, skinning = 0, rtRefit = 0, rtRebuilt = 0;
        for (int mode = 0; mode < 2; ++mode) {  // 0: refit every frame, 1: rebuild every frame
            RenderSettings rs = settingsFor(o);
            rs.animation = anim;
            rs.blasRebuildInterval = mode == 0 ? 1000000 : 1;
            DeferredPipeline p(ctx, scene, rs);
            Measured m;
            const uint32_t frames = mode == 0 ? refitFrames : o.frames;
            for (uint32_t f = 0; f < frames; ++f) {
                SceneUpdate u;
                u.pose = evaluatePose(scene, anim, 0.05f * float(f + 1));
                p.update(u);
                p.submitFrame();
                for (const FrameTimings& t : p.takeCompletedTimings()) m.add(t);
            }
            p.finish();
            for (const FrameTimings& t : p.takeCompletedTimings()) m.add(t);
            if (mode == 0) {
                refit = m.get("blas_refit");
                skinning = m.get("skinning");
                // The trace after the last refit, then the same pose right after a rebuild.
                Measured last;
                last.add(p.renderFrame());
                rtRefit = requirePass(last, "rt_shadow");
                p.requestBlasRebuild();
                Measured rebuilt;
                rebuilt.add(p.renderFrame());
                rtRebuilt = requirePass(rebuilt, "rt_shadow");
            } else {
                rebuild = m.get("blas_rebuild");
            }
        }
        out << "           " << std::setw(9) << triangles << std::setw(10) << skinning << std::setw(8) << refit
            << std::setw(10) << rebuild << std::setw(12) << rtRefit << " / " << rtRebuilt << " ("
            << std::setprecision(2) << (rtRebuilt > 0 ? rtRefit / rtRebuilt : 0.0) << "x)" << std::setprecision(3)
            << std::endl;
    }
}

}  // namespace voltex::bench
