// SSGI on scenes built in code, through the real DeferredPipeline (lavapipe, validation on):
// ambient occlusion in an inside corner, colour bleeding from a lit wall, independence from
// the scene's scale, and the cost at 1280x720.
#include <cmath>
#include <iostream>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test_support.h"
#include "renderer/ssgi_pass.h"
#include "shaders/shared/frame.h"

namespace voltex {
namespace {

void addQuadGrid(Mesh& m, glm::vec3 origin, glm::vec3 u, glm::vec3 v, int n) {
    const glm::vec3 normal = glm::normalize(glm::cross(u, v));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            glm::vec3 o = origin + u * (float(i) / n) + v * (float(j) / n);
            glm::vec3 du = u / float(n), dv = v / float(n);
            uint32_t b = uint32_t(m.vertices.size());
            m.vertices.push_back({o, normal, {0, 0}});
            m.vertices.push_back({o + du, normal, {1, 0}});
            m.vertices.push_back({o + du + dv, normal, {1, 1}});
            m.vertices.push_back({o + dv, normal, {0, 1}});
            m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
        }
}

// A floor (x, z in [0, 8]) and two walls meeting along the y axis: the inside corner of a
// room. The x = 0 wall is red, the rest light grey; the sun shines onto the red wall.
Scene makeCornerScene() {
    Scene s;
    s.name = "corner";
    Material grey;
    grey.baseColorFactor = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    grey.roughness = 0.9f;
    Material red = grey;
    red.baseColorFactor = glm::vec4(0.9f, 0.1f, 0.1f, 1.0f);
    s.materials = {grey, red};
    Mesh floor, wallX, wallZ;
    addQuadGrid(floor, {0, 0, 8}, {8, 0, 0}, {0, 0, -8}, 8);  // normal +y
    addQuadGrid(wallX, {0, 0, 0}, {0, 0, 8}, {0, 3, 0}, 8);   // x = 0, normal +x
    addQuadGrid(wallZ, {0, 0, 0}, {0, 3, 0}, {8, 0, 0}, 8);   // z = 0, normal +z
    wallX.material = 1;
    for (Mesh* m : {&floor, &wallX, &wallZ}) s.meshes.push_back(std::move(*m));
    for (uint32_t i = 0; i < 3; ++i) s.instances.push_back({i, glm::mat4(1.0f)});
    s.camera.eye = {9.0f, 5.0f, 9.0f};
    s.camera.target = {1.8f, 0.3f, 1.8f};
    s.hasCamera = true;
    s.light.direction = glm::normalize(glm::vec3(-1.0f, -0.8f, -0.25f));  // lights the x = 0 wall
    s.light.intensity = 30000.0f;  // lux: 3 in the renderer's units (shaders/shared/exposure.h)
    s.hasLight = true;
    return s;
}

// The AO the trace estimates, computed exactly: the cosine-weighted fraction of the
// hemisphere of a floor point at (dx, 0, dz) whose rays hit one of the walls x = 0 (if dx is
// finite) or z = 0 within `radius` (the SSGI search radius) and below the walls' 3 m top.
double analyticAo(double dx, double dz, double radius) {
    const int n = 600;
    double open = 0.0;
    for (int i = 0; i < n; ++i) {
        const double u = (i + 0.5) / n, sinT = std::sqrt(u), cosT = std::sqrt(1.0 - u);  // cosine-weighted
        for (int j = 0; j < n; ++j) {
            const double phi = (j + 0.5) / n * 2.0 * 3.14159265358979;
            const glm::dvec3 w{sinT * std::cos(phi), cosT, sinT * std::sin(phi)};
            bool hit = false;
            if (w.x < 0.0) hit |= -dx / w.x <= radius && w.y * (-dx / w.x) <= 3.0;
            if (w.z < 0.0) hit |= -dz / w.z <= radius && w.y * (-dz / w.z) <= 3.0;
            open += hit ? 0.0 : 1.0;
        }
    }
    return open / (double(n) * n);
}

struct Frame {
    std::unique_ptr<DeferredPipeline> pipeline;
    std::vector<glm::vec4> hdr;
    FrameTimings timings;
};

// Renders one frame and keeps its HDR image; the tonemapped frame goes to the test output
// directory as NAME.png for a human to look at.
Frame render(const GpuContext& ctx, const Scene& scene, uint32_t viewMode, const std::string& name,
             uint32_t w = 320, uint32_t h = 240) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.backend = ShadowBackend::Pcf;
    rs.viewMode = viewMode;
    rs.ssgi = true;
    Frame f;
    f.pipeline = std::make_unique<DeferredPipeline>(ctx, scene, rs);
    f.timings = f.pipeline->renderFrame();
    f.hdr = f.pipeline->readHdr();
    writePng(test::outputDir("ssgi") / (name + ".png"), f.pipeline->readFinal());
    return f;
}

