# voltex_scene: CPU scene data, loaders and built-in scenes (no Vulkan; unit-testable).
file(GLOB_RECURSE scene_sources CONFIGURE_DEPENDS scene/*.cpp)
add_library(voltex_scene STATIC ${scene_sources})
target_include_directories(voltex_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(voltex_scene PUBLIC meshoptimizer::meshoptimizer)
target_precompile_headers(voltex_scene PRIVATE <glm/glm.hpp> <vector> <string> <memory>)

# voltex_common: what the apps and readers share without needing a GPU: the command-line
# parsers (CLI11) and the JSON reader policy (nlohmann-json). Only Vulkan's headers, for
# UserError. Both libraries are header-only and included only by these .cpp files.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(voltex_common STATIC common/cli_parse.cpp common/json_read.cpp)
target_include_directories(voltex_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voltex_common PUBLIC Vulkan::Headers nlohmann_json::nlohmann_json PRIVATE CLI11::CLI11)

# voltex: the Vulkan layer (gpu/), the passes (renderer/) and the application layer (app/:
# CLI parsing, dumps, image files) shared by deferred_demo, voltex_bench and the tests.
file(GLOB_RECURSE voltex_sources CONFIGURE_DEPENDS gpu/*.cpp renderer/*.cpp app/*.cpp)
add_library(voltex STATIC ${voltex_sources})
target_include_directories(voltex PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(voltex PUBLIC voltex_scene voltex_common voltex_shaders Vulkan::Vulkan)
# OpenEXR (HDR environment maps for IBL) is used only inside renderer/ibl.cpp.
find_package(OpenEXR 3 REQUIRED)
target_link_libraries(voltex PRIVATE OpenEXR::OpenEXR)
target_precompile_headers(voltex PRIVATE
  <vulkan/vulkan.h> <glm/glm.hpp> <glm/gtc/matrix_transform.hpp>
  <vector> <string> <memory> <span> <functional> <stdexcept>)

# voltex_reference: the independent CPU visibility reference (Embree) and dump readers, used
# by the tests and by voltex_bench; never by the renderer itself.
file(GLOB_RECURSE reference_sources CONFIGURE_DEPENDS reference/*.cpp)
add_library(voltex_reference STATIC ${reference_sources})
target_include_directories(voltex_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voltex_reference PUBLIC voltex_scene voltex_common embree)
