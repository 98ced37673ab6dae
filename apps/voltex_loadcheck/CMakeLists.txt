# voltex_loadcheck: the scene loaders and image readers without Vulkan (runs the hostile-file
# corpus in tests/data/bad).
add_executable(voltex_loadcheck main.cpp)
target_link_libraries(voltex_loadcheck PRIVATE voltex_scene)
