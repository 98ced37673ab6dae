// The CPU soft-shadow reference (src/reference/soft_reference, soft_compare): the dump's
// lights, sampling, converged visibility against closed forms and independent quadrature,
// the issue-10 metrics on constructed images, and the voltex_reference CLI's soft mode.
//
// The geometric fixtures are a floor (y = 0) under a large occluding half-plane (y = h,
// x < 0) whose edge runs along z. Below the edge the visible share of a light centred over
// x = 0 is exactly 1/2 by mirror symmetry; elsewhere the tests integrate the expected share
// themselves, with a parameterisation unlike the one under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <glm/gtc/constants.hpp>

#include "reference/embree_reference.h"
#include "reference/soft_compare.h"
#include "reference/soft_reference.h"
#include "scene/image_io.h"
#include "scene/scene.h"
#include "temp_dir.h"

namespace {

namespace ref = voltex::reference;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kPi = glm::pi<double>();

double radians(double degrees) { return degrees * kPi / 180.0; }

// A quad a-b-c-d (in order around it) as two triangles.
voltex::Mesh makeQuad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    voltex::Mesh mesh;
    mesh.name = "quad";
    for (const glm::vec3& p : {a, b, c, d}) mesh.vertices.push_back({p, glm::vec3(0.0f), glm::vec2(0.0f)});
    mesh.indices = {0, 1, 2, 0, 2, 3};
    return mesh;
}

// A horizontal quad at height y over [x0, x1] x [z0, z1].
voltex::Mesh horizontalQuad(float y, float x0, float x1, float z0, float z1) {
    return makeQuad({x0, y, z0}, {x1, y, z0}, {x1, y, z1}, {x0, y, z1});
}

voltex::Scene sceneOf(std::vector<voltex::Mesh> meshes) {
    voltex::Scene s;
    s.materials.resize(1);
    for (uint32_t i = 0; i < meshes.size(); ++i) s.instances.push_back({i, glm::mat4(1.0f)});
    s.meshes = std::move(meshes);
    return s;
}

// Floor [-5, 5]^2 at y = 0, occluder [-5, 0] x [-5, 5] at y = h.
voltex::Scene halfPlaneScene(float h) {
    return sceneOf({horizontalQuad(0.0f, -5.0f, 5.0f, -5.0f, 5.0f),
                    horizontalQuad(h, -5.0f, 0.0f, -5.0f, 5.0f)});
}

// A one-row dump of surface points with one normal.
ref::DumpData rowDump(const std::vector<glm::vec3>& points, glm::vec3 normal = {0, 1, 0}) {
    ref::DumpData d;
    d.width = uint32_t(points.size());
    d.height = 1;
    d.position = points;
    d.normal.assign(points.size(), normal);
    return d;
}

std::vector<glm::vec3> floorRow(const std::vector<double>& xs) {
    std::vector<glm::vec3> points;
    for (double x : xs) points.push_back({float(x), 0.0f, 0.0f});
    return points;
}

ref::DumpLight sun(glm::dvec3 direction, double diameterDegrees) {
    ref::DumpLight l;
    l.type = ref::DumpLightType::Directional;
    l.direction = direction;
    l.angularDiameter = radians(diameterDegrees);
    return l;
}

ref::DumpLight pointLight(glm::dvec3 position, double radius, double range = 0.0) {
    ref::DumpLight l;
    l.type = ref::DumpLightType::Point;
    l.position = position;
    l.radius = radius;
    l.range = range;
    return l;
}

// The visible share of a sun straight overhead (cone half-angle a) from the floor point at x
// under the half-plane at height h: a direction at polar angle t and azimuth phi passes the
// plane at x + h tan(t) cos(phi), visible where that is >= 0. cos(t) is uniform over the
// cone; for each t the azimuths that pass make acos(-x / (h tan t)) / pi of the circle.
double sunHalfPlaneShare(double x, double h, double a) {
    constexpr int kSteps = 20000;
    double sum = 0.0;
    for (int k = 0; k < kSteps; ++k) {
        const double cosT = 1.0 - (k + 0.5) / kSteps * (1.0 - std::cos(a));
        const double tanT = std::sqrt(1.0 - cosT * cosT) / cosT;
        const double c = -x / (h * tanT);
        sum += c <= -1.0 ? 1.0 : c >= 1.0 ? 0.0 : std::acos(c) / kPi;
    }
    return sum / kSteps;
}

