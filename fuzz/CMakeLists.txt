# libFuzzer harnesses (clang only; scripts/fuzz configures build-fuzz with clang, ASan and
# UBSan). Each links the CPU-only scene library; none needs Vulkan.
foreach(harness gltf obj image exr)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE voltex_scene)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
