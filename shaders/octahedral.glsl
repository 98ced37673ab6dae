// Unit vectors as two numbers in [-1, 1] (the octahedral map): for normals kept in fewer bits
// than a vec3's -- the edge fit's window (32 bits, shared memory) and last frame's surface
// (24 bits, history_surface.glsl).
#ifndef VOLTEX_OCTAHEDRAL_GLSL
#define VOLTEX_OCTAHEDRAL_GLSL

vec2 octahedralEncode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    return n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
}

vec3 octahedralDecode(vec2 e) {
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.xy += vec2(n.x >= 0.0 ? -t : t, n.y >= 0.0 ? -t : t);
    return normalize(n);
}

#endif
