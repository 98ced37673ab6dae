#include "viewer/script.h"

#include <fstream>
#include <sstream>

#include "app/cli.h"
#include "common/cli_parse.h"
#include "common/errors.h"

namespace voltex {

namespace {

struct Spec {
    const char* name;
    size_t minArgs, maxArgs;
};
constexpr Spec kCommands[] = {
    {"hold", 2, 2},       {"look", 2, 2},  {"camera", 1, 1}, {"speed", 1, 1},  {"sun", 2, 2},
    {"backend", 1, 1},    {"view", 1, 1},  {"ibl", 1, 1},    {"ssgi", 1, 1},   {"vsync", 1, 1},
    {"panel", 1, 1},      {"resize", 2, 2}, {"load", 1, 1},  {"screenshot", 1, 1},
    {"await-key", 2, 2},  {"quit", 0, 0},   {"sun-angle", 1, 1}, {"light-radius", 1, 1},
    {"lights", 1, 1},     {"time", 1, 1},  {"pause", 0, 0},  {"play", 0, 0},
};

// Checks the arguments now, so that a typo fails before the window opens, not mid-run.
void checkArgs(const ScriptCommand& c) {
    using namespace cli;
    const std::string& n = c.name;
    const auto& a = c.args;
    if (n == "hold") {
        for (char k : a[0])
            if (std::string_view("wasdqe").find(k) == std::string_view::npos)
                throw UserError("hold: keys must be among w a s d q e, not '" + a[0] + "'", 2);
        parseUint("hold", a[1], 1, 100000);
    } else if (n == "look" || n == "sun") {
        parseFloat(n, a[0]);
        parseFloat(n, a[1]);
    } else if (n == "camera") {
        parseFloats("camera", a[0], 6);
    } else if (n == "speed") {
        if (parseFloat("speed", a[0]) <= 0.0f) throw UserError("speed must be positive", 2);
    } else if (n == "backend") {
        parseShadowMode(a[0]);
    } else if (n == "view") {
        parseDemoArgs({"--view", a[0]});
    } else if (n == "ibl" || n == "ssgi" || n == "vsync" || n == "panel") {
        parseOnOff(n, a[0]);
    } else if (n == "resize") {
        parseUint("resize", a[0], 1, 16384);
        parseUint("resize", a[1], 1, 16384);
    } else if (n == "sun-angle") {
        const float deg = parseFloat("sun-angle", a[0]);
        if (deg < 0.0f || deg > 90.0f) throw UserError("sun-angle: degrees must be in [0, 90]", 2);
    } else if (n == "light-radius" || n == "time") {
        if (parseFloat(n, a[0]) < 0.0f) throw UserError(n + ": must not be negative", 2);
    } else if (n == "lights") {
        parseUint("lights", a[0], 0, 1000000);
    } else if (n == "await-key") {
        if (parseFloat("await-key", a[1]) <= 0.0f) throw UserError("await-key: seconds must be positive", 2);
    }
}

}  // namespace

std::vector<ScriptCommand> parseScript(const std::string& text, const std::string& fileName) {
    std::vector<ScriptCommand> out;
    std::istringstream in(text);
    std::string lineText;
    int line = 0;
    uint64_t last = 0;
    while (std::getline(in, lineText)) {
        ++line;
        if (auto hash = lineText.find('#'); hash != std::string::npos) lineText.resize(hash);
        std::istringstream words(lineText);
        std::vector<std::string> w;
        for (std::string s; words >> s;) w.push_back(s);
        if (w.empty()) continue;
        const std::string where = fileName + ":" + std::to_string(line) + ": ";
        try {
            if (w.size() < 2) throw UserError("expected 'FRAME COMMAND [ARGS]'", 2);
            ScriptCommand c;
            c.frame = cli::parseUint("frame", w[0], 0, UINT32_MAX);
            c.name = w[1];
            c.args.assign(w.begin() + 2, w.end());
            c.line = line;
            const Spec* spec = nullptr;
            for (const Spec& s : kCommands)
                if (c.name == s.name) spec = &s;
            if (!spec) throw UserError("unknown command '" + c.name + "'", 2);
            if (c.args.size() < spec->minArgs || c.args.size() > spec->maxArgs)
                throw UserError(c.name + " takes " + std::to_string(spec->minArgs) +
                                    (spec->maxArgs != spec->minArgs ? "+" : "") + " argument(s)",
                                2);
            if (c.frame < last) throw UserError("frame " + w[0] + " comes before frame " + std::to_string(last), 2);
            checkArgs(c);
            last = c.frame;
            out.push_back(std::move(c));
        } catch (const UserError& e) {
            throw UserError(where + e.what(), 2);
        }
    }
    return out;
}

std::vector<ScriptCommand> loadScript(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw UserError(path + ": cannot read the script", 2);
    std::stringstream ss;
    ss << f.rdbuf();
    return parseScript(ss.str(), path);
}

std::vector<ScriptCommand> ScriptPlayer::step() {
    std::vector<ScriptCommand> due;
    if (paused_) return due;
    while (next_ < commands_.size() && commands_[next_].frame <= frame_) {
        due.push_back(commands_[next_++]);
        if (due.back().name == "await-key") break;  // what follows waits for the key
    }
    if (!due.empty() && due.back().name == "await-key") paused_ = true;
    else ++frame_;
    return due;
}

}  // namespace voltex
