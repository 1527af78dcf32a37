#pragma once
// Private: turning a query's touched nodes into the sparse per-vertex result.

#include <algorithm>
#include <utility>
#include <vector>

#include "dgpc/mesh.h"

namespace dgpc::detail {

/// Sorts non-negative ints below `bound` in place: LSD radix sort by 11-bit
/// digits, O(size) per digit and no comparisons, so that sorting a local
/// query's few thousand indices does not cost a comparison sort's log factor.
/// Small inputs go to std::sort.
inline void sort_indices(std::vector<int>& values, int bound) {
  if (values.size() < 256) {
    std::sort(values.begin(), values.end());
    return;
  }
  constexpr int kBits = 11, kBuckets = 1 << kBits;
  std::vector<int> scratch(values.size());
  for (int shift = 0; shift < 31 && (bound - 1) >> shift > 0; shift += kBits) {
    int count[kBuckets + 1] = {};
    for (const int v : values) ++count[((v >> shift) & (kBuckets - 1)) + 1];
    for (int b = 0; b < kBuckets; ++b) count[b + 1] += count[b];
    for (const int v : values) scratch[count[(v >> shift) & (kBuckets - 1)]++] = v;
    values.swap(scratch);
  }
}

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
    std::vector<int> vertices;
    vertices.reserve(touched.size());
    for (const int node : touched) {
      if (node < n) vertices.push_back(node);
      else extra.emplace_back(mesh.node_vertex(node), node);
    }
    sort_indices(vertices, n);
    for (const int v : vertices) primary.emplace_back(v, v);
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
