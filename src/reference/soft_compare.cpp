#include "reference/soft_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace voltex::reference {

namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Max filter of radius r along the rows or the columns of a 0/1 image.
std::vector<uint8_t> dilate1d(const std::vector<uint8_t>& in, uint32_t width, uint32_t height,
                              bool alongRows, int r) {
    std::vector<uint8_t> out(in.size(), 0);
    const uint32_t lines = alongRows ? height : width;
    const uint32_t length = alongRows ? width : height;
    const size_t step = alongRows ? 1 : width;
    for (uint32_t line = 0; line < lines; ++line) {
        const size_t first = alongRows ? size_t(line) * width : line;
        // Distance to the last set pixel seen, forward then backward.
        long last = std::numeric_limits<long>::min() / 2;
        for (uint32_t k = 0; k < length; ++k) {
            if (in[first + k * step]) last = k;
            if (long(k) - last <= r) out[first + k * step] = 1;
        }
        last = std::numeric_limits<long>::max() / 2;
        for (uint32_t k = length; k-- > 0;) {
            if (in[first + k * step]) last = k;
            if (last - long(k) <= r) out[first + k * step] = 1;
        }
    }
    return out;
}

void checkSizes(const voltex::Image8& gpu, const SoftReference& ref,
                std::span<const uint8_t> edges, const char* who) {
    const size_t count = size_t(ref.width) * ref.height;
    if (gpu.width != ref.width || gpu.height != ref.height) {
        throw std::invalid_argument(std::string(who) + ": the GPU visibility image is " +
                                    std::to_string(gpu.width) + "x" +
                                    std::to_string(gpu.height) + " but the reference is " +
                                    std::to_string(ref.width) + "x" +
                                    std::to_string(ref.height) + ".");
    }
    if (ref.visibility.size() != count || edges.size() != count || gpu.channels == 0 ||
        gpu.pixels.size() != count * gpu.channels) {
        throw std::invalid_argument(std::string(who) +
                                    ": an image's pixel data does not match its size.");
    }
}

double gpuValue(const voltex::Image8& gpu, size_t i) {
    return double(gpu.pixels[i * gpu.channels]) / 255.0;
}

}  // namespace

std::vector<uint8_t> geometricEdges(const DumpData& dump, int edgeRadius) {
    const uint32_t w = dump.width, h = dump.height;
    const size_t count = size_t(w) * h;
    if (dump.position.size() != count || dump.normal.size() != count) {
        throw std::invalid_argument("geometricEdges: the dump's position and normal arrays do "
                                    "not hold width * height entries.");
    }
    if (edgeRadius < 0) throw std::invalid_argument("geometricEdges: edgeRadius must be >= 0.");

    // Background as traceReference defines it; unit normals for the rest.
    std::vector<uint8_t> seed(count, 0);
    std::vector<glm::dvec3> n(count);
    for (size_t i = 0; i < count; ++i) {
        const double len = glm::length(glm::dvec3(dump.normal[i]));
        const bool background = !finite(dump.position[i]) || !finite(dump.normal[i]) ||
                                !(len > 0.0);
        seed[i] = background;
        if (!background) n[i] = glm::dvec3(dump.normal[i]) / len;
    }
    auto p = [&](size_t i) { return glm::dvec3(dump.position[i]); };

    std::vector<double> footprint(count, std::numeric_limits<double>::infinity());
    auto neighbours = [&](auto&& visit) {  // every 4-neighbour pair (a, b) of non-background
        for (uint32_t y = 0; y < h; ++y) {
            for (uint32_t x = 0; x < w; ++x) {
                const size_t a = size_t(y) * w + x;
                if (seed[a]) continue;
                if (x + 1 < w && !seed[a + 1]) visit(a, a + 1);
                if (y + 1 < h && !seed[a + w]) visit(a, a + w);
            }
        }
    };
    neighbours([&](size_t a, size_t b) {
        const double d = glm::length(p(b) - p(a));
        footprint[a] = std::min(footprint[a], d);
        footprint[b] = std::min(footprint[b], d);
    });
    std::vector<uint8_t> discontinuity(count, 0);
    neighbours([&](size_t a, size_t b) {
        const glm::dvec3 ab = p(b) - p(a);
        const double gap = std::max(std::abs(glm::dot(n[a], ab)), std::abs(glm::dot(n[b], ab)));
        if (glm::dot(n[a], n[b]) < kEdgeNormalDot ||
            gap > kEdgePlaneFootprints * std::min(footprint[a], footprint[b])) {
            discontinuity[a] = discontinuity[b] = 1;
        }
    });
    for (size_t i = 0; i < count; ++i) seed[i] |= discontinuity[i];
    // A Chebyshev disc is a square: one pass along rows, one along columns.
    return dilate1d(dilate1d(seed, w, h, true, edgeRadius), w, h, false, edgeRadius);
}

