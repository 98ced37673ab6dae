# The library target is already called voltex_reference (src/CMakeLists.txt) and CMake target
# names are global, so the tool's target has its own name; the binary is still
# bin/voltex_reference.
add_executable(voltex_reference_cli main.cpp)
set_target_properties(voltex_reference_cli PROPERTIES OUTPUT_NAME voltex_reference)
target_link_libraries(voltex_reference_cli PRIVATE voltex_reference)
