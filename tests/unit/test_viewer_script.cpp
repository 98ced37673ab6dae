// The viewer's --script format and fly-camera math (no window, no GPU).
#include <gtest/gtest.h>

#include "common/errors.h"
#include "viewer/fly_camera.h"
#include "viewer/scene_controls.h"
#include "viewer/script.h"

using namespace voltex;

TEST(ViewerScript, ParsesCommandsAndPlaysThemOnTheirFrames) {
    const auto cmds = parseScript("# comment\n0 screenshot a.png\n2 hold wd 3 # inline\n2 backend pcf\n5 quit\n", "s");
    ASSERT_EQ(cmds.size(), 4u);
    EXPECT_EQ(cmds[1].name, "hold");
    EXPECT_EQ(cmds[1].args, (std::vector<std::string>{"wd", "3"}));
    EXPECT_EQ(cmds[1].line, 3);
    ScriptPlayer p(cmds);
    EXPECT_EQ(p.step().size(), 1u);  // frame 0
    EXPECT_TRUE(p.step().empty());   // frame 1
    EXPECT_EQ(p.step().size(), 2u);  // frame 2
    p.step();
    p.step();
    EXPECT_EQ(p.step().front().name, "quit");
    EXPECT_TRUE(p.done());
}

TEST(ViewerScript, AwaitKeyStopsTheClock) {
    ScriptPlayer p(parseScript("0 await-key F12 5\n0 screenshot b.png\n1 quit\n", "s"));
    EXPECT_EQ(p.step().front().name, "await-key");
    EXPECT_TRUE(p.paused());
    EXPECT_TRUE(p.step().empty());
    p.pause(false);
    EXPECT_EQ(p.step().front().name, "screenshot");
    EXPECT_EQ(p.step().front().name, "quit");
}

