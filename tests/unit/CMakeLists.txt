# voltex_unit_tests: CPU-only tests (loaders, image files, CLI, barrier rules); no GPU needed.
file(GLOB unit_sources CONFIGURE_DEPENDS *.cpp)
add_executable(voltex_unit_tests ${unit_sources})
target_link_libraries(voltex_unit_tests PRIVATE voltex_app voltex_viewer voltex_reference voltex_bench_lib GTest::gtest_main)
target_compile_definitions(voltex_unit_tests PRIVATE
  VOLTEX_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

include(GoogleTest)
gtest_discover_tests(voltex_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# test_soft_reference runs the voltex_reference tool end to end on a synthetic dump.
add_dependencies(voltex_unit_tests voltex_reference_cli)
target_compile_definitions(voltex_unit_tests PRIVATE
  VOLTEX_REFERENCE_CLI="$<TARGET_FILE:voltex_reference_cli>")
