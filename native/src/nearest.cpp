#include "dgpc/nearest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"

namespace dgpc {

namespace {

// Closest point of triangle (a, b, c) to p, by the Voronoi regions of its
// vertices, edges and interior (barycentric coordinates from dot products).
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Degenerate (collinear) triangle: the nearest of its three edges.
    glm::dvec3 best = a;
    for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const glm::dvec3 e = v - u;
      const double len2 = glm::dot(e, e);
      const glm::dvec3 q = len2 > 0.0 ? u + std::clamp(glm::dot(p - u, e) / len2, 0.0, 1.0) * e : u;
      if (glm::dot(q - p, q - p) < glm::dot(best - p, best - p)) best = q;
    }
    return best;
  }
  return a + ab * (vb / sum) + ac * (vc / sum);
}

}  // namespace

SurfacePoint nearest_surface_point(const Mesh& mesh, const glm::dvec3& query, double snap_tolerance) {
  if (mesh.n_faces() == 0) throw InvalidInput("the mesh has no faces");
  if (!(std::isfinite(query.x) && std::isfinite(query.y) && std::isfinite(query.z)))
    throw InvalidInput("query point is not finite");
  SurfacePoint best;
  double best2 = std::numeric_limits<double>::infinity();
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int b = mesh.face_begin(f), e = mesh.face_end(f);
    const glm::dvec3& a = mesh.position(mesh.corner_vertex(b));
    for (int c = b + 1; c + 1 < e; ++c) {
      const glm::dvec3 q =
          closest_on_triangle(query, a, mesh.position(mesh.corner_vertex(c)), mesh.position(mesh.corner_vertex(c + 1)));
      const double d2 = glm::dot(q - query, q - query);
      if (d2 < best2) {
        best2 = d2;
        best.face = f;
        best.point = q;
      }
    }
  }
  best.distance = std::sqrt(best2);
  best.source = snap_face_point(mesh, best.face, best.point, snap_tolerance);
  return best;
}

}  // namespace dgpc
