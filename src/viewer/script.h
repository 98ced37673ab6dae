// --script FILE: timed inputs for reproducible viewer runs (no GLFW or ImGui here).
//
// One command a line, `FRAME COMMAND [ARGS...]`; `#` starts a comment. FRAME counts the
// frames the script has seen (0 = the first), and commands run in file order when their
// frame comes; FRAMEs must not decrease. A scripted run uses a fixed 1/60 s time step for
// camera motion, so it moves the same on any machine. The commands (README.md lists them):
//   hold KEYS N          hold movement keys (any of w a s d q e) for N frames
//   look DYAW DPITCH     turn the camera (degrees)
//   camera ex,ey,ez,tx,ty,tz   place the camera
//   speed S              fly speed (scene units per second)
//   sun AZIMUTH ELEVATION      sun direction (degrees)
//   backend auto|rayquery|pipeline|pcf, view MODE, ibl on|off, ssgi on|off, vsync on|off
//   panel on|off         show or hide the ImGui panel
//   sun-angle DEGREES    the sun's angular diameter (0 = hard shadows)
//   light-radius R       every point/spot light's radius (scene units; 0 = a point)
//   lights N             enable the first N point/spot lights
//   time SECONDS         jump to this time of the animation
//   pause, play          stop or resume the animation
//   resize W H           resize the window
//   load PATH            load a scene file, as a dropped file would
//   screenshot PATH      write what the window shows (panel included) as PNG
//   await-key KEY SECONDS  stop the script's clock until KEY (a GLFW key name such as F12 or
//                          w) is really pressed; fail (exit 4) after SECONDS
//   quit
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace voltex {

struct ScriptCommand {
    uint64_t frame = 0;
    std::string name;
    std::vector<std::string> args;
    int line = 0;
};

// Throws UserError (exit 2) "FILE:LINE: reason" for an unknown command or a bad argument.
std::vector<ScriptCommand> parseScript(const std::string& text, const std::string& fileName);
std::vector<ScriptCommand> loadScript(const std::string& path);

// Plays a parsed script frame by frame.
class ScriptPlayer {
public:
    explicit ScriptPlayer(std::vector<ScriptCommand> commands) : commands_(std::move(commands)) {}
    // The commands due at the script's current frame; then advances its clock one frame
    // unless paused (await-key).
    std::vector<ScriptCommand> step();
    void pause(bool paused) { paused_ = paused; }
    bool paused() const { return paused_; }
    bool done() const { return next_ >= commands_.size(); }
    uint64_t frame() const { return frame_; }

private:
    std::vector<ScriptCommand> commands_;
    size_t next_ = 0;
    uint64_t frame_ = 0;
    bool paused_ = false;
};

}  // namespace voltex
