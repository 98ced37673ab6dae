# The `shader_build` test: cmake/compile_shader.cmake must fail when the compiler prints an
# error but exits 0, and when spirv-val rejects the binary; and must compile a whole-struct
# copy (OpCopyLogical) cleanly with debug info stripped. Run:
#   cmake -DROOT=<repo> -DGLSLANG=... -DSPIRV_VAL=... -DWORK=<scratch dir> -P this
cmake_policy(VERSION 3.25)
set(here ${ROOT}/tests/shader_build)
file(MAKE_DIRECTORY ${WORK})

# Runs the build step on struct_copy.comp with COMPILER; sets ok (exit 0) and log.
function(compile_with COMPILER mode)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env REAL_GLSLANG=${GLSLANG} FAKE_MODE=${mode}
            ${CMAKE_COMMAND} -DGLSLANG=${COMPILER} -DSPIRV_VAL=${SPIRV_VAL}
            -DSRC=${here}/struct_copy.comp -DINCLUDE=${here} -DOUT=${WORK}/struct_copy.h
            -DVN=spv_struct_copy -P ${ROOT}/cmake/compile_shader.cmake
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
  if(rc EQUAL 0)
    set(ok TRUE PARENT_SCOPE)
  else()
    set(ok FALSE PARENT_SCOPE)
  endif()
  set(log "${log}" PARENT_SCOPE)
endfunction()

set(failures "")
compile_with(${GLSLANG} none)
if(NOT ok)
  string(APPEND failures "the real compiler failed on a whole-struct copy:\n${log}\n")
else()
  # -g0 must have worked: no OpName left. The words of "main" (6e69616d 0000 0000) only
  # appear in the entry point then, not twice (OpEntryPoint and OpName).
  file(READ ${WORK}/struct_copy.h header)
  string(REGEX MATCHALL "0x6e69616d" mains "${header}")
  list(LENGTH mains n)
  if(NOT n EQUAL 1)
    string(APPEND failures "debug names not stripped (\"main\" appears ${n} times)\n")
  endif()
endif()

compile_with(${here}/fake_glslang.sh print_error)
if(ok)
  string(APPEND failures "an error the compiler printed (exit 0) did not fail the step\n")
elseif(NOT log MATCHES "Invalid opcode: 400")
  string(APPEND failures "the failure does not quote the compiler's message:\n${log}\n")
endif()
if(EXISTS ${WORK}/struct_copy.h)
  string(APPEND failures "a failed step left its header behind\n")
endif()

compile_with(${here}/fake_glslang.sh truncate)
if(ok)
  string(APPEND failures "spirv-val did not fail the step on a truncated binary\n")
elseif(NOT log MATCHES "spirv-val rejected")
  string(APPEND failures "the failure does not name spirv-val:\n${log}\n")
endif()

if(failures)
  message(FATAL_ERROR "${failures}")
endif()
message(STATUS "shader build step: fails on printed errors and on spirv-val, strips -g0")
