#pragma once
// Private: a polygon face mapped into its best-fit plane, as the face source
// (local_map.cpp) and the nearest-point query (nearest.cpp) both see it.

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "dgpc/mesh.h"

namespace dgpc::detail {

struct PolygonFrame {
  glm::dvec3 origin{0.0}, e1{0.0}, e2{0.0}, normal{0.0};  // normal is zero for a degenerate face

  bool degenerate() const { return glm::length(normal) == 0.0; }
  glm::dvec2 flat(const glm::dvec3& p) const { return {glm::dot(p - origin, e1), glm::dot(p - origin, e2)}; }
  glm::dvec3 lift(const glm::dvec2& p) const { return origin + p.x * e1 + p.y * e2; }
};

/// Face f in the plane through its first vertex with its Newell normal, e1 along
/// its first edge: the isometric map for planar faces, the best-fit plane otherwise.
/// With `internal`, in the mesh's internal units (Mesh::scale()).
inline PolygonFrame polygon_frame(const Mesh& mesh, int f, bool internal = false) {
  PolygonFrame frame;
  const int begin = mesh.face_begin(f);
  auto position = [&](int c) { return internal ? mesh.internal_position(mesh.corner_vertex(c)) : mesh.position(mesh.corner_vertex(c)); };
  frame.origin = position(begin);
  const glm::dvec3 n = internal ? mesh.internal_face_normal(f) : mesh.face_normal(f);
  const double len = glm::length(n);
  if (!(len > 0.0)) return frame;
  frame.normal = n / len;
  glm::dvec3 e1 = position(begin + 1) - frame.origin;
  e1 -= glm::dot(e1, frame.normal) * frame.normal;
  if (!(glm::length(e1) > 0.0)) {
    const glm::dvec3 helper = std::abs(frame.normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    e1 = glm::cross(frame.normal, helper);
  }
  frame.e1 = glm::normalize(e1);
  frame.e2 = glm::cross(frame.normal, frame.e1);
  return frame;
}

/// Winding number test: is `p` inside the (possibly non-convex) polygon whose
/// k-th corner is corner(k), k < n?
template <class Corner>
bool polygon_contains(int n, const Corner& corner, const glm::dvec2& p) {
  int winding = 0;
  for (int k = 0; k < n; ++k) {
    const glm::dvec2 a = corner(k), b = corner(k + 1 < n ? k + 1 : 0);
    const double side = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    if (a.y <= p.y) {
      if (b.y > p.y && side > 0) ++winding;
    } else if (b.y <= p.y && side < 0) {
      --winding;
    }
  }
  return winding != 0;
}

}  // namespace dgpc::detail
