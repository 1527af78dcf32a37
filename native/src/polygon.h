#pragma once
// Private: a polygon face mapped into its best-fit plane, as the face source
// (local_map.cpp) and the nearest-point query (nearest.cpp) both see it.

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "dgpc/mesh.h"

namespace dgpc::detail {

struct PolygonPlane {
  glm::dvec3 origin{0.0}, e1{0.0}, e2{0.0}, normal{0.0};  // normal is zero for a degenerate face
  std::vector<glm::dvec2> corners;                        // the face's vertices in (e1, e2)

  glm::dvec2 flat(const glm::dvec3& p) const { return {glm::dot(p - origin, e1), glm::dot(p - origin, e2)}; }
  glm::dvec3 lift(const glm::dvec2& p) const { return origin + p.x * e1 + p.y * e2; }

  bool contains(const glm::dvec2& p) const;
};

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

inline bool PolygonPlane::contains(const glm::dvec2& p) const {
  return polygon_contains(static_cast<int>(corners.size()), [&](int k) { return corners[k]; }, p);
}

/// Face f in the plane through its first vertex with its Newell normal, e1 along
/// its first edge: the isometric map for planar faces, the best-fit plane otherwise.
inline PolygonPlane polygon_plane(const Mesh& mesh, int f) {
  PolygonPlane plane;
  const int begin = mesh.face_begin(f), size = mesh.face_size(f);
  plane.origin = mesh.position(mesh.corner_vertex(begin));
  const glm::dvec3 n = mesh.face_normal(f);
  const double len = glm::length(n);
  if (!(len > 0.0)) return plane;
  plane.normal = n / len;
  glm::dvec3 e1 = mesh.position(mesh.corner_vertex(begin + 1)) - plane.origin;
  e1 -= glm::dot(e1, plane.normal) * plane.normal;
  if (!(glm::length(e1) > 0.0)) {
    const glm::dvec3 helper = std::abs(plane.normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    e1 = glm::cross(plane.normal, helper);
  }
  plane.e1 = glm::normalize(e1);
  plane.e2 = glm::cross(plane.normal, plane.e1);
  plane.corners.resize(size);
  for (int k = 0; k < size; ++k) plane.corners[k] = plane.flat(mesh.position(mesh.corner_vertex(begin + k)));
  return plane;
}

}  // namespace dgpc::detail
