// The transparent pass (renderer/transparent_pass.h): glTF BLEND surfaces composited over the
// lit deferred image, nearest first, with ray-traced shadows -- in both RT variants.
//
// Each expectation comes from renders that do not use the pass: the same blended quad drawn
// OPAQUE (the G-buffer path, whose lighting and RT shadows the other suites check against
// Embree) and the scene without it. With coverage alpha a, the "over" operator must give
//   composite = a * (the quad lit as an opaque surface) + (1 - a) * (what lies behind),
// so a mismatch in shading, shadows, sorting or compositing shows as a number, not a look.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test_support.h"
#include "renderer/deferred_pipeline.h"
#include "shaders/shared/frame.h"
#include "shaders/shared/transparent.h"

namespace voltex {
namespace {

constexpr uint32_t kSize = 64;

// A square of half-size h in the plane z, facing +Z (counter-clockwise seen from +Z); uv (0, 0)
// at its top-left corner.
Mesh square(float h, float z) {
    Mesh m;
    m.name = "square";
    const glm::vec3 n(0, 0, 1);
    m.vertices = {{{-h, -h, z}, n, {0, 1}}, {{h, -h, z}, n, {1, 1}}, {{h, h, z}, n, {1, 0}}, {{-h, h, z}, n, {0, 0}}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

Material colour(glm::vec4 c, AlphaMode mode = AlphaMode::Opaque) {
    Material m;
    m.baseColorFactor = c;
    m.roughness = 0.6f;
    m.metallic = 0.0f;
    m.alphaMode = mode;
    return m;
}

// A white wall at z = -1 filling the view, the camera at +Z, the sun straight down the view
// (hard, so that both paths trace one ray along the same direction) and a point light.
Scene wallScene() {
    Scene s;
    s.name = "transparency";
    s.meshes.push_back(square(4.0f, -1.0f));
    s.materials.push_back(colour({0.8f, 0.8f, 0.8f, 1.0f}));
    s.meshes.back().material = 0;
    s.instances.push_back({0, glm::mat4(1.0f)});
    s.camera.eye = {0, 0, 2.5f};
    s.camera.target = {0, 0, 0};
    s.camera.yfov = glm::radians(50.0f);
    s.hasCamera = true;
    s.light.direction = glm::normalize(glm::vec3(0.2f, -0.3f, -1.0f));
    s.light.angularDiameter = 0.0f;
    s.hasLight = true;
    LocalLight point;
    point.position = {1.5f, 1.0f, 2.0f};
    point.color = {1.0f, 0.9f, 0.7f};
    point.intensity = 40000.0f;
    s.localLights.push_back(point);
    return s;
}

// Adds a square of material `m` (its own mesh) to the scene; returns its instance index.
uint32_t addSquare(Scene& s, float h, float z, const Material& m, const glm::mat4& transform = glm::mat4(1.0f)) {
    s.materials.push_back(m);
    s.meshes.push_back(square(h, z));
    s.meshes.back().material = uint32_t(s.materials.size() - 1);
    s.instances.push_back({uint32_t(s.meshes.size() - 1), transform});
    return uint32_t(s.instances.size() - 1);
}

struct Render {
    std::vector<glm::vec4> hdr;
    ImageRgb32f positions;
    FrameTimings timings;
    glm::vec3 at(glm::ivec2 p) const { return glm::vec3(hdr[size_t(p.y) * kSize + size_t(p.x)]); }
    float depthZ(glm::ivec2 p) const { return positions.pixels[size_t(p.y) * kSize + size_t(p.x)].z; }
};

Render render(const GpuContext& ctx, const Scene& scene, ShadowBackend backend) {
    RenderSettings rs;
    rs.width = rs.height = kSize;
    rs.backend = backend;
    DeferredPipeline p(ctx, scene, rs);
    const FrameTimings t = p.renderFrame();
    return {p.readHdr(), p.readPositions(), t};
}

// The pixel whose centre sees world point (x, y) of the plane z = 0.
glm::ivec2 pixelAt(float x, float y) {
    const float half = 2.5f * std::tan(glm::radians(25.0f));
    return {int((x / half + 1.0f) * 0.5f * kSize), int((-y / half + 1.0f) * 0.5f * kSize)};
}

void expectNear(glm::vec3 got, glm::vec3 want, float relative, const std::string& what) {
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(got[c], want[c], relative * std::max(want[c], 1e-3f) + 1e-4f) << what << ", channel " << c;
}

class Transparency : public ::testing::TestWithParam<ShadowBackend> {};

TEST_P(Transparency, CompositesOverTheLitImageAsCoverage) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    Scene behind = wallScene();
    Scene glass = behind, solid = behind;
    const float alpha = 0.4f;
    addSquare(glass, 1.0f, 0.0f, colour({0.9f, 0.2f, 0.1f, alpha}, AlphaMode::Blend));
    addSquare(solid, 1.0f, 0.0f, colour({0.9f, 0.2f, 0.1f, 1.0f}));

    const Render g = render(*ctx, glass, GetParam()), o = render(*ctx, solid, GetParam()), b = render(*ctx, behind, GetParam());
    EXPECT_GT(g.timings.get("transparent"), 0.0) << "the pass ran";
    EXPECT_EQ(o.timings.get("transparent"), 0.0) << "no blended material, no pass";
    for (glm::vec2 xy : {glm::vec2(0, 0), glm::vec2(-0.6f, 0.5f), glm::vec2(0.6f, -0.6f)}) {
        const glm::ivec2 px = pixelAt(xy.x, xy.y);
        const std::string where = "at " + std::to_string(xy.x) + "," + std::to_string(xy.y);
        // The G-buffer holds the wall behind the glass: blended surfaces are not in it.
        EXPECT_NEAR(g.depthZ(px), -1.0f, 1e-3f) << where;
        EXPECT_NEAR(o.depthZ(px), 0.0f, 1e-3f) << where;
        expectNear(g.at(px), alpha * o.at(px) + (1.0f - alpha) * b.at(px), 0.01f, "composite " + where);
    }
    // Outside the glass the frame is the one without it.
    const glm::ivec2 out = pixelAt(1.1f, 0.0f);
    expectNear(g.at(out), b.at(out), 1e-4f, "beside the glass");
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST_P(Transparency, LayersAreSortedByDistanceNotByDrawOrder) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    // Both below the 0.5 at which blended surfaces cast shadows: what each layer receives is
    // then what it receives in the single-square renders the expectation is built from.
    const Material red = colour({0.9f, 0.1f, 0.1f, 0.45f}, AlphaMode::Blend);
    const Material blue = colour({0.1f, 0.2f, 0.9f, 0.4f}, AlphaMode::Blend);
    Scene nearFirst = wallScene(), farFirst = wallScene();
    addSquare(nearFirst, 1.0f, 0.3f, red);  // nearer the camera
    addSquare(nearFirst, 1.0f, 0.0f, blue);
    addSquare(farFirst, 1.0f, 0.0f, blue);
    addSquare(farFirst, 1.0f, 0.3f, red);
    Scene redSolid = wallScene(), blueSolid = wallScene();
    Material r = red, bl = blue;
    r.alphaMode = bl.alphaMode = AlphaMode::Opaque;
    r.baseColorFactor.a = bl.baseColorFactor.a = 1.0f;
    addSquare(redSolid, 1.0f, 0.3f, r);
    addSquare(blueSolid, 1.0f, 0.0f, bl);

    const ShadowBackend be = GetParam();
    const Render a = render(*ctx, nearFirst, be), z = render(*ctx, farFirst, be);
    const Render rs = render(*ctx, redSolid, be), bs = render(*ctx, blueSolid, be), wall = render(*ctx, wallScene(), be);
    const glm::ivec2 px = pixelAt(0.1f, -0.1f);
    expectNear(a.at(px), z.at(px), 1e-4f, "the draw order does not matter");
    // Red over (blue over the wall).
    const glm::vec3 want = 0.45f * rs.at(px) + 0.55f * (0.4f * bs.at(px) + 0.6f * wall.at(px));
    expectNear(a.at(px), want, 0.01f, "red over blue over the wall");
    // The reverse order would give a clearly different colour: the test can tell.
    const glm::vec3 wrong = 0.4f * bs.at(px) + 0.6f * (0.45f * rs.at(px) + 0.55f * wall.at(px));
    EXPECT_GT(glm::length(want - wrong), 0.1f * glm::length(want));
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST_P(Transparency, BlendedSurfacesReceiveRayTracedShadows) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    // An occluder between the sun and the left half of the glass, turned away from the camera:
    // single-sided, so the G-buffer culls it, while shadow rays see both faces.
    Scene glass = wallScene(), solid = wallScene();
    glass.localLights.clear();
    solid.localLights.clear();
    glass.light.direction = solid.light.direction = glm::vec3(0, 0, -1);
    Material occluder = colour({0.5f, 0.5f, 0.5f, 1.0f});
    occluder.doubleSided = false;
    const glm::mat4 away = glm::translate(glm::mat4(1.0f), {-0.75f, 0, 1.0f}) *
                           glm::rotate(glm::mat4(1.0f), glm::pi<float>(), glm::vec3(0, 1, 0));
    Mesh strip = square(1.0f, 0.0f);
    for (Vertex& v : strip.vertices) v.position.x *= 0.75f;
    for (Scene* s : {&glass, &solid}) {
        s->materials.push_back(occluder);
        strip.material = uint32_t(s->materials.size() - 1);
        s->meshes.push_back(strip);
        s->instances.push_back({uint32_t(s->meshes.size() - 1), away});
    }
    const float alpha = 0.3f;  // below the 0.5 shadow threshold: the glass casts no shadow itself
    addSquare(glass, 1.0f, 0.0f, colour({0.2f, 0.9f, 0.3f, alpha}, AlphaMode::Blend));
    addSquare(solid, 1.0f, 0.0f, colour({0.2f, 0.9f, 0.3f, 1.0f}));
    Scene wall = solid;
    wall.instances.pop_back();

    const ShadowBackend be = GetParam();
    const Render g = render(*ctx, glass, be), o = render(*ctx, solid, be), w = render(*ctx, wall, be);
    const glm::ivec2 shade = pixelAt(-0.6f, 0.3f), lit = pixelAt(0.6f, 0.3f);
    EXPECT_NEAR(g.depthZ(shade), -1.0f, 1e-3f) << "the occluder is not seen";
    EXPECT_LT(o.at(shade).g, 0.5f * o.at(lit).g) << "the occluder shadows the solid square: the test can tell";
    expectNear(g.at(shade), alpha * o.at(shade) + (1.0f - alpha) * w.at(shade), 0.01f, "in the occluder's shadow");
    expectNear(g.at(lit), alpha * o.at(lit) + (1.0f - alpha) * w.at(lit), 0.01f, "in the sun");
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST_P(Transparency, SingleSidedBlendedBackFacesAreCulled) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    Material m = colour({0.9f, 0.2f, 0.1f, 0.45f}, AlphaMode::Blend);  // casts no shadow (< 0.5)
    m.doubleSided = false;
    const glm::mat4 turned = glm::rotate(glm::mat4(1.0f), glm::pi<float>(), glm::vec3(0, 1, 0));
    Scene front = wallScene(), back = wallScene(), mirrored = wallScene(), both = wallScene();
    addSquare(front, 1.0f, 0.0f, m);
    addSquare(back, 1.0f, 0.0f, m, turned);
    addSquare(mirrored, 1.0f, 0.0f, m, glm::scale(glm::mat4(1.0f), {-1, 1, 1}));
    m.doubleSided = true;
    addSquare(both, 1.0f, 0.0f, m, turned);
    const ShadowBackend be = GetParam();
    const glm::ivec2 px = pixelAt(0, 0);
    const glm::vec3 wall = render(*ctx, wallScene(), be).at(px);
    EXPECT_GT(glm::length(render(*ctx, front, be).at(px) - wall), 0.05f) << "a front face is drawn";
    EXPECT_GT(glm::length(render(*ctx, mirrored, be).at(px) - wall), 0.05f) << "a mirrored front face is drawn";
    expectNear(render(*ctx, back, be).at(px), wall, 1e-4f, "a single-sided back face is culled");
    EXPECT_GT(glm::length(render(*ctx, both, be).at(px) - wall), 0.05f) << "a double-sided back face is drawn";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// A single-sided layer's back is culled without taking one of the pixel's layers: eight
// glass panes, each with a culled back face in front of it (16 blended hits), all composite.
TEST_P(Transparency, CulledBackFacesTakeNoLayer) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    Material m = colour({0.9f, 0.3f, 0.1f, 0.2f}, AlphaMode::Blend);  // casts no shadow (< 0.5)
    m.doubleSided = false;
    const glm::mat4 turned = glm::rotate(glm::mat4(1.0f), glm::pi<float>(), glm::vec3(0, 1, 0));
    Scene panes = wallScene(), withBacks = wallScene();
    for (int i = 0; i < VOLTEX_TRANSPARENT_MAX_LAYERS; ++i) {
        const float z = 0.1f * float(i);
        addSquare(panes, 1.0f, z, m);
        addSquare(withBacks, 1.0f, z, m);
        addSquare(withBacks, 1.0f, 0.0f, m, glm::translate(glm::mat4(1.0f), {0, 0, z + 0.05f}) * turned);
    }
    Scene fewer = wallScene();  // one pane less: the test can tell a dropped pane
    for (int i = 0; i + 1 < VOLTEX_TRANSPARENT_MAX_LAYERS; ++i) addSquare(fewer, 1.0f, 0.1f * float(i), m);
    const ShadowBackend be = GetParam();
    const glm::ivec2 px = pixelAt(0.1f, 0.2f);
    const glm::vec3 want = render(*ctx, panes, be).at(px);
    expectNear(render(*ctx, withBacks, be).at(px), want, 1e-4f, "eight panes behind eight culled backs");
    EXPECT_GT(glm::length(render(*ctx, fewer, be).at(px) - want), 0.01f * glm::length(want));
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// Past VOLTEX_TRANSPARENT_MAX_LAYERS drawn layers the rest of a pixel's blended surfaces are
// not drawn; every frame counts the pixels where that happened, so the demo and the viewer
// can say so (DemoCli.DroppedBlendedLayersAreReported): never dropped silently.
TEST_P(Transparency, PixelsWithLayersBeyondTheLimitAreCounted) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    // Cards larger than the view at every depth: each pixel's ray meets all of them.
    auto stack = [](int cards, float alpha) {
        Scene s = wallScene();
        for (int i = 0; i < cards; ++i) addSquare(s, 4.0f, 0.1f * float(i), colour({0.2f, 0.5f, 0.9f, alpha}, AlphaMode::Blend));
        return s;
    };
    auto dropped = [&](const Scene& s, int frames) {
        RenderSettings rs;
        rs.width = rs.height = kSize;
        rs.backend = GetParam();
        DeferredPipeline p(*ctx, s, rs);
        for (int i = 0; i < frames; ++i) p.submitFrame();
        p.finish();
        return p.blendedPixelsDropped();
    };
    const uint32_t all = kSize * kSize;
    EXPECT_EQ(dropped(stack(VOLTEX_TRANSPARENT_MAX_LAYERS, 0.1f), 1), 0u) << "as many cards as layers";
    EXPECT_EQ(dropped(stack(VOLTEX_TRANSPARENT_MAX_LAYERS + 1, 0.1f), 1), all) << "one card more, in every pixel";
    // Over several frames in flight: each frame's count is its own (reset per slot), not a sum.
    EXPECT_EQ(dropped(stack(VOLTEX_TRANSPARENT_MAX_LAYERS + 2, 0.1f), 5), all);
    // Eight cards of 0.6 let through 0.4^8 < 1/1024: what lies behind cannot show, nothing is lost.
    EXPECT_EQ(dropped(stack(VOLTEX_TRANSPARENT_MAX_LAYERS + 2, 0.6f), 1), 0u);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// Ray hits have no implicit derivatives: the pass intersects the neighbouring pixels' rays
// with the triangle's plane instead. A one-texel checkerboard seen minified must average
// (a mip level chosen from the footprint), not alias as level 0 would.
TEST_P(Transparency, TexturesFilterByTheRayFootprint) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    Scene s = wallScene();
    s.localLights.clear();
    Texture checker;
    checker.width = checker.height = 256;
    for (uint32_t y = 0; y < 256; ++y)
        for (uint32_t x = 0; x < 256; ++x) {
            const uint8_t v = ((x ^ y) & 1u) ? 255 : 0;
            checker.rgba.insert(checker.rgba.end(), {v, v, v, 255});
        }
    s.textures.push_back(checker);
    Material m = colour({1, 1, 1, 0.999f}, AlphaMode::Blend);  // all but opaque: the wall barely shows
    m.baseColorTexture.texture = 0;
    addSquare(s, 1.0f, 0.0f, m);
    const Render r = render(*ctx, s, GetParam());
    // The square spans about 55 pixels: ~5 texels per pixel. Level 0 would give pixels
    // anywhere between black and white; the mips give the same grey everywhere.
    float lo = 1e9f, hi = 0.0f;
    for (float y = -0.6f; y <= 0.6f; y += 0.3f)
        for (float x = -0.6f; x <= 0.6f; x += 0.3f) {
            const float v = r.at(pixelAt(x, y)).g;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    EXPECT_GT(lo, 0.0f);
    EXPECT_LT(hi - lo, 0.1f * hi) << "a minified checkerboard filters to one grey";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// A blended layer has no denoiser: under a sized sun it traces the light's average itself
// (transparent_common.glsl, layerShadowSamples). The glass in the penumbra of a straight edge
// must show the visible fraction of the sun's disc -- computed here in closed form, not by
// the renderer -- in each frame, not one frame's binary ray.
TEST_P(Transparency, BlendedLayersAverageASizedSunInEveryFrame) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    // No wall: behind the glass is the sky, the same in every render, so that the layer's
    // shading can be read from the composite. The occluder (turned away, culled by the
    // G-buffer) covers x < 0 at z = 1; `dark` covers the whole glass.
    const float angle = 10.0f, alpha = 0.3f;
    auto glassScene = [&](float occluderHalfWidth, float occluderCentre) {
        Scene s = wallScene();
        s.localLights.clear();
        s.meshes.clear();
        s.materials.clear();
        s.instances.clear();
        s.light.direction = glm::vec3(0, 0, -1);
        s.light.angularDiameter = glm::radians(angle);
        Material occluder = colour({0.5f, 0.5f, 0.5f, 1.0f});
        occluder.doubleSided = false;
        Mesh strip = square(2.0f, 0.0f);
        for (Vertex& v : strip.vertices) v.position.x *= occluderHalfWidth / 2.0f;
        s.materials.push_back(occluder);
        strip.material = 0;
        s.meshes.push_back(strip);
        s.instances.push_back({0, glm::translate(glm::mat4(1.0f), {occluderCentre, 0, 1.0f}) *
                                      glm::rotate(glm::mat4(1.0f), glm::pi<float>(), glm::vec3(0, 1, 0))});
        addSquare(s, 1.0f, 0.0f, colour({0.2f, 0.9f, 0.3f, alpha}, AlphaMode::Blend));
        return s;
    };
    const Scene edge = glassScene(1.5f, -1.5f), lit = glassScene(0.5f, -3.0f), dark = glassScene(3.0f, 0.0f);
    const ShadowBackend be = GetParam();
    const Render l = render(*ctx, lit, be), d = render(*ctx, dark, be);
    RenderSettings rs;
    rs.width = rs.height = kSize;
    rs.backend = be;
    DeferredPipeline p(*ctx, edge, rs);
    // The sun's cone seen from the glass: a disc of radius tan(5 deg) on the occluder's plane,
    // 1 above; the visible fraction is the disc's part beyond the edge x = 0.
    const float radius = std::tan(glm::radians(0.5f * angle));
    const float half = 2.5f * std::tan(glm::radians(25.0f));
    for (int frame = 0; frame < 2; ++frame) {
        p.renderFrame();
        const std::vector<glm::vec4> hdr = p.readHdr();
        double squares = 0.0, worst = 0.0;
        int penumbra = 0;
        for (int y = pixelAt(0, 0.8f).y; y <= pixelAt(0, -0.8f).y; ++y)
            for (int x = pixelAt(-0.5f, 0).x; x <= pixelAt(0.5f, 0).x; ++x) {
                const float u = std::clamp(((float(x) + 0.5f) / float(kSize) * 2.0f - 1.0f) * half / radius, -1.0f, 1.0f);
                const float want = (std::acos(-u) + u * std::sqrt(1.0f - u * u)) / glm::pi<float>();
                const glm::ivec2 px(x, y);
                const float got = (hdr[size_t(y) * kSize + size_t(x)].g - d.at(px).g) / (l.at(px).g - d.at(px).g);
                const double e = std::abs(double(got) - want);
                if (want > 0.02f && want < 0.98f) {
                    squares += e * e;
                    ++penumbra;
                    worst = std::max(worst, e);
                } else {
                    EXPECT_LT(e, 0.02) << "outside the penumbra at (" << x << ", " << y << "), frame " << frame;
                }
            }
        ASSERT_GT(penumbra, 60) << "the penumbra spans a few pixels of each row";
        const double rmse = std::sqrt(squares / penumbra);
        RecordProperty("penumbra_rmse_frame_" + std::to_string(frame), std::to_string(rmse));
        std::printf("blended layer, frame %d: penumbra RMSE %.4f, worst %.4f over %d pixels\n", frame, rmse, worst, penumbra);
        EXPECT_LT(rmse, 0.06) << "frame " << frame << ": one binary ray per pixel would be about 0.4";
        EXPECT_LT(worst, 0.2) << "frame " << frame;
    }
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// Frames in flight, every extra pass on, a soft sun, a resize: the transparent pass's
// barriers (the HDR image read and written in place between lighting and exposure) are
// derived like every other pass's, and synchronization validation finds nothing.
TEST_P(Transparency, ContinuousFramesAndAResizeAreSyncClean) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    Scene s = loadScene("builtin:fence_blend");
    s.light.angularDiameter = glm::radians(0.53f);
    RenderSettings rs;
    rs.width = 48;
    rs.height = 32;
    rs.backend = GetParam();
    rs.ibl.enabled = true;
    rs.ssgi = true;
    rs.history = true;
    DeferredPipeline p(*ctx, s, rs);
    for (int i = 0; i < 3; ++i) p.submitFrame();
    p.resize(40, 24);
    for (int i = 0; i < 2; ++i) p.submitFrame();
    EXPECT_GT(p.finish().get("transparent"), 0.0);
    (void)p.readFinal();
    EXPECT_VALIDATION_CLEAN(*ctx);
}

INSTANTIATE_TEST_SUITE_P(BothVariants, Transparency, ::testing::Values(ShadowBackend::RayQuery, ShadowBackend::Pipeline),
                         [](const auto& info) { return info.param == ShadowBackend::RayQuery ? "rayquery" : "pipeline"; });

// Without rays there is no transparent pass: blended materials stay in the G-buffer as
// stochastic coverage (some pixels hold the glass, some the wall behind it).
TEST(TransparencyPcf, BlendedMaterialsAreCoverageInTheGBuffer) {
    auto ctx = test::makeContext();
    Scene s = wallScene();
    addSquare(s, 1.0f, 0.0f, colour({0.9f, 0.2f, 0.1f, 0.5f}, AlphaMode::Blend));
    const Render r = render(*ctx, s, ShadowBackend::Pcf);
    EXPECT_EQ(r.timings.get("transparent"), 0.0);
    int glassPixels = 0, wallPixels = 0;
    for (int y = pixelAt(0, 0.8f).y; y <= pixelAt(0, -0.8f).y; ++y)
        for (int x = pixelAt(-0.8f, 0).x; x <= pixelAt(0.8f, 0).x; ++x)
            (std::abs(r.depthZ({x, y})) < 1e-3f ? glassPixels : wallPixels)++;
    EXPECT_GT(glassPixels, 0);
    EXPECT_GT(wallPixels, 0);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

}  // namespace
}  // namespace voltex
