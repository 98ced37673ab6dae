cmake_minimum_required(VERSION 3.25)
project(voltex LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Binaries must run on a machine that has only libvulkan.so.1 and a C++ runtime (the NVIDIA
# machine of the device tool): link the GCC runtime statically and find the few shared
# libraries we do need (meshoptimizer) next to the binary.
set(CMAKE_BUILD_RPATH "\$ORIGIN/../lib")

# ASan + UBSan build of the tests (scripts/test builds build-asan/ with it). The static GCC
# runtime above is incompatible with ASan (it must interpose operator new/delete), so this
# build links the shared one; its binaries are for this machine only.
option(VOLTEX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(VOLTEX_SANITIZE)
  set(_voltex_sanitize -fsanitize=address,undefined -fno-omit-frame-pointer
                       -fno-sanitize-recover=undefined)
  add_compile_options(${_voltex_sanitize})
  add_link_options(${_voltex_sanitize})
else()
  add_link_options(-static-libstdc++ -static-libgcc)
endif()

find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_package(meshoptimizer REQUIRED)
# Ship libmeshoptimizer beside the binaries (build/lib, found through the RPATH) so that
# build/bin + build/lib run on a machine without Debian's packages.
get_target_property(_meshopt_lib meshoptimizer::meshoptimizer IMPORTED_LOCATION_NONE)
if(NOT _meshopt_lib)
  get_target_property(_meshopt_lib meshoptimizer::meshoptimizer LOCATION)
endif()
get_filename_component(_meshopt_real ${_meshopt_lib} REALPATH)
get_target_property(_meshopt_soname meshoptimizer::meshoptimizer IMPORTED_SONAME_NONE)
if(NOT _meshopt_soname)
  set(_meshopt_soname libmeshoptimizer.so.2d)
endif()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
file(COPY_FILE ${_meshopt_real} ${CMAKE_BINARY_DIR}/lib/${_meshopt_soname} ONLY_IF_DIFFERENT)
find_package(embree 3 REQUIRED)
find_package(GTest REQUIRED)

add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

include(CTest)  # before apps/: voltex_bench registers its CI test there
include(cmake/Shaders.cmake)
add_subdirectory(shaders)
add_subdirectory(src)
add_subdirectory(apps)

if(BUILD_TESTING)
  add_subdirectory(tests)
  add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/src
                                 -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
endif()

# libFuzzer harnesses: only in a clang build configured by scripts/fuzz.
option(VOLTEX_FUZZ "Build the libFuzzer harnesses in fuzz/ (needs clang)" OFF)
if(VOLTEX_FUZZ)
  add_subdirectory(fuzz)
endif()
