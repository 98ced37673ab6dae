// Linked into voltex_gpu_tests in the ASan + UBSan build only (VOLTEX_SANITIZE).
//
// The Vulkan loader dlclose()s the ICDs and layers when the instance is destroyed. Their
// global state (the validation layer's object maps, Mesa's caches) is then unmapped with the
// library, so LeakSanitizer sees what those globals pointed to as "indirect leaks" from an
// "<unknown module>" at exit: dozens per test, none of them Voltex's. This loader (1.3.239)
// predates VK_LOADER_DISABLE_DYNAMIC_LIBRARY_UNLOADING, so before main() we dlopen every
// library the installed ICD and layer manifests name with RTLD_NODELETE (and RTLD_LOCAL:
// nothing is interposed). The loader's own dlopen then gets the same object, its dlclose
// unloads nothing, and a real leak inside one of them is reported with the library's name
// (tests/sanitizer/lsan.supp suppresses those by library).
#include <dlfcn.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

struct KeepVulkanLibrariesLoaded {
    KeepVulkanLibrariesLoaded() {
        for (const char* dir : {"/usr/share/vulkan/icd.d", "/usr/share/vulkan/explicit_layer.d",
                                "/usr/share/vulkan/implicit_layer.d"}) {
            std::error_code ec;
            for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
                std::ifstream in(entry.path());
                std::string text((std::istreambuf_iterator<char>(in)), {});
                // Each "library_path": "NAME" in the manifest (no JSON parser needed).
                for (size_t at = text.find("\"library_path\""); at != std::string::npos;
                     at = text.find("\"library_path\"", at + 1)) {
                    size_t open = text.find('"', text.find(':', at));
                    size_t close = open == std::string::npos ? open : text.find('"', open + 1);
                    if (close == std::string::npos) break;
                    std::string name = text.substr(open + 1, close - open - 1);
                    dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
                }
            }
        }
    }
} keepVulkanLibrariesLoaded;

}  // namespace
