// The CPU shadow reference (src/reference): Embree scene, tracing, dump readers, comparison.
//
// The main fixture is an orthographic top-down "render" of a ground quad with two boxes,
// synthesised analytically: each pixel's surface is the highest box top above it, else the
// ground, else background. The expected visibility of each ground pixel comes from an exact
// ray/box slab test in double precision, so the reference is checked against geometry, not
// against itself; the same scene and pixels are then scaled by 100, moved 20 km from the
// origin and rotated, and the classification must not change.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>

#include "reference/embree_reference.h"
#include "scene/image_io.h"
#include "scene/scene.h"

namespace {

namespace ref = voltex::reference;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The light travels down and toward -x, -z, so a box's shadow falls on its -x/-z side.
const glm::dvec3 kLight = glm::normalize(glm::dvec3(-0.4, -1.0, -0.3));

constexpr double kGroundHalf = 10.0;  // ground quad [-10, 10]^2 at y = 0
constexpr double kImageHalf = 11.0;   // the image covers [-11, 11]^2: a background border
constexpr double kPixel = 0.1;        // pixel footprint in world units
constexpr uint32_t kImageSize = uint32_t(2 * kImageHalf / kPixel + 0.5);

voltex::Mesh makeGround(int cells) {
    // Tessellated on purpose: rays must not leak through the shared edges.
    voltex::Mesh mesh;
    mesh.name = "ground";
    for (int j = 0; j <= cells; ++j) {
        for (int i = 0; i <= cells; ++i) {
            const float x = float(-kGroundHalf + 2 * kGroundHalf * i / cells);
            const float z = float(-kGroundHalf + 2 * kGroundHalf * j / cells);
            mesh.vertices.push_back({{x, 0.0f, z}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f}});
        }
    }
    for (int j = 0; j < cells; ++j) {
        for (int i = 0; i < cells; ++i) {
            const uint32_t a = uint32_t(j * (cells + 1) + i), b = a + 1;
            const uint32_t c = a + uint32_t(cells + 1), d = c + 1;
            mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
        }
    }
    return mesh;
}

// The unit box [-1, 1] x [0, 2] x [-1, 1] (standing on y = 0), 12 triangles.
voltex::Mesh makeBox() {
    voltex::Mesh mesh;
    mesh.name = "box";
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 p((k & 1) ? 1.0f : -1.0f, (k & 2) ? 2.0f : 0.0f, (k & 4) ? 1.0f : -1.0f);
        mesh.vertices.push_back({p, glm::vec3(0.0f), glm::vec2(0.0f)});
    }
    const uint32_t faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                                  {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    for (const auto& f : faces) {
        mesh.indices.insert(mesh.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
    }
    return mesh;
}

// The scene in its own (canonical) frame. Box instance 0 is axis-aligned and tall, box
// instance 1 is scaled and rotated so that instance transforms are exercised.
struct Canonical {
    voltex::Scene scene;
    std::vector<glm::dmat4> boxTransforms;  // object -> world of each box instance

    Canonical() {
        scene.name = "ground+boxes";
        scene.meshes = {makeGround(8), makeBox()};
        scene.materials.resize(1);
        scene.instances.push_back({0, glm::mat4(1.0f)});
        boxTransforms.push_back(glm::scale(glm::translate(glm::dmat4(1.0), {2.0, 0.0, 1.0}),
                                           {1.0, 2.0, 1.0}));  // [1,3] x [0,4] x [0,2]
        boxTransforms.push_back(glm::scale(glm::rotate(glm::translate(glm::dmat4(1.0),
                                                                      {-5.0, 0.0, -4.0}),
                                                       glm::radians(30.0), {0.0, 1.0, 0.0}),
                                           glm::dvec3(1.5)));
        for (const glm::dmat4& m : boxTransforms) scene.instances.push_back({1, glm::mat4(m)});
    }
};

// Exact ray / transformed-box test in double: does q + t * dir, t >= 0, hit the box?
bool rayHitsBox(const glm::dmat4& boxToWorld, const glm::dvec3& q, const glm::dvec3& dir) {
    const glm::dmat4 inv = glm::inverse(boxToWorld);
    const glm::dvec3 o(inv * glm::dvec4(q, 1.0));
    const glm::dvec3 d(inv * glm::dvec4(dir, 0.0));
    const glm::dvec3 lo(-1.0, 0.0, -1.0), hi(1.0, 2.0, 1.0);
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-300) {
            if (o[a] < lo[a] || o[a] > hi[a]) return false;
            continue;
        }
        double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return false;
    }
    return true;
}

