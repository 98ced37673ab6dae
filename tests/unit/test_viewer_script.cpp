// The viewer's --script format and fly-camera math (no window, no GPU).
#include <gtest/gtest.h>

#include "common/errors.h"
#include "viewer/fly_camera.h"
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