TEST(ViewerScript, BadLinesNameTheFileAndLine) {
    auto message = [](const std::string& text) {
        try {
            parseScript(text, "f.script");
        } catch (const UserError& e) {
            EXPECT_EQ(e.exitCode, 2);
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("1 fly\n"), "f.script:1: unknown command 'fly'");
    EXPECT_NE(message("\n3 hold x 2\n").find("f.script:2: hold"), std::string::npos);
    EXPECT_NE(message("5 quit\n2 quit\n").find("f.script:2:"), std::string::npos);
    EXPECT_NE(message("1 backend fast\n").find("f.script:1:"), std::string::npos);
    EXPECT_NE(message("1 view tiles\n").find("f.script:1:"), std::string::npos);
    EXPECT_NE(message("-1 quit\n").find("f.script:1:"), std::string::npos);
    EXPECT_NE(message("1 look 5\n").find("takes 2"), std::string::npos);
}

TEST(ViewerScript, ParsesLightAndAnimationCommands) {
    const auto cmds = parseScript("1 sun-angle 2.5\n1 light-radius 0.25\n2 lights 0\n3 pause\n3 time 1.5\n4 play\n", "s");
    ASSERT_EQ(cmds.size(), 6u);
    EXPECT_EQ(cmds[0].name, "sun-angle");
    EXPECT_EQ(cmds[0].args, (std::vector<std::string>{"2.5"}));
    EXPECT_EQ(cmds[2].name, "lights");
    EXPECT_EQ(cmds[2].args, (std::vector<std::string>{"0"}));
    EXPECT_EQ(cmds[3].name, "pause");
    EXPECT_TRUE(cmds[3].args.empty());
    EXPECT_EQ(cmds[4].name, "time");
    EXPECT_EQ(cmds[4].frame, 3u);
    EXPECT_EQ(cmds[5].name, "play");
}

TEST(ViewerScript, BadLightAndAnimationArgumentsFailBeforeTheRun) {
    auto fails = [](const std::string& text, const std::string& expect) {
        try {
            parseScript(text, "f.script");
        } catch (const UserError& e) {
            EXPECT_EQ(e.exitCode, 2);
            EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
            return;
        }
        ADD_FAILURE() << "no error for: " << text;
    };
    fails("1 sun-angle -1\n", "f.script:1: sun-angle");
    fails("1 sun-angle 91\n", "f.script:1: sun-angle");
    fails("1 sun-angle wide\n", "f.script:1:");
    fails("1 light-radius -0.5\n", "f.script:1: light-radius");
    fails("1 lights -1\n", "f.script:1:");
    fails("1 lights 2.5\n", "f.script:1:");
    fails("1 time -2\n", "f.script:1: time");
    fails("1 time\n", "takes 1");
    fails("1 pause now\n", "takes 0");
    fails("1 play 1\n", "takes 0");
}

TEST(ViewerControls, EnablesTheFirstLocalLightsWithTheChosenRadius) {
    std::vector<LocalLight> lights(3);
    for (size_t i = 0; i < lights.size(); ++i) {
        lights[i].radius = 0.1f * float(i + 1);
        lights[i].name = "l" + std::to_string(i);
    }
    const auto two = enabledLocalLights(lights, 2, std::nullopt);
    ASSERT_EQ(two.size(), 2u);
    EXPECT_EQ(two[1].name, "l1");
    EXPECT_FLOAT_EQ(two[1].radius, 0.2f);  // its own until a radius is chosen
    const auto all = enabledLocalLights(lights, 10, 0.5f);
    ASSERT_EQ(all.size(), 3u);
    for (const LocalLight& l : all) EXPECT_FLOAT_EQ(l.radius, 0.5f);
    EXPECT_TRUE(enabledLocalLights(lights, 0, 0.5f).empty());
}

TEST(ViewerControls, AnimationTimeLoopsOverTheDuration) {
    EXPECT_FLOAT_EQ(advanceAnimationTime(0.5f, 0.25f, 2.0f), 0.75f);
    EXPECT_NEAR(advanceAnimationTime(1.9f, 0.2f, 2.0f), 0.1f, 1e-5f);
    EXPECT_FLOAT_EQ(advanceAnimationTime(1.0f, 0.5f, 0.0f), 0.0f);
}

TEST(FlyCamera, KeepsTheViewAndMovesAlongIt) {
    Camera c;
    c.eye = {0, 1, 5};
    c.target = {0, 1, 0};
    FlyCamera f(c, 4.0f);
    EXPECT_NEAR(glm::length(f.forward() - glm::vec3(0, 0, -1)), 0.0f, 1e-5f);
    f.setSpeed(2.0f);
    FlyInput in;
    in.move.z = 1.0f;
    f.apply(in, 0.5f);
    EXPECT_NEAR(glm::length(f.camera().eye - glm::vec3(0, 1, 4)), 0.0f, 1e-5f);
    in = {};
    in.look.y = 200.0f;  // pitch is clamped short of straight up
    f.apply(in, 0.0f);
    EXPECT_LT(glm::dot(f.forward(), glm::vec3(0, 1, 0)), 1.0f);
    EXPECT_GT(glm::dot(f.forward(), glm::vec3(0, 1, 0)), 0.99f);
}

TEST(FlyCamera, KeepsAnOrthographicLens) {
    Camera c;
    c.eye = {0, 1, 5};
    c.projection = Projection::Orthographic;
    c.xmag = 3.0f;
    c.ymag = 2.0f;
    const Camera flown = FlyCamera(c, 4.0f).camera();
    EXPECT_EQ(flown.projection, Projection::Orthographic);
    EXPECT_FLOAT_EQ(flown.xmag, 3.0f);
    EXPECT_FLOAT_EQ(flown.ymag, 2.0f);
}

TEST(FlyCamera, SunAnglesRoundTrip) {
    const glm::vec3 d = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
    const glm::vec3 back = directionFromSun(sunFromDirection(d));
    EXPECT_NEAR(glm::length(back - d), 0.0f, 1e-5f);
    EXPECT_GT(sunFromDirection(d).elevation, 0.0f);
}