// Height of the highest box top above (x, z), or nullopt.
std::optional<double> boxTopAt(const Canonical& c, double x, double z) {
    std::optional<double> top;
    for (const glm::dmat4& m : c.boxTransforms) {
        const glm::dvec3 local(glm::inverse(m) * glm::dvec4(x, 0.0, z, 1.0));
        if (std::abs(local.x) < 1.0 && std::abs(local.z) < 1.0) {
            const double y = glm::dvec3(m * glm::dvec4(0.0, 2.0, 0.0, 1.0)).y;
            if (!top || y > *top) top = y;
        }
    }
    return top;
}

bool groundShadowed(const Canonical& c, double x, double z) {
    for (const glm::dmat4& m : c.boxTransforms) {
        if (rayHitsBox(m, {x, 0.0, z}, -kLight)) return true;
    }
    return false;
}

// What the test expects of each pixel of the canonical view.
enum class Expect : uint8_t { Background, Lit, Occluded, Uncertain };

struct View {
    ref::DumpData dump;            // canonical frame
    std::vector<Expect> expected;  // per pixel
};

View makeTopDownView(const Canonical& c) {
    View v;
    v.dump.width = v.dump.height = kImageSize;
    const size_t n = size_t(kImageSize) * kImageSize;
    v.dump.position.resize(n);
    v.dump.normal.resize(n);
    v.expected.resize(n);
    // A ground pixel whose classification changes within this distance is not asserted: the
    // offset origin and the float rounding of the transformed variants may move the
    // boundary by a few hundredths of a unit.
    constexpr double kMargin = 0.12;
    for (uint32_t row = 0; row < kImageSize; ++row) {
        for (uint32_t col = 0; col < kImageSize; ++col) {
            const size_t i = size_t(row) * kImageSize + col;
            const double x = -kImageHalf + (col + 0.5) * kPixel;
            const double z = -kImageHalf + (row + 0.5) * kPixel;
            if (std::abs(x) > kGroundHalf || std::abs(z) > kGroundHalf) {
                v.dump.position[i] = glm::vec3(kNaN);
                v.dump.normal[i] = glm::vec3(kNaN);
                v.expected[i] = Expect::Background;
                continue;
            }
            v.dump.normal[i] = {0.0f, 1.0f, 0.0f};
            if (const auto top = boxTopAt(c, x, z)) {
                v.dump.position[i] = glm::vec3(glm::dvec3(x, *top, z));
                v.expected[i] = Expect::Lit;  // nothing is above a box top
                continue;
            }
            v.dump.position[i] = glm::vec3(glm::dvec3(x, 0.0, z));
            const bool shadowed = groundShadowed(c, x, z);
            bool certain = true;
            for (int k = 0; k < 8 && certain; ++k) {
                const double a = k * glm::pi<double>() / 4.0;
                certain = groundShadowed(c, x + kMargin * std::cos(a),
                                         z + kMargin * std::sin(a)) == shadowed;
            }
            v.expected[i] = !certain ? Expect::Uncertain
                            : shadowed ? Expect::Occluded
                                       : Expect::Lit;
        }
    }
    v.dump.shadow.width = v.dump.shadow.height = kImageSize;
    v.dump.shadow.channels = 1;
    v.dump.shadow.pixels.assign(n, 0);
    return v;
}

// The canonical scene and view carried to another frame by world' = m * world, where m is a
// uniform scale, a rotation and a translation. Positions are rounded to float as a dump
// would be; the light direction turns with the scene.
struct Variant {
    std::string name;
    glm::dmat4 m;
    // Moves every dumped position this fraction of the scene radius INTO its surface,
    // standing in for the error of a GPU position reconstruction (depth -> world).
    double sink = 0.0;
};

struct Transformed {
    voltex::Scene scene;
    ref::DumpData dump;
    glm::vec3 light;
};

Transformed transformAll(const Canonical& c, const View& v, const glm::dmat4& m,
                         double sink = 0.0) {
    Transformed t;
    t.scene = c.scene;
    for (voltex::Instance& inst : t.scene.instances) {
        inst.transform = glm::mat4(m * glm::dmat4(inst.transform));
    }
    const glm::dmat3 linear(m);
    t.dump = v.dump;
    // The canonical scene's radius is about 14.2; a uniform scale s makes it 14.2 * s.
    const double radius = 14.2 * std::cbrt(std::abs(glm::determinant(linear)));
    for (size_t i = 0; i < t.dump.position.size(); ++i) {
        if (v.expected[i] == Expect::Background) continue;
        const glm::dvec3 n = glm::normalize(linear * glm::dvec3(v.dump.normal[i]));
        const glm::dvec3 p(m * glm::dvec4(glm::dvec3(v.dump.position[i]), 1.0));
        t.dump.position[i] = glm::vec3(p - n * (sink * radius));
        t.dump.normal[i] = glm::vec3(n);
    }
    t.light = glm::vec3(glm::normalize(linear * kLight));
    return t;
}

