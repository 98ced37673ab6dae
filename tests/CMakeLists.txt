add_subdirectory(unit)
add_subdirectory(gpu)
add_subdirectory(viewer)

# The hostile-file corpus (tests/data/bad, written by its generate.py): every file through the
# CPU-only loader driver under a 2 GiB address-space cap and a per-file timeout, checking the
# exit code and message of each.
add_test(NAME hostile_corpus
         COMMAND ${PROJECT_SOURCE_DIR}/tests/data/bad/run_corpus.sh $<TARGET_FILE:voltex_loadcheck>)
set_tests_properties(hostile_corpus PROPERTIES TIMEOUT 600)

# The shader build step (cmake/compile_shader.cmake) fails when glslang prints an error but
# exits 0, and when spirv-val rejects the binary.
add_test(NAME shader_build
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DGLSLANG=${GLSLANG_VALIDATOR}
                 -DSPIRV_VAL=${SPIRV_VAL} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/shader_build
                 -P ${PROJECT_SOURCE_DIR}/tests/shader_build/check_shader_build.cmake)
set_tests_properties(shader_build PROPERTIES LABELS unit)