// The visible share of a sphere light (centre, radius) from floor point p under the
// half-plane at height h, by midpoint quadrature in (theta, phi) around the direction to the
// centre with sin(theta) weights: a different parameterisation from the reference's
// (uniform in cos theta), so a mapping error would show.
double sphereHalfPlaneShare(glm::dvec3 p, glm::dvec3 centre, double radius, double h) {
    const glm::dvec3 toCentre = centre - p;
    const double d = glm::length(toCentre);
    const glm::dvec3 a = toCentre / d;
    const glm::dvec3 t = glm::normalize(glm::cross(a, std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 b = glm::cross(a, t);
    const double thetaMax = std::asin(radius / d);
    constexpr int kTheta = 600, kPhi = 1200;
    double visible = 0.0, total = 0.0;
    for (int i = 0; i < kTheta; ++i) {
        const double theta = (i + 0.5) / kTheta * thetaMax;
        const double weight = std::sin(theta);
        for (int j = 0; j < kPhi; ++j) {
            const double phi = (j + 0.5) / kPhi * 2.0 * kPi;
            const glm::dvec3 w = a * std::cos(theta) +
                                 (t * std::cos(phi) + b * std::sin(phi)) * std::sin(theta);
            const double xAtPlane = p.x + (h - p.y) / w.y * w.x;
            total += weight;
            if (xAtPlane >= 0.0) visible += weight;
        }
    }
    return visible / total;
}

// ---------------------------------------------------------------------------------------
// The dump's lights

TEST(SoftDumpInfo, ParsesTheLightsArrayOfTheContract) {
    const ref::DumpInfo info = ref::parseDumpInfo(R"({
      "lights": [
        {"type": "directional", "direction": [0, -1, 0], "color": [1, 0.9, 0.8], "intensity": 2.5,
         "angular_diameter_degrees": 5},
        {"type": "point", "position": [1, 2, 3], "color": [1, 1, 1], "intensity": 40.0,
         "range": 0.0, "radius": 0.1},
        {"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "color": [1, 1, 1],
         "intensity": 80.0, "range": 12.0, "radius": 0.05,
         "inner_cone_angle": 0.2, "outer_cone_angle": 0.6}
      ],
      "shadow_rays": 4, "frames": 16
    })");
    ASSERT_TRUE(info.lights);
    ASSERT_EQ(info.lights->size(), 3u);
    const ref::DumpLight& s = (*info.lights)[0];
    EXPECT_EQ(s.type, ref::DumpLightType::Directional);
    EXPECT_EQ(s.direction, glm::dvec3(0, -1, 0));
    EXPECT_EQ(s.color, glm::dvec3(1, 0.9, 0.8));
    EXPECT_DOUBLE_EQ(s.intensity, 2.5);
    EXPECT_DOUBLE_EQ(s.angularDiameter, radians(5.0));
    EXPECT_TRUE(s.sized());
    const ref::DumpLight& p = (*info.lights)[1];
    EXPECT_EQ(p.type, ref::DumpLightType::Point);
    EXPECT_EQ(p.position, glm::dvec3(1, 2, 3));
    EXPECT_DOUBLE_EQ(p.radius, 0.1);
    EXPECT_DOUBLE_EQ(p.range, 0.0);
    const ref::DumpLight& q = (*info.lights)[2];
    EXPECT_EQ(q.type, ref::DumpLightType::Spot);
    EXPECT_DOUBLE_EQ(q.range, 12.0);
    EXPECT_DOUBLE_EQ(q.innerConeAngle, 0.2);
    EXPECT_DOUBLE_EQ(q.outerConeAngle, 0.6);
    EXPECT_EQ(info.shadowRays, 4u);
    for (const ref::DumpLight& l : *info.lights) EXPECT_TRUE(l.shadowed);  // absent: shadowed
    const ref::DumpInfo pcf = ref::parseDumpInfo(
        R"({"lights": [{"type": "point", "position": [1, 2, 3], "shadowed": false}]})");
    EXPECT_FALSE((*pcf.lights)[0].shadowed);
}

TEST(SoftDumpInfo, MissingOptionalFieldsTakeDefaults) {
    const ref::DumpInfo info = ref::parseDumpInfo(R"({"lights": [
        {"type": "directional", "direction": [0, -1, 0]},
        {"type": "point", "position": [0, 1, 0]},
        {"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "radius": null}]})");
    ASSERT_EQ(info.lights->size(), 3u);
    const ref::DumpLight& s = (*info.lights)[0];
    EXPECT_NEAR(s.angularDiameter, radians(0.53), 1e-12);  // the real sun's, as the scene's default
    EXPECT_EQ(s.color, glm::dvec3(1.0));
    EXPECT_DOUBLE_EQ(s.intensity, 1.0);
    const ref::DumpLight& p = (*info.lights)[1];
    EXPECT_DOUBLE_EQ(p.radius, 0.0);
    EXPECT_DOUBLE_EQ(p.range, 0.0);
    EXPECT_FALSE(p.sized());
    const ref::DumpLight& q = (*info.lights)[2];
    EXPECT_DOUBLE_EQ(q.innerConeAngle, 0.0);
    EXPECT_DOUBLE_EQ(q.outerConeAngle, kPi / 4.0);  // KHR_lights_punctual's default
    EXPECT_FALSE(info.shadowRays);

    const ref::DumpInfo none = ref::parseDumpInfo("{}");
    EXPECT_FALSE(none.lights);
    const ref::DumpInfo empty = ref::parseDumpInfo(R"({"lights": []})");
    ASSERT_TRUE(empty.lights);
    EXPECT_TRUE(empty.lights->empty());
}

TEST(SoftDumpInfo, RejectsWrongTypesAndValuesInOneSentence) {
    auto message = [](const std::string& json) {
        try {
            ref::parseDumpInfo(json, "DIR/info.json");
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string point = R"("type": "point", "position": [0, 1, 0])";
    EXPECT_EQ(message(R"({"lights": 3})"), "DIR/info.json: \"lights\" is not an array.");
    EXPECT_EQ(message(R"({"lights": [7]})"), "DIR/info.json: \"lights[0]\" is not an object.");
    EXPECT_EQ(message(R"({"lights": [{"position": [0, 1, 0]}]})"),
              "DIR/info.json: \"lights[0].type\" is missing.");
    EXPECT_EQ(message(R"({"lights": [{"type": "area"}]})"),
              "DIR/info.json: \"lights[0].type\" is not \"directional\", \"point\" or \"spot\".");
    EXPECT_EQ(message(R"({"lights": [{"type": 1}]})"),
              "DIR/info.json: \"lights[0].type\" is not a string.");
    EXPECT_EQ(message(R"({"lights": [{)" + point + R"(}, {"type": "point"}]})"),
              "DIR/info.json: \"lights[1].position\" is missing.");
    EXPECT_EQ(message(R"({"lights": [{"type": "spot", "position": [0, 1, 0]}]})"),
              "DIR/info.json: \"lights[0].direction\" is missing.");
    EXPECT_EQ(message(R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})"),
              "DIR/info.json: \"lights[0].direction\" is not a non-zero vector.");
    EXPECT_EQ(message(R"({"lights": [{"type": "directional", "direction": [0, -1]}]})"),
              "DIR/info.json: \"lights[0].direction\" is not an array of 3 numbers.");
    EXPECT_EQ(message(R"({"lights": [{)" + point + R"(, "radius": "big"}]})"),
              "DIR/info.json: \"lights[0].radius\" is not a non-negative number.");
    EXPECT_EQ(message(R"({"lights": [{)" + point + R"(, "range": -1}]})"),
              "DIR/info.json: \"lights[0].range\" is not a non-negative number.");
    EXPECT_EQ(message(R"({"lights": [{)" + point + R"(, "shadowed": 0}]})"),
              "DIR/info.json: \"lights[0].shadowed\" is not true or false.");
    EXPECT_EQ(message(R"({"lights": [{)" + point + R"(, "color": [1, 1, "x"]}]})"),
              "DIR/info.json: \"lights[0].color\" is not an array of 3 numbers.");
    EXPECT_EQ(message(R"({"lights": [{)" + point + R"(, "intensity": true}]})"),
              "DIR/info.json: \"lights[0].intensity\" is not a number.");
    EXPECT_EQ(message(R"({"lights": [{"type": "directional", "direction": [0, -1, 0],
                          "angular_diameter_degrees": 180}]})"),
              "DIR/info.json: \"lights[0].angular_diameter_degrees\" is not below 180.");
    EXPECT_EQ(message(R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
                          "inner_cone_angle": 0.7, "outer_cone_angle": 0.6}]})"),
              "DIR/info.json: \"lights[0].inner_cone_angle\" is not at most the outer cone angle.");
    EXPECT_EQ(message(R"({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
                          "outer_cone_angle": 2}]})"),
              "DIR/info.json: \"lights[0].outer_cone_angle\" is not at most pi/2.");
    for (const char* rays : {"0", "1.5", "-2", "\"4\"", "4294967296"}) {
        EXPECT_EQ(message(std::string(R"({"shadow_rays": )") + rays + "}"),
                  "DIR/info.json: \"shadow_rays\" is not a positive integer.")
            << rays;
    }
}

