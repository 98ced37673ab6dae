// deferred_demo: renders a scene headlessly with RT (or PCF) shadows and writes a PNG.
#include <iostream>

#include "app/demo.h"

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    return voltex::demoMain(args, std::cout, std::cerr);
}
