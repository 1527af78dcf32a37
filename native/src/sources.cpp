#include "dgpc/sources.h"

#include <algorithm>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "dgpc/mesh.h"

namespace dgpc {

Source snap_face_point(const Mesh& mesh, int face, const glm::dvec3& point_in, double tolerance) {
  if (face < 0 || face >= mesh.n_faces())
    throw InvalidInput("face " + std::to_string(face) + " is out of range for " + std::to_string(mesh.n_faces()) +
                       " faces");
  const int begin = mesh.face_begin(face), size = mesh.face_size(face);
  // In the mesh's internal units, where lengths neither under- nor overflow.
  const glm::dvec3 point = point_in * mesh.scale();
  auto pos = [&](int k) { return mesh.internal_position(mesh.corner_vertex(begin + (k % size))); };
  auto length = [&](int k) { return glm::length(pos(k + 1) - pos(k)); };  // edge k -> k+1
  for (int k = 0; k < size; ++k) {
    const double local = std::min(length(k), length(k + size - 1));
    if (glm::length(point - pos(k)) <= tolerance * local) return Source::at_vertex(mesh.corner_vertex(begin + k), face);
  }
  for (int k = 0; k < size; ++k) {
    const glm::dvec3 a = pos(k), ab = pos(k + 1) - a;
    const double len2 = glm::dot(ab, ab);
    if (!(len2 > 0.0)) continue;
    const double u = std::clamp(glm::dot(point - a, ab) / len2, 0.0, 1.0);
    if (glm::length(point - (a + u * ab)) <= tolerance * std::sqrt(len2))
      return Source::on_edge(mesh.corner_vertex(begin + k), mesh.corner_vertex(begin + (k + 1) % size), u, face);
  }
  return Source::on_face(face, point_in);
}

}  // namespace dgpc
