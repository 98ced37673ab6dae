# voltex_gpu_tests: everything that needs a Vulkan device (lavapipe in CI), validation on.
file(GLOB gpu_sources CONFIGURE_DEPENDS *.cpp)
add_executable(voltex_gpu_tests ${gpu_sources})
target_link_libraries(voltex_gpu_tests PRIVATE voltex_app voltex_reference GTest::gtest_main)
target_compile_definitions(voltex_gpu_tests PRIVATE
  VOLTEX_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  VOLTEX_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
  VOLTEX_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
target_precompile_headers(voltex_gpu_tests PRIVATE <gtest/gtest.h> <vulkan/vulkan.h> <glm/glm.hpp>)

include(GoogleTest)
gtest_discover_tests(voltex_gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS gpu)
if(VOLTEX_SANITIZE)
  # Keeps the Vulkan ICDs and layers mapped so that LeakSanitizer can see their globals.
  target_sources(voltex_gpu_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/sanitizer/keep_vulkan_libraries_loaded.cpp)
endif()