std::vector<Variant> variants() {
    const glm::dmat4 far = glm::translate(glm::dmat4(1.0), {20000.0, 0.0, 20000.0});
    // An arbitrary tilt, so that ground positions are no longer exact in float and a too
    // small offset would show up as acne.
    const glm::dmat4 tilt =
        glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1.0, 0.3, -0.6)));
    const glm::dmat4 farTilted = glm::translate(glm::dmat4(1.0), {20000.0, -1234.5, -20000.0});
    return {
        {"scale 1", glm::dmat4(1.0)},
        {"scale 100, translate (20000, 0, 20000)", glm::scale(far, glm::dvec3(100.0))},
        {"scale 1, translate (20000, 0, 20000)", far},
        {"scale 100, tilted, translate (20000, -1234.5, -20000)",
         farTilted * tilt * glm::scale(glm::dmat4(1.0), glm::dvec3(100.0))},
        {"scale 1, tilted, translate (20000, -1234.5, -20000)", farTilted * tilt},
        // Here the float grid (2 mm) is coarser than 1e-4 of the radius (0.36 mm): the |p|
        // term of the offset is what prevents acne.
        {"scale 0.25, tilted, translate (20000, -1234.5, -20000)",
         farTilted * tilt * glm::scale(glm::dmat4(1.0), glm::dvec3(0.25))},
        {"scale 0.01, tilted", tilt * glm::scale(glm::dmat4(1.0), glm::dvec3(0.01))},
        // Positions 2e-5 radius inside their surface: the radius term of the offset covers it.
        {"scale 1, positions sunk by 2e-5 radius", glm::dmat4(1.0), 2e-5},
        {"scale 100, tilted, sunk by 2e-5 radius",
         tilt * glm::scale(glm::dmat4(1.0), glm::dvec3(100.0)), 2e-5},
    };
}

ref::ReferenceMask traceVariant(const Canonical& c, const View& v, const glm::dmat4& m,
                                double sink = 0.0) {
    const Transformed t = transformAll(c, v, m, sink);
    const ref::EmbreeScene embree(t.scene);
    return ref::traceReference(embree, t.dump, t.light, embree.radius());
}

voltex::Image8 gpuImageFrom(const ref::ReferenceMask& mask) {
    voltex::Image8 img;
    img.width = mask.width;
    img.height = mask.height;
    img.channels = 1;
    img.pixels.resize(mask.values.size());
    for (size_t i = 0; i < mask.values.size(); ++i) {
        img.pixels[i] = mask.values[i] == ref::kRefLit ? 255 : 0;
    }
    return img;
}

// ---------------------------------------------------------------------------------------

TEST(EmbreeScene, FlattensInstancesAndRebasesToTheBoundsCentre) {
    Canonical c;
    voltex::transformScene(c.scene, 100.0f, {20000.0f, 0.0f, 20000.0f});
    const ref::EmbreeScene embree(c.scene);
    EXPECT_EQ(embree.triangleCount(), 8u * 8u * 2u + 2u * 12u);
    EXPECT_NEAR(embree.rebasedOrigin().x, 20000.0, 1.0);
    EXPECT_NEAR(embree.rebasedOrigin().z, 20000.0, 1.0);
    EXPECT_NEAR(embree.boundsMin().x, 20000.0 - 1000.0, 1e-6);
    EXPECT_NEAR(embree.boundsMax().y, 400.0, 1e-6);  // the tall box, 4 units high
    EXPECT_GT(embree.radius(), 1000.0);
}

