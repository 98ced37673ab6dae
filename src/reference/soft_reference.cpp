#include "reference/soft_reference.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include <glm/gtc/constants.hpp>

#include "reference/parallel_rows.h"

namespace voltex::reference {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// splitmix64's finaliser: a stateless, well-mixed hash, so the jitter of a sample depends on
// nothing but its pixel and index.
uint64_t mix64(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

// Two independent uniforms in [0, 1) (32 bits each: far finer than any grid cell).
glm::dvec2 jitter(uint64_t pixel, uint32_t sample) {
    const uint64_t h = mix64(mix64(pixel + 0x9e3779b97f4a7c15ull) ^ sample);
    return {double(h >> 32) * 0x1.0p-32, double(h & 0xffffffffull) * 0x1.0p-32};
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// 1 - cos(asin(s)) without the cancellation of 1 - sqrt(1 - s^2) for a small, far light.
double oneMinusCosFromSin(double s) { return s * s / (1.0 + std::sqrt(std::max(0.0, 1.0 - s * s))); }

// Where the ray o + t * w (w unit) meets the sphere: the entry point from outside, the exit
// point from inside. A ray that just misses (its direction was drawn from p, not from the
// offset origin o) ends at its closest approach.
double sphereTmax(const glm::dvec3& o, const glm::dvec3& w, const glm::dvec3& centre,
                  double radius) {
    const glm::dvec3 oc = centre - o;
    const double b = glm::dot(oc, w);
    const double q = glm::dot(oc, oc) - radius * radius;
    const double disc = b * b - q;
    if (q <= 0.0) return b + std::sqrt(std::max(0.0, disc));
    if (disc < 0.0 || b <= 0.0) return std::max(0.0, b);
    return q / (b + std::sqrt(disc));  // b - sqrt(disc), without its cancellation
}

void checkLight(const DumpLight& light) {
    auto bad = [](const char* what) {
        throw std::invalid_argument(std::string("traceSoftReference: ") + what);
    };
    if (light.type != DumpLightType::Point) {
        const double len = glm::length(light.direction);
        if (!(len > 0.0) || !std::isfinite(len)) bad("the light direction must be finite and non-zero.");
    }
    if (light.type == DumpLightType::Directional) {
        if (!(light.angularDiameter >= 0.0 && light.angularDiameter < glm::pi<double>())) {
            bad("the angular diameter must be in [0, pi).");
        }
        return;
    }
    const glm::dvec3& p = light.position;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        bad("the light position must be finite.");
    }
    if (!(light.radius >= 0.0) || !std::isfinite(light.radius)) bad("the radius must be finite and >= 0.");
    if (!(light.range >= 0.0)) bad("the range must be >= 0.");
}

}  // namespace

glm::uvec2 stratifiedGrid(uint32_t samples) {
    if (samples == 0) throw std::invalid_argument("stratifiedGrid: samples must be >= 1.");
    uint32_t rows = uint32_t(std::sqrt(double(samples)));
    while (samples % rows != 0) --rows;
    return {rows, samples / rows};
}

glm::dvec3 sampleCone(const glm::dvec3& axis, double oneMinusCosMax, double u, double v) {
    // An orthonormal basis around the axis without a branch on its direction (Duff et al.,
    // "Building an Orthonormal Basis, Revisited", 2017).
    const double sign = std::copysign(1.0, axis.z);
    const double a = -1.0 / (sign + axis.z);
    const double b = axis.x * axis.y * a;
    const glm::dvec3 t(1.0 + sign * axis.x * axis.x * a, sign * b, -sign * axis.x);
    const glm::dvec3 bt(b, sign + axis.y * axis.y * a, -axis.y);
    const double h = u * oneMinusCosMax;  // 1 - cos(theta)
    const double sinTheta = std::sqrt(std::max(0.0, h * (2.0 - h)));
    const double phi = 2.0 * glm::pi<double>() * v;
    return t * (sinTheta * std::cos(phi)) + bt * (sinTheta * std::sin(phi)) + axis * (1.0 - h);
}

SoftReference traceSoftReference(const EmbreeScene& scene, const DumpData& dump,
                                 const DumpLight& light, uint32_t samples) {
    const size_t count = size_t(dump.width) * dump.height;
    if (dump.position.size() != count || dump.normal.size() != count) {
        throw std::invalid_argument("traceSoftReference: the dump's position and normal arrays "
                                    "do not hold width * height entries.");
    }
    if (samples == 0) throw std::invalid_argument("traceSoftReference: samples must be >= 1.");
    checkLight(light);
    const glm::uvec2 grid = stratifiedGrid(samples);
    const double sceneRadius = scene.radius();
    const bool sun = light.type == DumpLightType::Directional;
    const glm::dvec3 sunAxis = sun ? -glm::normalize(light.direction) : glm::dvec3(0.0);
    // 1 - cos of the sun's half-angle, as 2 sin^2(half / 2): exact for a 0.27 degree half-angle.
    const double sunOneMinusCos = 2.0 * std::pow(std::sin(light.angularDiameter / 4.0), 2.0);
    const glm::dvec3 spotAxis =
        light.type == DumpLightType::Spot ? glm::normalize(light.direction) : glm::dvec3(0.0);
    const double cosOuter = std::cos(light.outerConeAngle);

    // The visibility of one pixel's surface point p (geometric normal n, unit), or NaN for
    // background. dirs and tmax are the calling thread's scratch buffers.
    auto shade = [&](size_t i, std::vector<glm::dvec3>& dirs, std::vector<double>& tmax) -> float {
        // The same background rule as traceReference.
        const glm::vec3 pf = dump.position[i];
        const glm::vec3 nf = dump.normal[i];
        if (!finite(pf) || !finite(nf)) return std::numeric_limits<float>::quiet_NaN();
        const double nLength = glm::length(glm::dvec3(nf));
        if (!(nLength > 0.0)) return std::numeric_limits<float>::quiet_NaN();
        const glm::dvec3 p(pf);
        const glm::dvec3 n = glm::dvec3(nf) / nLength;
        const glm::dvec3 origin = p + n * shadowRayOffset(p, sceneRadius);

        glm::dvec3 axis;
        double oneMinusCosMax;
        if (sun) {
            axis = sunAxis;
            if (!light.sized()) {
                if (glm::dot(n, axis) <= 0.0) return 0.0f;
                return scene.occluded(origin, axis) ? 0.0f : 1.0f;
            }
            oneMinusCosMax = sunOneMinusCos;
        } else {
            const glm::dvec3 toCentre = light.position - p;
            const double d = glm::length(toCentre);
            // The extension's window and cone are exactly 0 there: the light cannot light p.
            if (light.range > 0.0 && d >= light.range) return 0.0f;
            if (light.type == DumpLightType::Spot && d > 0.0 &&
                glm::dot(spotAxis, -toCentre / d) <= cosOuter) {
                return 0.0f;
            }
            if (!light.sized()) {
                if (d == 0.0) return 1.0f;  // p is the point light: nothing lies between
                if (glm::dot(n, toCentre / d) <= 0.0) return 0.0f;
                const glm::dvec3 segment = light.position - origin;
                const double length = glm::length(segment);
                return length > 0.0 && scene.occluded(origin, segment / length, length) ? 0.0f
                                                                                         : 1.0f;
            }
            axis = d > 0.0 ? toCentre / d : n;
            oneMinusCosMax = d > light.radius ? oneMinusCosFromSin(light.radius / d) : 1.0;
        }

        dirs.clear();
        tmax.clear();
        for (uint32_t r = 0; r < grid.x; ++r) {
            for (uint32_t c = 0; c < grid.y; ++c) {
                const uint32_t k = r * grid.y + c;
                const glm::dvec2 xi = jitter(i, k);
                const glm::dvec3 w = sampleCone(axis, oneMinusCosMax, (r + xi.x) / grid.x,
                                                (c + xi.y) / grid.y);
                if (glm::dot(n, w) <= 0.0) continue;  // below the horizon: occluded, no ray
                dirs.push_back(w);
                tmax.push_back(sun ? kInfinity
                                   : sphereTmax(origin, w, light.position, light.radius));
            }
        }
        const size_t visible = dirs.size() - scene.countOccluded(origin, dirs, tmax);
        return float(double(visible) / double(samples));
    };

    SoftReference out;
    out.width = dump.width;
    out.height = dump.height;
    out.visibility.assign(count, 0.0f);
    parallelRows(dump.height, [&](uint32_t y0, uint32_t y1) {
        std::vector<glm::dvec3> dirs;
        std::vector<double> tmax;
        dirs.reserve(samples);
        tmax.reserve(samples);
        for (size_t i = size_t(y0) * dump.width; i < size_t(y1) * dump.width; ++i) {
            out.visibility[i] = shade(i, dirs, tmax);
        }
    });
    return out;
}

}  // namespace voltex::reference
