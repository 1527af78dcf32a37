#include "dgpc/graph_distance.h"

#include <algorithm>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "sparse_result.h"

namespace dgpc {

GraphDistanceSolver::GraphDistanceSolver(const Mesh& mesh)
    : mesh_(mesh), distance_(mesh.n_nodes(), kInfinity), fans_(mesh) {
  heap_.resize(mesh.n_nodes());
}

GraphDistances GraphDistanceSolver::compute(int source_vertex, double max_distance) {
  if (source_vertex < 0 || source_vertex >= mesh_.n_vertices())
    throw InvalidInput("source vertex " + std::to_string(source_vertex) + " is out of range for " +
                       std::to_string(mesh_.n_vertices()) + " vertices");
  if (!(max_distance > 0.0)) throw InvalidInput("max_distance must be > 0");
  fans_.sync();  // vertices moved by Mesh::update_positions
  const double limit = max_distance * mesh_.scale();  // fan lengths are in internal units
  for (const int node : touched_) distance_[node] = kInfinity;
  touched_.clear();
  heap_.clear();

  GraphDistances result;
  distance_[source_vertex] = 0.0;
  touched_.push_back(source_vertex);
  heap_.push_or_decrease(source_vertex, 0.0);
  const Mesh& m = mesh_;
  while (!heap_.empty()) {
    const int j = heap_.pop();
    ++result.popped;
    const double uj = distance_[j];
    if (!heap_.empty()) fans_.prefetch(heap_.top());  // as the DGPC solver does
    detail::for_each_edge(m, j, fans_.get(j), [&](int i, double length) {
      const double candidate = uj + length;
      if (candidate < distance_[i]) {
        if (distance_[i] == kInfinity) touched_.push_back(i);
        distance_[i] = candidate;
        if (candidate < limit) heap_.push_or_decrease(i, candidate);
      }
    });
  }

  const auto order = detail::nearest_node_per_vertex(m, touched_, mark_, [&](int node) { return distance_[node]; });
  result.vertices.reserve(order.size());
  result.distance.reserve(order.size());
  for (const auto& [vertex, node] : order) {
    result.vertices.push_back(vertex);
    result.distance.push_back(distance_[node] / m.scale());
  }
  return result;
}

}  // namespace dgpc
