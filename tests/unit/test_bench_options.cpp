// voltex_bench's command line, and what --soft makes of it (no GPU).
#include <gtest/gtest.h>

#include "bench/format.h"
#include "bench/options.h"
#include "bench/soft.h"
#include "gpu/vk_check.h"

namespace voltex::bench {
namespace {

std::vector<std::string> sceneNames(const BenchOptions& o) {
    std::vector<std::string> names;
    for (const WorkloadSpec& w : o.scenes) names.push_back(w.name);
    return names;
}

TEST(BenchCli, Defaults) {
    const BenchOptions o = parseBenchArgs({});
    EXPECT_EQ(sceneNames(o), std::vector<std::string>{"default"});
    ASSERT_EQ(o.resolutions.size(), 1u);
    EXPECT_EQ(o.resolutions[0].width, 1280u);
    EXPECT_EQ(o.warmup, 3u);
    EXPECT_EQ(o.frames, 20u);
    EXPECT_EQ(o.backendSelection, BackendSelection::Auto);
    EXPECT_TRUE(o.embree);
    EXPECT_FALSE(o.help);
}

TEST(BenchCli, ExplicitFlagsOverrideThePresetWhereverItStands) {
    const BenchOptions o = parseBenchArgs({"--frames", "7", "--scenes", "thin", "--preset", "lavapipe"});
    EXPECT_EQ(o.preset, "lavapipe");
    EXPECT_EQ(o.frames, 7u);
    EXPECT_EQ(o.warmup, 2u);  // the preset's
    EXPECT_EQ(sceneNames(o), std::vector<std::string>{"thin"});
    EXPECT_EQ(o.resolutions.size(), 2u);  // the preset's
    EXPECT_EQ(o.commandLine, "--frames 7 --scenes thin --preset lavapipe");
}

TEST(BenchCli, ParsesEveryFlag) {
    const BenchOptions o = parseBenchArgs(
        {"--scenes", "default,tri10k", "--resolutions", "320x180,640x360", "--backends", "pcf,rayquery",
         "--warmup", "0", "--ssgi", "on", "--no-embree", "--validation", "--gpu", "nv", "--mask-features",
         "pipeline", "--model", "m.obj", "--json", "r.json", "--plot", "p.png", "--images", "img", "--help"});
    EXPECT_EQ(sceneNames(o), (std::vector<std::string>{"default", "tri10k"}));
    ASSERT_EQ(o.resolutions.size(), 2u);
    EXPECT_EQ(o.resolutions[1].height, 360u);
    EXPECT_EQ(o.backendSelection, BackendSelection::List);
    EXPECT_EQ(o.backends, (std::vector<ShadowBackend>{ShadowBackend::Pcf, ShadowBackend::RayQuery}));
    EXPECT_EQ(o.warmup, 0u);
    EXPECT_TRUE(o.ssgi);
    EXPECT_FALSE(o.embree);
    EXPECT_TRUE(o.validation);
    EXPECT_EQ(o.gpu, "nv");
    EXPECT_EQ(o.modelPath, "m.obj");
    EXPECT_EQ(o.jsonPath, "r.json");
    EXPECT_EQ(o.plotPath, "p.png");
    EXPECT_EQ(o.imagesDir, "img");
    EXPECT_TRUE(o.help);
    // --from-json re-reports: it takes only what writes or draws the report.
    const BenchOptions saved = parseBenchArgs({"--from-json", "old.json", "--json", "r.json", "--plot", "p.png"});
    EXPECT_EQ(saved.fromJson, "old.json");
    EXPECT_EQ(saved.plotPath, "p.png");
    EXPECT_EQ(parseBenchArgs({"--backends", "all"}).backendSelection, BackendSelection::All);
}

TEST(BenchCli, BadValuesAreOneSentenceAndExitCode2) {
    const std::vector<std::vector<std::string>> bad = {
        {"--nope"},
        {"--frames"},
        {"--preset", "fast"},
        {"--scenes", "default,"},
        {"--scenes", ""},
        {"--resolutions", "1280"},
        {"--resolutions", "+1280x720"},
        {"--resolutions", "1280x720,"},
        {"--resolutions", "1280x 720"},
        {"--backends", "rtx"},
        {"--backends", "auto,pcf"},
        {"--backends", "pcf,pcf"},
        {"--warmup", "-1"},
        {"--frames", "0"},
        {"--frames", "5 "},
        {"--ssgi", "yes"},
        {"--plot", "chart.svg"},
        {"--json", ""},
        {"--from-json", ""},
        {"--no-embree=1"},
        {"--rays", "1,4"},  // without --soft
        {"--lights", "8"},
        {"--edge-fit"},  // without --soft
        {"--orbit", "1"},  // without --soft
        {"--orbit", "0", "--soft"},
        {"--orbit", "91", "--soft"},
        {"--orbit", "x", "--soft"},
        {"--rays", "0", "--soft"},
        {"--rays", "65", "--soft"},
        {"--lights", "33", "--soft"},  // room32 has 32
        {"--lights", "1,,8", "--soft"},
        {"--dynamic", "--soft"},
        {"--plot", "p.png", "--soft"},
        {"--images", "dir", "--soft"},
        {"--from-json", "old.json", "--soft"},
        {"--backends", "pcf", "--soft"},  // the soft path is ray traced
        {"--backends", "rayquery,pcf", "--soft"},
        {"--soft=1"},
        // --dynamic measures its own scenes at one size: what it would ignore is refused.
        {"--scenes", "thin", "--dynamic"},
        {"--ssgi", "on", "--dynamic"},
        {"--plot", "p.png", "--dynamic"},
        {"--images", "dir", "--dynamic"},
        {"--json", "r.json", "--dynamic"},
        {"--resolutions", "64x36,128x72", "--dynamic"},
        {"--instances", "5"},  // without --dynamic
        {"--skinned", "100"},
        {"--scenes", "default,thin,default"},
        {"--resolutions", "64x36,64x36"},
        {"--scenes", "default,builtin:default"},  // one scene, two spellings
        {"--rays", "1,1", "--soft"},
        {"--lights", "8,8", "--soft"},
        {"--instances", "10,10", "--dynamic"},
        {"--backends", "pcf", "--dynamic"},  // --dynamic measures one ray-tracing backend
        {"--backends", "rayquery,pipeline", "--dynamic"},
        {"--backends", "all", "--dynamic"},
        {"--no-embree", "--soft"},  // --soft runs no Embree comparison
        // --from-json measures nothing.
        {"--scenes", "thin", "--from-json", "old.json"},
        {"--resolutions", "64x36", "--from-json", "old.json"},
        {"--dynamic", "--from-json", "old.json"},
    };
    for (const auto& args : bad) {
        try {
            parseBenchArgs(args);
            ADD_FAILURE() << "accepted " << args[0] << " " << (args.size() > 1 ? args[1] : "") << " "
                          << (args.size() > 2 ? args[2] : "");
        } catch (const UserError& e) {
            EXPECT_EQ(e.exitCode, 2) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(args[0].substr(0, args[0].find('='))), std::string::npos)
                << e.what();
        }
    }
}

TEST(BenchCli, DynamicTakesOneResolution) {
    const BenchOptions o = parseBenchArgs({"--dynamic", "--resolutions", "64x36", "--frames", "2"});
    ASSERT_TRUE(o.dynamicResolution.has_value());
    EXPECT_EQ(o.dynamicResolution->width, 64u);
    EXPECT_EQ(o.dynamicResolution->height, 36u);
    EXPECT_FALSE(parseBenchArgs({"--dynamic"}).dynamicResolution.has_value());
}

TEST(BenchCli, SoftTakesRaysAndLightsAndKeepsThePresetsSizesNotItsSeries) {
    const BenchOptions defaults = parseBenchArgs({"--soft"});
    EXPECT_TRUE(defaults.soft);
    EXPECT_EQ(defaults.softRays, (std::vector<uint32_t>{1, 4}));
    EXPECT_EQ(defaults.softLights, (std::vector<uint32_t>{1, 8, 32}));
    EXPECT_EQ(sceneNames(defaults), std::vector<std::string>{"default"});

    const BenchOptions o = parseBenchArgs({"--lights", "2,32", "--preset", "ci", "--rays", "8", "--soft"});
    EXPECT_EQ(o.softRays, std::vector<uint32_t>{8});
    EXPECT_EQ(o.softLights, (std::vector<uint32_t>{2, 32}));
    EXPECT_EQ(sceneNames(o), std::vector<std::string>{"default"});  // not the preset's tri10k
    ASSERT_EQ(o.resolutions.size(), 1u);
    EXPECT_EQ(o.resolutions[0].width, 320u);  // the preset's
    EXPECT_EQ(o.frames, 3u);
    EXPECT_EQ(sceneNames(parseBenchArgs({"--soft", "--scenes", "tri10k,thin"})),
              (std::vector<std::string>{"tri10k", "thin"}));
    EXPECT_EQ(parseBenchArgs({"--soft", "--backends", "pipeline"}).backends,
              std::vector<ShadowBackend>{ShadowBackend::Pipeline});
    EXPECT_EQ(defaults.orbitDegrees, 0.0f);
    EXPECT_EQ(parseBenchArgs({"--soft", "--orbit", "-1.5"}).orbitDegrees, -1.5f);
}

TEST(BenchCli, SoftCasesAreTheHardSunThenTheSizedSunThenTheLocalLightsAtEveryRayCount) {
    const std::vector<SoftCase> cases = softCases(parseBenchArgs({"--soft", "--scenes", "default,thin"}));
    ASSERT_EQ(cases.size(), 2u * 3u + 3u * 2u);
    std::vector<std::string> got;
    for (const SoftCase& c : cases)
        got.push_back(c.scene.name + (c.sun ? " sun " + std::to_string(int(c.sunAngleDegrees * 100)) : " x" + std::to_string(c.lights)) +
                      " r" + std::to_string(c.rays));
    EXPECT_EQ(got, (std::vector<std::string>{"default sun 0 r1", "default sun 53 r1", "default sun 53 r4",
                                             "thin sun 0 r1", "thin sun 53 r1", "thin sun 53 r4", "room32 x1 r1",
                                             "room32 x1 r4", "room32 x8 r1", "room32 x8 r4", "room32 x32 r1",
                                             "room32 x32 r4"}));
    EXPECT_EQ(cases.back().scene.sceneSpec, "builtin:room32");
}

Stat at(double median) {
    Stat s;
    s.median = s.p95 = s.min = s.max = median;
    s.samples = 1;
    return s;
}

SoftRow softRow(bool sun, double angle, uint32_t lights, uint32_t rays, double shadowMs, double denoiseMs) {
    SoftRow r;
    r.scene = sun ? "default" : "room32";
    r.sun = sun;
    r.sunAngleDegrees = angle;
    r.lights = lights;
    r.rays = rays;
    r.width = 1920;
    r.height = 1080;
    r.backend = "pipeline";
    r.passes = {{sun && angle == 0 ? "rt_shadow" : "rt_soft_shadow", at(shadowMs)}};
    if (denoiseMs > 0) r.passes.push_back({"shadow_denoise", at(denoiseMs)});
    r.shadows = at(shadowMs + denoiseMs);
    return r;
}

TEST(BenchSoftFigures, RatioToTheHardMaskWorstDenoisePerLightAnd32LightTotals) {
    SoftReport report;
    report.rows = {softRow(true, 0, 1, 1, 0.10, 0), softRow(true, 0.53, 1, 1, 0.12, 0.20),
                   softRow(true, 0.53, 1, 4, 0.40, 0.21), softRow(false, 0, 8, 1, 0.50, 2.0),
                   softRow(false, 0, 32, 1, 1.5, 6.4), softRow(false, 0, 32, 4, 5.0, 6.6)};
    // The same configuration on another backend must not be compared with these.
    SoftRow other = softRow(true, 0.53, 1, 1, 9.0, 9.0);
    other.backend = "rayquery";
    report.rows.push_back(other);

    const std::vector<SoftFigure> f = softFigures(report);
    ASSERT_EQ(f.size(), 2u + 2u + 2u);  // soft/hard twice; worst denoise per backend; two 32-light rows
    EXPECT_NEAR(f[0].value, 1.2, 1e-9);  // rt_soft_shadow / rt_shadow
    EXPECT_EQ(f[0].target, "<= 1.3x");
    EXPECT_NEAR(f[1].value, 3.2, 1e-9);  // (0.12 + 0.20) / 0.10
    EXPECT_EQ(f[2].backend, "pipeline");
    EXPECT_NEAR(f[2].value, 0.25, 1e-9);  // 8 lights: 2.0 / 8, above 0.21 and 6.6 / 32
    EXPECT_EQ(f[2].where, "room32 8 local, 1 ray");
    EXPECT_EQ(f[3].backend, "rayquery");  // its own worst row: the only one it has
    EXPECT_NEAR(f[3].value, 9.0, 1e-9);
    EXPECT_NEAR(f[4].value, 7.9, 1e-9);
    EXPECT_NEAR(f[5].value, 11.6, 1e-9);
    EXPECT_EQ(f[5].where, "room32 32 local, 4 rays");
}

}  // namespace
}  // namespace voltex::bench

namespace voltex::bench {
namespace {

// A count takes the unit it would not round up out of: 999,950 triangles read "1.00M", not
// "1000.0k" (tri1m's rows did).
TEST(BenchFormat, CountsNeverShowAThousandOfAUnit) {
    EXPECT_EQ(count(999.0), "999");
    EXPECT_EQ(count(999.6), "1.0k");
    EXPECT_EQ(count(2600.0), "2.6k");
    EXPECT_EQ(count(999949.0), "999.9k");
    EXPECT_EQ(count(999950.0), "1.00M");
    EXPECT_EQ(count(999999999.0), "1.00G");
}

}  // namespace
}  // namespace voltex::bench