// The HDR texel a world point projects to.
glm::vec4 at(const Frame& f, const glm::vec3& world) {
    glm::vec4 clip = f.pipeline->viewProjection() * glm::vec4(world, 1.0f);
    glm::vec2 ndc = glm::vec2(clip) / clip.w;
    const uint32_t w = f.pipeline->settings().width, h = f.pipeline->settings().height;
    glm::ivec2 px = glm::ivec2((ndc * 0.5f + 0.5f) * glm::vec2(w, h));
    EXPECT_TRUE(px.x >= 0 && px.y >= 0 && px.x < int(w) && px.y < int(h)) << "off screen";
    px = glm::clamp(px, glm::ivec2(0), glm::ivec2(w - 1, h - 1));
    return f.hdr[size_t(px.y) * w + px.x];
}

TEST(Ssgi, InsideCornerIsOccludedAndOpenFloorIsNot) {
    auto ctx = test::makeContext();
    Scene scene = makeCornerScene();
    render(*ctx, scene, VOLTEX_VIEW_FINAL, "corner_final", 640, 480);
    Frame f = render(*ctx, scene, VOLTEX_VIEW_AO, "corner_ao", 640, 480);
    const float corner = at(f, {0.12f, 0.0f, 0.12f}).r;  // floor, 12 cm from both walls
    const float edge = at(f, {0.12f, 0.0f, 3.0f}).r;     // floor, 12 cm from one wall
    const float open = at(f, {5.0f, 0.0f, 5.0f}).r;      // floor, metres from any wall
    const float wall = at(f, {0.0f, 1.5f, 4.0f}).r;      // middle of the red wall
    std::cout << "[ ao ] corner " << corner << ", wall edge " << edge << ", open floor " << open
              << ", mid wall " << wall << "\n";
    EXPECT_GT(open, 0.97f);
    EXPECT_GT(wall, 0.95f);
    EXPECT_LT(edge, open - 0.2f);
    EXPECT_LT(corner, edge - 0.1f) << "two walls occlude more than one";

    // Against the exact radius-limited AO of the same geometry (the trace's own definition
    // of occlusion: a hit within the search radius), along the floor away from the walls.
    const double radius = SsgiSettings{}.radius * scene.bounds().radius();
    for (float d : {0.12f, 0.2f, 0.3f, 0.45f}) {
        const double exactCorner = analyticAo(d, d, radius), exactEdge = analyticAo(d, 1e9, radius);
        const float gotCorner = at(f, {d, 0.0f, d}).r, gotEdge = at(f, {d, 0.0f, 3.0f}).r;
        std::cout << "[ ao profile ] " << d << " m from the walls: corner " << gotCorner << " (exact " << exactCorner
                  << "), one wall " << gotEdge << " (exact " << exactEdge << ")\n";
        EXPECT_NEAR(gotCorner, exactCorner, 0.12) << d;
        EXPECT_NEAR(gotEdge, exactEdge, 0.12) << d;
    }
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Ssgi, LitRedWallBleedsRedOntoTheFloor) {
    auto ctx = test::makeContext();
    Scene scene = makeCornerScene();
    Frame f = render(*ctx, scene, VOLTEX_VIEW_SSGI, "corner_indirect");
    const glm::vec3 nearWall = at(f, {0.15f, 0.0f, 4.0f});
    const glm::vec3 open = at(f, {5.0f, 0.0f, 5.0f});
    std::cout << "[ indirect ] floor by the red wall (" << nearWall.r << ", " << nearWall.g << ", " << nearWall.b
              << "), open floor (" << open.r << ", " << open.g << ", " << open.b << ")\n";
    EXPECT_GT(nearWall.r, 0.02f);
    EXPECT_GT(nearWall.r, 3.0f * nearWall.g) << "the bounce off a red wall is red";
    EXPECT_LT(glm::length(open), 0.01f);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// The first bounce counts point and spot lights as the sun (until 2026-12-22 the sun alone: a
// room lit by lamps had no indirect light at all). The corner's sun, replaced by a point light
// 200 m away in the sun's direction whose irradiance there is the sun's (I = E d^2 candela;
// the 8 m wall is within +-4% of that distance), bounces the same red light onto the floor.
TEST(Ssgi, APointLightBouncesLikeTheSunItReplaces) {
    auto ctx = test::makeContext();
    const Scene sunScene = makeCornerScene();
    Scene lampScene = sunScene;
    lampScene.light.intensity = 0.0f;
    const float distance = 200.0f;
    LocalLight lamp;
    lamp.type = LocalLightType::Point;
    lamp.position = glm::vec3(0.0f, 1.5f, 4.0f) - sunScene.light.direction * distance;
    lamp.intensity = sunScene.light.intensity * distance * distance;
    lampScene.localLights.push_back(lamp);
    Frame sun = render(*ctx, sunScene, VOLTEX_VIEW_SSGI, "corner_indirect_sun");
    Frame point = render(*ctx, lampScene, VOLTEX_VIEW_SSGI, "corner_indirect_point");
    const glm::vec3 bySun = at(sun, {0.15f, 0.0f, 4.0f}), byPoint = at(point, {0.15f, 0.0f, 4.0f});
    std::cout << "[ indirect ] floor by the red wall: sun (" << bySun.r << ", " << bySun.g << ", " << bySun.b
              << "), point light (" << byPoint.r << ", " << byPoint.g << ", " << byPoint.b << ")\n";
    EXPECT_GT(bySun.r, 0.02f);
    EXPECT_NEAR(byPoint.r, bySun.r, 0.1f * bySun.r);
    EXPECT_GT(byPoint.r, 3.0f * byPoint.g) << "the bounce off a red wall is red";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Ssgi, ResultDoesNotDependOnTheSceneScale) {
    auto ctx = test::makeContext();
    const Scene base = makeCornerScene();
    Frame reference = render(*ctx, base, VOLTEX_VIEW_AO, "scale_1");
    for (float scale : {0.01f, 100.0f}) {
        Scene scaled = base;
        transformScene(scaled, scale, glm::vec3(0.0f));
        Frame f = render(*ctx, scaled, VOLTEX_VIEW_AO, "scale_" + std::to_string(scale));
        double sum = 0.0;
        size_t n = 0, off = 0;
        for (size_t i = 0; i < f.hdr.size(); ++i) {
            const float d = std::abs(f.hdr[i].r - reference.hdr[i].r);
            sum += d;
            off += d > 0.05f;
            ++n;
        }
        std::cout << "[ scale " << scale << " ] mean |AO - AO(1x)| " << sum / n << ", pixels off by > 0.05: " << off
                  << " of " << n << "\n";
        EXPECT_LT(sum / n, 0.002);
        EXPECT_LT(off, n / 500);
        EXPECT_NEAR(at(f, glm::vec3(0.12f, 0.0f, 0.12f) * scale).r, at(reference, {0.12f, 0.0f, 0.12f}).r, 0.02f);
    }
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// Not a pass/fail gate (CI machines differ): prints what docs/ibl_ssgi.md records. The
// first frame pays lavapipe's shader JIT; the next ones are the steady state.
TEST(Ssgi, CostAt720pOnTheDefaultScene) {
    auto ctx = test::makeContext();
    DemoOptions o = test::options("builtin:default", ShadowMode::Auto, 1280, 720);
    o.ssgi = true;
    o.ibl = true;
    DemoFrame f = renderDemoFrame(*ctx, o);
    double steady = 1e30, steadyFrame = 1e30;
    for (int k = 0; k < 3; ++k) {
        FrameTimings t = f.pipeline->renderFrame();
        if (t.get("ssgi") < steady) steady = t.get("ssgi"), steadyFrame = t.frameMs;
    }
    std::cout << "[ timing ] " << ctx->deviceName() << " 1280x720, shadows " << backendName(f.choice.backend)
              << ": ssgi " << f.timings.get("ssgi") << " ms in the first frame (of " << f.timings.frameMs
              << "), " << steady << " ms steady (of " << steadyFrame << "); ibl precompute "
              << f.pipeline->ibl().precomputeMs() << " ms\n";
    EXPECT_GT(steady, 0.0);
    RecordProperty("ssgi_ms", std::to_string(steady));
    EXPECT_VALIDATION_CLEAN(*ctx);
}

}  // namespace
}  // namespace voltex
