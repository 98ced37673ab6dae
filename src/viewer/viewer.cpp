#include "viewer/viewer.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>

#include "app/demo.h"
#include "common/cli_parse.h"
#include "common/errors.h"
#include "gpu/vk_check.h"
#include "scene/animation.h"
#include "shaders/shared/frame.h"
#include "viewer/fly_camera.h"
#include "viewer/scene_controls.h"
#include "viewer/script.h"
#include "viewer/swapchain.h"

namespace voltex {

namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kViewNames[] = {"final", "albedo", "normal", "position", "depth", "shadow", "ssgi", "ao"};
static_assert(std::size(kViewNames) == VOLTEX_VIEW_AO + 1);

bool hasFlag(const std::vector<std::string>& args, const char* flag) {
    const std::string eq = std::string(flag) + "=";
    return std::any_of(args.begin(), args.end(), [&](const std::string& a) { return a == flag || a.rfind(eq, 0) == 0; });
}

struct ViewerFlags {
    std::string script;
    bool vsync = true;
    std::vector<std::string> demoArgs;  // what parseDemoArgs takes
};

// Takes the viewer's own flags out; the rest are deferred_demo's.
ViewerFlags splitArgs(const std::vector<std::string>& args) {
    ViewerFlags f;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&](const char* flag) -> std::optional<std::string> {
            const std::string eq = std::string(flag) + "=";
            if (a.rfind(eq, 0) == 0) return a.substr(eq.size());
            if (a != flag) return std::nullopt;
            if (i + 1 >= args.size()) throw UserError(std::string(flag) + " needs a value", 2);
            return args[++i];
        };
        if (a == "--window") continue;
        if (auto v = value("--script")) f.script = cli::parsePath("--script", *v);
        else if (auto v2 = value("--vsync")) f.vsync = cli::parseOnOff("--vsync", *v2);
        else f.demoArgs.push_back(a);
    }
    return f;
}

std::string keyName(int key) {
    if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) return std::string(1, char('a' + key - GLFW_KEY_A));
    if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9) return std::string(1, char('0' + key - GLFW_KEY_0));
    if (key >= GLFW_KEY_F1 && key <= GLFW_KEY_F25) return "F" + std::to_string(key - GLFW_KEY_F1 + 1);
    if (key == GLFW_KEY_SPACE) return "space";
    if (key == GLFW_KEY_ESCAPE) return "escape";
    return "key" + std::to_string(key);
}

bool sameKey(const std::string& a, const std::string& b) {
    return a.size() == b.size() &&
           std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return std::tolower(x) == std::tolower(y); });
}

std::string formatBytes(double bytes) {
    char buf[64];
    if (bytes >= 1024.0 * 1024.0) snprintf(buf, sizeof buf, "%.2f MiB", bytes / (1024.0 * 1024.0));
    else snprintf(buf, sizeof buf, "%.1f KiB", bytes / 1024.0);
    return buf;
}

struct GlfwSession {
    GlfwSession() {
        if (!glfwInit()) throw UserError("cannot open a window: GLFW could not initialise (is DISPLAY set?)");
    }
    ~GlfwSession() { glfwTerminate(); }
};

struct WindowOwner {
    GLFWwindow* window = nullptr;
    ~WindowOwner() {
        if (window) glfwDestroyWindow(window);
    }
};

// The settings a rebuild of the DeferredPipeline applies.
struct Wanted {
    ShadowBackend backend;
    uint32_t viewMode;
    bool ibl, ssgi;
};

class Viewer {
public:
    Viewer(DemoOptions o, ViewerFlags f, std::ostream& out, std::ostream& err);
    ~Viewer() { shutdown(); }
    int run();
    // Destroys everything but the GPU context (so that what teardown makes the validation
    // layer say is counted), then reports validation messages as exit code 3.
    int shutdownAndCheckValidation();

private:
    static Viewer& self(GLFWwindow* w) { return *static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }
    void onKey(int key, int action);
    void recreateSwapchain();
    void rebuildPipeline(const Wanted& w);
    void loadScene(const std::string& path);
    void warnUnshadowedLights();
    void runScript();
    void scriptCommand(const ScriptCommand& c);
    void buildPanel();
    void updateCamera(float dt);
    // Animation and lights: the panel and the script edit the viewer's copy, and every frame
    // sends the pose (when the time moved), then the lights, so that the edits win over what
    // the pose moved.
    void resetSceneControls();
    void advanceAnimation(float dt);
    void sendPose();
    void reportLights();
    void collectTimings();
    void renderAndPresent();
    void writeScreenshot(const std::vector<uint8_t>& pixels, VkExtent2D size, bool bgra, const std::string& path);
    void updateTitle();
    void shutdown();
    std::vector<ShadowBackend> supportedBackends() const;
    std::string nextScreenshotPath();

    DemoOptions options_;
    ViewerFlags flags_;
    std::ostream& out_;
    std::ostream& err_;
    GlfwSession glfw_;
    WindowOwner window_;
    std::unique_ptr<GpuContext> ctx_;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    std::unique_ptr<Swapchain> swapchain_;
    VkDescriptorPool imguiPool_ = VK_NULL_HANDLE;
    bool imguiVulkan_ = false, imguiGlfw_ = false;
    struct PresentSlot {
        UniqueCommandPool pool;
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        uint64_t serial = 0;
    };
    std::vector<PresentSlot> slots_;
    uint64_t presented_ = 0;

