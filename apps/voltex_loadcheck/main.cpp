// voltex_loadcheck: loads files the way deferred_demo does, without a GPU, and prints what
// was loaded. Exit 0 when the file loads (warnings, if any, on stderr), 1 with one line
// "error: PATH: reason" when it does not. The hostile-file corpus (tests/data/bad) runs
// through it under a memory cap, and it is a quick way to check a user's file.
//
//   voltex_loadcheck SCENE.gltf|SCENE.glb|SCENE.obj   (or builtin:NAME)
//   voltex_loadcheck --png FILE | --pfm FILE           (the image readers)
#include <exception>
#include <iostream>
#include <string>

#include "common/message_text.h"
#include "scene/image_io.h"
#include "scene/scene.h"

namespace {

int usage() {
    std::cerr << "usage: voltex_loadcheck SCENE | --png FILE | --pfm FILE\n";
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
        std::cout << "usage: voltex_loadcheck SCENE | --png FILE | --pfm FILE\n";
        return 0;
    }
    // Any other option, or --png/--pfm without their file, is a usage error, not a file name.
    if (argc == 2 && std::string(argv[1]).rfind('-', 0) == 0) return usage();
    if (argc == 3 && std::string(argv[1]) != "--png" && std::string(argv[1]) != "--pfm") {
        return usage();
    }
    if (argc == 3 && std::string(argv[2]).empty()) return usage();
    if (argc != 2 && argc != 3) return usage();
    try {
        if (argc == 3) {
            const std::string kind = argv[1];
            if (kind == "--png") {
                voltex::Image8 image = voltex::readPng(argv[2]);
                std::cout << image.width << "x" << image.height << " PNG, " << image.channels
                          << " channels\n";
            } else {
                voltex::ImageRgb32f image = voltex::readPfm(argv[2]);
                std::cout << image.width << "x" << image.height << " PFM\n";
            }
            return 0;
        }
        const voltex::Scene scene = voltex::loadScene(argv[1]);
        std::cout << scene.meshes.size() << " meshes, " << scene.instances.size()
                  << " instances, " << scene.triangleCount() << " triangles, "
                  << scene.textures.size() << " textures (largest side "
                  << scene.maxTextureDimension() << ")\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "error: " << voltex::messageLine(e.what(), 1000) << "\n";
        return 1;
    }
}
