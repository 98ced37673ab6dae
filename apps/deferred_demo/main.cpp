// deferred_demo: renders a scene headlessly with RT (or PCF) shadows and writes a PNG, or,
// with --window (the default when a display is set and no --out/--dump-dir/--help is given),
// opens the interactive viewer.
#include <cstdlib>
#include <iostream>

#include "app/demo.h"
#include "viewer/viewer.h"

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    const voltex::WindowChoice choice = voltex::windowChoice(args, std::getenv("DISPLAY"));
    if (choice == voltex::WindowChoice::Window ||
        (choice == voltex::WindowChoice::WindowIfPossible && voltex::windowSystemAvailable()))
        return voltex::viewerMain(args, std::cout, std::cerr);
    const int rc = voltex::demoMain(args, std::cout, std::cerr);
    if (rc == 0 && voltex::hasHelpFlag(args)) std::cout << voltex::viewerUsage();
    return rc;
}
