#pragma once

#include <glm/vec3.hpp>

#include "dgpc/mesh.h"
#include "dgpc/sources.h"

namespace dgpc {

/// The point of the mesh surface nearest to a query point.
struct SurfacePoint {
  int face = -1;           // face holding the nearest point
  glm::dvec3 point{0.0};   // the nearest point itself
  double distance = 0.0;   // |query - point|
  Source source;           // the base point there: a vertex or edge point when the
                           // nearest point lies within the snapping tolerance of one
};

/// Nearest surface point by one linear pass over the faces; no acceleration
/// structure to build, so it is safe to call right after the mesh changes.
/// Polygons are measured by a fan of triangles from their first vertex.
/// \throws InvalidInput if the mesh has no faces or the query is not finite.
SurfacePoint nearest_surface_point(const Mesh& mesh, const glm::dvec3& query, double snap_tolerance = 1e-6);

}  // namespace dgpc
