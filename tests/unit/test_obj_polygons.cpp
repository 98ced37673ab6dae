// OBJ polygon faces through the loader: concave faces (an L, a comb, a star, a spiral, a ring
// joined to its hole by a bridge, as exporters write faces with holes) in every plane and
// either winding must come out as triangles that tile the polygon exactly. A fan, or an ear
// clipper that has convex and reflex corners swapped, keeps the signed area (any fan does) but
// puts triangles outside the polygon, so each triangle is checked to lie inside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "temp_dir.h"

namespace voltex {
namespace {

using Polygon = std::vector<glm::vec2>;

double signedArea(const Polygon& p) {
    double a = 0.0;
    for (size_t i = 0; i < p.size(); ++i) {
        const glm::vec2 u = p[i], v = p[(i + 1) % p.size()];
        a += 0.5 * (double(u.x) * v.y - double(v.x) * u.y);
    }
    return a;
}

// Crossing-number test; `p` strictly inside (points on the boundary are not asked about).
bool inside(const Polygon& poly, const glm::vec2& p) {
    bool in = false;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const glm::vec2 a = poly[i], b = poly[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

Polygon lShape() { return {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}}; }

Polygon comb(int teeth) {  // a bar along the bottom with `teeth` teeth pointing up
    Polygon p = {{0, 0}, {float(2 * teeth - 1), 0}};
    for (int i = teeth - 1; i >= 0; --i) {
        p.push_back({float(2 * i + 1), 5});
        p.push_back({float(2 * i), 5});
        if (i > 0) {
            p.push_back({float(2 * i), 1});
            p.push_back({float(2 * i - 1), 1});
        }
    }
    return p;
}

Polygon star(int points, float inner) {
    Polygon p;
    for (int i = 0; i < 2 * points; ++i) {
        const float r = i % 2 ? inner : 1.0f, a = 3.14159265f * float(i) / float(points);
        p.push_back({r * std::cos(a), r * std::sin(a)});
    }
    return p;
}

Polygon spiral() {  // a band wound twice around the origin
    Polygon p;
    const int n = 40;
    for (int i = 0; i < n; ++i) {
        const float a = 0.3f * float(i);
        p.push_back((1.0f + 0.2f * a) * glm::vec2(std::cos(a), std::sin(a)));
    }
    for (int i = n - 1; i >= 0; --i) {
        const float a = 0.3f * float(i);
        p.push_back((1.5f + 0.2f * a) * glm::vec2(std::cos(a), std::sin(a)));
    }
    return p;
}

// A ring of `segments` outer and inner corners as one face: around the outside, along a
// bridge to the hole, around the hole the other way and back along the bridge. The bridge's
// two ends appear twice each, as the same OBJ vertex (`corner` holds the face's vertex order).
struct Ring {
    Polygon vertices;             // the distinct vertices, outer then inner
    std::vector<int> corner;      // the face: indices into vertices
};
Ring ring(int segments) {
    Ring r;
    for (int ring = 0; ring < 2; ++ring)
        for (int i = 0; i < segments; ++i) {
            const float a = 6.2831853f * float(i) / float(segments) * (ring ? -1.0f : 1.0f);
            r.vertices.push_back((ring ? 0.5f : 1.0f) * glm::vec2(std::cos(a), std::sin(a)));
        }
    for (int i = 0; i <= segments; ++i) r.corner.push_back(i % segments);
    for (int i = 0; i <= segments; ++i) r.corner.push_back(segments + i % segments);
    return r;
}

// The plane a face is written in: (a, b) -> 3D, and back.
struct Plane {
    const char* name;
    std::function<glm::vec3(glm::vec2)> to3d;
    std::function<glm::vec2(glm::vec3)> to2d;
};
const Plane kPlanes[] = {
    {"xy", [](glm::vec2 p) { return glm::vec3(p.x, p.y, 0.5f); }, [](glm::vec3 p) { return glm::vec2(p.x, p.y); }},
    // (a, b) -> (a, 0, b): the face's normal is -Y for a counter-clockwise polygon.
    {"xz", [](glm::vec2 p) { return glm::vec3(p.x, -2.0f, p.y); }, [](glm::vec3 p) { return glm::vec2(p.x, p.z); }},
    // (a, b) -> (0, b, a): normal -X, the dominant axis negative.
    {"zy", [](glm::vec2 p) { return glm::vec3(3.0f, p.y, p.x); }, [](glm::vec3 p) { return glm::vec2(p.z, p.y); }},
};

// Writes the face as an OBJ (reversed when `reverse`), loads it, and checks the triangles.
void expectTiled(const std::string& label, const Polygon& vertices, std::vector<int> corner, bool reverse) {
    if (reverse) std::reverse(corner.begin(), corner.end());
    for (const Plane& plane : kPlanes) {
        SCOPED_TRACE(label + " in " + plane.name + (reverse ? ", reversed" : ""));
        Polygon outline;
        for (int c : corner) outline.push_back(vertices[size_t(c)]);
        std::ostringstream obj;
        for (const glm::vec2& v : vertices) {
            const glm::vec3 p = plane.to3d(v);
            obj << "v " << p.x << " " << p.y << " " << p.z << "\n";
        }
        obj << "f";
        for (int c : corner) obj << " " << c + 1;
        obj << "\n";
        TempDir tmp;
        const Scene scene = loadSceneFile(tmp.write("face.obj", obj.str()));
        ASSERT_EQ(scene.meshes.size(), 1u);
        const Mesh& mesh = scene.meshes[0];
        EXPECT_EQ(mesh.indices.size(), 3 * (corner.size() - 2));
        const double area = signedArea(outline);
        double unsignedSum = 0.0;
        size_t outside = 0, flipped = 0;
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
            Polygon tri;
            for (int k = 0; k < 3; ++k) tri.push_back(plane.to2d(mesh.vertices[mesh.indices[t + k]].position));
            const double a = signedArea(tri);
            unsignedSum += std::abs(a);
            if (a * area <= 0.0) ++flipped;  // opposite winding to the face, or no area
            if (!inside(outline, (tri[0] + tri[1] + tri[2]) / 3.0f)) ++outside;
        }
        EXPECT_EQ(outside, 0u) << "triangles outside the polygon";
        EXPECT_EQ(flipped, 0u) << "triangles wound against the face";
        EXPECT_NEAR(unsignedSum, std::abs(area), 1e-4 * std::abs(area)) << "overlapping triangles";
    }
}

void expectTiled(const std::string& label, const Polygon& polygon) {
    std::vector<int> corner(polygon.size());
    for (size_t i = 0; i < corner.size(); ++i) corner[i] = int(i);
    expectTiled(label, polygon, corner, false);
    expectTiled(label, polygon, corner, true);
}

TEST(ObjPolygons, ConcaveFacesAreTiledExactly) {
    expectTiled("L", lShape());
    expectTiled("comb", comb(8));
    expectTiled("66-corner star", star(33, 0.4f));
    expectTiled("spiral", spiral());
}

TEST(ObjPolygons, ARingJoinedToItsHoleKeepsTheHole) {
    const Ring r = ring(32);  // 66 corners, as the face of assimp's concave_polygon.obj
    ASSERT_EQ(r.corner.size(), 66u);
    expectTiled("ring", r.vertices, r.corner, false);
    expectTiled("ring", r.vertices, r.corner, true);
}

TEST(ObjPolygons, AssimpConcavePolygonIsARingNotADisc) {
    // A LightWave export: one 66-corner face, a ring in the plane x = -1.146 facing +X.
    const Scene scene = loadSceneFile("/usr/share/assimp/models/OBJ/concave_polygon.obj");
    ASSERT_EQ(scene.meshes.size(), 1u);
    const Mesh& mesh = scene.meshes[0];
    ASSERT_EQ(mesh.indices.size(), 3u * 64);
    double area = 0.0;
    for (size_t t = 0; t < mesh.indices.size(); t += 3) {
        const glm::vec3 a = mesh.vertices[mesh.indices[t]].position, b = mesh.vertices[mesh.indices[t + 1]].position,
                        c = mesh.vertices[mesh.indices[t + 2]].position;
        const double x = 0.5 * glm::cross(b - a, c - a).x;
        EXPECT_GT(x, 0.0) << "triangle " << t / 3 << " faces away from the ring's +X";
        area += x;
    }
    // Radii 0.74 and 0.69 around (2.4, 2.35): a thin ring's area, not the disc's 1.7.
    EXPECT_NEAR(area, 0.2455, 1e-3);
}

}  // namespace
}  // namespace voltex