TEST(SoftDumpFiles, ReadsVisibilityImagesOfTheDumpsSize) {
    voltex::TempDir tmp("voltex_soft_ref");
    voltex::Image8 grey{4, 3, 1, std::vector<uint8_t>(12, 200)};
    grey.pixels[5] = 7;
    voltex::writePng(tmp.path() / "visibility_0.png", grey);
    const voltex::Image8 v = ref::readVisibility(tmp.path(), 0, 4, 3);
    EXPECT_EQ(v.channels, 1u);
    EXPECT_EQ(v.pixels[5], 7);
    EXPECT_EQ(v.pixels[4], 200);

    // RGB is read by its first channel.
    voltex::Image8 rgb{4, 3, 3, {}};
    for (int i = 0; i < 12; ++i) rgb.pixels.insert(rgb.pixels.end(), {uint8_t(i), 99, 99});
    voltex::writePng(tmp.path() / "visibility_2.png", rgb);
    EXPECT_EQ(ref::readVisibility(tmp.path(), 2, 4, 3).pixels[11], 11);

    auto message = [&](size_t light, uint32_t w, uint32_t h) {
        try {
            ref::readVisibility(tmp.path(), light, w, h);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string wrongSize = message(0, 5, 3);
    EXPECT_NE(wrongSize.find("visibility_0.png: the image is 4x3 but position.pfm is 5x3."),
              std::string::npos) << wrongSize;
    const std::string missing = message(1, 4, 3);
    EXPECT_NE(missing.find("visibility_1.png: the file is missing from the dump."),
              std::string::npos) << missing;
}

// ---------------------------------------------------------------------------------------
// Sampling

TEST(SoftSampling, StratifiedGridIsTheMostSquareFactorisation) {
    EXPECT_EQ(ref::stratifiedGrid(512), glm::uvec2(16, 32));
    EXPECT_EQ(ref::stratifiedGrid(4096), glm::uvec2(64, 64));
    EXPECT_EQ(ref::stratifiedGrid(1), glm::uvec2(1, 1));
    EXPECT_EQ(ref::stratifiedGrid(12), glm::uvec2(3, 4));
    EXPECT_EQ(ref::stratifiedGrid(7), glm::uvec2(1, 7));
    EXPECT_THROW(ref::stratifiedGrid(0), std::invalid_argument);
}

TEST(SoftSampling, ConeSamplesAreUnitInsideTheConeAndUniformInSolidAngle) {
    for (const glm::dvec3 axis : {glm::dvec3(0, 1, 0), glm::dvec3(0, 0, -1), glm::dvec3(0, 0, 1),
                                  glm::normalize(glm::dvec3(-0.4, -1.0, -0.3))}) {
        for (const double oneMinusCos : {2.0 * std::pow(std::sin(radians(0.53) / 4.0), 2.0), 0.3, 1.0}) {
            SCOPED_TRACE(testing::Message() << "axis " << axis.x << "," << axis.y << "," << axis.z
                                            << " 1-cos " << oneMinusCos);
            EXPECT_NEAR(glm::length(ref::sampleCone(axis, oneMinusCos, 0.0, 0.3) - axis), 0.0, 1e-15);
            // Uniform in solid angle: E[cos] = 1 - (1 - cos max) / 2, and the azimuth is
            // uniform: E[w] lies along the axis.
            constexpr int kN = 64;
            double meanCos = 0.0;
            glm::dvec3 mean(0.0);
            for (int i = 0; i < kN; ++i) {
                for (int j = 0; j < kN; ++j) {
                    const glm::dvec3 w = ref::sampleCone(axis, oneMinusCos, (i + 0.5) / kN, (j + 0.5) / kN);
                    ASSERT_NEAR(glm::length(w), 1.0, 1e-12);
                    const double c = glm::dot(w, axis);
                    ASSERT_GE(c, 1.0 - oneMinusCos - 1e-12);
                    meanCos += c;
                    mean += w;
                }
            }
            meanCos /= kN * kN;
            mean /= double(kN * kN);
            EXPECT_NEAR(meanCos, 1.0 - oneMinusCos / 2.0, 1e-9);
            EXPECT_NEAR(glm::length(mean - axis * meanCos), 0.0, 1e-9);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Converged visibility

TEST(SoftReference, SunPenumbraUnderAHalfPlaneMatchesTheClosedForm) {
    constexpr double kH = 1.0, kDiameter = 5.0;
    const ref::EmbreeScene embree(halfPlaneScene(float(kH)));
    std::vector<double> xs = {-1.0, 1.0};
    for (int k = -6; k <= 6; ++k) xs.push_back(0.01 * k);  // the penumbra is +-0.044 wide
    // 4096 samples: the stratified estimate's error is then well below the tolerance.
    const ref::SoftReference r =
        ref::traceSoftReference(embree, rowDump(floorRow(xs)), sun({0, -1, 0}, kDiameter), 4096);
    EXPECT_EQ(r.visibility[0], 0.0f);  // umbra
    EXPECT_EQ(r.visibility[1], 1.0f);  // lit
    for (size_t i = 2; i < xs.size(); ++i) {
        SCOPED_TRACE(testing::Message() << "x " << xs[i]);
        // The ray offset lifts the origin 7e-4 (the scene radius is 7): a 0.1% shorter
        // distance to the occluder, well inside the tolerance.
        EXPECT_NEAR(r.visibility[i], sunHalfPlaneShare(xs[i], kH, radians(kDiameter / 2.0)), 0.01);
    }
    EXPECT_NEAR(r.visibility[2 + 6], 0.5, 0.01);  // under the edge: 1/2 by symmetry
}

TEST(SoftReference, SphereLightPenumbraIsSymmetricMonotonicAndMatchesQuadrature) {
    constexpr double kH = 1.0, kRadius = 0.3;
    const glm::dvec3 centre(0.0, 3.0, 0.0);
    const ref::EmbreeScene embree(halfPlaneScene(float(kH)));
    std::vector<double> xs;
    for (int k = -8; k <= 8; ++k) xs.push_back(0.025 * k);  // the penumbra is +-0.15 wide
    const ref::SoftReference r =
        ref::traceSoftReference(embree, rowDump(floorRow(xs)), pointLight(centre, kRadius), 4096);
    for (size_t i = 0; i < xs.size(); ++i) {
        SCOPED_TRACE(testing::Message() << "x " << xs[i]);
        EXPECT_NEAR(r.visibility[i],
                    sphereHalfPlaneShare({xs[i], 0.0, 0.0}, centre, kRadius, kH), 0.01);
        if (i > 0) {
            EXPECT_GE(r.visibility[i], r.visibility[i - 1] - 0.005);
        }
        // Mirror symmetry about the edge: v(x) + v(-x) = 1.
        EXPECT_NEAR(r.visibility[i] + r.visibility[xs.size() - 1 - i], 1.0, 0.01);
    }
    EXPECT_NEAR(r.visibility[8], 0.5, 0.01);
    EXPECT_EQ(r.visibility.front(), 0.0f);
    EXPECT_EQ(r.visibility.back(), 1.0f);
}

TEST(SoftReference, FiveHundredTwelveSamplesAreWithin002OfFourThousand) {
    const ref::EmbreeScene embree(halfPlaneScene(1.0f));
    std::vector<double> xs;
    for (int k = -40; k <= 40; ++k) xs.push_back(0.003 * k);
    const ref::DumpData dump = rowDump(floorRow(xs));
    for (const ref::DumpLight& light : {pointLight({0.0, 3.0, 0.0}, 0.3), sun({0.0, -1, 0.3}, 5.0)}) {
        const ref::SoftReference a = ref::traceSoftReference(embree, dump, light, 512);
        const ref::SoftReference b = ref::traceSoftReference(embree, dump, light, 4096);
        double worst = 0.0;
        size_t penumbra = 0;
        for (size_t i = 0; i < xs.size(); ++i) {
            worst = std::max(worst, double(std::abs(a.visibility[i] - b.visibility[i])));
            penumbra += b.visibility[i] > 0.02f && b.visibility[i] < 0.98f;
        }
        EXPECT_LT(worst, 0.02);
        EXPECT_GT(penumbra, 20u);  // the row does cross the penumbra
        // The jitter is a hash of pixel and sample: the same call gives the same result.
        EXPECT_EQ(ref::traceSoftReference(embree, dump, light, 512).visibility, a.visibility);
    }
}

TEST(SoftReference, AHardSunIsExactlyTraceReference) {
    // Floor and a box, seen top-down on a 64 x 64 grid with a background border.
    voltex::Scene scene = halfPlaneScene(1.0f);
    scene.meshes[1] = horizontalQuad(1.5f, -1.0f, 0.5f, -0.5f, 1.0f);
    const ref::EmbreeScene embree(scene);
    ref::DumpData dump;
    dump.width = dump.height = 64;
    for (uint32_t row = 0; row < 64; ++row) {
        for (uint32_t col = 0; col < 64; ++col) {
            const float x = -6.0f + (col + 0.5f) * 12.0f / 64.0f;
            const float z = -6.0f + (row + 0.5f) * 12.0f / 64.0f;
            const bool onFloor = std::abs(x) < 5.0f && std::abs(z) < 5.0f;
            dump.position.push_back(onFloor ? glm::vec3(x, 0.0f, z) : glm::vec3(kNaN));
            dump.normal.push_back(onFloor ? glm::vec3(0, 1, 0) : glm::vec3(kNaN));
        }
    }
    const glm::vec3 direction = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
    const ref::ReferenceMask hard = ref::traceReference(embree, dump, direction, embree.radius());
    const ref::SoftReference soft = ref::traceSoftReference(embree, dump, sun(glm::dvec3(direction), 0.0));
    size_t occluded = 0;
    for (size_t i = 0; i < hard.values.size(); ++i) {
        if (hard.values[i] == ref::kRefBackground) {
            EXPECT_TRUE(soft.background(i)) << i;
            continue;
        }
        EXPECT_EQ(soft.visibility[i], hard.values[i] == ref::kRefLit ? 1.0f : 0.0f) << i;
        occluded += hard.values[i] == ref::kRefOccluded;
    }
    EXPECT_GT(occluded, 20u);
}

TEST(SoftReference, LocalRaysEndAtTheLightsSurface) {
    const glm::dvec3 centre(0.0, 3.0, 0.0);
    // A small quad inside the light's sphere, below its centre, and a large one above it.
    const ref::EmbreeScene embree(sceneOf({horizontalQuad(0.0f, -5, 5, -5, 5),
                                           horizontalQuad(2.9f, -0.1f, 0.1f, -0.1f, 0.1f),
                                           horizontalQuad(4.0f, -5, 5, -5, 5)}));
    const ref::DumpData dump = rowDump(floorRow({0.0}));
    // Sized: every ray ends at the sphere (y <= 2.7 below the quad): fully visible.
    EXPECT_EQ(ref::traceSoftReference(embree, dump, pointLight(centre, 0.3)).visibility[0], 1.0f);
    // A point light: the one ray runs to the centre, through the inner quad.
    EXPECT_EQ(ref::traceSoftReference(embree, dump, pointLight(centre, 0.0)).visibility[0], 0.0f);
    // Below the inner quad, the hard light at y = 2.5 is seen; the quad at 4 is beyond it.
    EXPECT_EQ(ref::traceSoftReference(embree, dump, pointLight({0, 2.5, 0}, 0.0)).visibility[0], 1.0f);
}

TEST(SoftReference, APointInsideTheSphereSeesTheHemisphereTowardItsCentre) {
    const ref::EmbreeScene embree(sceneOf({horizontalQuad(0.0f, -5, 5, -5, 5)}));
    const ref::DumpData dump = rowDump(floorRow({0.0}));
    // The centre straight above: the hemisphere is the normal's, all of it above the horizon.
    EXPECT_EQ(ref::traceSoftReference(embree, dump, pointLight({0, 0.5, 0}, 1.0)).visibility[0], 1.0f);
    // The centre beside the point: half of the hemisphere toward it lies below the floor.
    EXPECT_NEAR(ref::traceSoftReference(embree, dump, pointLight({0.5, 0, 0}, 1.0)).visibility[0],
                0.5f, 0.01f);
    // A plane inside the sphere at y = 0.5 (centre 0.2 above the point, radius 1): a ray at
    // cos(theta) = c from the vertical leaves the sphere at height c (0.2 c + sqrt(0.04 c^2 +
    // 0.96)), so it crosses the plane exactly when c exceeds the root c* of that height = 0.5.
    // cos(theta) is uniform over the hemisphere: the visible share is c*.
    const ref::EmbreeScene covered(sceneOf({horizontalQuad(0.0f, -5, 5, -5, 5),
                                            horizontalQuad(0.5f, -5, 5, -5, 5)}));
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
        const double c = 0.5 * (lo + hi);
        (c * (0.2 * c + std::sqrt(0.04 * c * c + 0.96)) < 0.5 ? lo : hi) = c;
    }
    EXPECT_NEAR(ref::traceSoftReference(covered, dump, pointLight({0, 0.2, 0}, 1.0)).visibility[0],
                lo, 0.01);
}

TEST(SoftReference, RangeSpotConeAndHorizonGiveZeroWithoutARay) {
    const ref::EmbreeScene embree(sceneOf({horizontalQuad(0.0f, -5, 5, -5, 5)}));
    const ref::DumpData dump = rowDump(floorRow({0.0, 1.5, 3.0}));
    // Range 2.5 from (0, 1, 0): distances 1, 1.8, 3.2.
    const ref::SoftReference ranged =
        ref::traceSoftReference(embree, dump, pointLight({0, 1, 0}, 0.1, 2.5));
    EXPECT_EQ(ranged.visibility, (std::vector<float>{1.0f, 1.0f, 0.0f}));
    // A spot pointing down, outer cone 45 degrees: x = 1.5 at height 1 is 56 degrees off.
    ref::DumpLight spot = pointLight({0, 1, 0}, 0.1);
    spot.type = ref::DumpLightType::Spot;
    spot.direction = {0, -1, 0};
    spot.outerConeAngle = radians(45.0);
    EXPECT_EQ(ref::traceSoftReference(embree, dump, spot).visibility,
              (std::vector<float>{1.0f, 0.0f, 0.0f}));
    // A surface facing away from the light, and a light below the floor's plane.
    EXPECT_EQ(ref::traceSoftReference(embree, rowDump(floorRow({0.0}), {0, -1, 0}),
                                      pointLight({0, 1, 0}, 0.1)).visibility[0], 0.0f);
    EXPECT_EQ(ref::traceSoftReference(embree, rowDump(floorRow({0.0})),
                                      pointLight({0, -1, 0}, 0.0)).visibility[0], 0.0f);
    // A sun on the horizon: the half of its cone below the floor's plane counts as occluded.
    const float grazing = ref::traceSoftReference(embree, rowDump(floorRow({0.0})),
                                                  sun({-1, 0, 0}, 5.0)).visibility[0];
    EXPECT_NEAR(grazing, 0.5f, 0.01f);
}

TEST(SoftReference, BackgroundAndBadInput) {
    const ref::EmbreeScene embree(sceneOf({horizontalQuad(0.0f, -5, 5, -5, 5)}));
    ref::DumpData dump = rowDump({{0, 0, 0}, {kNaN, kNaN, kNaN}, {1, 0, 0}});
    dump.normal[2] = glm::vec3(0.0f);
    const ref::SoftReference r = ref::traceSoftReference(embree, dump, sun({0, -1, 0}, 1.0));
    EXPECT_EQ(r.visibility[0], 1.0f);
    EXPECT_TRUE(r.background(1));
    EXPECT_TRUE(r.background(2));
    EXPECT_THROW(ref::traceSoftReference(embree, dump, sun({0, -1, 0}, 1.0), 0), std::invalid_argument);
    EXPECT_THROW(ref::traceSoftReference(embree, dump, sun({0, 0, 0}, 1.0)), std::invalid_argument);
    EXPECT_THROW(ref::traceSoftReference(embree, dump, pointLight({0, 1, 0}, -1.0)), std::invalid_argument);
    dump.normal.pop_back();
    EXPECT_THROW(ref::traceSoftReference(embree, dump, sun({0, -1, 0}, 1.0)), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// Geometric edges and metrics

// A top-down grid, 0.1 per pixel, columns < stepAt on y = 0 and the rest on y = stepHeight.
ref::DumpData stepDump(uint32_t w, uint32_t h, uint32_t stepAt, float stepHeight) {
    ref::DumpData d;
    d.width = w;
    d.height = h;
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            d.position.push_back({0.1f * x, x < stepAt ? 0.0f : stepHeight, 0.1f * y});
            d.normal.push_back({0, 1, 0});
        }
    }
    return d;
}

std::vector<uint32_t> excludedColumns(const std::vector<uint8_t>& edges, uint32_t w, uint32_t row) {
    std::vector<uint32_t> cols;
    for (uint32_t x = 0; x < w; ++x) {
        if (edges[size_t(row) * w + x]) cols.push_back(x);
    }
    return cols;
}

TEST(GeometricEdges, ExcludesDepthStepsCreasesAndBackgroundButNotSmoothSlopes) {
    // A step of 0.5 (5 footprints) between columns 9 and 10.
    const ref::DumpData step = stepDump(20, 10, 10, 0.5f);
    const std::vector<uint8_t> e2 = ref::geometricEdges(step, 2);
    EXPECT_EQ(excludedColumns(e2, 20, 5), (std::vector<uint32_t>{7, 8, 9, 10, 11, 12}));
    EXPECT_EQ(excludedColumns(ref::geometricEdges(step, 0), 20, 5), (std::vector<uint32_t>{9, 10}));
    // A step below a footprint is the same surface.
    EXPECT_TRUE(excludedColumns(ref::geometricEdges(stepDump(20, 10, 10, 0.05f), 2), 20, 5).empty());

    // A steep, grazing slope (10 footprints of rise per pixel) with its true normal: one surface.
    ref::DumpData slope = stepDump(20, 10, 20, 0.0f);
    const glm::vec3 n = glm::normalize(glm::vec3(-10.0f, 1.0f, 0.0f));
    for (size_t i = 0; i < slope.position.size(); ++i) {
        slope.position[i].y = 10.0f * slope.position[i].x;
        slope.normal[i] = n;
    }
    const std::vector<uint8_t> es = ref::geometricEdges(slope, 2);
    EXPECT_EQ(std::count(es.begin(), es.end(), 1), 0);

    // A crease: same positions, the normal turns 30 degrees from column 10 on.
    ref::DumpData crease = stepDump(20, 10, 20, 0.0f);
    for (size_t i = 0; i < crease.normal.size(); ++i) {
        if (i % 20 >= 10) crease.normal[i] = {std::sin(0.5236f), std::cos(0.5236f), 0.0f};
    }
    EXPECT_EQ(excludedColumns(ref::geometricEdges(crease, 1), 20, 5), (std::vector<uint32_t>{8, 9, 10, 11}));

    // Background (0, 0): itself and everything within 2 px.
    ref::DumpData withHole = stepDump(20, 10, 20, 0.0f);
    withHole.position[0] = glm::vec3(kNaN);
    const std::vector<uint8_t> eh = ref::geometricEdges(withHole, 2);
    EXPECT_EQ(std::count(eh.begin(), eh.end(), 1), 9);
    EXPECT_EQ(eh[2 * 20 + 2], 1);
    EXPECT_EQ(eh[3 * 20 + 0], 0);
    EXPECT_THROW(ref::geometricEdges(withHole, -1), std::invalid_argument);
}

// A 10 x 1 reference row: background, 3 umbra, 3 penumbra, 3 lit.
ref::SoftReference handMadeReference() {
    ref::SoftReference r;
    r.width = 10;
    r.height = 1;
    r.visibility = {kNaN, 0.0f, 0.01f, 0.0f, 0.25f, 0.5f, 0.75f, 1.0f, 0.99f, 1.0f};
    return r;
}

voltex::Image8 greyRow(std::vector<uint8_t> values) {
    return voltex::Image8{uint32_t(values.size()), 1, 1, std::move(values)};
}

TEST(CompareSoft, ComputesTheIssueMetrics) {
    const ref::SoftReference r = handMadeReference();
    // Pixel 1 leaks (0.4 > 0.2), 2 is dark enough (51 = 0.2, not above), 4 and 6 err by +-0.1
    // (in 1/255 steps), 8 is a false shadow (0.6 < 0.8), 9 is 0.8 exactly (not below).
    const voltex::Image8 gpu = greyRow({255, 102, 51, 0, 89, 128, 166, 255, 153, 204});
    std::vector<uint8_t> edges(10, 0);
    edges[0] = 1;  // background pixels are edges too; they count as background
    ref::SoftMetrics m = ref::compareSoft(gpu, r, edges);
    EXPECT_EQ(m.total, 10u);
    EXPECT_EQ(m.background, 1u);
    EXPECT_EQ(m.edgeExcluded, 0u);
    EXPECT_EQ(m.compared, 9u);
    EXPECT_EQ(m.umbra, 3u);
    EXPECT_EQ(m.penumbra, 3u);
    EXPECT_EQ(m.lit, 3u);
    EXPECT_EQ(m.leaks, 1u);
    EXPECT_EQ(m.falseShadow, 1u);
    EXPECT_DOUBLE_EQ(m.leakShare(), 1.0 / 3.0);
    EXPECT_DOUBLE_EQ(m.falseShadowShare(), 1.0 / 3.0);
    auto err = [&](size_t i) { return gpu.pixels[i] / 255.0 - r.visibility[i]; };
    double penumbra = 0.0, all = 0.0;
    for (size_t i = 1; i < 10; ++i) {
        all += err(i) * err(i);
        if (i >= 4 && i <= 6) penumbra += err(i) * err(i);
    }
    EXPECT_NEAR(m.penumbraRmse, std::sqrt(penumbra / 3.0), 1e-6);
    EXPECT_NEAR(m.rmse, std::sqrt(all / 9.0), 1e-6);
    EXPECT_NEAR(m.penumbraRmse, 0.0816, 0.002);

    // Excluding the leaking pixel and a penumbra one.
    edges[1] = edges[5] = 1;
    m = ref::compareSoft(gpu, r, edges);
    EXPECT_EQ(m.edgeExcluded, 2u);
    EXPECT_EQ(m.compared, 7u);
    EXPECT_EQ(m.leaks, 0u);
    EXPECT_EQ(m.umbra, 2u);
    EXPECT_EQ(m.penumbra, 2u);

    // Nothing compared: the shares and RMSEs are 0, and compared says why.
    m = ref::compareSoft(gpu, r, std::vector<uint8_t>(10, 1));
    EXPECT_EQ(m.compared, 0u);
    EXPECT_EQ(m.rmse, 0.0);
    EXPECT_EQ(m.leakShare(), 0.0);

    EXPECT_THROW(ref::compareSoft(greyRow({1, 2}), r, edges), std::invalid_argument);
    EXPECT_THROW(ref::compareSoft(gpu, r, std::vector<uint8_t>(9, 0)), std::invalid_argument);
}

TEST(SoftImages, ReferenceErrorAndSideBySide) {
    const ref::SoftReference r = handMadeReference();
    const voltex::Image8 refImage = ref::makeReferenceImage(r);
    EXPECT_EQ(refImage.channels, 1u);
    EXPECT_EQ(refImage.pixels, (std::vector<uint8_t>{0, 0, 3, 0, 64, 128, 191, 255, 252, 255}));

    const voltex::Image8 gpu = greyRow({255, 255, 0, 0, 64, 0, 191, 255, 255, 128});
    std::vector<uint8_t> edges(10, 0);
    edges[0] = edges[6] = 1;
    const voltex::Image8 e = ref::makeErrorImage(gpu, r, edges);
    ASSERT_EQ(e.channels, 3u);
    auto px = [&](size_t i) { return glm::ivec3(e.pixels[3 * i], e.pixels[3 * i + 1], e.pixels[3 * i + 2]); };
    EXPECT_EQ(px(0), glm::ivec3(128));            // background
    EXPECT_EQ(px(1), glm::ivec3(255, 0, 0));      // GPU brighter by 1: full red
    EXPECT_EQ(px(3), glm::ivec3(0));              // agreement: black
    EXPECT_EQ(px(5), glm::ivec3(0, 0, 255));      // GPU darker by 0.5: full blue
    EXPECT_EQ(px(6), glm::ivec3(40, 40, 40));     // excluded, agreeing: dark grey
    const glm::ivec3 small = px(9);               // darker by ~0.5
    EXPECT_GT(small.b, 200);
    EXPECT_EQ(small.r, 0);

    const voltex::Image8 tall{2, 3, 1, std::vector<uint8_t>(6, 9)};
    const voltex::Image8 parts[] = {refImage, e, tall};
    const voltex::Image8 s = ref::sideBySide(parts, 2);
    EXPECT_EQ(s.width, 10u + 2u + 10u + 2u + 2u);
    EXPECT_EQ(s.height, 3u);
    EXPECT_EQ(s.channels, 3u);
    auto at = [&](uint32_t x, uint32_t y) {
        const size_t i = 3 * (size_t(y) * s.width + x);
        return glm::ivec3(s.pixels[i], s.pixels[i + 1], s.pixels[i + 2]);
    };
    EXPECT_EQ(at(4, 0), glm::ivec3(64));            // grey into every channel
    EXPECT_EQ(at(10, 0), glm::ivec3(0));            // the gap
    EXPECT_EQ(at(12 + 1, 0), glm::ivec3(255, 0, 0));
    EXPECT_EQ(at(4, 2), glm::ivec3(0));             // below the shorter images
    EXPECT_EQ(at(24 + 1, 2), glm::ivec3(9));
    EXPECT_THROW(ref::sideBySide({}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// The CLI's soft mode, end to end on a synthetic dump

// The half-plane scene as an OBJ file, and a 40 x 8 top-down dump of the floor under its
// edge (x in [-1, 1], 0.05 per pixel; the outer columns are background).
struct CliDump {
    voltex::TempDir dir{"voltex_soft_cli"};
    uint32_t width = 40, height = 8;
    ref::DumpData dump;

    CliDump() {
        std::ofstream(dir.path() / "scene.obj") << "v -5 0 -5\nv 5 0 -5\nv 5 0 5\nv -5 0 5\n"
                                                   "v -5 1 -5\nv 0 1 -5\nv 0 1 5\nv -5 1 5\n"
                                                   "f 1 4 3 2\nf 5 8 7 6\n";
        voltex::ImageRgb32f pos{width, height, {}}, nrm{width, height, {}};
        for (uint32_t y = 0; y < height; ++y) {
            for (uint32_t x = 0; x < width; ++x) {
                const bool bg = x == 0 || x == width - 1;
                pos.pixels.push_back(bg ? glm::vec3(kNaN) : glm::vec3(-1.0f + 0.05f * (x + 0.5f), 0.0f, 0.05f * y));
                nrm.pixels.push_back(bg ? glm::vec3(kNaN) : glm::vec3(0, 1, 0));
            }
        }
        voltex::writePfm(dir.path() / "position.pfm", pos);
        voltex::writePfm(dir.path() / "normal.pfm", nrm);
        voltex::writePng(dir.path() / "shadow.png", voltex::Image8{width, height, 1, std::vector<uint8_t>(width * height, 255)});
        dump.width = width;
        dump.height = height;
        dump.position = pos.pixels;
        dump.normal = nrm.pixels;
    }

    void writeInfo(const std::string& lights) const {
        std::ofstream(dir.path() / "info.json")
            << R"({"scene": ")" << (dir.path() / "scene.obj").string()
            << R"(", "light_direction": [0, -1, 0], )" << lights << "}";
    }

    // visibility_<i>.png from the reference itself, optionally with every value shifted.
    void writeVisibility(size_t i, const ref::DumpLight& light, int shift = 0) const {
        const ref::EmbreeScene embree(voltex::loadScene((dir.path() / "scene.obj").string()));
        voltex::Image8 img = ref::makeReferenceImage(ref::traceSoftReference(embree, dump, light, 256));
        for (uint8_t& v : img.pixels) v = uint8_t(std::clamp(int(v) + shift, 0, 255));
        voltex::writePng(dir.path() / ("visibility_" + std::to_string(i) + ".png"), img);
    }

    // Runs the CLI; returns its exit status and puts stdout + stderr in `output`.
    int run(const std::string& args, std::string& output) const {
        const auto out = dir.path() / "out.txt";
        const std::string cmd = std::string(VOLTEX_REFERENCE_CLI) + " --dump-dir " +
                                dir.path().string() + " " + args + " > " + out.string() + " 2>&1";
        const int status = std::system(cmd.c_str());
        std::ifstream in(out);
        output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
};

TEST(ReferenceCliSoft, PassesFailsAndRefusesLikeTheHardMode) {
    CliDump d;
    d.writeInfo(R"("lights": [{"type": "directional", "direction": [0, -1, 0], "angular_diameter_degrees": 10},
                              {"type": "point", "position": [0, 3, 0], "radius": 0.3}])");
    d.writeVisibility(0, sun({0, -1, 0}, 10.0));
    d.writeVisibility(1, pointLight({0, 3, 0}, 0.3), 60);  // 0.24 too bright: every umbra pixel leaks
    std::string out;

    EXPECT_EQ(d.run("--only-light 0", out), 0) << out;
    EXPECT_TRUE(out.starts_with("light 0 (directional 10.00 deg): rmse 0.0")) << out;
    EXPECT_NE(out.find(" umbra px, false shadow 0.00% of "), std::string::npos) << out;
    EXPECT_NE(out.find(" lit px, 32 edge-excluded\n"), std::string::npos) << out;  // 2 columns by each border

    EXPECT_EQ(d.run("", out), 1) << out;
    EXPECT_NE(out.find("light 1 (point radius 0.3): rmse 0."), std::string::npos) << out;
    EXPECT_NE(out.find("voltex_reference: light 1: the leak share 1 is above 0.001."), std::string::npos) << out;
    // Loosened limits let it pass.
    EXPECT_EQ(d.run("--only-light 1 --max-leaks 1 --max-penumbra-rmse 0.3", out), 0) << out;
    EXPECT_EQ(d.run("--only-light 1 --max-leaks 1 --max-penumbra-rmse 0.3 --max-rmse 0.1", out), 1) << out;

    // --images writes the pictures.
    EXPECT_EQ(d.run("--only-light 0 --images " + (d.dir.path() / "img").string(), out), 0) << out;
    for (const char* f : {"reference_0.png", "error_0.png", "side_by_side_0.png"}) {
        EXPECT_TRUE(std::filesystem::exists(d.dir.path() / "img" / f)) << f;
    }
    EXPECT_EQ(voltex::readPng(d.dir.path() / "img" / "side_by_side_0.png").width, 3u * 40u + 2u * 4u);

    // Bad input: 2, one sentence.
    EXPECT_EQ(d.run("--only-light 2", out), 2);
    EXPECT_EQ(out, "voltex_reference: --only-light 2 is not a light of this dump, which has 2.\n");
    EXPECT_EQ(d.run("--light 0,-1,0", out), 2);
    EXPECT_TRUE(out.starts_with("voltex_reference: --light applies to hard mode only")) << out;
    std::filesystem::remove(d.dir.path() / "visibility_1.png");
    EXPECT_EQ(d.run("", out), 2);
    EXPECT_NE(out.find("visibility_1.png: the file is missing from the dump."), std::string::npos) << out;
}

// A light the dump's backend left unshadowed (PCF and a point light: "shadowed": false) is
// listed, not compared; a dump with no shadowed light has nothing to compare.
TEST(ReferenceCliSoft, UnshadowedLightsAreListedNotCompared) {
    CliDump d;
    d.writeInfo(R"("lights": [{"type": "directional", "direction": [0, -1, 0], "angular_diameter_degrees": 10},
                              {"type": "point", "position": [0, 3, 0], "radius": 0.3, "shadowed": false}])");
    d.writeVisibility(0, sun({0, -1, 0}, 10.0));
    d.writeVisibility(1, pointLight({0, 3, 0}, 0.3), 255);  // all lit, as PCF lights it
    std::string out;
    EXPECT_EQ(d.run("", out), 0) << out;
    EXPECT_NE(out.find("light 1 (point radius 0.3): not shadowed in this dump (\"shadowed\": false: its backend lit it unoccluded, or it is dark), "
                       "not compared\n"),
              std::string::npos)
        << out;
    EXPECT_EQ(d.run("--only-light 1", out), 1) << out;
    EXPECT_NE(out.find("voltex_reference: no light of this dump is shadowed: nothing to compare.\n"), std::string::npos)
        << out;
}

TEST(ReferenceCliSoft, HardDumpsStayInHardModeUnlessAsked) {
    CliDump d;
    // A hard sun only: the old one-line agreement check, on shadow.png (all lit: the floor
    // under the half-plane disagrees).
    d.writeInfo(R"("lights": [{"type": "directional", "direction": [0, -1, 0], "angular_diameter_degrees": 0}])");
    std::string out;
    EXPECT_EQ(d.run("--min-agreement 0.4", out), 0) << out;
    EXPECT_TRUE(out.starts_with("agreement ")) << out;
    EXPECT_EQ(d.run("--samples 64", out), 2);
    EXPECT_EQ(out, "voltex_reference: --samples applies to soft mode only; this dump has no sized "
                   "or local light (pass --soft to check it in soft mode).\n");
    // --soft checks the hard sun's visibility image: exact, so everything passes.
    d.writeVisibility(0, sun({0, -1, 0}, 0.0));
    EXPECT_EQ(d.run("--soft", out), 0) << out;
    EXPECT_TRUE(out.starts_with("light 0 (directional 0.00 deg): rmse 0.000, penumbra rmse 0.000 (0 px)")) << out;
    // No lights array at all: --soft has nothing to trace.
    d.writeInfo(R"("backend": "rayquery")");
    EXPECT_EQ(d.run("--soft", out), 2);
    EXPECT_EQ(out, "voltex_reference: --soft needs the \"lights\" array of info.json, which this "
                   "dump lacks.\n");
}

}  // namespace
