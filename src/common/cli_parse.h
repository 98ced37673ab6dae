// What every Voltex command line (deferred_demo, voltex_bench, voltex_reference) shares: one
// CLI11-based option matcher and the strict value parsers.
//
// A value is accepted only if the whole text is that value: no sign where none means anything
// (an unsigned count, a '+' anywhere), no surrounding spaces, no trailing text ("64px"), no
// empty or trailing list items ("1,,3", "1,2,3,"), finite numbers only (no nan, inf or a float
// overflow such as 1e999), and the documented range. Every rejection is a UserError with exit
// code 2 and one sentence naming the flag and the text it was given.
//
// CLI11 is header-only and large, so only cli_parse.cpp includes it; the apps declare their
// options through CommandLine.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace CLI {
class App;
}

namespace voltex::cli {

// Matches a command line against the options declared on it. Each occurrence of an option
// calls its handler right there, in command-line order, so a later occurrence overrides an
// earlier one and the first bad value is the one reported.
class CommandLine {
public:
    CommandLine();
    ~CommandLine();
    CommandLine(const CommandLine&) = delete;
    CommandLine& operator=(const CommandLine&) = delete;

    // `names`: comma-separated, e.g. "--verbose,-v". `--name=value` works as `--name value`,
    // and a value may start with '-' (--translate -5,0,0) but not with "--" (the next option:
    // "--out needs a value, not the option '--auto-frame'").
    void option(const std::string& names, std::function<void(const std::string& value)> handler);
    void flag(const std::string& names, std::function<void()> handler);

    // Throws UserError (exit 2) for an unknown option, a missing value, or whatever a handler
    // throws. --help is not built in: each app declares it and prints its own usage text.
    void parse(const std::vector<std::string>& args);

private:
    std::unique_ptr<CLI::App> app_;
};

uint32_t parseUint(std::string_view flag, std::string_view text, uint32_t min, uint32_t max);
// A '-' is accepted (a coordinate may be negative); callers check the range they need.
float parseFloat(std::string_view flag, std::string_view text);
double parseDouble(std::string_view flag, std::string_view text);
// Exactly `count` comma-separated numbers.
std::vector<float> parseFloats(std::string_view flag, std::string_view text, size_t count);
glm::vec3 parseVec3(std::string_view flag, std::string_view text);
glm::dvec3 parseDVec3(std::string_view flag, std::string_view text);

// Comma-separated items, none empty and at least one.
std::vector<std::string> splitList(std::string_view flag, std::string_view text);
// The index of `text` in `names`; otherwise "FLAG must be a, b or c, not 'x'".
size_t parseChoice(std::string_view flag, std::string_view text, std::span<const std::string_view> names);
bool parseOnOff(std::string_view flag, std::string_view text);
// A file or directory name: anything but empty ("--scene: empty path").
std::string parsePath(std::string_view flag, std::string_view text);

}  // namespace voltex::cli