    Scene scene_;
    std::string sceneName_;
    std::unique_ptr<DeferredPipeline> pipeline_;
    Wanted current_{};
    std::optional<Wanted> pendingRebuild_;
    std::optional<std::string> pendingLoad_;
    std::optional<bool> pendingVsync_;
    FlyCamera fly_;
    SunAngles sun_;
    DirectionalLight light_;  // direction from sun_; angularDiameter from the panel
    // The scene's point/spot lights as the current pose places them (the scene's own when it
    // has no nodes), of which the first localLightCount_ are on, each with radius
    // localRadius_ once the panel or the script set one (until then, its own).
    std::vector<LocalLight> posedLocalLights_;
    uint32_t localLightCount_ = 0;
    std::optional<float> localRadius_;
    bool reportLights_ = false;  // a script changed a light: print what the pipeline got
    // The animation played (-1: none, a static scene or one without animations), its time,
    // and whether the time advances by itself.
    int animation_ = -1;
    float animTime_ = 0.0f;
    bool playing_ = false;
    bool scrubbing_ = false;  // the time slider is held: the panel, not the clock, moves time
    bool poseDirty_ = false;  // animTime_ (or the scene) changed: the pipeline needs the pose

    // input
    std::vector<int> pressed_;  // key presses since the last frame
    float scroll_ = 0.0f;
    bool looking_ = false;
    double lastX_ = 0, lastY_ = 0;
    bool fbResized_ = true;

    // script
    std::optional<ScriptPlayer> script_;
    std::map<char, uint32_t> holds_;
    glm::vec2 scriptLook_{0.0f};
    std::string awaitKey_;
    Clock::time_point awaitSince_;
    float awaitSeconds_ = 0;
    bool quit_ = false;
    int exitCode_ = 0;

    // ui state
    bool panel_ = true;
    std::string lastError_;
    bool droppedReported_ = false;  // this pipeline's undrawn blended surfaces were reported
    std::vector<std::string> screenshotRequests_;
    std::string lastScreenshot_;
    int screenshotCount_ = 0;
    FrameTimings timings_;
    std::deque<float> gpuHistory_, fpsHistory_;
    Clock::time_point lastFrame_ = Clock::now();
};

