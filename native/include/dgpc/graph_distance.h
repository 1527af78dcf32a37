#pragma once

#include <cstdint>
#include <vector>

#include "dgpc/detail/fan_cache.h"
#include "dgpc/detail/indexed_heap.h"
#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"

namespace dgpc {

/// Shortest edge-path distances from a vertex along the mesh's face edges: the
/// plain Dijkstra that bounds DGPC from above (r <= graph distance) and serves
/// as the speed floor in benchmarks. Same sparse layout as PolarCoordinates.
struct GraphDistances {
  std::vector<int> vertices;     // reached vertex indices, sorted
  std::vector<double> distance;  // one per entry of `vertices`
  std::int64_t popped = 0;       // heap pops that expanded a node
};

/// Reusable like GeodesicPolarSolver: resets only what the last query touched.
class GraphDistanceSolver {
 public:
  explicit GraphDistanceSolver(const Mesh& mesh);

  /// \throws InvalidInput if `source_vertex` is out of range or max_distance <= 0.
  GraphDistances compute(int source_vertex, double max_distance = kInfinity);

 private:
  const Mesh& mesh_;
  std::vector<double> distance_;
  std::vector<int> touched_;
  std::vector<char> mark_;
  detail::IndexedHeap heap_;
  detail::FanCache fans_;
};

}  // namespace dgpc
