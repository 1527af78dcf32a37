#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <unordered_map>
#include <vector>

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

/// Nearest surface point by one linear pass over the faces; nothing to build.
/// Polygons (convex or not) are measured in their best-fit plane, the plane a
/// face source maps them into, so every result is a valid face source.
/// \throws InvalidInput if the mesh has no faces or the query is not finite.
SurfacePoint nearest_surface_point(const Mesh& mesh, const glm::dvec3& query, double snap_tolerance = 1e-6);

/// The point of face f nearest to `query`, as the queries above measure it (a
/// polygon in its best-fit plane). \throws InvalidInput if `f` is out of range.
glm::dvec3 closest_point_on_face(const Mesh& mesh, int f, const glm::dvec3& query);

/// The same query through a uniform grid of face bounding boxes, built once
/// (linear time) and then answered by visiting only the cells near the query.
/// Same results as nearest_surface_point. Thread-safe for concurrent queries.
/// Follows Mesh::update_positions: the next query first adds the faces at the
/// moved vertices to the cells their boxes reach now (not a rebuild).
class SurfaceLocator {
 public:
  /// \throws InvalidInput if the mesh has no faces.
  explicit SurfaceLocator(const Mesh& mesh);
  /// \throws InvalidInput if the query is not finite.
  SurfacePoint nearest(const glm::dvec3& query, double snap_tolerance = 1e-6) const;

 private:
  const Mesh& mesh_;
  glm::dvec3 origin_{0.0};
  double cell_ = 1.0;
  int dims_[3] = {1, 1, 1};
  std::vector<int> cell_offsets_;  // CSR: faces overlapping each cell
  std::vector<int> cell_faces_;

  void refresh() const;
  size_t cell_index(const glm::dvec3& p, int k) const;
  // Faces added to cells by refresh(): cell -> faces. Guarded by refresh_mutex_.
  mutable std::unordered_map<size_t, std::vector<int>> extra_faces_;
  mutable std::atomic<std::uint64_t> revision_{0};
  mutable std::mutex refresh_mutex_;
  mutable std::vector<int> moved_scratch_;
};

}  // namespace dgpc
