// Procedural sky used as the background and as the environment when no HDR map is given.
// Radiance along a world direction; the sun disc is left out (the sun is the direct light).
vec3 proceduralSky(vec3 dir) {
    float h = clamp(dir.y, -1.0, 1.0);
    vec3 zenith = vec3(0.20, 0.38, 0.80);
    vec3 horizon = vec3(0.75, 0.82, 0.92);
    vec3 ground = vec3(0.28, 0.26, 0.24);
    if (h >= 0.0) return mix(horizon, zenith, pow(h, 0.5));
    return mix(horizon, ground, pow(-h, 0.35));
}
