// Mesh::update_positions: moving vertices without rebuilding the mesh (kept apart
// from mesh.cpp's construction code).
#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "dgpc/mesh.h"
#include "polygon.h"

namespace dgpc {

// Mesh::update_positions keeps everything the constructor derives from positions
// current for the faces at the moved vertices: node lengths and convex splits here;
// caches built on the mesh follow through the moved-vertex log.
void Mesh::update_positions(const std::vector<int>& indices, const std::vector<glm::dvec3>& positions) {
  if (indices.size() != positions.size())
    throw InvalidInput("update_positions: " + std::to_string(indices.size()) + " indices but " +
                       std::to_string(positions.size()) + " positions");
  // === Validate everything first, so that a bad entry moves nothing.
  for (size_t k = 0; k < indices.size(); ++k) {
    const int v = indices[k];
    if (v < 0 || v >= n_vertices())
      throw InvalidInput("update_positions: entry " + std::to_string(k) + ": vertex " + std::to_string(v) +
                         " is out of range [0, " + std::to_string(n_vertices()) + ")");
    for (int a = 0; a < 3; ++a)
      if (!(std::abs(positions[k][a]) <= 1e60))
        throw InvalidInput("update_positions: entry " + std::to_string(k) + " (vertex " + std::to_string(v) +
                           ") has a non-finite coordinate or one beyond 1e60");
  }
  for (size_t k = 0; k < indices.size(); ++k) positions_[indices[k]] = positions[k];

  // === Internal units (Mesh::scale()): the moved vertices take the mesh's
  // scale. A move that takes a coordinate beyond 2^64 in internal units (where
  // the constructor would have scaled) makes the mesh choose its scale again
  // from all positions, and every cache refresh (below).
  bool rescale = false;
  for (const glm::dvec3& p : positions)
    rescale = rescale || std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) * scale_ > 0x1p64;
  if (rescale) {
    scale_ = 1.0;
    scaled_.clear();
    choose_scale();
    measure_nodes();  // as a rebuild would, in the new units
  } else if (!scaled_.empty()) {
    for (const int v : indices) scaled_[v] = positions_[v] * scale_;
  }

  // === Longest edge of every node on a moved vertex's faces (a superset of the
  // nodes with an edge to it), each measured once, again from its own fan.
  std::vector<int> nodes;
  for (const int v : indices)
    for (const int* c = vertex_corners_begin(v); c < vertex_corners_end(v); ++c) {
      const int f = corner_face_[*c];
      for (int w = face_offsets_[f]; w < face_offsets_[f + 1]; ++w) nodes.push_back(corner_node_[w]);
    }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  for (const int node : nodes) {
    double longest = 0.0;
    for (int k = node_corner_offsets_[node]; k < node_corner_offsets_[node + 1]; ++k) {
      const int u = node_corners_[k];
      // As measure_nodes: internal units, then the caller's.
      const glm::dvec3& p = internal_position(face_vertices_[u]);
      longest = std::max({longest, glm::length(internal_position(face_vertices_[next_corner(u)]) - p),
                          glm::length(internal_position(face_vertices_[prev_corner(u)]) - p)});
    }
    node_max_edge_[node] = longest / scale_;
  }

  // === Convex splits of the polygons at the moved vertices (split_nonconvex_faces,
  // face by face): a move can make a face non-convex, or convex again.
  std::vector<int> polygons;
  for (const int v : indices)
    for (const int* c = vertex_corners_begin(v); c < vertex_corners_end(v); ++c)
      if (face_size(corner_face_[*c]) >= 4) polygons.push_back(corner_face_[*c]);
  std::sort(polygons.begin(), polygons.end());
  polygons.erase(std::unique(polygons.begin(), polygons.end()), polygons.end());
  std::vector<glm::dvec2> flat;
  for (const int f : polygons) {
    const detail::PolygonFrame frame = detail::polygon_frame_ccw(*this, f);
    detail::FaceSplit split;
    bool is_split = false;
    if (!frame.degenerate()) {
      flat.clear();
      for (int c = face_begin(f); c < face_end(f); ++c)
        flat.push_back(frame.flat(internal_position(face_vertices_[c])));
      is_split = detail::split_polygon(flat, split);
    }
    if (!is_split) {
      if (!face_split_index_.empty()) face_split_index_[f] = -1;  // its old record, if any, is left unused
      continue;
    }
    if (face_split_index_.empty()) face_split_index_.assign(n_faces(), -1);
    if (face_split_index_[f] >= 0) {
      face_splits_[face_split_index_[f]] = std::move(split);
    } else {
      face_split_index_[f] = static_cast<int>(face_splits_.size());
      face_splits_.push_back(std::move(split));
    }
  }

  // === The log caches read. It is dropped when it would outgrow the mesh; a
  // cache that has not caught up by then refreshes everything once.
  const size_t cap = std::max<size_t>(size_t{1} << 16, static_cast<size_t>(n_vertices()));
  if (rescale) {  // every internal position changed: everyone refreshes
    moved_base_ += moved_log_.size() + indices.size();
    moved_log_.clear();
    return;
  }
  if (moved_log_.size() + indices.size() > cap) {
    moved_base_ += moved_log_.size();
    moved_log_.clear();
  }
  if (indices.size() > cap) {
    moved_base_ += indices.size();  // too many to record: everyone refreshes
    return;
  }
  moved_log_.insert(moved_log_.end(), indices.begin(), indices.end());
}

bool Mesh::moved_since(std::uint64_t since, std::vector<int>& out) const {
  if (since < moved_base_ || since > geometry_revision()) return false;
  out.insert(out.end(), moved_log_.begin() + static_cast<std::ptrdiff_t>(since - moved_base_), moved_log_.end());
  return true;
}

}  // namespace dgpc
