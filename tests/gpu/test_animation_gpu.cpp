// Dynamic scenes on the GPU (issue 12): skinning and morphing in compute, BLAS refits, TLAS
// rebuilds per frame, checked against Embree tracing the same pose on the CPU.
#include "gpu_test_support.h"
#include "common/errors.h"
#include "scene/animation.h"

namespace voltex {
namespace {

const std::string kAnimated = std::string(VOLTEX_TEST_DATA_DIR) + "/gltf/animated_shadows.gltf";

class AnimatedShadows : public ::testing::TestWithParam<ShadowMode> {};

// Twelve continuous frames at 6 fps through every kind of motion (node TRS, a skinned
// column, a moving sun, STEP and CUBICSPLINE keys), dumped per frame; three of them are
// traced by Embree with the scene posed on the CPU at the dump's time.
TEST_P(AnimatedShadows, DumpsAtSeveralTimesMatchEmbreeWithRefittedBlases) {
    auto ctx = test::makeContext();
    test::requireRayTracing(*ctx);
    const std::string mode = GetParam() == ShadowMode::RayQuery ? "rayquery" : "pipeline";
    DemoOptions o = test::options(kAnimated, GetParam());
    o.frames = 12;
    o.fps = 6.0f;
    const std::filesystem::path dumps = test::outputDir("animated_" + mode);
    o.dumpDir = (dumps / "%02d").string();
    DemoFrame f = renderDemoFrame(*ctx, o);
    const RtAccelStats& a = *f.pipeline->accelStats();
    EXPECT_EQ(a.deformingBlases, 1u);
    EXPECT_EQ(a.blasRebuilds, 1u) << "only the first frame rebuilds (interval 60)";
    EXPECT_EQ(a.blasRefits, 11u);
    EXPECT_EQ(a.tlasRebuilds, 12u);

    Scene file = loadScene(kAnimated);
    for (int frame : {2, 6, 11}) {
        const std::filesystem::path dir = dumps / (frame < 10 ? "0" + std::to_string(frame) : std::to_string(frame));
        const reference::DumpInfo info = reference::readDumpInfo(dir);
        ASSERT_TRUE(info.time.has_value());
        EXPECT_NEAR(*info.time, frame / 6.0, 1e-5);
        const Scene posed = sceneAtTime(file, info.animation.value_or(""), float(*info.time));
        reference::EmbreeScene embree(posed);
        const reference::DumpData dump = reference::readDump(dir);
        const reference::ReferenceMask mask = reference::traceReference(embree, dump, *info.lightDirection, embree.radius());
        reference::writeDiffImage(dir / "diff.png", dump.shadow, mask);
        const reference::Agreement ag = reference::compareMasks(dump.shadow, mask);
        EXPECT_GT(ag.refOccluded, 300u) << "frame " << frame << ": the shadows must be in view";
        EXPECT_GE(ag.fraction(), 0.999) << "frame " << frame << ", see " << dir / "diff.png";
        if (frame == 11) {  // the scene as it was at t = 0 does not explain this frame
            reference::EmbreeScene stale(sceneAtTime(file, "", 0.0f));
            const reference::Agreement old =
                reference::compareMasks(dump.shadow, reference::traceReference(stale, dump, *info.lightDirection, stale.radius()));
            EXPECT_GT(old.lightLeaks + old.acne, 200u);
        }
    }
    EXPECT_VALIDATION_CLEAN(*ctx);
}

INSTANTIATE_TEST_SUITE_P(RtBackends, AnimatedShadows, ::testing::Values(ShadowMode::RayQuery, ShadowMode::Pipeline),
                         [](const auto& info) { return info.param == ShadowMode::RayQuery ? "rayquery" : "pipeline"; });

// Debian's glTF sample files: the skinned strip and the morphing cube deform on the GPU (the
// G-buffer's positions move between times) with every layer quiet.
TEST(AnimatedDebianModels, SkinAndMorphDeformOnTheGpu) {
    for (const char* file : {"/usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf",
                             "/usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf"}) {
        auto ctx = test::makeContext();
        DemoOptions o = test::options(file, ShadowMode::Auto, 160, 120);
        Scene scene = prepareScene(o);
        const int anim = findAnimation(scene, "");
        const float duration = scene.animations[size_t(anim)].duration;
        o.time = duration * 0.25f;
        DemoFrame early = renderDemoFrame(*ctx, o);
        o.time = duration * 0.6f;
        DemoFrame late = renderDemoFrame(*ctx, o);
        const ImageRgb32f a = early.pipeline->readPositions(), b = late.pipeline->readPositions();
        size_t moved = 0, covered = 0;
        for (size_t i = 0; i < a.pixels.size(); ++i) {
            if (std::isnan(a.pixels[i].x) || std::isnan(b.pixels[i].x)) {
                moved += std::isnan(a.pixels[i].x) != std::isnan(b.pixels[i].x);
                continue;
            }
            ++covered;
            moved += glm::distance(a.pixels[i], b.pixels[i]) > 1e-3f * scene.bounds().radius();
        }
        EXPECT_GT(covered, 100u) << file;
        EXPECT_GT(moved, 50u) << file << ": the deformation did not reach the G-buffer";
        EXPECT_VALIDATION_CLEAN(*ctx) << file;
    }
}

TEST(AnimatedCli, BadAnimationInputIsOneLineAndExitTwo) {
    auto ctx = test::makeContext();
    DemoOptions o = test::options("builtin:default", ShadowMode::Pcf, 32, 32);
    o.animation = "walk";
    try {
        renderDemoFrame(*ctx, o);
        ADD_FAILURE() << "a static scene has no animation to play";
    } catch (const UserError& e) {
        EXPECT_EQ(e.exitCode, 2);
        EXPECT_NE(std::string(e.what()).find("no animations"), std::string::npos) << e.what();
    }
    o = test::options(kAnimated, ShadowMode::Pcf, 32, 32);
    o.animation = "run";
    EXPECT_THROW(renderDemoFrame(*ctx, o), SceneError);  // names the animations it has
}

}  // namespace
}  // namespace voltex