Viewer::Viewer(DemoOptions o, ViewerFlags f, std::ostream& out, std::ostream& err)
    : options_(std::move(o)), flags_(std::move(f)), out_(out), err_(err) {
    if (!flags_.script.empty()) script_.emplace(loadScript(flags_.script));
    scene_ = prepareScene(options_);
    sceneName_ = options_.scene;
    if (!options_.animation.empty() && scene_.animations.empty())
        throw UserError(options_.scene + ": --animation: the scene has no animations", 2);
    if (!scene_.nodes.empty()) animation_ = findAnimation(scene_, options_.animation);
    animTime_ = options_.time;

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    window_.window = glfwCreateWindow(int(options_.width), int(options_.height), "Voltex", nullptr, nullptr);
    if (!window_.window) throw UserError("cannot open a window (glfwCreateWindow failed)");
    GLFWwindow* win = window_.window;
    glfwSetWindowUserPointer(win, this);
    // Installed before ImGui's, which chains to them.
    glfwSetKeyCallback(win, [](GLFWwindow* w, int key, int, int action, int) { self(w).onKey(key, action); });
    glfwSetScrollCallback(win, [](GLFWwindow* w, double, double dy) { self(w).scroll_ += float(dy); });
    glfwSetDropCallback(win, [](GLFWwindow* w, int count, const char** paths) {
        if (count > 0) self(w).pendingLoad_ = paths[count - 1];
    });
    glfwSetFramebufferSizeCallback(win, [](GLFWwindow* w, int, int) { self(w).fbResized_ = true; });

    if (!glfwVulkanSupported()) throw UserError("GLFW finds no Vulkan loader for windows");
    GpuContextOptions co;
    co.validation = options_.validation;
    co.gpuFilter = options_.gpu;
    co.maskedFeatures = options_.maskedFeatures;
    uint32_t extCount = 0;
    const char** exts = glfwGetRequiredInstanceExtensions(&extCount);
    if (!exts) throw UserError("GLFW reports no Vulkan surface extensions for this window system");
    co.instanceExtensions.assign(exts, exts + extCount);
    co.presentation = true;
    ctx_ = std::make_unique<GpuContext>(co);
    VK_CHECK(glfwCreateWindowSurface(ctx_->instance(), win, nullptr, &surface_));
    swapchain_ = std::make_unique<Swapchain>(*ctx_, surface_);
    int w, h;
    glfwGetFramebufferSize(win, &w, &h);
    swapchain_->recreate({uint32_t(std::max(w, 1)), uint32_t(std::max(h, 1))}, flags_.vsync);
    fbResized_ = false;

    for (uint32_t i = 0; i < kFramesInFlight; ++i) {
        PresentSlot& s = slots_.emplace_back();
        VkCommandPoolCreateInfo ci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        ci.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
        ci.queueFamilyIndex = ctx_->queueFamily();
        VkCommandPool pool;
        VK_CHECK(vkCreateCommandPool(ctx_->device(), &ci, nullptr, &pool));
        s.pool = UniqueCommandPool(ctx_->device(), pool);
        VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        ai.commandPool = pool;
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        VK_CHECK(vkAllocateCommandBuffers(ctx_->device(), &ai, &s.cmd));
    }

    // ---- ImGui
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
    ImGui::StyleColorsDark();
    ImGui::GetStyle().Colors[ImGuiCol_WindowBg].w = 1.0f;  // opaque panel (the test finds its colour)
    ImGui_ImplGlfw_InitForVulkan(win, true);
    imguiGlfw_ = true;
    VkDescriptorPoolSize poolSize{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8};
    VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pci.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    pci.maxSets = 8;
    pci.poolSizeCount = 1;
    pci.pPoolSizes = &poolSize;
    VK_CHECK(vkCreateDescriptorPool(ctx_->device(), &pci, nullptr, &imguiPool_));
    ImGui_ImplVulkan_InitInfo ii{};
    ii.Instance = ctx_->instance();
    ii.PhysicalDevice = ctx_->physicalDevice();
    ii.Device = ctx_->device();
    ii.QueueFamily = ctx_->queueFamily();
    ii.Queue = ctx_->queue();
    ii.DescriptorPool = imguiPool_;
    // ImGui keeps ImageCount vertex/index buffer sets and reuses one every ImageCount-th
    // draw; the viewer waits for the frame two back before recording, so frames in flight
    // is the right count.
    ii.MinImageCount = kFramesInFlight;
    ii.ImageCount = kFramesInFlight;
    ii.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ii.CheckVkResultFn = [](VkResult r) { VK_CHECK(r); };
    if (!ImGui_ImplVulkan_Init(&ii, swapchain_->renderPass())) throw UserError("ImGui's Vulkan backend failed to start");
    imguiVulkan_ = true;
    ctx_->submitAndWait([](CommandRecorder& rec) { ImGui_ImplVulkan_CreateFontsTexture(rec.cmd()); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();

    // ---- renderer
    const BackendChoice choice = chooseShadowBackend(options_.shadows, *ctx_);
    current_ = {choice.backend, options_.viewMode, options_.ibl, options_.ssgi};
    light_ = scene_.light;
    sun_ = sunFromDirection(light_.direction);
    fly_ = FlyCamera(scene_.camera, glm::length(scene_.bounds().max - scene_.bounds().min));
    resetSceneControls();
    rebuildPipeline(current_);
    if (!pipeline_) throw UserError(lastError_);
    out_ << "window: " << swapchain_->extent().width << "x" << swapchain_->extent().height << ", "
         << swapchain_->imageCount() << " images, "
         << (swapchain_->presentMode() == VK_PRESENT_MODE_FIFO_KHR ? "vsync" : "no vsync") << "\n";
    out_ << "gpu: " << ctx_->deviceName() << " [" << ctx_->driverInfo() << "]\n";
    out_ << "shadows: " << backendName(current_.backend) << " (" << choice.reason << ")\n";
    warnUnshadowedLights();
    out_.flush();
}

void Viewer::shutdown() {
    if (ctx_) vkDeviceWaitIdle(ctx_->device());
    pipeline_.reset();
    if (imguiVulkan_) ImGui_ImplVulkan_Shutdown();
    imguiVulkan_ = false;
    if (imguiGlfw_) ImGui_ImplGlfw_Shutdown();
    imguiGlfw_ = false;
    if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
    if (imguiPool_) vkDestroyDescriptorPool(ctx_->device(), imguiPool_, nullptr);
    imguiPool_ = VK_NULL_HANDLE;
    slots_.clear();
    swapchain_.reset();
    if (surface_) vkDestroySurfaceKHR(ctx_->instance(), surface_, nullptr);
    surface_ = VK_NULL_HANDLE;
}

int Viewer::shutdownAndCheckValidation() {
    shutdown();
    return validationExitCode(*ctx_, err_);
}

std::vector<ShadowBackend> Viewer::supportedBackends() const {
    std::vector<ShadowBackend> b;
    if (ctx_->features().rayQuery) b.push_back(ShadowBackend::RayQuery);
    if (ctx_->features().rayTracingPipeline) b.push_back(ShadowBackend::Pipeline);
    b.push_back(ShadowBackend::Pcf);
    return b;
}

void Viewer::updateTitle() {
    const std::string title = "Voltex - " + ctx_->deviceName() + " - " + backendName(current_.backend) + " shadows";
    glfwSetWindowTitle(window_.window, title.c_str());
}

void Viewer::onKey(int key, int action) {
    if (action != GLFW_PRESS) return;
    pressed_.push_back(key);
    const bool uiTyping = ImGui::GetCurrentContext() && ImGui::GetIO().WantTextInput;
    if (uiTyping) return;
    if (key == GLFW_KEY_F12) screenshotRequests_.push_back(nextScreenshotPath());
    if (key == GLFW_KEY_F1) panel_ = !panel_;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window_.window, GLFW_TRUE);
}

std::string Viewer::nextScreenshotPath() {
    std::filesystem::path dir = "out";
    if (hasFlag(flags_.demoArgs, "--out")) dir = std::filesystem::path(options_.out).parent_path();
    char name[64];
    snprintf(name, sizeof name, "screenshot-%03d.png", ++screenshotCount_);
    return (dir / name).string();
}

void Viewer::recreateSwapchain() {
    int w, h;
    glfwGetFramebufferSize(window_.window, &w, &h);
    swapchain_->recreate({uint32_t(w), uint32_t(h)}, pendingVsync_.value_or(swapchain_->vsync()));
    pendingVsync_.reset();
    const VkExtent2D e = swapchain_->extent();
    if (pipeline_ && (pipeline_->settings().width != e.width || pipeline_->settings().height != e.height))
        pipeline_->resize(e.width, e.height);
}

void Viewer::rebuildPipeline(const Wanted& w) {
    RenderSettings rs;
    rs.width = swapchain_->extent().width;
    rs.height = swapchain_->extent().height;
    rs.backend = w.backend;
    rs.viewMode = w.viewMode;
    rs.ibl.enabled = w.ibl;
    rs.ibl.environment = options_.env;
    rs.ssgi = w.ssgi;
    rs.shadowMapResolution = options_.shadowMapSize;
    rs.exposureEv100 = options_.exposureEv100;
    rs.fxaa = options_.fxaa;
    rs.animation = animation_;  // the fixed bounds (shadow-map fit, depth range) cover its poses
    rs.time = animTime_;
    try {
        auto fresh = std::make_unique<DeferredPipeline>(*ctx_, scene_, rs);
        ctx_->waitIdle();  // the old pipeline's final image may still be blitted
        pipeline_ = std::move(fresh);
        droppedReported_ = false;
        current_ = w;
        timings_ = {};  // the old pipeline's passes
        gpuHistory_.clear();
        lastError_.clear();
        updateTitle();
    } catch (const std::exception& e) {
        lastError_ = e.what();
        err_ << "error: " << e.what() << "\n";
    }
}

// After each line that names the backend or the scene: the PCF fallback's unshadowed lights.
void Viewer::warnUnshadowedLights() {
    if (const std::string w = unshadowedLights(current_.backend, scene_.localLights.size()); !w.empty())
        out_ << "warning: " << w << "\n";
}

void Viewer::loadScene(const std::string& path) {
    DemoOptions o = options_;
    o.scene = path;
    o.scale = 1.0f;
    o.translate = glm::vec3(0.0f);
    o.camera.reset();
    o.lightDir.reset();
    try {
        Scene next = prepareScene(o);
        const int nextAnimation = next.nodes.empty() ? -1 : findAnimation(next, "");
        std::swap(scene_, next);
        auto oldPipeline = std::move(pipeline_);
        const int oldAnimation = std::exchange(animation_, nextAnimation);
        const float oldTime = std::exchange(animTime_, 0.0f);
        const Wanted w = current_;
        rebuildPipeline(w);
        if (!pipeline_) {  // the renderer refused it (e.g. a texture too large): keep the old one
            std::swap(scene_, next);
            pipeline_ = std::move(oldPipeline);
            animation_ = oldAnimation;
            animTime_ = oldTime;
            lastError_ = path + ": " + lastError_;
            return;
        }
        sceneName_ = path;
        light_ = scene_.light;
        sun_ = sunFromDirection(light_.direction);
        fly_ = FlyCamera(scene_.camera, glm::length(scene_.bounds().max - scene_.bounds().min));
        resetSceneControls();
        out_ << "loaded: " << path << " (" << scene_.triangleCount() << " triangles)\n";
        warnUnshadowedLights();
    } catch (const std::exception& e) {
        lastError_ = e.what();
        err_ << "error: " << e.what() << "\n";
    }
}

void Viewer::scriptCommand(const ScriptCommand& c) {
    const auto& a = c.args;
    const std::string& n = c.name;
    auto fail = [&](const std::string& why) {
        throw UserError(flags_.script + ":" + std::to_string(c.line) + ": " + why, 2);
    };
    if (n == "hold") {
        for (char k : a[0]) holds_[k] = cli::parseUint("hold", a[1], 1, 100000);
    } else if (n == "look") {
        scriptLook_ += glm::vec2(cli::parseFloat("look", a[0]), cli::parseFloat("look", a[1]));
    } else if (n == "camera") {
        const std::vector<float> v = cli::parseFloats("camera", a[0], 6);
        Camera cam = fly_.camera();
        cam.eye = {v[0], v[1], v[2]};
        cam.target = {v[3], v[4], v[5]};
        const float speed = fly_.speed();
        fly_ = FlyCamera(cam, 0.0f);
        fly_.setSpeed(speed);
    } else if (n == "speed") {
        fly_.setSpeed(cli::parseFloat("speed", a[0]));
    } else if (n == "sun") {
        sun_ = {cli::parseFloat("sun", a[0]), cli::parseFloat("sun", a[1])};
    } else if (n == "backend") {
        Wanted w = pendingRebuild_.value_or(current_);
        try {
            w.backend = chooseShadowBackend(parseShadowMode(a[0]), *ctx_).backend;
        } catch (const UserError& e) {
            fail(e.what());
        }
        pendingRebuild_ = w;
    } else if (n == "view" || n == "ibl" || n == "ssgi") {
        Wanted w = pendingRebuild_.value_or(current_);
        if (n == "view") w.viewMode = parseDemoArgs({"--view", a[0]}).viewMode;
        if (n == "ibl") w.ibl = cli::parseOnOff("ibl", a[0]);
        if (n == "ssgi") w.ssgi = cli::parseOnOff("ssgi", a[0]);
        pendingRebuild_ = w;
    } else if (n == "vsync") {
        pendingVsync_ = cli::parseOnOff("vsync", a[0]);
    } else if (n == "panel") {
        panel_ = cli::parseOnOff("panel", a[0]);
    } else if (n == "resize") {
        glfwSetWindowSize(window_.window, int(cli::parseUint("resize", a[0], 1, 16384)),
                          int(cli::parseUint("resize", a[1], 1, 16384)));
    } else if (n == "sun-angle") {
        light_.angularDiameter = glm::radians(cli::parseFloat("sun-angle", a[0]));
        reportLights_ = true;
    } else if (n == "light-radius" || n == "lights") {
        if (posedLocalLights_.empty()) fail(n + ": the scene has no point or spot lights");
        if (n == "light-radius") {
            localRadius_ = cli::parseFloat("light-radius", a[0]);
        } else {
            const uint32_t count = cli::parseUint("lights", a[0], 0, 1000000);
            if (count > posedLocalLights_.size())
                fail("lights: the scene has " + std::to_string(posedLocalLights_.size()) + " point/spot light(s), not " +
                     a[0]);
            localLightCount_ = count;
        }
        reportLights_ = true;
    } else if (n == "time" || n == "pause" || n == "play") {
        if (animation_ < 0) fail(n + ": the scene has no animation");
        if (n == "time") {
            animTime_ = std::min(cli::parseFloat("time", a[0]), scene_.animations[animation_].duration);
            poseDirty_ = true;
        }
        if (n != "time") playing_ = n == "play";
        out_ << "animation: " << animTime_ << " s, " << (playing_ ? "playing" : "paused") << "\n";
        out_.flush();
    } else if (n == "load") {
        pendingLoad_ = a[0];
    } else if (n == "screenshot") {
        screenshotRequests_.push_back(a[0]);
    } else if (n == "await-key") {
        awaitKey_ = a[0];
        awaitSeconds_ = cli::parseFloat("await-key", a[1]);
        awaitSince_ = Clock::now();
        out_ << "script: waiting for key " << awaitKey_ << "\n";
        out_.flush();
    } else if (n == "quit") {
        quit_ = true;
    }
}

void Viewer::runScript() {
    if (!script_) return;
    if (!awaitKey_.empty()) {
        const bool seen = std::any_of(pressed_.begin(), pressed_.end(), [&](int k) { return sameKey(keyName(k), awaitKey_); });
        if (seen) {
            out_ << "script: got key " << awaitKey_ << "\n";
            awaitKey_.clear();
            script_->pause(false);
        } else if (std::chrono::duration<float>(Clock::now() - awaitSince_).count() > awaitSeconds_) {
            err_ << "error: " << flags_.script << ": no " << awaitKey_ << " key press within " << awaitSeconds_
                 << " s (await-key)\n";
            exitCode_ = 4;
            quit_ = true;
            return;
        }
    }
    for (const ScriptCommand& c : script_->step()) scriptCommand(c);
}

void Viewer::updateCamera(float dt) {
    const ImGuiIO& io = ImGui::GetIO();
    FlyInput in;
    GLFWwindow* w = window_.window;
    auto down = [&](int key) {
        return glfwGetKey(w, key) == GLFW_PRESS || std::find(pressed_.begin(), pressed_.end(), key) != pressed_.end();
    };
    if (!io.WantCaptureKeyboard) {
        in.move.z += float(down(GLFW_KEY_W)) - float(down(GLFW_KEY_S));
        in.move.x += float(down(GLFW_KEY_D)) - float(down(GLFW_KEY_A));
        in.move.y += float(down(GLFW_KEY_E)) - float(down(GLFW_KEY_Q));
    }
    for (auto it = holds_.begin(); it != holds_.end();) {
        const char k = it->first;
        in.move.z += float(k == 'w') - float(k == 's');
        in.move.x += float(k == 'd') - float(k == 'a');
        in.move.y += float(k == 'e') - float(k == 'q');
        it = --it->second == 0 ? holds_.erase(it) : std::next(it);
    }
    in.move = glm::clamp(in.move, glm::vec3(-1.0f), glm::vec3(1.0f));

    double x, y;
    glfwGetCursorPos(w, &x, &y);
    const bool right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    if (right && !looking_ && !io.WantCaptureMouse) looking_ = true;
    else if (!right) looking_ = false;
    if (looking_) in.look = glm::vec2(float(x - lastX_), float(lastY_ - y)) * 0.15f;
    lastX_ = x;
    lastY_ = y;
    in.look += scriptLook_;
    scriptLook_ = glm::vec2(0.0f);
    if (scroll_ != 0.0f && !io.WantCaptureMouse) fly_.scaleSpeed(scroll_);
    scroll_ = 0.0f;
    fly_.apply(in, dt);
}

void Viewer::resetSceneControls() {
    posedLocalLights_ = scene_.localLights;
    localLightCount_ = uint32_t(posedLocalLights_.size());
    localRadius_.reset();
    playing_ = animation_ >= 0;
    // A scene with nodes is posed (at animTime_, or its rest pose) before its first frame.
    poseDirty_ = !scene_.nodes.empty();
}

void Viewer::advanceAnimation(float dt) {
    if (animation_ < 0 || !playing_ || scrubbing_) return;
    animTime_ = advanceAnimationTime(animTime_, dt, scene_.animations[animation_].duration);
    poseDirty_ = true;
}

void Viewer::sendPose() {
    Pose pose = evaluatePose(scene_, animation_, animTime_);
    posedLocalLights_ = pose.localLights;
    // A sun on an animated node moves with it; the sliders follow (and set it while paused).
    if (scene_.lightNode >= 0) sun_ = sunFromDirection(pose.light.direction);
    SceneUpdate up;
    up.pose = std::move(pose);
    pipeline_->update(up);
    poseDirty_ = false;
}

// What the pipeline holds after update(), not what the viewer meant to send.
void Viewer::reportLights() {
    const std::vector<LocalLight>& local = pipeline_->localLights();
    char line[160];
    snprintf(line, sizeof line, "lights: %u (sun %.2f deg, %zu of %zu local", pipeline_->lightCount(),
             glm::degrees(pipeline_->light().angularDiameter), local.size(), posedLocalLights_.size());
    out_ << line;
    for (const LocalLight& l : local) {
        snprintf(line, sizeof line, " r=%.3g", l.radius);
        out_ << line;
    }
    out_ << ")\n";
    out_.flush();
    reportLights_ = false;
}

void Viewer::collectTimings() {
    for (FrameTimings& t : pipeline_->takeCompletedTimings()) {
        gpuHistory_.push_back(float(t.frameMs));
        if (gpuHistory_.size() > 120) gpuHistory_.pop_front();
        timings_ = std::move(t);
    }
    // Once per pipeline: the first frame that left blended surfaces undrawn.
    if (!droppedReported_) {
        if (const std::string w = droppedBlendedLayersWarning(pipeline_->blendedPixelsDropped()); !w.empty()) {
            out_ << "warning: " << w << "\n";
            droppedReported_ = true;
        }
    }
}

void Viewer::buildPanel() {
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(270, std::min(ImGui::GetIO().DisplaySize.y - 16.0f, 560.0f)), ImGuiCond_FirstUseEver);
    ImGui::Begin("Voltex");
    ImGui::PushItemWidth(ImGui::GetWindowWidth() * 0.5f);
    ImGui::TextWrapped("%s", ctx_->deviceName().c_str());
    ImGui::Text("%ux%u  %s", swapchain_->extent().width, swapchain_->extent().height,
                swapchain_->presentMode() == VK_PRESENT_MODE_FIFO_KHR ? "FIFO" :
                swapchain_->presentMode() == VK_PRESENT_MODE_MAILBOX_KHR ? "MAILBOX" : "IMMEDIATE");

    if (!lastError_.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.3f, 1.0f));
        ImGui::TextWrapped("%s", lastError_.c_str());
        ImGui::PopStyleColor();
    }
    Wanted w = pendingRebuild_.value_or(current_);
    bool changed = false;
    if (ImGui::BeginCombo("shadows", backendName(w.backend))) {
        for (ShadowBackend b : supportedBackends())
            if (ImGui::Selectable(backendName(b), b == w.backend)) {
                w.backend = b;
                changed = true;
            }
        ImGui::EndCombo();
    }
    int view = int(w.viewMode);
    if (ImGui::Combo("view", &view, kViewNames, int(std::size(kViewNames)))) {
        w.viewMode = uint32_t(view);
        changed = true;
    }
    changed |= ImGui::Checkbox("IBL", &w.ibl);
    ImGui::SameLine();
    changed |= ImGui::Checkbox("SSGI", &w.ssgi);
    if (changed) pendingRebuild_ = w;
    bool vsync = pendingVsync_.value_or(swapchain_->vsync());
    if (ImGui::Checkbox("vsync", &vsync)) pendingVsync_ = vsync;

    ImGui::SliderFloat("sun azimuth", &sun_.azimuth, -180.0f, 180.0f, "%.0f deg");
    ImGui::SliderFloat("sun elevation", &sun_.elevation, 1.0f, 90.0f, "%.0f deg");
    float speed = fly_.speed();
    if (ImGui::DragFloat("fly speed", &speed, speed * 0.01f, 1e-4f, 1e6f, "%.3g")) fly_.setSpeed(speed);

    if (ImGui::CollapsingHeader("Lights", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (posedLocalLights_.empty())
            ImGui::Text("lights  %u (%s)", pipeline_->lightCount(), light_.enabled() ? "sun" : "none");
        else
            ImGui::Text("lights  %u (%s%u of %zu point/spot)", pipeline_->lightCount(), light_.enabled() ? "sun + " : "",
                        std::min<uint32_t>(localLightCount_, uint32_t(posedLocalLights_.size())),
                        posedLocalLights_.size());
        // The full apex angle: 0 is a point at infinity (hard shadows), the real sun 0.53.
        float sunDeg = glm::degrees(light_.angularDiameter);
        if (ImGui::SliderFloat("sun size", &sunDeg, 0.0f, 10.0f, "%.2f deg"))
            light_.angularDiameter = glm::radians(std::max(sunDeg, 0.0f));
        if (!posedLocalLights_.empty()) {
            int count = int(std::min<size_t>(localLightCount_, posedLocalLights_.size()));
            if (ImGui::SliderInt("point/spot on", &count, 0, int(posedLocalLights_.size())))
                localLightCount_ = uint32_t(std::max(count, 0));
            // Sized relative to the scene, and never below what the scene's lights have.
            float radius = localRadius_.value_or(posedLocalLights_.front().radius);
            float maxRadius = 0.1f * glm::length(scene_.bounds().extent());
            for (const LocalLight& l : posedLocalLights_) maxRadius = std::max(maxRadius, l.radius);
            if (ImGui::SliderFloat("light radius", &radius, 0.0f, maxRadius, "%.3g"))
                localRadius_ = std::max(radius, 0.0f);
        }
    }
    if (animation_ >= 0 && ImGui::CollapsingHeader("Animation", ImGuiTreeNodeFlags_DefaultOpen)) {
        const Animation& a = scene_.animations[animation_];
        ImGui::Text("%s  (%.2f s)", a.name.empty() ? ("#" + std::to_string(animation_)).c_str() : a.name.c_str(),
                    a.duration);
        if (ImGui::Button(playing_ ? "pause" : "play")) playing_ = !playing_;
        ImGui::SameLine();
        if (ImGui::SliderFloat("time", &animTime_, 0.0f, a.duration, "%.2f s")) poseDirty_ = true;
        scrubbing_ = ImGui::IsItemActive();
    }

    if (ImGui::CollapsingHeader("GPU timings", ImGuiTreeNodeFlags_DefaultOpen)) {
        for (const auto& [name, ms] : timings_.passes) ImGui::Text("%-12s %7.2f ms", name.c_str(), ms);
        ImGui::Text("%-12s %7.2f ms", "frame", timings_.frameMs);
        std::vector<float> g(gpuHistory_.begin(), gpuHistory_.end()), f(fpsHistory_.begin(), fpsHistory_.end());
        ImGui::PlotLines("GPU ms", g.data(), int(g.size()), 0, nullptr, 0.0f, FLT_MAX, ImVec2(0, 40));
        ImGui::Text("FPS %.1f", f.empty() ? 0.0f : f.back());
        ImGui::PlotLines("FPS", f.data(), int(f.size()), 0, nullptr, 0.0f, FLT_MAX, ImVec2(0, 40));
    }
    if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::TextWrapped("%s", sceneName_.c_str());
        ImGui::Text("triangles  %zu", size_t(pipeline_->gpuScene().triangleCount()));
        ImGui::Text("instances  %zu", scene_.instances.size());
        if (const RtAccelStats* a = pipeline_->accelStats()) {
            ImGui::Text("BLAS  %u, %s (%s compacted)", a->blasCount, formatBytes(double(a->blasBytes)).c_str(),
                        formatBytes(double(a->blasCompactedBytes)).c_str());
            ImGui::Text("TLAS  %s", formatBytes(double(a->tlasBytes)).c_str());
        } else {
            ImGui::TextUnformatted("BLAS/TLAS  none (PCF)");
        }
    }
    ImGui::TextDisabled("WASD/QE fly, right mouse look,");
    ImGui::TextDisabled("scroll speed, F12 screenshot, F1 panel");
    ImGui::TextDisabled("drop .gltf/.glb/.obj to load");
    if (!lastScreenshot_.empty()) ImGui::TextWrapped("saved %s", lastScreenshot_.c_str());
    ImGui::PopItemWidth();
    ImGui::End();
}