SoftMetrics compareSoft(const voltex::Image8& gpuVisibility, const SoftReference& ref,
                        std::span<const uint8_t> edges) {
    checkSizes(gpuVisibility, ref, edges, "compareSoft");
    SoftMetrics m;
    m.total = ref.visibility.size();
    double sum = 0.0, penumbraSum = 0.0;
    for (size_t i = 0; i < m.total; ++i) {
        if (ref.background(i)) {
            ++m.background;
            continue;
        }
        if (edges[i]) {
            ++m.edgeExcluded;
            continue;
        }
        const double r = ref.visibility[i];
        const double g = gpuValue(gpuVisibility, i);
        const double e2 = (g - r) * (g - r);
        ++m.compared;
        sum += e2;
        if (r < kUmbraBelow) {
            ++m.umbra;
            m.leaks += g > kLeakAbove;
        } else if (r > kLitAbove) {
            ++m.lit;
            m.falseShadow += g < kFalseShadowBelow;
        } else {
            ++m.penumbra;
            penumbraSum += e2;
        }
    }
    if (m.compared) m.rmse = std::sqrt(sum / double(m.compared));
    if (m.penumbra) m.penumbraRmse = std::sqrt(penumbraSum / double(m.penumbra));
    return m;
}

voltex::Image8 makeReferenceImage(const SoftReference& ref) {
    voltex::Image8 out;
    out.width = ref.width;
    out.height = ref.height;
    out.channels = 1;
    out.pixels.resize(ref.visibility.size());
    for (size_t i = 0; i < ref.visibility.size(); ++i) {
        out.pixels[i] = ref.background(i)
                            ? 0
                            : uint8_t(std::lround(std::clamp(ref.visibility[i], 0.0f, 1.0f) * 255.0f));
    }
    return out;
}

voltex::Image8 makeErrorImage(const voltex::Image8& gpuVisibility, const SoftReference& ref,
                              std::span<const uint8_t> edges) {
    checkSizes(gpuVisibility, ref, edges, "makeErrorImage");
    voltex::Image8 out;
    out.width = ref.width;
    out.height = ref.height;
    out.channels = 3;
    out.pixels.resize(ref.visibility.size() * 3);
    for (size_t i = 0; i < ref.visibility.size(); ++i) {
        uint8_t* px = &out.pixels[3 * i];
        if (ref.background(i)) {
            px[0] = px[1] = px[2] = 128;
            continue;
        }
        const double e = gpuValue(gpuVisibility, i) - ref.visibility[i];
        const int base = edges[i] ? 40 : 0;
        const int strength = base + int(std::lround(std::min(1.0, std::abs(e) / 0.5) * (255 - base)));
        px[0] = uint8_t(e > 0.0 ? strength : base);
        px[1] = uint8_t(base);
        px[2] = uint8_t(e < 0.0 ? strength : base);
    }
    return out;
}

voltex::Image8 sideBySide(std::span<const voltex::Image8> images, uint32_t gap) {
    if (images.empty()) throw std::invalid_argument("sideBySide: there is no image.");
    uint64_t width = 0;
    uint32_t height = 0;
    for (const voltex::Image8& img : images) {
        if (img.channels < 1 || img.channels > 4 ||
            img.pixels.size() != size_t(img.width) * img.height * img.channels) {
            throw std::invalid_argument("sideBySide: an image's pixel data does not match its "
                                        "size.");
        }
        width += img.width;
        height = std::max(height, img.height);
    }
    width += uint64_t(gap) * (images.size() - 1);
    if (width > voltex::kMaxImageDimension || height > voltex::kMaxImageDimension) {
        throw std::invalid_argument("sideBySide: the composed image would exceed " +
                                    std::to_string(voltex::kMaxImageDimension) + " pixels.");
    }
    voltex::Image8 out;
    out.width = uint32_t(width);
    out.height = height;
    out.channels = 3;
    out.pixels.assign(size_t(out.width) * height * 3, 0);
    uint32_t x0 = 0;
    for (const voltex::Image8& img : images) {
        for (uint32_t y = 0; y < img.height; ++y) {
            for (uint32_t x = 0; x < img.width; ++x) {
                const uint8_t* src = &img.pixels[(size_t(y) * img.width + x) * img.channels];
                uint8_t* dst = &out.pixels[(size_t(y) * out.width + x0 + x) * 3];
                for (int c = 0; c < 3; ++c) dst[c] = img.channels >= 3 ? src[c] : src[0];
            }
        }
        x0 += img.width + gap;
    }
    return out;
}

}  // namespace voltex::reference
