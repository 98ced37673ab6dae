// deferred_demo's command line, parsed into DemoOptions (unit-tested without a GPU).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "renderer/shadow_backend.h"

namespace voltex {

struct DemoOptions {
    std::string scene = "builtin:default";
    uint32_t width = 1280;
    uint32_t height = 720;
    std::string out = "out/deferred_demo.png";
    ShadowMode shadows = ShadowMode::Auto;
    std::optional<glm::vec3> lightDir;  // direction light travels
    std::optional<std::pair<glm::vec3, glm::vec3>> camera;  // eye, target
    std::string gpu;
    bool validation = false;
    uint32_t maskedFeatures = 0;
    std::string dumpDir;
    float scale = 1.0f;
    glm::vec3 translate{0.0f};
    bool ibl = true;   // the demo shows the whole engine by default
    bool ssgi = true;
    std::string env = "sky";
    uint32_t viewMode = 0;
    uint32_t shadowMapSize = 2048;
    bool help = false;
};

// Throws UserError with exit code 2 and one sentence for an unknown flag or a bad value.
DemoOptions parseDemoArgs(const std::vector<std::string>& args);
std::string demoUsage();

// Parsing helpers shared with voltex_bench.
glm::vec3 parseVec3(const std::string& flag, const std::string& text);
uint32_t parseUint(const std::string& flag, const std::string& text, uint32_t min, uint32_t max);
float parseFloat(const std::string& flag, const std::string& text);
bool parseOnOff(const std::string& flag, const std::string& text);
uint32_t parseViewMode(const std::string& text);

}  // namespace voltex