void Viewer::writeScreenshot(const std::vector<uint8_t>& pixels, VkExtent2D size, bool bgra, const std::string& path) {
    Image8 img{size.width, size.height, 4, pixels};
    for (size_t i = 0; i + 3 < img.pixels.size(); i += 4) {
        if (bgra) std::swap(img.pixels[i], img.pixels[i + 2]);
        img.pixels[i + 3] = 255;
    }
    try {
        std::filesystem::path p(path);
        if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
        writePng(p, img);
        lastScreenshot_ = path;
        out_ << "screenshot: " << path << "\n";
        out_.flush();
    } catch (const std::exception& e) {
        lastError_ = e.what();
        err_ << "error: " << e.what() << "\n";
    }
}

void Viewer::renderAndPresent() {
    const uint32_t slotIndex = uint32_t(presented_ % kFramesInFlight);
    PresentSlot& slot = slots_[slotIndex];
    if (slot.serial) ctx_->wait(slot.serial);  // its command buffer, semaphore and ImGui buffers are free
    std::optional<Swapchain::Acquired> img = swapchain_->acquire(slotIndex);
    if (!img) {
        fbResized_ = true;  // out of date: recreate, draw next frame
        return;
    }
    VK_CHECK(vkResetCommandPool(ctx_->device(), slot.pool, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(slot.cmd, &bi));
    CommandRecorder rec(slot.cmd, slotIndex);
    using namespace access;

    // The tonemapped frame into the window's image (RGBA -> the swapchain's order, scaled
    // if the sizes differ for a frame after a resize).
    const Image& final = pipeline_->finalImage();
    const ExternalImage& target = *img->image;
    const VkExtent2D ext = swapchain_->extent();
    rec.require({read(final, kBlitRead), write(target, kBlitWrite, /*discard=*/true)});
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(final.width()), int32_t(final.height()), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[1] = {int32_t(ext.width), int32_t(ext.height), 1};
    vkCmdBlitImage(rec, final, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target.image,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_NEAREST);

    // The panel on top.
    rec.require({write(target, kColorAttachmentLoadWrite)});
    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = swapchain_->renderPass();
    rp.framebuffer = img->framebuffer;
    rp.renderArea = {{0, 0}, ext};
    vkCmdBeginRenderPass(rec, &rp, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), rec);
    vkCmdEndRenderPass(rec);

    // Screenshots: what the window shows, panel included.
    std::optional<Buffer> staging;
    if (!screenshotRequests_.empty() && swapchain_->canReadBack()) {
        staging.emplace(*ctx_, VkDeviceSize(ext.width) * ext.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, "screenshot");
        rec.require({read(target, kTransferRead), write(*staging, kTransferWrite)});
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {ext.width, ext.height, 1};
        vkCmdCopyImageToBuffer(rec, target.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, *staging, 1, &copy);
        rec.require({read(*staging, kHostRead)});
    }
    rec.require({read(target, kPresent)});
    VK_CHECK(vkEndCommandBuffer(slot.cmd));
    SubmitSemaphores sems;
    sems.wait = img->acquired;
    sems.waitStages = kAcquireStage;
    sems.signal = img->readyToPresent;
    slot.serial = ctx_->submit(slot.cmd, sems);
    ++presented_;
    if (!swapchain_->present(*img)) fbResized_ = true;

    if (!screenshotRequests_.empty()) {
        std::vector<uint8_t> pixels;
        VkExtent2D size = ext;
        bool bgra = swapchain_->format() == VK_FORMAT_B8G8R8A8_UNORM;
        if (staging) {
            ctx_->wait(slot.serial);
            const auto* p = static_cast<const uint8_t*>(staging->data());
            pixels.assign(p, p + staging->size());
        } else {  // the window's images cannot be read: the frame without the panel
            Image8 f = pipeline_->readFinal();
            pixels = std::move(f.pixels);
            size = {f.width, f.height};
            bgra = false;
        }
        for (const std::string& path : screenshotRequests_) writeScreenshot(pixels, size, bgra, path);
        screenshotRequests_.clear();
        if (staging) ctx_->retire(std::move(*staging));
    }
}

