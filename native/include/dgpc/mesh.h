#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace dgpc {

namespace detail {
/// Internal (not API): a face that is not convex in its best-fit plane, split
/// there into convex pieces by diagonals between its own corners. Corners are
/// the face's positions 0..size-1 in the caller's order; pieces keep that order.
/// The split is the propagation's view only: results stay per caller's face.
struct FaceSplit {
  std::vector<int> piece_offsets;  // piece p: piece_corners[piece_offsets[p], piece_offsets[p+1])
  std::vector<int> piece_corners;
  std::vector<int> corner_piece_offsets;  // (size+1): the pieces that hold corner k
  std::vector<int> corner_pieces;
  std::vector<int> sight_offsets;  // (size+1): the corners that corner k sees inside the face
  std::vector<int> sight_corners;  // and shares no piece with, in increasing order
};
}  // namespace detail

/// How `Mesh` treats the defects that real scans and game assets carry.
struct MeshOptions {
  bool strict = false;  // throw InvalidInput on the first tolerated defect instead
};

/// What the constructor found and handled. All zero for a clean manifold,
/// consistently oriented mesh.
struct MeshDefects {
  int nonmanifold_edges = 0;  // edges shared by more than two faces; cut for every face on them
  int split_vertices = 0;     // vertices whose faces form several fans (bow-ties); split per fan
  int flipped_faces = 0;      // faces whose orientation disagreed with their neighbours
  int orientation_cuts = 0;   // edges cut because their piece is not orientable
  int coincident_vertices = 0;  // vertices (of faces) at exactly the position of a lower-index one
  int zero_length_edges = 0;    // edges whose two vertices coincide
  int duplicate_faces = 0;      // faces with the vertex cycle of a lower-index face (either direction); dropped

  bool any() const {
    return nonmanifold_edges + split_vertices + flipped_faces + orientation_cuts + coincident_vertices +
               zero_length_edges + duplicate_faces > 0;
  }
};

/// An indexed polygon mesh with its adjacency, validated once at construction.
///
/// Input is Blender's layout: `positions` (n,3), `face_offsets` (F+1,) with
/// face f spanning corners [face_offsets[f], face_offsets[f+1]), and
/// `face_vertices` (corners,). Faces have any size >= 3, mixed freely. The
/// caller's face and vertex order is never changed.
///
/// Internally the faces around each vertex are grouped into *fans*: maximal
/// runs of faces joined by manifold, consistently oriented edges. Every fan is
/// one *node* of the propagation graph. Node v (v < n_vertices()) is the fan of
/// vertex v that contains its lowest-index face; extra fans of split vertices
/// get nodes n_vertices() and up. On a clean mesh nodes and vertices coincide.
///
/// A face that is not convex in its best-fit plane is split there into convex
/// pieces for the distance update only (`face_split`); faces stay as given.
///
/// Orientation is made consistent per connected piece; `is_flipped(f)` tells
/// whether face f runs against its piece's internal orientation. The piece takes
/// the orientation of its lowest-index face.
///
/// An exact duplicate of a face (the same vertex cycle, in either direction) is
/// dropped from the adjacency: only the lowest-index copy joins edges and fans,
/// so the copies do not cut each other's edges. The dropped face keeps its index
/// and corners (as a face source, in UVs), its corners on the kept copy's nodes.
///
/// \throws InvalidInput naming the face or vertex for: offsets that are not a
///   valid CSR layout, a face with fewer than 3 vertices, a vertex index out of
///   range, a vertex repeated within a face, a non-finite coordinate or one
///   beyond 1e60 (small coordinates have no bound: see scale()). With `options.strict`, also for each tolerated defect, naming
///   the edge or vertex.
class Mesh {
 public:
  Mesh(std::vector<glm::dvec3> positions, std::vector<int> face_offsets,
       std::vector<int> face_vertices, const MeshOptions& options = {});

  // === Input, as given
  int n_vertices() const { return static_cast<int>(positions_.size()); }
  int n_faces() const { return static_cast<int>(face_offsets_.size()) - 1; }
  int n_corners() const { return static_cast<int>(face_vertices_.size()); }
  const glm::dvec3& position(int v) const { return positions_[v]; }
  const std::vector<glm::dvec3>& positions() const { return positions_; }
  int face_begin(int f) const { return face_offsets_[f]; }
  int face_end(int f) const { return face_offsets_[f + 1]; }
  int face_size(int f) const { return face_offsets_[f + 1] - face_offsets_[f]; }
  int corner_vertex(int c) const { return face_vertices_[c]; }

  // === Corners (caller's order)
  int corner_face(int c) const { return corner_face_[c]; }
  int next_corner(int c) const {
    return c + 1 < face_offsets_[corner_face_[c] + 1] ? c + 1 : face_offsets_[corner_face_[c]];
  }
  int prev_corner(int c) const {
    return c > face_offsets_[corner_face_[c]] ? c - 1 : face_offsets_[corner_face_[c] + 1] - 1;
  }
  /// The corner of another face that holds the same undirected edge as the edge
  /// from corner c to next_corner(c), or -1 on a boundary or a cut edge.
  int edge_twin(int c) const { return edge_twin_[c]; }
  /// Corners of vertex v, in increasing corner (and so face) order.
  const int* vertex_corners_begin(int v) const { return vertex_corners_.data() + vertex_corner_offsets_[v]; }
  const int* vertex_corners_end(int v) const { return vertex_corners_.data() + vertex_corner_offsets_[v + 1]; }

