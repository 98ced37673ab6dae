# One shader's build step (cmake/Shaders.cmake runs it once per shader):
#   cmake -DGLSLANG=... -DSPIRV_VAL=... -DSRC=x.comp -DINCLUDE=dir -DOUT=x.comp.h -DVN=spv_x
#         [-DDEPFILE=x.comp.h.d] -P compile_shader.cmake
# compiles GLSL to SPIR-V 1.4 for Vulkan 1.3, validates it, and writes the words as a C header.
#
# Why not glslangValidator --vn directly: glslang prints some failures ("error: ... Invalid
# opcode: 400", from its own spirv-tools passes) and still exits 0, so the build went on with
# a binary that was not what the flags asked for. Here any "error" in its output fails the
# step, and spirv-val (its own exit code is trustworthy) checks every binary against the
# Vulkan 1.3 rules the device applies.
#
# Why "--target-env vulkan1.3 --target-env spirv1.4" and not spirv1.4 alone: alone, glslang
# assumes a Vulkan 1.0 client and runs its -g0 debug-info strip in the SPIR-V 1.0 environment,
# which rejects 1.4's opcodes (OpCopyLogical, emitted for a whole-struct copy out of a buffer):
# that was the "Invalid opcode: 400". Vulkan 1.3 is what GpuContext requires.
cmake_policy(VERSION 3.25)
foreach(var GLSLANG SRC INCLUDE OUT VN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "compile_shader.cmake: -D${var}= is required")
  endif()
endforeach()

set(spv "${OUT}.spv")
set(args -V --target-env vulkan1.3 --target-env spirv1.4 -g0 --quiet "-I${INCLUDE}" -o "${spv}")
if(DEPFILE)
  list(APPEND args --depfile "${DEPFILE}")
endif()
file(REMOVE "${OUT}" "${spv}")
execute_process(COMMAND ${GLSLANG} ${args} "${SRC}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
string(STRIP "${log}" log)
string(TOLOWER "${log}" lower)
# A line that starts with "error" (glslang's "ERROR: ..." and spirv-tools' "error: ..."); not
# any "error" anywhere, which a warning's file path could contain.
if(NOT rc EQUAL 0 OR lower MATCHES "(^|\n)[ \t]*error")
  file(REMOVE "${spv}")
  message(FATAL_ERROR "glslang failed on ${SRC} (exit ${rc}):\n${log}")
endif()
if(log)
  message("${log}")  # warnings: shown, not fatal
endif()

if(SPIRV_VAL)
  execute_process(COMMAND ${SPIRV_VAL} --target-env vulkan1.3 "${spv}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE vlog ERROR_VARIABLE vlog)
  if(NOT rc EQUAL 0)
    file(REMOVE "${spv}")
    message(FATAL_ERROR "spirv-val rejected ${SRC}:\n${vlog}")
  endif()
endif()

# The depfile names glslang's output (the .spv); ninja wants the rule's output (the header).
if(DEPFILE)
  file(READ "${DEPFILE}" deps)
  string(REPLACE "${spv}:" "${OUT}:" deps "${deps}")
  file(WRITE "${DEPFILE}" "${deps}")
endif()

# Little-endian bytes to uint32 words, the same array glslang's --vn writes.
file(READ "${spv}" hex HEX)
string(LENGTH "${hex}" nhex)
math(EXPR rem "${nhex} % 8")
if(nhex EQUAL 0 OR NOT rem EQUAL 0)
  message(FATAL_ERROR "${spv}: not a whole number of 32-bit words")
endif()
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1," words "${hex}")
string(REGEX REPLACE "((0x[0-9a-f]+,){8})" "\\1\n" words "${words}")
file(WRITE "${OUT}" "// Generated from ${SRC} by cmake/compile_shader.cmake.\n#pragma once\n"
     "const uint32_t ${VN}[] = {\n${words}\n};\n")
file(REMOVE "${spv}")