int Viewer::run() {
    GLFWwindow* w = window_.window;
    glfwGetCursorPos(w, &lastX_, &lastY_);
    while (!glfwWindowShouldClose(w) && !quit_) {
        glfwPollEvents();
        int fw, fh;
        glfwGetFramebufferSize(w, &fw, &fh);
        while ((fw == 0 || fh == 0) && !glfwWindowShouldClose(w)) {  // minimised: nothing to draw
            glfwWaitEvents();
            glfwGetFramebufferSize(w, &fw, &fh);
            fbResized_ = true;
        }
        if (glfwWindowShouldClose(w)) break;
        if (fbResized_ || pendingVsync_) {
            fbResized_ = false;
            recreateSwapchain();
        }

        runScript();
        if (quit_ && exitCode_) break;

        ImGui_ImplVulkan_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        scrubbing_ = false;  // held only while a drawn panel's time slider is
        if (panel_) buildPanel();
        ImGui::Render();

        if (pendingLoad_) {
            const std::string path = *pendingLoad_;
            pendingLoad_.reset();
            loadScene(path);
        }
        if (pendingRebuild_) {
            const Wanted want = *pendingRebuild_;
            pendingRebuild_.reset();
            rebuildPipeline(want);
            out_ << "shadows: " << backendName(current_.backend) << ", view " << kViewNames[current_.viewMode]
                 << ", ibl " << (current_.ibl ? "on" : "off") << ", ssgi " << (current_.ssgi ? "on" : "off") << "\n";
            warnUnshadowedLights();
            out_.flush();
        }

        const Clock::time_point now = Clock::now();
        const float wallDt = std::chrono::duration<float>(now - lastFrame_).count();
        lastFrame_ = now;
        fpsHistory_.push_back(wallDt > 0 ? 1.0f / wallDt : 0.0f);
        if (fpsHistory_.size() > 120) fpsHistory_.pop_front();
        // A script moves by a fixed step per frame, so its run is the same on any machine.
        const float dt = script_ ? 1.0f / 60.0f : std::min(wallDt, 0.1f);
        updateCamera(dt);
        pressed_.clear();
        advanceAnimation(dt);
        if (poseDirty_) sendPose();
        light_.direction = directionFromSun(sun_);
        SceneUpdate up;
        up.camera = fly_.camera();
        up.light = light_;
        up.localLights = enabledLocalLights(posedLocalLights_, localLightCount_, localRadius_);
        pipeline_->update(up);
        if (reportLights_) reportLights();
        pipeline_->submitFrame();
        collectTimings();
        renderAndPresent();
    }
    vkDeviceWaitIdle(ctx_->device());
    pipeline_->finish();
    return exitCode_;
}

}  // namespace

