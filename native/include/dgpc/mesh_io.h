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

/// Reads an OBJ (`v` and `f` records; `vt`/`vn` ignored; 1-based or negative
/// indices) or OFF file, chosen by extension (case-insensitive).
/// \throws InvalidInput naming the file (and line, for OFF) on unreadable or
///   malformed input.
MeshArrays read_mesh(const std::string& path);

}  // namespace dgpc
