#include "app/cli.h"

#include <cmath>
#include <sstream>

#include "gpu/gpu_context.h"
#include "gpu/vk_check.h"
#include "shaders/shared/frame.h"

namespace voltex {

namespace {
[[noreturn]] void bad(const std::string& msg) { throw UserError(msg, 2); }

std::vector<float> parseFloats(const std::string& flag, const std::string& text, size_t n) {
    std::vector<float> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(parseFloat(flag, item));
    if (out.size() != n)
        bad(flag + " expects " + std::to_string(n) + " comma-separated numbers, got '" + text + "'");
    return out;
}
}  // namespace

float parseFloat(const std::string& flag, const std::string& text) {
    size_t used = 0;
    float v = 0;
    try {
        v = std::stof(text, &used);
    } catch (...) {
        used = 0;
    }
    if (used == 0 || used != text.size() || !std::isfinite(v))
        bad(flag + " expects a number, got '" + text + "'");
    return v;
}

uint32_t parseUint(const std::string& flag, const std::string& text, uint32_t min, uint32_t max) {
    size_t used = 0;
    unsigned long v = 0;
    try {
        if (!text.empty() && text[0] != '-') v = std::stoul(text, &used);
    } catch (...) {
        used = 0;
    }
    if (used == 0 || used != text.size() || v < min || v > max)
        bad(flag + " expects an integer from " + std::to_string(min) + " to " + std::to_string(max) +
            ", got '" + text + "'");
    return uint32_t(v);
}

glm::vec3 parseVec3(const std::string& flag, const std::string& text) {
    std::vector<float> f = parseFloats(flag, text, 3);
    return {f[0], f[1], f[2]};
}

bool parseOnOff(const std::string& flag, const std::string& text) {
    if (text == "on") return true;
    if (text == "off") return false;
    bad(flag + " expects on or off, got '" + text + "'");
}

uint32_t parseViewMode(const std::string& t) {
    const char* names[] = {"final", "albedo", "normal", "position", "depth", "shadow", "ssgi", "ao"};
    for (uint32_t i = 0; i < 8; ++i)
        if (t == names[i]) return i;
    bad("--view must be final, albedo, normal, position, depth, shadow, ssgi or ao, not '" + t + "'");
}

std::string demoUsage() {
    return R"(usage: deferred_demo [options]
Renders a scene with the Voltex deferred renderer and writes a PNG (headless).

  --scene PATH|builtin:NAME   glTF (.gltf/.glb) or OBJ file, or a built-in scene:
                              default, instances, terrain, thin   [builtin:default]
  --width N, --height N       image size                          [1280 x 720]
  --out PNG                   output image                        [out/deferred_demo.png]
  --shadows MODE              auto | rayquery | pipeline | pcf    [auto]
  --light-dir x,y,z           direction the sunlight travels      [the scene's]
  --camera ex,ey,ez,tx,ty,tz  camera eye and target               [the scene's]
  --scale S, --translate x,y,z  transform the whole scene (and camera) first
  --ibl on|off, --ssgi on|off image-based lighting, screen-space GI   [on, on]
  --env PATH|sky|constant:R,G,B  HDR environment (EXR) for IBL     [sky]
  --view MODE                 final | albedo | normal | position | depth | shadow | ssgi | ao
  --shadow-map-size N         PCF shadow map resolution           [2048]
  --dump-dir DIR              also write position.pfm, normal.pfm, shadow.png, final.png, info.json
  --gpu SUBSTRING             pick the Vulkan device whose name contains SUBSTRING
  --mask-features LIST        pretend the device lacks: rayquery,pipeline,accel
                              (also VOLTEX_MASK_FEATURES=LIST)
  --validation                enable the Khronos validation layer
  --help                      this text
)";
}

DemoOptions parseDemoArgs(const std::vector<std::string>& args) {
    DemoOptions o;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) bad(a + " needs a value");
            return args[++i];
        };
        if (a == "--help" || a == "-h") o.help = true;
        else if (a == "--scene") o.scene = value();
        else if (a == "--width") o.width = parseUint(a, value(), 1, 16384);
        else if (a == "--height") o.height = parseUint(a, value(), 1, 16384);
        else if (a == "--out") o.out = value();
        else if (a == "--shadows") o.shadows = parseShadowMode(value());
        else if (a == "--light-dir") {
            glm::vec3 d = parseVec3(a, value());
            if (glm::length(d) < 1e-6f) bad("--light-dir must not be the zero vector");
            o.lightDir = glm::normalize(d);
        } else if (a == "--camera") {
            std::vector<float> f = parseFloats(a, value(), 6);
            glm::vec3 eye{f[0], f[1], f[2]}, target{f[3], f[4], f[5]};
            if (glm::length(eye - target) < 1e-9f) bad("--camera eye and target must differ");
            o.camera = std::make_pair(eye, target);
        } else if (a == "--gpu") o.gpu = value();
        else if (a == "--validation") o.validation = true;
        else if (a == "--mask-features") o.maskedFeatures = parseFeatureMask(value());
        else if (a == "--dump-dir") o.dumpDir = value();
        else if (a == "--scale") {
            o.scale = parseFloat(a, value());
            if (o.scale <= 0.0f) bad("--scale must be positive");
        } else if (a == "--translate") o.translate = parseVec3(a, value());
        else if (a == "--ibl") o.ibl = parseOnOff(a, value());
        else if (a == "--ssgi") o.ssgi = parseOnOff(a, value());
        else if (a == "--env") o.env = value();
        else if (a == "--view") o.viewMode = parseViewMode(value());
        else if (a == "--shadow-map-size") o.shadowMapSize = parseUint(a, value(), 64, 16384);
        else bad("unknown option '" + a + "' (see --help)");
    }
    return o;
}

}  // namespace voltex
