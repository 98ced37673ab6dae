// Shared by every shadow-ray shader (hard and soft, both RT variants).
// Self-intersection offset, scaled by the position's magnitude. After Ray Tracing Gems
// ch. 6 (Wächter & Binder): the error of a float position is a few ULPs of its largest
// coordinate, so move the origin along the normal by 256 ULPs of max|p|, or by a tiny
// absolute 1/65536 near the world origin where ULPs vanish. RTG's own version offsets each
// component by ULPs of that component, which fails on real hardware far from the origin: a
// ground plane at y = 0 in a city block 20 km out got only the absolute 1/65536 along y, and
// the H100's intersection arithmetic (done relative to the whole origin, in instance space)
// reported the plane itself as an occluder on ~5% of the pixels. Scaling by max|p| holds from
// a 5 cm diorama to that block (tests/gpu/test_rt_reference.cpp, and the H100's dumps).
float rayOriginOffset(vec3 p) {
    const float kOriginFloor = 1.0 / 65536.0;
    const float kUlpScale = 256.0 / 8388608.0;  // 256 ULPs at 2^-23 relative spacing
    float magnitude = max(abs(p.x), max(abs(p.y), abs(p.z)));
    return max(kOriginFloor, magnitude * kUlpScale);
}
vec3 offsetRayOrigin(vec3 p, vec3 n) { return p + n * rayOriginOffset(p); }
