// Helpers shared by the scene loaders (and usable by the built-in scenes). Internal to
// voltex_scene: nothing outside src/scene needs them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "scene/image_io.h"
#include "scene/scene.h"

namespace voltex {

// The one way loaders build their error: "PATH: reason".
SceneError sceneError(const std::filesystem::path& path, const std::string& reason);

// Area-weighted smooth vertex normals: each triangle adds its unnormalised cross product (whose
// length is twice its area) to its three vertices. Vertices touched only by degenerate
// triangles get +Z so the renderer never sees a zero normal. Indices must be in range.
void generateSmoothNormals(Mesh& mesh);

// Flat normals (glTF's rule for a mesh without them): every triangle gets three vertices of
// its own, copies of its corners (and of `perVertex`'s entries, where it is not empty), with
// the triangle's face normal; a degenerate triangle's are zero (validateMesh replaces them).
void generateFlatNormals(Mesh& mesh, std::vector<VertexAttributes>& perVertex);

// Makes `mesh` safe to upload: throws SceneError (naming `path` and the mesh) when an index is
// out of range, the index count is not a multiple of 3 or a position is not finite; replaces
// non-finite texture coordinates with 0 and zero or non-finite normals with generated ones.
void validateMesh(const std::filesystem::path& path, Mesh& mesh);

// Per-vertex tangents for normal mapping (VertexAttributes::tangent, Mesh::hasTangents), in the
// MikkTSpace convention glTF specifies, from the positions, the normals and texture coordinate
// set `texCoord` (0: Vertex::uv, 1: VertexAttributes::uv1) as the normal map samples it: after
// `transform` (the normal slot's KHR_texture_transform), so that a rotated, mirrored or
// unevenly scaled normal texture is read in the frame of its own image axes. (That is exact for
// any affine transform, and mirroring by a negative scale comes out as the other handedness.)
// Written from the algorithm (Morten
// Mikkelsen's thesis and the glTF 2.0 specification), not from mikktspace.c:
//  1. Vertices with bit-identical position, normal and UV are welded (so an unindexed mesh
//     still gets smooth tangents), as the reference does.
//  2. Per triangle: the tangent dP/du from the UV derivatives, and the orientation of the
//     triangle in UV space (glTF's v runs down the image, so the bitangent -dP/dv makes
//     w = +1 for an unmirrored mapping). A triangle whose UVs (or positions) have no area is
//     degenerate: it adds no direction and takes whichever handedness its vertex already has.
//  3. Per welded vertex and handedness: the triangles' tangents, each projected into the plane
//     of the vertex normal and weighted by the triangle's corner angle in that plane, summed;
//     the sum is made orthogonal to the normal (Gram-Schmidt) and normalised. Where nothing is
//     left (every incident triangle degenerate) any unit vector orthogonal to the normal is used.
//  4. A vertex whose triangles disagree in handedness (a mirrored UV seam) is split: the
//     triangles of the second handedness get a copy of it (vertex, attributes, skin weights and
//     morph deltas), so the index buffer changes. w holds the handedness, +1 or -1.
// How it differs from mikktspace.c: the reference groups a vertex's triangles by edge
// connectivity (two fans of the same handedness that meet only at the vertex get separate
// tangents there) and this groups them by handedness alone; the reference also copies
// tangents onto triangles that are degenerate in position from identical vertices, where this
// gives their corners whatever their vertex has; and all sums here are in float. On meshes
// whose UV charts are connected (what normal-map bakers produce) the results
// should agree closely, but this has not been compared with the reference itself (which may
// not be copied or linked into Voltex). Indices must be in range and normals unit length
// (validateMesh). Returns the number of vertices added by splits.
size_t generateTangents(Mesh& mesh, uint32_t texCoord = 0, const TextureTransform& transform = {});

// Tangents given in the file (glTF's TANGENT: dP/du of the untransformed texture coordinates)
// re-expressed for a normal texture sampled through `transform`: the frame's axes become
// dP/du' and -dP/dv' of the transformed uv' = A uv + offset, i.e. (T, -B) times A^-1's first
// column, with the handedness flipped where A mirrors (det A < 0). TANGENT carries directions
// only, so the frame is taken as conformal (|dP/du| = |dP/dv|): exact for rotations, uniform
// scales and mirrors, approximate for an uneven scale on a stretched mapping. Done on load, not
// in the shader, because a mesh has one material: every consumer of VertexAttributes (the
// G-buffer, future passes) then gets tangents in the normal map's frame at no cost per pixel,
// and generated tangents (generateTangents) are in that frame already. Tangents must be unit
// and orthogonal to the normals; identity transforms change nothing.
void transformTangents(Mesh& mesh, const TextureTransform& transform);

// Any unit vector orthogonal to the unit vector `n`.
glm::vec3 anyOrthogonal(const glm::vec3& n);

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
// `colorSpace` is how its texels are decoded (sRGB for colour slots, linear for data).
int32_t addTexture(Scene& scene, uint64_t& usedBytes, const uint8_t* bytes, size_t size,
                   const LoadLimits& limits,
                   const std::function<SceneError(const std::string&)>& overBudget,
                   ColorSpace colorSpace = ColorSpace::Srgb);

// Adds a texture the loader made itself (a copy of another in the other colour space, OBJ's
// diffuse + alpha combination, a normal map converted from a height map): the same budget
// check as addTexture, on `texture.rgba`'s size. Returns its index.
int32_t addDerivedTexture(Scene& scene, uint64_t& usedBytes, Texture texture, const LoadLimits& limits,
                          const std::function<SceneError(const std::string&)>& overBudget);

// Decodes encoded image bytes to RGBA8 with addTexture's checks (a side above the limit is a
// std::runtime_error; decoded bytes past the budget, counted as if added, the SceneError
// `overBudget(reason)`), without adding it to a scene or counting it. `fileChannels` gets the
// channel count stored in the file (1 to 4). For loaders that transform an image first.
Image8 decodeTexture(const uint8_t* bytes, size_t size, uint64_t usedBytes, const LoadLimits& limits,
                     const std::function<SceneError(const std::string&)>& overBudget,
                     uint32_t* fileChannels = nullptr);

}  // namespace voltex
