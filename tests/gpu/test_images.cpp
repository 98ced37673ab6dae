// Images where the shadows show (issue 11, deliverable 3; docs/images.md): the shadow-catcher
// ground, exposure, the sun/sky balance and FXAA, measured on final.png with the demo's
// DEFAULT settings (IBL, SSGI, automatic exposure, FXAA on).
//
// The darkness criterion: on ground pixels (G-buffer y at the plane, normal up) away from
// shadow edges, the mean linear luminance (sRGB-decoded final.png) of fully shadowed pixels
// is at most kMaxShadowRatio of the fully lit ones'. Measured on lavapipe (480x270): 0.074
// for the box, 0.047 for the couch (docs/images.md): a 100 000 lux sun against a sky giving
// about 17 000 lux, half of which the model hides from its own shadow. Before this work the
// couch had no ground, and the old balance (a sun of "2.5" under the same sky) gives 0.63 on
// the same box and ground (TheOldSunSkyBalanceFailsTheCriterion). 0.35 leaves room for
// drivers, SSGI and other models while failing that washed-out balance.
#include <cmath>
#include <fstream>
#include <iostream>

#include "gpu_test_support.h"
#include "scene/ground.h"
#include "scene/image_io.h"
#include "shaders/shared/frame.h"

namespace voltex {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxShadowRatio = 0.35;

// A 1 m white box floating on nothing, as an OBJ (the scene without a floor that always exists).
fs::path writeBoxObj() {
    const fs::path dir = test::outputDir("images");
    const fs::path path = dir / "white_box.obj";
    std::ofstream obj(path);
    obj << "# a white unit box, bottom at y = 0\n";
    for (int i = 0; i < 8; ++i)
        obj << "v " << ((i & 1) ? 0.5 : -0.5) << " " << ((i & 2) ? 1.0 : 0.0) << " " << ((i & 4) ? 0.5 : -0.5) << "\n";
    // Flat faces (one normal each), counter-clockwise from outside (vertex = 1 + x + 2y + 4z).
    obj << "vn 0 0 -1\nvn 0 0 1\nvn -1 0 0\nvn 1 0 0\nvn 0 -1 0\nvn 0 1 0\n";
    obj << "f 1//1 3//1 4//1 2//1\nf 5//2 6//2 8//2 7//2\nf 1//3 5//3 7//3 3//3\n"
           "f 2//4 4//4 8//4 6//4\nf 1//5 2//5 6//5 5//5\nf 3//6 7//6 8//6 4//6\n";
    return path;
}

double srgbToLinear(uint8_t v) {
    const double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

struct GroundContrast {
    double lit = 0, shadowed = 0;  // mean linear luminance
    size_t litCount = 0, shadowedCount = 0;
    double ratio() const { return lit > 0 ? shadowed / lit : 1.0; }
};

// Ground pixels whose whole 5x5 neighbourhood is ground with the same shadow value.
GroundContrast measureGround(const DeferredPipeline& p, float groundY, float radius) {
    const Image8 final = p.readFinal();
    const Image8 shadow = p.readShadowFactor();
    const ImageRgb32f pos = p.readPositions();
    const ImageRgb32f nrm = p.readNormals();
    const int w = int(final.width), h = int(final.height);
    auto ground = [&](int x, int y) {
        const glm::vec3 q = pos.pixels[size_t(y) * w + x], n = nrm.pixels[size_t(y) * w + x];
        return !std::isnan(q.x) && std::abs(q.y - groundY) < 1e-4f * radius && n.y > 0.99f;
    };
    GroundContrast g;
    for (int y = 2; y < h - 2; ++y)
        for (int x = 2; x < w - 2; ++x) {
            const uint8_t s = shadow.pixels[size_t(y) * w + x];
            if ((s != 0 && s != 255) || !ground(x, y)) continue;
            bool uniform = true;
            for (int dy = -2; dy <= 2 && uniform; ++dy)
                for (int dx = -2; dx <= 2 && uniform; ++dx)
                    uniform = ground(x + dx, y + dy) && shadow.pixels[size_t(y + dy) * w + x + dx] == s;
            if (!uniform) continue;
            const uint8_t* c = &final.pixels[(size_t(y) * w + x) * 4];
            const double lum = 0.2126 * srgbToLinear(c[0]) + 0.7152 * srgbToLinear(c[1]) + 0.0722 * srgbToLinear(c[2]);
            if (s == 255) {
                g.lit += lum;
                ++g.litCount;
            } else {
                g.shadowed += lum;
                ++g.shadowedCount;
            }
        }
    if (g.litCount) g.lit /= double(g.litCount);
    if (g.shadowedCount) g.shadowed /= double(g.shadowedCount);
    return g;
}

// Renders `scene` with the demo's defaults at 480x270, checks the ground and the contrast.
void expectVisibleShadowOnGround(const std::string& scene, const std::string& name) {
    auto ctx = test::makeContext();
    DemoOptions o = parseDemoArgs({"--scene", scene, "--width", "480", "--height", "270"});
    DemoFrame f = renderDemoFrame(*ctx, o);
    ASSERT_TRUE(f.ground) << scene << ": --ground auto added no plane";
    const fs::path dir = test::outputDir("images_" + name);
    writeDump(dir, f, *ctx, o);
    const GroundContrast g = measureGround(*f.pipeline, f.ground->center.y, f.scene.bounds().radius());
    const ExposureInfo e = f.pipeline->readExposure();
    std::cout << "[images] " << name << ": ground lit " << g.lit << " (" << g.litCount << " px), shadowed "
              << g.shadowed << " (" << g.shadowedCount << " px), ratio " << g.ratio() << "; EV100 " << e.ev100
              << " (auto, average " << e.averageLuminanceNits << " cd/m2)\n";
    EXPECT_GT(g.litCount, 500u);
    EXPECT_GT(g.shadowedCount, 200u);
    EXPECT_LE(g.ratio(), kMaxShadowRatio) << "the shadow on the ground is too faint; see " << dir / "final.png";
    // Lit ground is neither black nor blown out.
    EXPECT_GT(g.lit, 0.15);
    EXPECT_LT(g.lit, 0.9);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Images, AWhiteBoxOnNothingShowsItsShadowOnTheGround) {
    expectVisibleShadowOnGround(writeBoxObj().string(), "white_box");
}

// The criterion tells the balances apart: the old one (a 25 000 lux sun -- the old "2.5" --
// under the same sky, HDR straight into ACES: scale-1 exposure, no FXAA), on the same box and
// ground seen the same way, is washed out (measured 0.63).
TEST(Images, TheOldSunSkyBalanceFailsTheCriterion) {
    auto ctx = test::makeContext();
    DemoOptions o = parseDemoArgs({"--scene", writeBoxObj().string(), "--width", "480", "--height", "270",
                                   "--sun-intensity", "25000", "--exposure", "13.0246780", "--aa", "off"});
    DemoFrame f = renderDemoFrame(*ctx, o);
    ASSERT_TRUE(f.ground);
    EXPECT_NEAR(f.pipeline->readExposure().scale, 1.0f, 1e-5f);
    const GroundContrast g = measureGround(*f.pipeline, f.ground->center.y, f.scene.bounds().radius());
    std::cout << "[images] white box, old balance: ratio " << g.ratio() << " (lit " << g.lit << ", shadowed "
              << g.shadowed << ")\n";
    EXPECT_GT(g.shadowedCount, 200u);
    EXPECT_GT(g.ratio(), kMaxShadowRatio);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Images, TheSweetHomeCouchShowsItsShadowOnTheGround) {
    const fs::path archive = "/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f";
    if (!fs::exists(archive)) GTEST_SKIP() << archive << " is not installed (sweethome3d-furniture)";
    const fs::path dir = test::outputDir("images_couch_model");
    const fs::path obj = dir / "blendswap-cc-0/couch2/couch2.obj";
    const std::string cmd = "unzip -q -o '" + archive.string() + "' 'blendswap-cc-0/couch2/*' -d '" + dir.string() +
                            "' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0 || !fs::exists(obj)) GTEST_SKIP() << "cannot unzip " << archive;
    expectVisibleShadowOnGround(obj.string(), "couch");
}

// The ground is real geometry: the RT mask with it still matches Embree, which adds the same
// plane from info.json's "ground".
TEST(Images, RtMaskWithTheGroundMatchesEmbree) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    DemoOptions o = test::options(writeBoxObj().string(), ShadowMode::RayQuery, 480, 270);
    DemoFrame f = renderDemoFrame(*ctx, o);
    ASSERT_TRUE(f.ground);
    test::ReferenceResult r = test::checkAgainstReference(f, *ctx, o, "images_box_reference");
    ASSERT_TRUE(r.info.ground) << "info.json does not record the ground";
    EXPECT_EQ(r.info.ground->center, f.ground->center);
    EXPECT_EQ(r.info.ground->halfSize, f.ground->halfSize);
    std::cout << "[images] box + ground vs Embree: " << 100.0 * r.agreement.fraction() << "% of "
              << r.agreement.compared << " px (occluded " << r.agreement.refOccluded << ")\n";
    EXPECT_GT(r.agreement.refOccluded, 1000u) << "the box must shadow the ground";
    EXPECT_GE(r.agreement.fraction(), 0.999);

    // A sun just below the horizon: only the ground can shadow the box's sunward faces, so
    // this frame tells a reference that traces the ground from one that does not.
    o.lightDir = glm::normalize(glm::vec3(-1.0f, 0.3f, -0.3f));
    DemoFrame low = renderDemoFrame(*ctx, o);
    const std::string name = "images_box_reference_low_sun";
    test::ReferenceResult withGround = test::checkAgainstReference(low, *ctx, o, name);
    EXPECT_GE(withGround.agreement.fraction(), 0.999);
    const reference::DumpData dump = reference::readDump(test::outputDir(name));
    const reference::EmbreeScene bare(loadScene(o.scene));  // the file alone, no ground
    const reference::Agreement without =
        reference::compareMasks(dump.shadow, reference::traceReference(bare, dump, *withGround.info.lightDirection,
                                                                       bare.radius()));
    std::cout << "[images] sun below the horizon vs Embree: " << 100.0 * withGround.agreement.fraction()
              << "% with the ground, " << 100.0 * without.fraction() << "% without it\n";
    EXPECT_LT(without.fraction(), 0.9) << "the ground made no difference to the reference";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// Exposure: automatic is a pure function of the frame (two pipelines, the same bits); a
// manual EV100 one stop lower doubles the scale; debug views and the shadow dump ignore it.
TEST(Images, ExposureIsDeterministicAndManualStopsScaleByTwo) {
    auto ctx = test::makeContext();
    DemoOptions o = test::options("builtin:default", ShadowMode::RayQuery, 160, 90);
    DemoFrame a = renderDemoFrame(*ctx, o);
    DemoFrame b = renderDemoFrame(*ctx, o);
    const ExposureInfo ea = a.pipeline->readExposure(), eb = b.pipeline->readExposure();
    EXPECT_TRUE(ea.automatic);
    EXPECT_EQ(ea.ev100, eb.ev100);
    EXPECT_EQ(a.pipeline->readFinal().pixels, b.pipeline->readFinal().pixels);
    // A sunlit outdoor scene meters near the photographer's "sunny 16" EV100 of 15.
    EXPECT_GT(ea.ev100, 12.0f);
    EXPECT_LT(ea.ev100, 17.0f);
    // (m12, m13: EV100 15 and 16, a stop either side of what the meter picks.)
    o.exposureEv100 = 15.0f;
    DemoFrame m12 = renderDemoFrame(*ctx, o);
    o.exposureEv100 = 16.0f;
    DemoFrame m13 = renderDemoFrame(*ctx, o);
    EXPECT_FALSE(m12.pipeline->readExposure().automatic);
    EXPECT_NEAR(m12.pipeline->readExposure().scale / m13.pipeline->readExposure().scale, 2.0, 1e-5);
    EXPECT_EQ(m12.pipeline->readShadowFactor().pixels, m13.pipeline->readShadowFactor().pixels);
    double sum12 = 0, sum13 = 0;
    const Image8 f12 = m12.pipeline->readFinal(), f13 = m13.pipeline->readFinal();
    for (size_t i = 0; i < f12.pixels.size(); ++i)
        if (i % 4 != 3) {  // colour, not alpha
            sum12 += f12.pixels[i];
            sum13 += f13.pixels[i];
        }
    EXPECT_GT(sum12, sum13 * 1.1) << "one stop less EV100 must brighten the image";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// FXAA changes final.png along edges only, and nothing the dumps compare.
TEST(Images, FxaaSmoothsEdgesOfTheFinalImageOnly) {
    auto ctx = test::makeContext();
    DemoOptions o = test::options("builtin:default", ShadowMode::RayQuery, 320, 180);
    o.fxaa = false;
    DemoFrame off = renderDemoFrame(*ctx, o);
    o.fxaa = true;
    DemoFrame on = renderDemoFrame(*ctx, o);
    EXPECT_EQ(off.pipeline->readShadowFactor().pixels, on.pipeline->readShadowFactor().pixels);
    EXPECT_EQ(off.pipeline->readVisibility(0).pixels, on.pipeline->readVisibility(0).pixels);
    const Image8 a = off.pipeline->readFinal(), b = on.pipeline->readFinal();
    size_t changed = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4)
        changed += a.pixels[i] != b.pixels[i] || a.pixels[i + 1] != b.pixels[i + 1] || a.pixels[i + 2] != b.pixels[i + 2];
    const double share = double(changed) / (a.width * a.height);
    std::cout << "[images] fxaa changed " << 100.0 * share << "% of the pixels\n";
    EXPECT_GT(share, 0.005) << "FXAA did nothing";
    EXPECT_LT(share, 0.35) << "FXAA blurred more than edges";
    bool names = false;
    for (const auto& [name, ms] : on.timings.passes) names |= name == "fxaa";
    EXPECT_TRUE(names);
    // A debug view is never anti-aliased.
    o.viewMode = VOLTEX_VIEW_SHADOW;
    DemoFrame view = renderDemoFrame(*ctx, o);
    for (const auto& [name, ms] : view.timings.passes) EXPECT_NE(name, "fxaa");
    EXPECT_VALIDATION_CLEAN(*ctx);
}

}  // namespace
}  // namespace voltex
