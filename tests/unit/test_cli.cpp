// deferred_demo CLI parsing, and the scene preparation the flags drive (no GPU).
#include <gtest/gtest.h>

#include <cmath>

#include "app/cli.h"
#include "app/demo.h"
#include "gpu/gpu_context.h"
#include "gpu/vk_check.h"
#include "shaders/shared/frame.h"

namespace voltex {
namespace {

void expectNear(const glm::vec3& a, const glm::vec3& b, float eps = 1e-4f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(DemoCli, Defaults) {
    DemoOptions o = parseDemoArgs({});
    EXPECT_EQ(o.scene, "builtin:default");
    EXPECT_EQ(o.width, 1280u);
    EXPECT_EQ(o.height, 720u);
    EXPECT_EQ(o.out, "out/deferred_demo.png");
    EXPECT_EQ(o.shadows, ShadowMode::Auto);
    EXPECT_FALSE(o.lightDir.has_value());
    EXPECT_FALSE(o.validation);
    EXPECT_TRUE(o.ibl);
    EXPECT_TRUE(o.ssgi);
    EXPECT_EQ(o.frames, 1u);
    EXPECT_EQ(o.orbitDegrees, 0.0f);  // a still camera
    EXPECT_FALSE(o.sunAngle.has_value());  // the scene's sizes
    EXPECT_FALSE(o.lightRadius.has_value());
    EXPECT_EQ(o.shadowRays, 1u);
    EXPECT_FALSE(o.edgeFit);  // its cost (docs/soft_shadows.md)
    EXPECT_FALSE(o.fov.has_value());
    EXPECT_FALSE(o.zUp);
    EXPECT_FALSE(o.autoFrame);
    EXPECT_FALSE(o.ignoreRequired);
    EXPECT_FALSE(o.help);
    EXPECT_EQ(o.ground, DemoOptions::Ground::Auto);
    EXPECT_FALSE(o.exposureEv100.has_value());  // automatic
    EXPECT_FALSE(o.sunIntensity.has_value());   // the scene's
    EXPECT_TRUE(o.fxaa);
}

TEST(DemoCli, ParsesGroundExposureSunIntensityAndAa) {
    DemoOptions o = parseDemoArgs({"--ground", "off", "--exposure", "14.5", "--sun-intensity", "50000", "--aa", "off"});
    EXPECT_EQ(o.ground, DemoOptions::Ground::Off);
    ASSERT_TRUE(o.exposureEv100);
    EXPECT_FLOAT_EQ(*o.exposureEv100, 14.5f);
    ASSERT_TRUE(o.sunIntensity);
    EXPECT_FLOAT_EQ(*o.sunIntensity, 50000.0f);
    EXPECT_FALSE(o.fxaa);
    o = parseDemoArgs({"--ground", "auto", "--exposure", "-10", "--sun-intensity", "0", "--aa", "fxaa"});
    EXPECT_EQ(o.ground, DemoOptions::Ground::Auto);
    EXPECT_EQ(parseDemoArgs({"--ground", "on"}).ground, DemoOptions::Ground::On);
    EXPECT_FLOAT_EQ(*o.exposureEv100, -10.0f);
    EXPECT_FLOAT_EQ(*o.sunIntensity, 0.0f);
    EXPECT_TRUE(o.fxaa);
    for (const char* flag : {"--ground auto|off|on", "--exposure EV", "--sun-intensity LUX", "--aa fxaa|off"})
        EXPECT_NE(demoUsage().find(flag), std::string::npos) << flag;
}

TEST(DemoCli, ParsesLightSizesAndShadowRays) {
    DemoOptions o = parseDemoArgs({"--sun-angle", "5", "--light-radius", "0.25", "--shadow-rays", "64"});
    ASSERT_TRUE(o.sunAngle);
    EXPECT_FLOAT_EQ(*o.sunAngle, 5.0f);
    ASSERT_TRUE(o.lightRadius);
    EXPECT_FLOAT_EQ(*o.lightRadius, 0.25f);
    EXPECT_EQ(o.shadowRays, 64u);
    // Size 0 is hard shadows, and the range ends are accepted.
    o = parseDemoArgs({"--sun-angle", "0", "--light-radius", "0", "--shadow-rays", "1"});
    EXPECT_EQ(o.sunAngle, 0.0f);
    EXPECT_EQ(o.lightRadius, 0.0f);
    EXPECT_EQ(parseDemoArgs({"--sun-angle", "20"}).sunAngle, 20.0f);
    for (const char* flag : {"--sun-angle DEG", "--light-radius M", "--shadow-rays N", "room32", "--edge-fit"})
        EXPECT_NE(demoUsage().find(flag), std::string::npos) << flag;
}

// The denoiser's edge fit is opt-in; PCF has no denoiser, so the two are refused together, and
// with more than one ray per pixel (which the fit does not read) the flag is warned.
TEST(DemoCli, EdgeFitIsOptInAndNeedsTheDenoiser) {
    EXPECT_TRUE(parseDemoArgs({"--edge-fit"}).edgeFit);
    EXPECT_THROW(parseDemoArgs({"--edge-fit", "--shadows", "pcf"}), UserError);
    DemoFrame f;
    f.scene = loadScene("builtin:default");
    f.choice = {ShadowBackend::RayQuery, "test"};
    EXPECT_TRUE(demoIgnoredOptions(parseDemoArgs({"--edge-fit"}), f).empty());
    const std::vector<std::string> w = demoIgnoredOptions(parseDemoArgs({"--edge-fit", "--shadow-rays", "4"}), f);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0], "--edge-fit: the fit reads one ray per light per pixel, not --shadow-rays 4; it changes nothing");
}

TEST(DemoCli, CameraFlags) {
    DemoOptions o = parseDemoArgs({"--fov", "30.5", "--up", "z", "--auto-frame", "--ignore-required"});
    ASSERT_TRUE(o.fov);
    EXPECT_FLOAT_EQ(*o.fov, glm::radians(30.5f));
    EXPECT_TRUE(o.zUp);
    EXPECT_TRUE(o.autoFrame);
    EXPECT_TRUE(o.ignoreRequired);
    EXPECT_FALSE(parseDemoArgs({"--up", "z", "--up=y"}).zUp);  // the last one wins
    EXPECT_FLOAT_EQ(*parseDemoArgs({"--fov", "1"}).fov, glm::radians(1.0f));
    EXPECT_FLOAT_EQ(*parseDemoArgs({"--fov", "179"}).fov, glm::radians(179.0f));
    for (const char* flag : {"--fov DEG", "--up y|z", "--auto-frame", "--ignore-required"})
        EXPECT_NE(demoUsage().find(flag), std::string::npos) << flag;
}

TEST(DemoCli, ParsesEveryFlag) {
    DemoOptions o = parseDemoArgs({"--scene", "a.glb", "--width", "64", "--height", "48", "--out", "x.png",
                                   "--shadows", "pcf", "--light-dir", "0,-2,0", "--camera",
                                   "1,2,3,4,5,6", "--gpu", "nvidia", "--validation", "--mask-features",
                                   "rayquery", "--dump-dir", "d", "--scale", "0.01", "--translate",
                                   "20000,0,0", "--ibl", "on", "--ssgi", "off", "--env", "e.exr", "--view",
                                   "shadow", "--shadow-map-size", "1024", "--frames", "100000", "--orbit", "-1.5"});
    EXPECT_EQ(o.scene, "a.glb");
    EXPECT_EQ(o.width, 64u);
    EXPECT_EQ(o.height, 48u);
    EXPECT_EQ(o.shadows, ShadowMode::Pcf);
    ASSERT_TRUE(o.lightDir);
    EXPECT_FLOAT_EQ(o.lightDir->y, -1.0f);  // normalised
    ASSERT_TRUE(o.camera);
    EXPECT_FLOAT_EQ(o.camera->second.z, 6.0f);
    EXPECT_EQ(o.gpu, "nvidia");
    EXPECT_TRUE(o.validation);
    EXPECT_EQ(o.maskedFeatures, uint32_t(kFeatureRayQuery));
    EXPECT_EQ(o.dumpDir, "d");
    EXPECT_FLOAT_EQ(o.scale, 0.01f);
    EXPECT_FLOAT_EQ(o.translate.x, 20000.0f);
    EXPECT_TRUE(o.ibl);
    EXPECT_FALSE(o.ssgi);
    EXPECT_EQ(o.env, "e.exr");
    EXPECT_EQ(o.viewMode, uint32_t(VOLTEX_VIEW_SHADOW));
    EXPECT_EQ(o.shadowMapSize, 1024u);
    EXPECT_EQ(o.frames, 100000u);
    EXPECT_FLOAT_EQ(o.orbitDegrees, -1.5f);
}

TEST(DemoCli, LaterFlagsOverrideEarlierOnesAndEqualsWorks) {
    DemoOptions o = parseDemoArgs({"--width", "64", "--width=32", "--light-dir=-1,0,0", "-h"});
    EXPECT_EQ(o.width, 32u);
    EXPECT_EQ(o.lightDir, glm::vec3(-1.0f, 0.0f, 0.0f));
    EXPECT_TRUE(o.help);
    EXPECT_NE(demoUsage().find("--frames N"), std::string::npos);
}

TEST(DemoCli, BadValuesAreUsageErrors) {
    const std::vector<std::vector<std::string>> bad = {
        {"--nope"},          {"--width"},          {"--width", "-3"},   {"--width", "1e3"},
        {"--height", "0"},   {"--shadows", "rtx"}, {"--light-dir", "a,b,c"},
        {"--light-dir", "0,0,0"}, {"--camera", "1,2,3"}, {"--camera", "1,1,1,1,1,1"},
        {"--scale", "0"},    {"--scale", "nan"},   {"--ibl", "yes"},    {"--view", "x"},
        {"--mask-features", "warp"}, {"--shadow-map-size", "5"}, {"--frames", "0"}, {"--max-triangles", "0"}, {"--max-triangles", "+5"},
        {"--frames", "100001"}, {"--width", "+64"}, {"--width", " 64"}, {"--width", "64px"},
        {"--light-dir", "1,2,3,"}, {"--translate", "1,,3"}, {"--scale", "inf"}, {"--scale", "1e999"},
        {"--scale", "-1"}, {"--scene", ""}, {"--out", ""}, {"--dump-dir", ""}, {"--validation=yes"},
        {"--sun-angle", "-0.1"}, {"--sun-angle", "20.5"}, {"--sun-angle", "nan"}, {"--sun-angle", "5deg"},
        {"--light-radius", "-1"}, {"--light-radius", "inf"}, {"--shadow-rays", "0"}, {"--shadow-rays", "65"},
        {"--shadow-rays", "2.5"},
        {"--fov", "0"}, {"--fov", "0.99"}, {"--fov", "179.5"}, {"--fov", "180"}, {"--fov", "-30"},
        {"--fov", "wide"}, {"--fov", "nan"}, {"--up", "x"}, {"--up", "Z"}, {"--up", ""}, {"--auto-frame=1"},
        {"--scene", "caf\xe9.gltf", "--dump-dir", "d"}, {"--time", "-1"}, {"--time", "2e9"}, {"--time", "1e9", "--frames", "2"}, {"--fps", "0"}, {"--fps", "5000"}, {"--video", "x.mp4"}, {"--animation", ""},
        {"--ground", "yes"}, {"--ground", ""}, {"--exposure", "31"}, {"--exposure", "-11"}, {"--exposure", "nan"},
        {"--exposure", "auto"}, {"--sun-intensity", "-1"}, {"--sun-intensity", "1e7"}, {"--sun-intensity", "inf"},
        {"--sun-intensity", "100klux"}, {"--aa", "smaa"}, {"--aa", "on"},
        {"--orbit", "46"}, {"--orbit", "-90"}, {"--orbit", "nan"}, {"--orbit", "1deg"},
        {"--scale", "1e30"}, {"--scale", "1e-30"}, {"--translate", "3e38,0,0"}, {"--translate", "0,-2e7,0"},
        {"--camera", "1e30,1e30,1e30,0,0,0"}, {"--out", "--auto-frame"}, {"--dump-dir", "--validation"},
        // What the rest of the line makes do nothing.
        {"--out", "x.jpg"}, {"--out", "noext"}, {"--gpu", ""}, {"--mask-features", ""}, {"--mask-features", ","}, {"--mask-features", "rayquery,,pipeline"},
        {"--orbit", "1"}, {"--orbit", "1", "--frames", "1"}, {"--env", "e.exr", "--ibl", "off"},
        {"--shadow-rays", "4", "--shadows", "pcf"}, {"--shadow-map-size", "512", "--shadows", "rayquery"},
        {"--shadow-map-size", "512", "--shadows", "pipeline"},
        {"stray"}};
    for (const auto& args : bad) {
        try {
            parseDemoArgs(args);
            ADD_FAILURE() << "accepted " << args[0];
        } catch (const UserError& e) {
            EXPECT_EQ(e.exitCode, 2) << args[0];
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
        }
    }
}

TEST(DemoCli, MessagesNameTheFlagAndTheValue) {
    auto message = [](const std::vector<std::string>& args) {
        try {
            parseDemoArgs(args);
        } catch (const UserError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(message({"--scene", ""}), "--scene: empty path");
    EXPECT_EQ(message({"--width", "+64"}), "--width expects an integer from 1 to 16384, got '+64'");
    EXPECT_EQ(message({"--light-dir", "1,2,3,"}), "--light-dir expects 3 comma-separated numbers, got '1,2,3,'");
    EXPECT_EQ(message({"--frames", "0"}), "--frames expects an integer from 1 to 100000, got '0'");
    EXPECT_EQ(message({"--sun-angle", "30"}), "--sun-angle must be from 0 to 20 degrees, not '30'");
    EXPECT_EQ(message({"--light-radius", "-0.5"}), "--light-radius must not be negative, not '-0.5'");
    EXPECT_EQ(message({"--shadow-rays", "0"}), "--shadow-rays expects an integer from 1 to 64, got '0'");
    EXPECT_EQ(message({"--nope"}), "unknown option '--nope' (see --help)");
    EXPECT_EQ(message({"--width"}), "--width needs a value");
    EXPECT_EQ(message({"--fov", "180"}), "--fov must be from 1 to 179 degrees, not '180'");
    EXPECT_EQ(message({"--up", "x"}), "--up must be y or z, not 'x'");
    EXPECT_EQ(message({"--ground", "yes"}), "--ground must be auto, off or on, not 'yes'");
    EXPECT_EQ(message({"--exposure", "40"}), "--exposure must be an EV100 from -10 to 30, not '40'");
    EXPECT_EQ(message({"--sun-intensity", "-5"}), "--sun-intensity must be from 0 to 1000000 lux, not '-5'");
    EXPECT_EQ(message({"--aa", "msaa"}), "--aa must be fxaa or off, not 'msaa'");
    EXPECT_EQ(message({"--scale", "1e30"}), "--scale must be from 0.0001 to 10000, not '1e30'");
    EXPECT_EQ(message({"--translate", "3e38,0,0"}), "--translate coordinates must be within 1e7 of the origin, not '3e38,0,0'");
    EXPECT_EQ(message({"--out", "--auto-frame"}), "--out needs a value, not the option '--auto-frame'");
}

// Only the light's direction counts: a huge vector is normalized without overflowing (a float
// square of 1e20 is infinite: the dump's light_direction came out NaN).
TEST(DemoCli, AHugeLightDirectionIsItsDirection) {
    const DemoOptions o = parseDemoArgs({"--light-dir", "1e20,0,-1e20"});
    ASSERT_TRUE(o.lightDir.has_value());
    EXPECT_NEAR(o.lightDir->x, 0.70710678f, 1e-6f);
    EXPECT_EQ(o.lightDir->y, 0.0f);
    EXPECT_NEAR(o.lightDir->z, -0.70710678f, 1e-6f);
    EXPECT_EQ(parseDemoArgs({"--scale", "0.0001", "--translate", "-1e7,0,1e7"}).scale, 0.0001f);
}

// prepareScene applies the camera flags on the CPU: what the GPU tests then render.
TEST(DemoScene, CameraFlagsReachTheScene) {
    const Scene plain = prepareScene(parseDemoArgs({"--scene", "builtin:default"}));
    ASSERT_TRUE(plain.hasCamera);
    const Scene framed = prepareScene(parseDemoArgs({"--scene", "builtin:default", "--auto-frame", "--fov", "30"}));
    EXPECT_NEAR(framed.camera.yfov, glm::radians(30.0f), 1e-6f);
    EXPECT_GT(glm::length(framed.camera.eye - plain.camera.eye), 1e-3f) << "the file's camera was kept";
    const Bounds b = framed.bounds();
    expectNear(framed.camera.target, b.center());
    EXPECT_NEAR(glm::length(framed.camera.eye - b.center()) * std::sin(glm::radians(15.0f)), b.radius(),
                1e-3f * b.radius());
    // Z up: the scene's extent along Z becomes its extent along Y.
    // (--ground off: upright, the default scene's floor is a wall and auto would add a ground.)
    const Scene upright = prepareScene(parseDemoArgs({"--scene", "builtin:default", "--up", "z", "--ground", "off"}));
    EXPECT_NEAR(upright.bounds().extent().y, plain.bounds().extent().z, 1e-4f);
    EXPECT_NEAR(upright.bounds().extent().z, plain.bounds().extent().y, 1e-4f);
}

TEST(FeatureMask, ParsesLists) {
    EXPECT_EQ(parseFeatureMask(""), 0u);
    EXPECT_EQ(parseFeatureMask("none"), 0u);
    EXPECT_EQ(parseFeatureMask("rayquery,pipeline"), uint32_t(kFeatureRayQuery | kFeatureRayTracingPipeline));
    EXPECT_EQ(parseFeatureMask("accel") & kFeatureRayQuery, uint32_t(kFeatureRayQuery));
    EXPECT_THROW(parseFeatureMask("rayquery,bogus"), UserError);
}

}  // namespace
}  // namespace voltex

namespace voltex {
namespace {

// What the scene or the chosen backend makes do nothing is warned of, one sentence each.
TEST(DemoCli, OptionsTheSceneOrBackendIgnoreAreWarned) {
    DemoFrame f;
    f.scene = loadScene("builtin:default");  // a sun, no point or spot light, no animation
    f.choice = {ShadowBackend::RayQuery, "test"};
    DemoOptions o = parseDemoArgs({"--light-radius", "0.5", "--time", "2", "--shadow-map-size", "512"});
    std::vector<std::string> w = demoIgnoredOptions(o, f);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_EQ(w[0], "--light-radius: builtin:default has no point or spot lights; it changes nothing");
    EXPECT_EQ(w[1], "--time: builtin:default has no animation; it changes nothing");
    EXPECT_EQ(w[2], "--shadow-map-size: the rayquery backend renders no shadow map; it changes nothing");
    f.choice = {ShadowBackend::Pcf, "test"};
    w = demoIgnoredOptions(parseDemoArgs({"--shadow-rays", "4", "--shadow-map-size", "512"}), f);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0], "--shadow-rays: the pcf backend traces no rays; it changes nothing");
    f.scene = loadScene("builtin:room");  // point and spot lights
    EXPECT_TRUE(demoIgnoredOptions(parseDemoArgs({"--light-radius", "0.5"}), f).empty());
}

// A scene of point lights only (a glTF without a directional light): the sun's flags do
// nothing, and several shadow rays find one shadow while no light has a size.
TEST(DemoCli, SunFlagsWithoutASunAndShadowRaysWithoutASizeAreWarned) {
    DemoFrame f;
    f.scene = loadScene("builtin:room");  // point and spot lights, no sun
    ASSERT_FALSE(f.scene.light.enabled());
    for (LocalLight& l : f.scene.localLights) l.radius = 0.0f;
    f.choice = {ShadowBackend::RayQuery, "test"};
    std::vector<std::string> w =
        demoIgnoredOptions(parseDemoArgs({"--scene", "builtin:room", "--light-dir", "0,-1,0", "--sun-angle", "2",
                                          "--shadow-rays", "4"}),
                           f);
    ASSERT_EQ(w.size(), 3u);
    EXPECT_EQ(w[0], "--light-dir: builtin:room has no sun; it changes nothing");
    EXPECT_EQ(w[1], "--sun-angle: builtin:room has no sun; it changes nothing");
    EXPECT_EQ(w[2], "--shadow-rays: no light of builtin:room has a size (the sun's angle and every point or spot "
                    "light's radius are 0), so every ray finds the same shadow; it changes nothing");
    // One light with a radius gives the rays something to sample.
    f.scene.localLights[0].radius = 0.1f;
    EXPECT_TRUE(demoIgnoredOptions(parseDemoArgs({"--shadow-rays", "4"}), f).empty());
    // A sun (--sun-intensity gives the drawn scene one) takes the sun's flags; a sun of angle 0
    // with unsized lights leaves the rays nothing to sample.
    f.scene = loadScene("builtin:default");
    f.scene.light.angularDiameter = 0.0f;
    w = demoIgnoredOptions(parseDemoArgs({"--light-dir", "0,-1,0", "--sun-angle", "0", "--shadow-rays", "2"}), f);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].rfind("--shadow-rays: no light of builtin:default has a size", 0), 0u) << w[0];
    f.scene.light.angularDiameter = 0.01f;
    EXPECT_TRUE(demoIgnoredOptions(parseDemoArgs({"--light-dir", "0,-1,0", "--shadow-rays", "2"}), f).empty());
}

}  // namespace
}  // namespace voltex
