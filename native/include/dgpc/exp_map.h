#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "dgpc/detail/fan_cache.h"
#include "dgpc/detail/indexed_heap.h"
#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "dgpc/sources.h"

namespace dgpc {

/// The discrete exponential map of Schmidt, Grimm & Wyvill 2006 ("Interactive
/// decal compositing with discrete exponential maps"), the baseline DGPC is
/// compared against: vertices in Dijkstra order of edge-path distance; each
/// gets the inverse-distance-weighted average of its processed neighbours'
/// estimates u(q) + F_q (v - q), with F_q the source frame rotated onto q's
/// tangent plane by the minimal rotation taking the source normal to q's normal
/// (as the paper does; not chained along the Dijkstra tree, so F_q does not depend
/// on the path to q).
/// Same sources, options (direction, max_distance on the edge-path distance),
/// conventions and sparse result type as GeodesicPolarSolver; r = |u|.
/// Exact on planar meshes; not on curved ones.
class ExpMapSolver {
 public:
  explicit ExpMapSolver(const Mesh& mesh);

  /// \throws InvalidInput as GeodesicPolarSolver::compute does.
  PolarCoordinates compute(const Source& source, const GeodesicPolarOptions& options = {});

 private:
  struct NodeState {
    double key = kInfinity;   // edge-path distance (the Dijkstra order)
    glm::dvec2 u{0.0};        // tangent-plane coordinates, internal orientation
    glm::dvec3 t1{0.0}, t2{0.0};  // frame: the source's, rotated onto this node's normal
    int parent = -1;
    std::uint8_t state = 0;   // 0 untouched, 1 in the queue, 2 done
  };
  glm::dvec3 normal(int node);

  const Mesh& mesh_;
  std::vector<NodeState> nodes_;
  std::vector<glm::dvec3> normals_;
  std::vector<char> has_normal_;
  std::uint64_t normals_revision_ = 0;  // mesh geometry normals_ was computed on
  std::vector<int> touched_;
  std::vector<char> mark_;
  detail::IndexedHeap heap_;
  detail::FanCache fans_;
};

/// One-shot wrapper around ExpMapSolver.
PolarCoordinates exp_map(const Mesh& mesh, const Source& source, const GeodesicPolarOptions& options = {});

}  // namespace dgpc
