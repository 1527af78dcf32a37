#include "dgpc/graph_distance.h"

#include <algorithm>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"

namespace dgpc {

namespace {
struct HeapGreater {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    return a.distance > b.distance;
  }
};
}  // namespace

GraphDistanceSolver::GraphDistanceSolver(const Mesh& mesh) : mesh_(mesh), distance_(mesh.n_nodes(), kInfinity) {}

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
  heap_.push_back({0.0, source_vertex});
  const Mesh& m = mesh_;
  // Edges of the fan: each corner contributes its two face edges at the node.
  auto relax = [&](int i, double candidate) {
    if (candidate < distance_[i]) {
      if (distance_[i] == kInfinity) touched_.push_back(i);
      distance_[i] = candidate;
      if (candidate < max_distance) {
        heap_.push_back({candidate, i});
        std::push_heap(heap_.begin(), heap_.end(), HeapGreater{});
      }
    }
  };
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), HeapGreater{});
    const HeapEntry top = heap_.back();
    heap_.pop_back();
    const int j = top.node;
    if (top.distance != distance_[j]) continue;
    ++result.popped;
    const glm::dvec3& pj = m.node_position(j);
    for (const int* it = m.node_corners_begin(j); it < m.node_corners_end(j); ++it) {
      const int kn = m.corner_node(m.next_corner(*it));
      const int kp = m.corner_node(m.prev_corner(*it));
      relax(kn, top.distance + glm::length(m.node_position(kn) - pj));
      relax(kp, top.distance + glm::length(m.node_position(kp) - pj));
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
