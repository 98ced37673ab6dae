// Helpers shared by the scene loaders (and usable by the built-in scenes). Internal to
// voltex_scene: nothing outside src/scene needs them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace voltex {

// The one way loaders build their error: "PATH: reason".
SceneError sceneError(const std::filesystem::path& path, const std::string& reason);

// Area-weighted smooth vertex normals: each triangle adds its unnormalised cross product (whose
// length is twice its area) to its three vertices. Vertices touched only by degenerate
// triangles get +Z so the renderer never sees a zero normal. Indices must be in range.
void generateSmoothNormals(Mesh& mesh);

// Makes `mesh` safe to upload: throws SceneError (naming `path` and the mesh) when an index is
// out of range, the index count is not a multiple of 3 or a position is not finite; replaces
// non-finite texture coordinates with 0 and zero or non-finite normals with generated ones.
void validateMesh(const std::filesystem::path& path, Mesh& mesh);

}  // namespace voltex

namespace voltex {

// Triangulates one polygon face given as its corners in order (convex or concave, either
// winding, roughly planar) by ear clipping in the plane of its Newell normal. Returns indices
// into `corners`, three per triangle, in the polygon's own winding so that front faces stay
// front faces. A face that is not a simple polygon (self-intersecting, or with no area) has no
// correct triangulation; it is fanned. O(n^2) typically, O(n^3) at worst: callers cap n.
std::vector<uint32_t> triangulatePolygon(const std::vector<glm::vec3>& corners);

// Coordinates are refused above this magnitude: the renderer squares distances in 32-bit
// floats (3.4e38 at most), so 1e18 keeps every squared distance and depth finite.
constexpr float kMaxCoordinate = 1e18f;

// The checks every loader applies to the finished scene, each a SceneError naming `path`:
// something to draw, the instance / triangle / vertex counts within `limits`, at least one
// triangle with a non-zero area, and world-space bounds that are finite and within
// kMaxCoordinate (a finite vertex under a large finite transform can still overflow).
void checkLoadedScene(const std::filesystem::path& path, const Scene& scene,
                      const LoadLimits& limits);

// Decodes encoded image bytes into a new texture of `scene` and returns its index. The header
// is read first: a side above limits.maxTextureDimension is a std::runtime_error (the caller
// warns and draws untextured, as for any undecodable image); a decoded size that would take
// `usedBytes` (the running total, updated) past limits.maxTextureBytes is the SceneError
// `overBudget(reason)`, because then the scene as a whole is too large.
int32_t addTexture(Scene& scene, uint64_t& usedBytes, const uint8_t* bytes, size_t size,
                   const LoadLimits& limits,
                   const std::function<SceneError(const std::string&)>& overBudget);

}  // namespace voltex