TEST(EmbreeScene, OccludedAndMoveOnly) {
    Canonical c;
    ref::EmbreeScene embree(c.scene);
    // Straight up from under the tall box's top: blocked; from open ground: free.
    EXPECT_TRUE(embree.occluded({2.0, 1.0, 1.0}, {0.0, 1.0, 0.0}));
    EXPECT_FALSE(embree.occluded({8.0, 0.001, 8.0}, {0.0, 1.0, 0.0}));
    // Through a shared edge of the tessellated ground (x = 0 and z = 0 are cell edges).
    EXPECT_TRUE(embree.occluded({0.0, -1.0, 0.0}, {0.0, 1.0, 0.0}));
    EXPECT_TRUE(embree.occluded({7.5, -1.0, 2.5}, {0.0, 1.0, 0.0}));

    ref::EmbreeScene moved(std::move(embree));
    EXPECT_TRUE(moved.occluded({2.0, 1.0, 1.0}, {0.0, 1.0, 0.0}));
    ref::EmbreeScene assigned(voltex::Scene{});
    EXPECT_EQ(assigned.triangleCount(), 0u);
    EXPECT_FALSE(assigned.occluded({0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}));
    assigned = std::move(moved);
    EXPECT_TRUE(assigned.occluded({2.0, 1.0, 1.0}, {0.0, 1.0, 0.0}));
    static_assert(!std::is_copy_constructible_v<ref::EmbreeScene>);
}

TEST(EmbreeScene, RejectsABadIndex) {
    voltex::Scene s;
    s.meshes.push_back(makeBox());
    s.meshes[0].indices.back() = 99;
    s.instances.push_back({0, glm::mat4(1.0f)});
    EXPECT_THROW(ref::EmbreeScene{s}, std::runtime_error);
    s.instances[0].mesh = 5;
    EXPECT_THROW(ref::EmbreeScene{s}, std::runtime_error);
}

TEST(TraceReference, TopDownViewMatchesTheAnalyticShadow) {
    const Canonical c;
    const View v = makeTopDownView(c);
    const ref::ReferenceMask mask = traceVariant(c, v, glm::dmat4(1.0));
    ASSERT_EQ(mask.width, kImageSize);
    ASSERT_EQ(mask.values.size(), v.expected.size());
    size_t lit = 0, occluded = 0, background = 0, wrong = 0;
    for (size_t i = 0; i < v.expected.size(); ++i) {
        switch (v.expected[i]) {
        case Expect::Background: background += mask.values[i] == ref::kRefBackground; break;
        case Expect::Lit: lit += mask.values[i] == ref::kRefLit; break;
        case Expect::Occluded: occluded += mask.values[i] == ref::kRefOccluded; break;
        case Expect::Uncertain: continue;
        }
        wrong += (v.expected[i] == Expect::Background) != (mask.values[i] == ref::kRefBackground) ||
                 (v.expected[i] == Expect::Lit && mask.values[i] != ref::kRefLit) ||
                 (v.expected[i] == Expect::Occluded && mask.values[i] != ref::kRefOccluded);
    }
    EXPECT_EQ(wrong, 0u);
    // The view has all three kinds in quantity: border, open ground and box tops, shadows.
    EXPECT_GT(background, 8000u);
    EXPECT_GT(lit, 30000u);
    EXPECT_GT(occluded, 500u);
    // Spot checks: open ground, the tall box's top, and ground in its shadow just -x of it.
    auto at = [&](double x, double z) {
        const uint32_t col = uint32_t((x + kImageHalf) / kPixel);
        const uint32_t row = uint32_t((z + kImageHalf) / kPixel);
        return mask.at(col, row);
    };
    EXPECT_EQ(at(8.05, 8.05), ref::kRefLit);
    EXPECT_EQ(at(2.05, 1.05), ref::kRefLit);
    EXPECT_EQ(at(0.55, 1.05), ref::kRefOccluded);
    EXPECT_EQ(at(-10.55, 0.05), ref::kRefBackground);
}

TEST(TraceReference, ClassificationIsScaleAndTranslationInvariant) {
    const Canonical c;
    const View v = makeTopDownView(c);
    const ref::ReferenceMask base = traceVariant(c, v, glm::dmat4(1.0));
    for (const Variant& var : variants()) {
        SCOPED_TRACE(var.name);
        const ref::ReferenceMask mask = traceVariant(c, v, var.m, var.sink);
        size_t differ = 0;
        for (size_t i = 0; i < base.values.size(); ++i) {
            if (v.expected[i] == Expect::Uncertain) continue;
            differ += mask.values[i] != base.values[i];
        }
        EXPECT_EQ(differ, 0u);
    }
}

