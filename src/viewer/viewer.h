// The interactive viewer: `deferred_demo --window` (and the default when a display is
// present and no headless output is asked for). GLFW window and swapchain, fly camera,
// Dear ImGui panel, --script playback. ImGui and GLFW are included only by viewer .cpp files.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace voltex {

enum class WindowChoice {
    Headless,          // the demo as it always was
    Window,            // --window, --script or --vsync: the viewer, or an error
    WindowIfPossible,  // a display is set and no --out/--dump-dir/--help: the viewer if GLFW starts
};
// `display`: $DISPLAY (null or empty: none).
WindowChoice windowChoice(const std::vector<std::string>& args, const char* display);
// Whether GLFW can open the display (tries glfwInit, then terminates).
bool windowSystemAvailable();

std::string viewerUsage();
bool hasHelpFlag(const std::vector<std::string>& args);

// The viewer program: exit code 0, 1 (runtime error), 2 (usage), 3 (validation messages),
// 4 (a script's await-key timed out).
int viewerMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace voltex
