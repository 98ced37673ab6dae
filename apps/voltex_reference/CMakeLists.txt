# The library target is already called voltex_reference (src/CMakeLists.txt) and CMake target
# names are global, so the tool's target has its own name; the binary is still
# bin/voltex_reference.
add_executable(voltex_reference_cli main.cpp)
set_target_properties(voltex_reference_cli PROPERTIES OUTPUT_NAME voltex_reference)
target_link_libraries(voltex_reference_cli PRIVATE voltex_reference)

# Usage errors are one line and exit code 2, before any file is read. (A pass regex replaces
# the exit-status check, so the status is printed and matched too.)
add_test(NAME reference_bad_flag
  COMMAND sh -c "$<TARGET_FILE:voltex_reference_cli> --dump-dir . --light 1,2,3, 2>&1; echo exit=$?")
set_tests_properties(reference_bad_flag PROPERTIES
  PASS_REGULAR_EXPRESSION "^voltex_reference: --light expects 3 comma-separated numbers, got '1,2,3,'\nexit=2\n$")
add_test(NAME reference_empty_scene
  COMMAND sh -c "$<TARGET_FILE:voltex_reference_cli> --dump-dir . --scene '' 2>&1; echo exit=$?")
set_tests_properties(reference_empty_scene PROPERTIES
  PASS_REGULAR_EXPRESSION "^voltex_reference: --scene: empty path\nexit=2\n$")
add_test(NAME reference_bad_samples
  COMMAND sh -c "$<TARGET_FILE:voltex_reference_cli> --dump-dir . --samples 0 2>&1; echo exit=$?")
set_tests_properties(reference_bad_samples PROPERTIES
  PASS_REGULAR_EXPRESSION "^voltex_reference: --samples expects an integer from 1 to 1048576, got '0'\nexit=2\n$")
add_test(NAME reference_bad_max_leaks
  COMMAND sh -c "$<TARGET_FILE:voltex_reference_cli> --dump-dir . --max-leaks 2 2>&1; echo exit=$?")
set_tests_properties(reference_bad_max_leaks PROPERTIES
  PASS_REGULAR_EXPRESSION "^voltex_reference: --max-leaks must be a fraction between 0 and 1, not '2'.\nexit=2\n$")
