// voltex_bench's command line (no GPU).
#include <gtest/gtest.h>

#include "bench/options.h"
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
         "pipeline", "--model", "m.obj", "--json", "r.json", "--plot", "p.png", "--images", "img",
         "--from-json", "old.json", "--help"});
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
    EXPECT_EQ(o.fromJson, "old.json");
    EXPECT_TRUE(o.help);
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
    };
    for (const auto& args : bad) {
        try {
            parseBenchArgs(args);
            ADD_FAILURE() << "accepted " << args[0] << " " << (args.size() > 1 ? args[1] : "");
        } catch (const UserError& e) {
            EXPECT_EQ(e.exitCode, 2) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(args[0].substr(0, args[0].find('='))), std::string::npos)
                << e.what();
        }
    }
}

}  // namespace
}  // namespace voltex::bench