WindowChoice windowChoice(const std::vector<std::string>& args, const char* display) {
    if (hasFlag(args, "--window") || hasFlag(args, "--script") || hasFlag(args, "--vsync")) return WindowChoice::Window;
    if (hasFlag(args, "--out") || hasFlag(args, "--dump-dir") || hasFlag(args, "--help") || hasFlag(args, "-h"))
        return WindowChoice::Headless;
    return display && *display ? WindowChoice::WindowIfPossible : WindowChoice::Headless;
}

bool hasHelpFlag(const std::vector<std::string>& args) { return hasFlag(args, "--help") || hasFlag(args, "-h"); }

bool windowSystemAvailable() {
    if (!glfwInit()) return false;
    glfwTerminate();
    return true;
}

std::string viewerUsage() {
    return R"(
Window (the default when DISPLAY is set and no --out, --dump-dir or --help is given):
  --window                    open the interactive viewer
  --vsync on|off              FIFO, or MAILBOX/IMMEDIATE                   [on]
  --script FILE               timed inputs for a reproducible run (README.md has the format)
  In the window: WASD/QE fly, right mouse look, scroll speed, F12 screenshot (out/),
  F1 panel, Esc quit; drop a .gltf/.glb/.obj file to load it. --width/--height: window size.
)";
}

int viewerMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
    return runReportingErrors(err, [&]() -> int {
        ViewerFlags f = splitArgs(args);
        DemoOptions o = parseDemoArgs(f.demoArgs);
        if (o.help) {
            out << demoUsage() << viewerUsage();
            return 0;
        }
        Viewer viewer(std::move(o), std::move(f), out, err);
        const int rc = viewer.run();
        const int v = viewer.shutdownAndCheckValidation();
        return rc ? rc : v;
    });
}

}  // namespace voltex
