#include "dgpc/graph_distance.h"

#include <algorithm>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"

namespace dgpc {

GraphDistanceSolver::GraphDistanceSolver(const Mesh& mesh) : mesh_(mesh), distance_(mesh.n_nodes(), kInfinity) {
  heap_.resize(mesh.n_nodes());
}

GraphDistances GraphDistanceSolver::compute(int source_vertex, double max_distance) {
  if (source_vertex < 0 || source_vertex >= mesh_.n_vertices())
    throw InvalidInput("source vertex " + std::to_string(source_vertex) + " is out of range for " +
                       std::to_string(mesh_.n_vertices()) + " vertices");
  if (!(max_distance > 0.0)) throw InvalidInput("max_distance must be > 0");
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
    const glm::dvec3& pj = m.node_position(j);
    // A node's face edges: the first and last entries of each face's ring run.
    for (const int* r = m.node_ring_begin(j); r < m.node_ring_end(j); r += *r + 1) {
      for (const int i : {r[1], r[*r]}) {
        const double candidate = uj + glm::length(m.node_position(i) - pj);
        if (candidate < distance_[i]) {
          if (distance_[i] == kInfinity) touched_.push_back(i);
          distance_[i] = candidate;
          if (candidate < max_distance) heap_.push_or_decrease(i, candidate);
        }
      }
    }
  }

  std::vector<std::pair<int, double>> order;
  order.reserve(touched_.size());
  for (const int node : touched_) order.emplace_back(m.node_vertex(node), distance_[node]);
  std::sort(order.begin(), order.end());
  for (size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && order[k].first == order[k - 1].first) continue;  // split vertex: nearest fan
    result.vertices.push_back(order[k].first);
    result.distance.push_back(order[k].second);
  }
  return result;
}

}  // namespace dgpc
