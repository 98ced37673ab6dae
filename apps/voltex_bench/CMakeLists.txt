# voltex_bench (issue 6). The measuring code is a library in src/bench/ (added here, not in
# src/CMakeLists.txt). The Embree comparison is a separate program, bin/voltex_bench_embree, so
# voltex_bench itself needs only libvulkan.so.1 where it runs (see src/bench/embree_tool.h).
set(bench_dir ${PROJECT_SOURCE_DIR}/src/bench)

# Shared by both programs: the workloads (both must build bit-identical scenes) and the files
# they exchange. No Vulkan here (the GPU ray struct is a shared C++/GLSL header).
add_library(voltex_bench_common STATIC ${bench_dir}/workloads.cpp ${bench_dir}/embree_tool.cpp)
target_link_libraries(voltex_bench_common PUBLIC voltex_scene)

add_library(voltex_bench_lib STATIC
  ${bench_dir}/bench.cpp ${bench_dir}/options.cpp ${bench_dir}/bare_kernel.cpp ${bench_dir}/dynamic.cpp
  ${bench_dir}/format.cpp ${bench_dir}/report.cpp ${bench_dir}/soft.cpp ${bench_dir}/soft_report.cpp)
target_link_libraries(voltex_bench_lib PUBLIC voltex_app voltex_bench_common)
# Same flags as voltex, so its precompiled header (Vulkan, glm, the standard headers) serves.
target_precompile_headers(voltex_bench_lib REUSE_FROM voltex_gpu)

add_executable(voltex_bench main.cpp)
target_link_libraries(voltex_bench PRIVATE voltex_bench_lib)

add_executable(voltex_bench_embree ${bench_dir}/embree_tool_main.cpp)
target_link_libraries(voltex_bench_embree PRIVATE voltex_reference voltex_bench_common)
# Building the benchmark builds its CPU side too.
add_dependencies(voltex_bench voltex_bench_embree)

# The triangle series' model beside bin/, so a carried build tree finds it where glmark2-data
# is not installed (the GPU machine).
set(bench_model /usr/share/glmark2/models/bunny.obj)
if(EXISTS ${bench_model})
  configure_file(${bench_model} ${CMAKE_BINARY_DIR}/share/voltex_bench/bunny.obj COPYONLY)
endif()

# Seconds on lavapipe; prints the table. No timing asserts: it fails on a crash, a bare-kernel
# setup error, or any validation message (exit 3).
add_test(NAME bench_ci COMMAND voltex_bench --preset ci --validation)
set_tests_properties(bench_ci PROPERTIES TIMEOUT 600)
# The moving-scene costs (issue 12), small: TLAS rebuild/update, skinned BLAS refit/rebuild,
# under synchronization validation (exit 3 on any message). No timing asserts.
add_test(NAME bench_dynamic_ci COMMAND voltex_bench --dynamic --preset ci --validation)
set_tests_properties(bench_dynamic_ci PROPERTIES TIMEOUT 300)
# The soft-shadow configurations (issue 10): hard and sized sun, 1/8/32 local lights at 1 and
# 4 rays, under validation (exit 3 on any message). No timing asserts; it fails (exit 1) where
# a configuration's frames lack the passes its lights must run.
add_test(NAME bench_soft_ci COMMAND voltex_bench --soft --preset ci --validation)
set_tests_properties(bench_soft_ci PROPERTIES TIMEOUT 600)
# Usage errors are one line and exit code 2.
add_test(NAME bench_bad_flag
  COMMAND sh -c "$<TARGET_FILE:voltex_bench> --resolutions 1280 2>&1; test $? -eq 2")
