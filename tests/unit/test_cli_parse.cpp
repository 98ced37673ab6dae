// The strict command-line value parsers and CommandLine shared by all three apps (no GPU).
#include <gtest/gtest.h>

#include "common/cli_parse.h"
#include "gpu/vk_check.h"

namespace voltex::cli {
namespace {

// Runs `parse` expecting a usage error; returns its message.
template <class F>
std::string usageError(F parse) {
    try {
        parse();
    } catch (const UserError& e) {
        EXPECT_EQ(e.exitCode, 2) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
        return e.what();
    }
    ADD_FAILURE() << "accepted";
    return {};
}

TEST(CliParse, UintAcceptsPlainDecimalsInRange) {
    EXPECT_EQ(parseUint("--width", "64", 1, 16384), 64u);
    EXPECT_EQ(parseUint("--width", "1", 1, 16384), 1u);
    EXPECT_EQ(parseUint("--width", "16384", 1, 16384), 16384u);
    EXPECT_EQ(parseUint("--warmup", "0", 0, 10), 0u);
}

TEST(CliParse, UintRejectsSignsSpacesGarbageAndRange) {
    for (const char* text : {"+64", "-5", "-0", " 64", "64 ", "64px", "0x40", "1e3", "6.4", "", "0", "16385",
                             "4294967296", "99999999999999999999"}) {
        const std::string msg = usageError([&] { parseUint("--width", text, 1, 16384); });
        EXPECT_NE(msg.find("--width"), std::string::npos) << msg;
        EXPECT_NE(msg.find("'" + std::string(text) + "'"), std::string::npos) << msg;
    }
}

TEST(CliParse, FloatAcceptsSignedDecimalsAndExponents) {
    EXPECT_FLOAT_EQ(parseFloat("--scale", "0.01"), 0.01f);
    EXPECT_FLOAT_EQ(parseFloat("--scale", "-2.5"), -2.5f);
    EXPECT_FLOAT_EQ(parseFloat("--scale", "1e3"), 1000.0f);
    EXPECT_FLOAT_EQ(parseFloat("--scale", ".5"), 0.5f);
    EXPECT_DOUBLE_EQ(parseDouble("--min-agreement", "0.999"), 0.999);
}

TEST(CliParse, FloatRejectsPlusSpacesGarbageAndNonFinite) {
    for (const char* text : {"+1", " 1", "1 ", "1.5x", "", "nan", "NaN", "inf", "-inf", "infinity", "1e999",
                             "1e39", "0x1p3", "1,5"}) {
        const std::string msg = usageError([&] { parseFloat("--scale", text); });
        EXPECT_NE(msg.find("--scale"), std::string::npos) << msg;
        EXPECT_NE(msg.find("'" + std::string(text) + "'"), std::string::npos) << msg;
    }
    // 1e39 fits a double but not a float.
    EXPECT_DOUBLE_EQ(parseDouble("--scale", "1e39"), 1e39);
    usageError([] { parseDouble("--scale", "1e999"); });
}

TEST(CliParse, NumberListsNeedExactlyTheCountAndNoEmptyItems) {
    EXPECT_EQ(parseVec3("--light-dir", "1,-2,3.5"), glm::vec3(1.0f, -2.0f, 3.5f));
    EXPECT_EQ(parseDVec3("--light", "-1,0,1e4"), glm::dvec3(-1.0, 0.0, 1e4));
    EXPECT_EQ(parseFloats("--camera", "1,2,3,4,5,6", 6).size(), 6u);
    for (const char* text : {"1,2,3,", ",1,2,3", "1,,3", "1,2", "1,2,3,4", "1, 2,3", "1,2,+3", "1,2,nan", "",
                             ",,", "1;2;3"}) {
        const std::string msg = usageError([&] { parseVec3("--light-dir", text); });
        EXPECT_NE(msg.find("--light-dir expects 3 comma-separated numbers"), std::string::npos) << msg;
        EXPECT_NE(msg.find("'" + std::string(text) + "'"), std::string::npos) << msg;
    }
    usageError([] { parseDVec3("--light", "1,2,3,"); });
}

TEST(CliParse, ListsRejectEmptyItems) {
    EXPECT_EQ(splitList("--scenes", "default,tri10k"), (std::vector<std::string>{"default", "tri10k"}));
    EXPECT_EQ(splitList("--scenes", "a"), std::vector<std::string>{"a"});
    for (const char* text : {"", "a,", ",a", "a,,b"})
        EXPECT_NE(usageError([&] { splitList("--scenes", text); }).find("--scenes has an empty item"),
                  std::string::npos);
}

TEST(CliParse, ChoicesAndOnOff) {
    constexpr std::string_view kNames[] = {"ci", "lavapipe", "full"};
    EXPECT_EQ(parseChoice("--preset", "lavapipe", kNames), 1u);
    EXPECT_EQ(usageError([&] { parseChoice("--preset", "Full", kNames); }),
              "--preset must be ci, lavapipe or full, not 'Full'");
    usageError([&] { parseChoice("--preset", " ci", kNames); });
    EXPECT_TRUE(parseOnOff("--ibl", "on"));
    EXPECT_FALSE(parseOnOff("--ibl", "off"));
    for (const char* text : {"yes", "ON", "1", "true", "", "on "}) usageError([&] { parseOnOff("--ibl", text); });
}

TEST(CliParse, EmptyPathsAreNamed) {
    EXPECT_EQ(parsePath("--scene", "a.glb"), "a.glb");
    EXPECT_EQ(usageError([] { parsePath("--scene", ""); }), "--scene: empty path");
}

struct Parsed {
    std::vector<std::string> events;
};

// A command line with one value option and one flag that records what it saw.
Parsed parse(const std::vector<std::string>& args) {
    Parsed p;
    CommandLine cl;
    cl.option("--size", [&](const std::string& v) { p.events.push_back("size=" + v); });
    cl.option("--name,-n", [&](const std::string& v) { p.events.push_back("name=" + v); });
    cl.flag("--verbose,-v", [&] { p.events.push_back("verbose"); });
    cl.parse(args);
    return p;
}

TEST(CommandLine, CallsHandlersInCommandLineOrder) {
    EXPECT_EQ(parse({"--size", "1", "-v", "--name", "a", "--size=2", "-n", "b"}).events,
              (std::vector<std::string>{"size=1", "verbose", "name=a", "size=2", "name=b"}));
    // A value may be a negative number or nothing (the handler judges it), but not the next
    // option (UsageErrorsAreOneSentence).
    EXPECT_EQ(parse({"--size", "-5,0,0", "--name", "-", "--size", ""}).events,
              (std::vector<std::string>{"size=-5,0,0", "name=-", "size="}));
    EXPECT_TRUE(parse({}).events.empty());
}

TEST(CommandLine, UsageErrorsAreOneSentence) {
    EXPECT_EQ(usageError([] { parse({"--bogus"}); }), "unknown option '--bogus' (see --help)");
    EXPECT_EQ(usageError([] { parse({"--size", "1", "-x", "2"}); }), "unknown option '-x' (see --help)");
    EXPECT_EQ(usageError([] { parse({"stray"}); }), "unexpected argument 'stray' (see --help)");
    EXPECT_EQ(usageError([] { parse({"--verbose", "--size"}); }), "--size needs a value");
    EXPECT_EQ(usageError([] { parse({"--size="}); }), "--size needs a value");
    // An option where the value should be: "--out --auto-frame" wrote a file named --auto-frame.
    EXPECT_EQ(usageError([] { parse({"--name", "--verbose"}); }), "--name needs a value, not the option '--verbose'");
    EXPECT_EQ(usageError([] { parse({"-n", "--size", "3"}); }), "--name needs a value, not the option '--size'");
    EXPECT_EQ(usageError([] { parse({"--size=--name"}); }), "--size needs a value, not the option '--name'");
    EXPECT_EQ(usageError([] { parse({"--verbose=no"}); }), "--verbose takes no value, got 'no'");
    // --help is each app's own option, not CLI11's.
    EXPECT_EQ(usageError([] { parse({"--help"}); }), "unknown option '--help' (see --help)");
}

TEST(CommandLine, HandlerErrorsStopTheParse) {
    std::vector<std::string> seen;
    CommandLine cl;
    cl.option("--size", [&](const std::string& v) {
        seen.push_back(v);
        parseUint("--size", v, 1, 10);
    });
    EXPECT_EQ(usageError([&] { cl.parse({"--size", "3", "--size", "0", "--size", "4"}); }),
              "--size expects an integer from 1 to 10, got '0'");
    EXPECT_EQ(seen, (std::vector<std::string>{"3", "0"}));
}

}  // namespace
}  // namespace voltex::cli
