// The shadow-catcher ground (deferred_demo --ground auto|off; docs/images.md).
//
// A model on its own (a piece of furniture, a scanned statue) has nothing for its shadow to
// fall on, so the headline feature is invisible. `--ground auto` adds a neutral plane under
// the scene's bounds when the scene has no floor of its own. The plane is real scene geometry
// (a Mesh, an Instance and a Material), so the RT shadow pass, the PCF shadow map and the
// Embree reference all see it; info.json records it ("ground") and voltex_reference adds the
// same plane through addGroundPlane().
//
// The floor test (detectFloor): the scene's XZ footprint is cut into kFloorGrid x kFloorGrid
// cells; every triangle is projected onto it and each cell keeps the LOWEST surface over its
// centre. A cell is floored when that lowest surface faces up (world normal y >= 0.7, i.e.
// within ~45 degrees of up). The scene has a floor when at least half of the cells are
// floored. Why the lowest surface: a couch's seat faces up and covers most of its footprint,
// but under it is the frame's underside or a cushion's bottom (they face down); a table's top
// is seen from below first; a floor, a hilly terrain or a room's ground plane is the lowest
// thing everywhere, whatever its height (a height test, "in the bottom quarter", failed the
// built-in terrain: 9% of its cells). The case it gets wrong: a one-sided model with an open
// bottom, whose up-facing seat is the lowest surface over half its footprint (--ground on
// forces the plane). Cost: one pass over the triangles, each visiting the cells its XZ box covers.
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace voltex {

// An axis-aligned square at height y (world units): [center.x +- halfSize] x [center.z +- halfSize].
struct GroundPlane {
    glm::vec3 center{0.0f};  // y is the plane's height
    float halfSize = 1.0f;
};

struct FloorCoverage {
    float flooredShare = 0.0f;  // of the footprint's cells, 0..1
    bool hasFloor() const { return flooredShare >= kHasFloorShare; }
    static constexpr float kHasFloorShare = 0.5f;
};

inline constexpr int kFloorGrid = 64;

// The share of the footprint floored as above (1 for a scene with no area footprint, e.g. a
// single vertical wall: a plane under it would be a line).
FloorCoverage detectFloor(const Scene& scene);

// The plane auto would add: at the bounds' bottom, centred under them, halfSize 5x the
// bounds' largest side (long enough for the shadow of a sun 12 degrees above the horizon, and
// its edge far behind a fitted camera's subject).
GroundPlane groundUnder(const Bounds& bounds);

// --ground auto: the plane if the scene has no floor, else nothing (--ground on: always).
std::optional<GroundPlane> autoGround(const Scene& scene);

// Appends the plane (a 16x16-quad grid facing +Y, a white-ish diffuse material: base colour
// 0.8, roughness 1) to the scene. Deterministic: the renderer and the reference build the
// same triangles from the same GroundPlane.
void addGroundPlane(Scene& scene, const GroundPlane& ground);

// The ground's material (tests and docs): linear base colour, roughness.
inline constexpr float kGroundAlbedo = 0.8f;

}  // namespace voltex