TEST(TraceReference, SurfacesFacingAwayFromTheLightAreOccluded) {
    const Canonical c;
    const ref::EmbreeScene embree(c.scene);
    // One row of hand-placed samples on the tall box ([1,3] x [0,4] x [0,2]) and in open space.
    struct Sample {
        glm::vec3 p, n;
        uint8_t expected;
    };
    const std::vector<Sample> samples = {
        {{3.0f, 2.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, ref::kRefLit},        // +x face, toward sun
        {{2.0f, 2.0f, 2.0f}, {0.0f, 0.0f, 1.0f}, ref::kRefLit},        // +z face, toward sun
        {{1.0f, 2.0f, 1.0f}, {-1.0f, 0.0f, 0.0f}, ref::kRefOccluded},  // -x face, away
        {{2.0f, 2.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, ref::kRefOccluded},  // -z face, away
        // Open ground seen from below: nothing blocks the sun, but it faces away from it.
        {{8.0f, 0.0f, 8.0f}, {0.0f, -1.0f, 0.0f}, ref::kRefOccluded},
        {{8.0f, 0.0f, 8.0f}, {0.0f, 1.0f, 0.0f}, ref::kRefLit},
        {{8.0f, 0.0f, 8.0f}, {0.0f, 5.0f, 0.0f}, ref::kRefLit},  // a non-unit normal is fine
        {{8.0f, 0.0f, 8.0f}, {0.0f, 0.0f, 0.0f}, ref::kRefBackground},
        {{kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}, ref::kRefBackground},
    };
    ref::DumpData dump;
    dump.width = uint32_t(samples.size());
    dump.height = 1;
    for (const Sample& s : samples) {
        dump.position.push_back(s.p);
        dump.normal.push_back(s.n);
    }
    const ref::ReferenceMask mask =
        ref::traceReference(embree, dump, glm::vec3(kLight), embree.radius());
    for (size_t i = 0; i < samples.size(); ++i) {
        EXPECT_EQ(mask.values[i], samples[i].expected) << "sample " << i;
    }

    // Edge-on (dot(n, -L) == 0 exactly) counts as facing away, even with nothing in the way.
    ref::DumpData edgeOn;
    edgeOn.width = 1;
    edgeOn.height = 1;
    edgeOn.position = {{5.0f, 1.0f, 5.0f}};
    edgeOn.normal = {{1.0f, 0.0f, 0.0f}};
    EXPECT_EQ(ref::traceReference(embree, edgeOn, {0.0f, -1.0f, 0.0f}, embree.radius()).values[0],
              ref::kRefOccluded);
    edgeOn.normal = {{0.0f, 1.0f, 0.0f}};
    EXPECT_EQ(ref::traceReference(embree, edgeOn, {0.0f, -1.0f, 0.0f}, embree.radius()).values[0],
              ref::kRefLit);
}

TEST(TraceReference, RejectsInconsistentInput) {
    const Canonical c;
    const ref::EmbreeScene embree(c.scene);
    ref::DumpData dump;
    dump.width = 2;
    dump.height = 2;
    dump.position.resize(3);
    dump.normal.resize(4);
    EXPECT_THROW(ref::traceReference(embree, dump, glm::vec3(kLight), 1.0), std::invalid_argument);
    dump.position.resize(4);
    EXPECT_THROW(ref::traceReference(embree, dump, glm::vec3(0.0f), 1.0), std::invalid_argument);
    EXPECT_THROW(ref::traceReference(embree, dump, glm::vec3(kLight), -1.0),
                 std::invalid_argument);
}

TEST(ShadowRayOffset, ScalesWithTheSceneAndWithFloatResolution) {
    const double a = ref::shadowRayOffset({1.0, 2.0, 3.0}, 10.0);
    EXPECT_NEAR(ref::shadowRayOffset({100.0, 200.0, 300.0}, 1000.0), 100.0 * a, 1e-12);
    // At 20 km the float grid is ~2 mm; the offset must clear many of its cells.
    const double far = ref::shadowRayOffset({20000.0, 0.0, 20000.0}, 10.0);
    const double ulp = std::nextafter(20000.0f, 1e9f) - 20000.0f;
    EXPECT_GT(far, 10.0 * ulp);
}

// A 10 x 6 reference: columns 0-4 lit, 5-9 occluded, pixel (0, 0) background.
ref::ReferenceMask handMadeMask() {
    ref::ReferenceMask m;
    m.width = 10;
    m.height = 6;
    for (uint32_t y = 0; y < m.height; ++y) {
        for (uint32_t x = 0; x < m.width; ++x) {
            m.values.push_back(x < 5 ? ref::kRefLit : ref::kRefOccluded);
        }
    }
    m.values[0] = ref::kRefBackground;
    return m;
}

voltex::Image8 handMadeGpu(const ref::ReferenceMask& m) {
    voltex::Image8 g;
    g.width = m.width;
    g.height = m.height;
    g.channels = 1;
    // 200 and 127 straddle the >= 128 threshold.
    for (uint8_t v : m.values) g.pixels.push_back(v == ref::kRefLit ? 200 : 127);
    return g;
}

TEST(CompareMasks, ExcludesShadowEdgesAndSilhouettes) {
    const ref::ReferenceMask m = handMadeMask();
    voltex::Image8 gpu = handMadeGpu(m);
    gpu.pixels[4 * 10 + 8] = 255;  // light leak, compared
    gpu.pixels[5 * 10 + 1] = 0;    // acne, compared
    gpu.pixels[3 * 10 + 4] = 0;    // disagreement at the shadow edge: excluded, not counted
    gpu.pixels[1 * 10 + 1] = 0;    // disagreement next to the background pixel: excluded

    const ref::Agreement r2 = ref::compareMasks(gpu, m, 2);
    EXPECT_EQ(r2.total, 60u);
    EXPECT_EQ(r2.background, 1u);
    // Columns 3-6 (within 2 of the lit/occluded boundary) plus the 8 pixels around (0, 0).
    EXPECT_EQ(r2.edgeExcluded, 24u + 8u);
    EXPECT_EQ(r2.compared, 27u);
    EXPECT_EQ(r2.refLit, 9u);
    EXPECT_EQ(r2.refOccluded, 18u);
    EXPECT_EQ(r2.lightLeaks, 1u);
    EXPECT_EQ(r2.acne, 1u);
    EXPECT_EQ(r2.agreeing, 25u);
    EXPECT_DOUBLE_EQ(r2.fraction(), 25.0 / 27.0);

    const ref::Agreement r1 = ref::compareMasks(gpu, m, 1);
    EXPECT_EQ(r1.edgeExcluded, 12u + 3u);
    EXPECT_EQ(r1.compared, 44u);

    const ref::Agreement r0 = ref::compareMasks(gpu, m, 0);
    EXPECT_EQ(r0.edgeExcluded, 0u);
    EXPECT_EQ(r0.compared, 59u);
    EXPECT_EQ(r0.agreeing, 55u);

    // A three-channel GPU image is read by its first channel.
    voltex::Image8 rgb;
    rgb.width = gpu.width;
    rgb.height = gpu.height;
    rgb.channels = 3;
    for (uint8_t v : gpu.pixels) rgb.pixels.insert(rgb.pixels.end(), {v, 0, 0});
    EXPECT_EQ(ref::compareMasks(rgb, m, 2).agreeing, 25u);
}

TEST(CompareMasks, NothingComparedIsNotAPass) {
    ref::ReferenceMask m;
    m.width = m.height = 2;
    m.values.assign(4, ref::kRefBackground);
    voltex::Image8 gpu;
    gpu.width = gpu.height = 2;
    gpu.channels = 1;
    gpu.pixels.assign(4, 255);
    const ref::Agreement a = ref::compareMasks(gpu, m);
    EXPECT_EQ(a.compared, 0u);
    EXPECT_EQ(a.fraction(), 0.0);
}

TEST(CompareMasks, RejectsMismatchedSizes) {
    const ref::ReferenceMask m = handMadeMask();
    voltex::Image8 gpu = handMadeGpu(m);
    gpu.width = 5;
    EXPECT_THROW(ref::compareMasks(gpu, m), std::invalid_argument);
    EXPECT_THROW(ref::compareMasks(handMadeGpu(m), m, -1), std::invalid_argument);
}

TEST(CompareMasks, TracedTopDownViewAgreesWithItselfAndHasBothClasses) {
    const Canonical c;
    const View v = makeTopDownView(c);
    const ref::ReferenceMask mask = traceVariant(c, v, glm::dmat4(1.0));
    voltex::Image8 gpu = gpuImageFrom(mask);
    const ref::Agreement a = ref::compareMasks(gpu, mask);
    EXPECT_EQ(a.agreeing, a.compared);
    EXPECT_GT(a.refLit, 10000u);
    EXPECT_GT(a.refOccluded, 300u);
    EXPECT_GT(a.edgeExcluded, 0u);
    // Background is exactly the pixels the view puts off the ground (NaN position).
    EXPECT_EQ(a.background, size_t(std::count(v.expected.begin(), v.expected.end(), Expect::Background)));
}

TEST(DiffImage, ColoursEachCase) {
    const ref::ReferenceMask m = handMadeMask();
    voltex::Image8 gpu = handMadeGpu(m);
    gpu.pixels[4 * 10 + 8] = 255;  // leak
    gpu.pixels[5 * 10 + 1] = 0;    // acne
    const voltex::Image8 d = ref::makeDiffImage(gpu, m, 2);
    ASSERT_EQ(d.channels, 3u);
    ASSERT_EQ(d.pixels.size(), 60u * 3u);
    auto px = [&](uint32_t x, uint32_t y) {
        const size_t i = 3 * (size_t(y) * 10 + x);
        return glm::ivec3(d.pixels[i], d.pixels[i + 1], d.pixels[i + 2]);
    };
    EXPECT_EQ(px(0, 0), glm::ivec3(0));                   // background: black
    EXPECT_EQ(px(8, 4), glm::ivec3(255, 0, 0));           // leak: red
    const glm::ivec3 acne = px(1, 5);
    EXPECT_GT(acne.b, acne.r);                            // acne: blue
    EXPECT_GT(px(0, 5).g, px(0, 5).r);                    // agree lit: green
    EXPECT_GT(px(0, 5).g, px(9, 0).g);                    // agree occluded: darker
    EXPECT_EQ(px(4, 0).r, px(4, 0).g);                    // excluded: grey
}

// ---------------------------------------------------------------------------------------
// Dump files

struct TempDir {
    std::filesystem::path path;
    TempDir() {
        // Unique per process and test, so parallel ctest runs do not share a directory.
        const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
        path = std::filesystem::temp_directory_path() /
               ("voltex_ref_test_" + std::to_string(::getpid()) + "_" + test->name());
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

void writeTestDump(const std::filesystem::path& dir, uint32_t w, uint32_t h, uint32_t shadowW) {
    voltex::ImageRgb32f pos{w, h, {}}, nrm{w, h, {}};
    for (uint32_t i = 0; i < w * h; ++i) {
        pos.pixels.push_back(i == 0 ? glm::vec3(kNaN) : glm::vec3(float(i), 0.5f, -2.0f));
        nrm.pixels.push_back(i == 0 ? glm::vec3(kNaN) : glm::vec3(0.0f, 1.0f, 0.0f));
    }
    voltex::Image8 shadow{shadowW, h, 1, std::vector<uint8_t>(size_t(shadowW) * h, 255)};
    shadow.pixels[1] = 0;
    voltex::writePfm(dir / "position.pfm", pos);
    voltex::writePfm(dir / "normal.pfm", nrm);
    voltex::writePng(dir / "shadow.png", shadow);
}

TEST(ReferenceReadDump, RoundTripsTheDumpFiles) {
    TempDir tmp;
    writeTestDump(tmp.path, 4, 3, 4);
    const ref::DumpData d = ref::readDump(tmp.path);
    EXPECT_EQ(d.width, 4u);
    EXPECT_EQ(d.height, 3u);
    ASSERT_EQ(d.position.size(), 12u);
    EXPECT_TRUE(std::isnan(d.position[0].x));
    EXPECT_EQ(d.position[5], glm::vec3(5.0f, 0.5f, -2.0f));
    EXPECT_EQ(d.normal[5], glm::vec3(0.0f, 1.0f, 0.0f));
    EXPECT_EQ(d.shadow.channels, 1u);
    EXPECT_EQ(d.shadow.pixels[1], 0);
    EXPECT_EQ(d.shadow.pixels[2], 255);
}

TEST(ReferenceReadDump, ReportsMissingAndMismatchedFiles) {
    TempDir tmp;
    auto message = [](const std::filesystem::path& dir) {
        try {
            ref::readDump(dir);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(tmp.path / "nope").find("does not exist"), std::string::npos);
    EXPECT_NE(message(tmp.path).find("position.pfm"), std::string::npos);
    writeTestDump(tmp.path, 4, 3, 5);
    const std::string mismatch = message(tmp.path);
    EXPECT_NE(mismatch.find("shadow.png"), std::string::npos) << mismatch;
    EXPECT_NE(mismatch.find("5x3"), std::string::npos) << mismatch;
    {
        std::ofstream(tmp.path / "normal.pfm") << "not a pfm";
    }
    EXPECT_NE(message(tmp.path).find("normal.pfm"), std::string::npos);
}

// A position Embree could not start a ray from (it asserts beyond ~1.8e18: a corrupt file, or
// a big-endian PFM read as little-endian) is refused with the file and pixel named.
TEST(ReferenceReadDump, RefusesPositionsNoRendererWrote) {
    TempDir tmp;
    writeTestDump(tmp.path, 4, 3, 4);
    voltex::ImageRgb32f pos = voltex::readPfm(tmp.path / "position.pfm");
    pos.pixels[6] = glm::vec3(1e20f, 0.0f, 0.0f);
    voltex::writePfm(tmp.path / "position.pfm", pos);
    try {
        ref::readDump(tmp.path);
        ADD_FAILURE() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("position.pfm: pixel (2, 1) lies farther than 1e15"), std::string::npos)
            << e.what();
    }
    pos.pixels[6] = glm::vec3(1e14f, 0.0f, 0.0f);  // far, but traceable
    voltex::writePfm(tmp.path / "position.pfm", pos);
    EXPECT_NO_THROW(ref::readDump(tmp.path));
}

TEST(ReferenceDumpInfo, ParsesTheFieldsItNeeds) {
    const ref::DumpInfo info = ref::parseDumpInfo(R"({
        "backend": "rayquery", "scene": "builtin:default \u00e9", "scale": 100,
        "translate": [20000, 0, -2.5e4], "light_direction": [-0.4, -1.0, -0.3],
        "extra": {"nested": [true, false, null, "x\"y"]}, "width": 1280, "up": "z", "ignore_required": true
    })");
    EXPECT_EQ(info.up, "z");
    EXPECT_EQ(info.ignoreRequired, true);
    ASSERT_TRUE(info.lightDirection);
    EXPECT_EQ(*info.lightDirection, glm::vec3(-0.4f, -1.0f, -0.3f));
    EXPECT_EQ(info.backend, "rayquery");
    EXPECT_EQ(info.scene, "builtin:default \xc3\xa9");
    EXPECT_EQ(info.scale, 100.0);
    ASSERT_TRUE(info.translate);
    EXPECT_EQ(*info.translate, glm::dvec3(20000.0, 0.0, -25000.0));

    const ref::DumpInfo empty = ref::parseDumpInfo("{}");
    EXPECT_FALSE(empty.lightDirection || empty.backend || empty.scene || empty.scale ||
                 empty.translate || empty.up || empty.ignoreRequired);
}

TEST(ReferenceDumpInfo, RejectsMalformedJsonAndWrongTypes) {
    EXPECT_THROW(ref::parseDumpInfo("{\"scale\": }"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"scale\": 1,}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("[1, 2]"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"scale\": \"big\"}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"light_direction\": [1, 2]}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"scene\": 3}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"up\": \"x\"}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"ignore_required\": 1}"), std::runtime_error);
    // The animation: an index (a number, as deferred_demo writes it) or a name or index (a
    // string, as --animation takes it and older dumps have it).
    EXPECT_EQ(ref::parseDumpInfo("{\"animation\": 2}").animationIndex, 2u);
    EXPECT_FALSE(ref::parseDumpInfo("{\"animation\": 2}").animation);
    EXPECT_EQ(ref::parseDumpInfo("{\"animation\": \"walk\"}").animation, "walk");
    EXPECT_THROW(ref::parseDumpInfo("{\"animation\": -1}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"animation\": 1.5}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"animation\": true}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{} x"), std::runtime_error);
    // Numbers no renderer wrote: they overflowed the float transform or posed a scene at an
    // impossible time, and read as a failed comparison rather than a bad file.
    EXPECT_THROW(ref::parseDumpInfo("{\"scale\": 1e39}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"scale\": 0}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"time\": -5}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"time\": 1e300}"), std::runtime_error);
    EXPECT_THROW(ref::parseDumpInfo("{\"translate\": [1e39, 0, 0]}"), std::runtime_error);
    EXPECT_NO_THROW(ref::parseDumpInfo("{\"scale\": 100, \"translate\": [20000, 0, 0], \"time\": 2.5}"));
    try {
        ref::parseDumpInfo("{\n\"a\": tru}", "DIR/info.json");
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("DIR/info.json"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
    }
}

TEST(ReferenceDumpInfo, ReadsInfoJsonFromADirectory) {
    TempDir tmp;
    EXPECT_THROW(ref::readDumpInfo(tmp.path), std::runtime_error);
    std::ofstream(tmp.path / "info.json") << R"({"light_direction": [0, -1, 0]})";
    EXPECT_EQ(ref::readDumpInfo(tmp.path).lightDirection, glm::vec3(0.0f, -1.0f, 0.0f));
}

}  // namespace
