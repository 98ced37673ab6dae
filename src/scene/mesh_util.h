// Helpers shared by the scene loaders (and usable by the built-in scenes). Internal to
// voltex_scene: nothing outside src/scene needs them.
#pragma once

#include <filesystem>
#include <string>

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
