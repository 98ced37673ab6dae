#!/usr/bin/env bash
# Stands in for glslangValidator in check_shader_build.cmake: runs the real one with the same
# arguments, then misbehaves as FAKE_MODE says, exiting 0 either way.
#   FAKE_MODE=print_error  print the message glslang printed for OpCopyLogical under -g0
#   FAKE_MODE=truncate     cut the last word off the binary (invalid SPIR-V; spirv-val must see it)
set -euo pipefail
"$REAL_GLSLANG" "$@"
out=""
prev=""
for a in "$@"; do
  [ "$prev" = "-o" ] && out="$a"
  prev="$a"
done
case "$FAKE_MODE" in
  print_error) echo "error: input:0:0:69: Invalid opcode: 400" >&2 ;;
  truncate) head -c -4 "$out" >"$out.cut" && mv "$out.cut" "$out" ;;
esac
exit 0
