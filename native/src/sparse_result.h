#pragma once
// Private: turning a query's touched nodes into the sparse per-vertex result.

#include <algorithm>
#include <utility>
#include <vector>

#include "dgpc/mesh.h"

namespace dgpc::detail {

/// (vertex, node) for every reached vertex, sorted by vertex; a split vertex
/// keeps its nearest fan. `distance(node)` gives a reached node's distance.
/// Dense queries scan the nodes in order instead of sorting, so a whole-mesh
/// query pays O(n), not O(n log n).
template <class Distance>
std::vector<std::pair<int, int>> nearest_node_per_vertex(const Mesh& mesh, const std::vector<int>& touched,
                                                         std::vector<char>& mark, const Distance& distance) {
  const int n = mesh.n_vertices();
  std::vector<std::pair<int, int>> primary, extra;
  primary.reserve(touched.size());
  if (touched.size() * 8 >= static_cast<size_t>(n)) {
    mark.assign(n, 0);
    for (const int node : touched) {
      if (node < n) mark[node] = 1;
      else extra.emplace_back(mesh.node_vertex(node), node);
    }
    for (int v = 0; v < n; ++v)
      if (mark[v]) primary.emplace_back(v, v);
  } else {
    for (const int node : touched) {
      if (node < n) primary.emplace_back(node, node);
      else extra.emplace_back(mesh.node_vertex(node), node);
    }
    std::sort(primary.begin(), primary.end());
  }
  if (extra.empty()) return primary;
  // Rare: fans of split vertices. Keep the nearest fan per vertex.
  std::vector<std::pair<int, int>> all = std::move(primary);
  all.insert(all.end(), extra.begin(), extra.end());
  std::sort(all.begin(), all.end(), [&](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && distance(a.second) < distance(b.second));
  });
  all.erase(std::unique(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
            all.end());
  return all;
}

}  // namespace dgpc::detail
