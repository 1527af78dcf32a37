#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace dgpc {

/// A polygon mesh as flat arrays, exactly as read: vertices 0-based in file
/// order, polygons kept as polygons, nothing welded or reordered.
struct MeshArrays {
  std::vector<glm::dvec3> positions;  // (n,3)
  std::vector<int> face_offsets;      // (F+1,)
  std::vector<int> face_vertices;     // (corners,)
};

/// Reads an OBJ (`v` and `f` records; `vt`/`vn` and other records ignored;
/// corners `v`, `v/vt`, `v//vn`, `v/vt/vn`; 1-based or negative indices; faces
/// of any size) or OFF file, chosen by extension (case-insensitive).
/// \throws InvalidInput naming the file and line on unreadable or malformed
///   input: a vertex with fewer than 3 coordinates or a non-numeric one, a face
///   with fewer than 3 corners, an index of 0, before the first vertex or beyond
///   32 bits; for OFF also counts that the file's size cannot hold.
MeshArrays read_mesh(const std::string& path);

}  // namespace dgpc