  // === Orientation
  bool is_flipped(int f) const { return flipped_[f] != 0; }

  // === Nodes (vertex fans)
  int n_nodes() const { return static_cast<int>(node_vertex_.size()); }
  int corner_node(int c) const { return corner_node_[c]; }
  int node_vertex(int node) const { return node_vertex_[node]; }
  const glm::dvec3& node_position(int node) const {
    return positions_[node < n_vertices() ? node : node_vertex_[node]];  // nodes past the vertices: split fans
  }

  // === Internal units: the positions times scale(), a power of two that brings
  // the largest coordinate into [0.5, 1) when it lies outside [2^-64, 2^64] (and
  // is 1 otherwise). Exact, so that results are scale invariant: the solvers
  // compute in these units, where no product of lengths under- or overflows.
  double scale() const { return scale_; }
  const glm::dvec3& internal_position(int v) const { return scaled_.empty() ? positions_[v] : scaled_[v]; }
  const glm::dvec3& internal_node_position(int node) const {
    return internal_position(node < n_vertices() ? node : node_vertex_[node]);
  }
  /// face_normal(f) in internal units.
  glm::dvec3 internal_face_normal(int f) const;
  /// The fan's corners, counter-clockwise in the internal orientation. An open
  /// fan starts at the corner whose clockwise side is a boundary.
  const int* node_corners_begin(int node) const { return node_corners_.data() + node_corner_offsets_[node]; }
  const int* node_corners_end(int node) const { return node_corners_.data() + node_corner_offsets_[node + 1]; }
  int node_degree(int node) const { return node_corner_offsets_[node + 1] - node_corner_offsets_[node]; }
  /// Length of the node's longest face edge.
  double node_max_edge(int node) const { return node_max_edge_[node]; }
  /// True when the fan is open: a boundary vertex, or one next to a cut.
  bool node_is_boundary(int node) const { return node_boundary_[node] != 0; }

  const MeshDefects& defects() const { return defects_; }
  /// The kept copy of face f if f is a dropped duplicate, else -1.
  int duplicate_of(int f) const { return duplicate_of_.empty() ? -1 : duplicate_of_[f]; }

  /// Newell normal of face f, unnormalised, in the internal orientation
  /// (its length is twice the area for planar faces).
  glm::dvec3 face_normal(int f) const;

  // === Moving vertices (topology unchanged)
  /// Moves vertex indices[k] to positions[k] (a later entry wins for a repeated
  /// index) and refreshes only what depends on them: the longest-edge lengths of
  /// the nodes around them here; the fan records of solvers and the cells of
  /// SurfaceLocators built on this mesh on their next query. Costs what it touches.
  /// \throws InvalidInput naming the entry for: sizes that differ, an index out of
  ///   range, a non-finite coordinate or one beyond 1e60. Nothing moves then.
  void update_positions(const std::vector<int>& indices, const std::vector<glm::dvec3>& positions);
  /// Grows by one per vertex moved by update_positions; caches compare it with theirs.
  std::uint64_t geometry_revision() const { return moved_base_ + moved_log_.size(); }
  /// Appends the vertices moved after revision `since` to `out` (with repeats).
  /// False when those are no longer recorded: the caller must refresh everything.
  bool moved_since(std::uint64_t since, std::vector<int>& out) const;
  /// Internal: the convex split of face f, or null for a convex face (and for a
  /// degenerate or self-intersecting one, which keeps straight chords).
  const detail::FaceSplit* face_split(int f) const {
    return face_split_index_.empty() || face_split_index_[f] < 0 ? nullptr : &face_splits_[face_split_index_[f]];
  }

 private:
  void validate_input() const;
  void choose_scale();
  void build_corner_tables();
  void find_coincident_vertices(const MeshOptions& options);
  void find_duplicate_faces(const MeshOptions& options);
  void attach_duplicates();
  void match_edges(const MeshOptions& options);
  void orient_pieces(const MeshOptions& options);
  void build_fans(const MeshOptions& options);
  void measure_nodes();
  void split_nonconvex_faces(bool dropped_duplicates);  // the dropped duplicates' faces, or all others
  bool clearly_convex(int f) const;

  std::vector<glm::dvec3> positions_;
  std::vector<int> face_offsets_;
  std::vector<int> face_vertices_;

  std::vector<int> corner_face_;
  std::vector<int> vertex_corner_offsets_;
  std::vector<int> vertex_corners_;
  std::vector<int> edge_twin_;
  std::vector<std::uint8_t> flipped_;

  std::vector<int> corner_node_;
  std::vector<int> node_vertex_;
  std::vector<int> node_corner_offsets_;
  std::vector<int> node_corners_;
  std::vector<std::uint8_t> node_boundary_;
  std::vector<double> node_max_edge_;
  std::vector<int> face_split_index_;  // per face: index into face_splits_, or -1; empty when none is split
  std::vector<detail::FaceSplit> face_splits_;
  std::vector<int> duplicate_of_;  // per face, the kept copy or -1; empty when there are no duplicates
  double scale_ = 1.0;
  std::vector<glm::dvec3> scaled_;  // positions in internal units; empty when scale_ == 1

  MeshDefects defects_;

  std::vector<int> moved_log_;      // vertices moved by update_positions, oldest first
  std::uint64_t moved_base_ = 0;    // revision of moved_log_[0]
};

}  // namespace dgpc
