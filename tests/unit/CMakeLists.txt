# voltex_unit_tests: CPU-only tests (loaders, image files, CLI, barrier rules); no GPU needed.
file(GLOB unit_sources CONFIGURE_DEPENDS *.cpp)
add_executable(voltex_unit_tests ${unit_sources})
target_link_libraries(voltex_unit_tests PRIVATE voltex_app voltex_viewer voltex_reference voltex_bench_lib GTest::gtest_main)
target_compile_definitions(voltex_unit_tests PRIVATE
  VOLTEX_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

include(GoogleTest)
gtest_discover_tests(voltex_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
