#version 460
// A whole-struct copy out of a buffer: SPIR-V 1.4 compiles it to OpCopyLogical, which made
// glslang's -g0 pass print "error: ... Invalid opcode: 400" (and exit 0) under the old flags.
layout(local_size_x = 1) in;
struct S { vec4 a; float b[2]; };
layout(std430, binding = 0) readonly buffer B { S s[]; } inBuf;
layout(std430, binding = 1) writeonly buffer O { vec4 o[]; } outBuf;
void main() {
    const S local = inBuf.s[0];
    outBuf.o[0] = local.a + vec4(local.b[1]);
}
