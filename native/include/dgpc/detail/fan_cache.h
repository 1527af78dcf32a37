#pragma once
// Internal (not API): each node's fan laid out for the propagation's inner loop,
// built the first time a solver expands that node and kept for later queries.
// On large meshes the inner loop is bound by memory latency, so a popped node's
// triangles, with their lengths and area, are one contiguous run: no positions
// or square roots are read for them afterwards. Building lazily keeps the Mesh
// cheap to construct and a local query's cost proportional to what it touches.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>

#include "dgpc/mesh.h"

namespace dgpc::detail {

/// One triangle of a node's fan.
struct FanTriangle {
  int next, prev;    // the other two nodes, counter-clockwise (internal) after this one
  double to_next;    // |node - next|
  double to_prev;    // |node - prev|
  double next_prev;  // |next - prev|
  double area2;      // twice the area
  double dot;        // (next - node) . (prev - node)
};

/// One quad (node, a, b, c) of a node's fan, counter-clockwise (internal), with
/// the lengths and products of its four updates (Section 4.2): b from both face
/// edges at the node, a from the edge to c and c from the edge to a. Quads are
/// common enough (Blender meshes) to get records of their own, like triangles.
struct FanQuad {
  int a, b, c;
  double l_a, l_b, l_c;           // |node - a|, |node - b|, |node - c|
  double l_ab, l_bc, l_ac;        // the two far edges and the chord
  double dot_ab, cross_ab;        // (a - node) . (b - node), |(a - node) x (b - node)|
  double dot_cb, cross_cb;
  double dot_ac, cross_ac;
};

class FanCache {
 public:
  explicit FanCache(const Mesh& mesh)
      : mesh_(mesh), entries_(mesh.n_nodes()), revision_(mesh.geometry_revision()) {}
  FanCache(const FanCache&) = delete;             // entries point into this cache's blocks
  FanCache& operator=(const FanCache&) = delete;
  FanCache(FanCache&&) = default;                 // the blocks move, the pointers stay valid
  ~FanCache();

  /// Drops the records of nodes whose faces moved since the last call
  /// (Mesh::update_positions); call at the start of each query.
  void sync() {
    if (revision_ != mesh_.geometry_revision()) sync_moved();
  }

  struct Span {
    const FanTriangle* tri_begin;
    const FanTriangle* tri_end;
    const FanQuad* quad_begin;
    const FanQuad* quad_end;
    const int* poly_begin;  // larger faces: [count of other nodes, those nodes counter-clockwise after this one];
    const int* poly_end;    // split (non-convex) faces: a negative first entry, see is_split_record below
  };

  /// The node's fan, built on first use. Pointers stay valid until the records
  /// are dropped (sync after Mesh::update_positions).
  Span get(int node) {
    Entry& e = entries_[node];
    if (!e.run) build(node, e);
    const FanQuad* q = reinterpret_cast<const FanQuad*>(e.run);
    const FanTriangle* t = reinterpret_cast<const FanTriangle*>(q + e.quad_count);
    const int* r = reinterpret_cast<const int*>(t + e.tri_count);
    return {t, t + e.tri_count, q, q + e.quad_count, r, r + e.poly_count};
  }

  /// Start loading where a node's fan is recorded (a hint only).
  void prefetch_entry(int node) const { __builtin_prefetch(&entries_[node]); }

  /// Start loading a node's fan if it is already built (a hint only): its first
  /// 11 cache lines, which hold four quads or six triangles.
  void prefetch(int node) const {
    const Entry& e = entries_[node];
    if (!e.run) return;
    const size_t lines = std::min<size_t>(11, (record_bytes(e) + 63) / 64);
    for (size_t line = 0; line < lines; ++line) __builtin_prefetch(e.run + 64 * line);
  }

 private:
  // A node's records are one run in a block: its quads, then its triangles, then
  // its polygon entries, starting on a cache line.
  struct Entry {
    const unsigned char* run = nullptr;  // null: not built
    int quad_count = 0;
    int tri_count = 0;
    int poly_count = 0;
  };
  // Blocks of kBlockBytes are kept when all records are dropped and filled again;
  // a run longer than a block (a node of very high valence) gets a block of its own.
  struct Block {
    unsigned char* data = nullptr;
    size_t bytes = 0;
  };
  static constexpr size_t kBlockBytes = size_t{2} << 20;

  static size_t record_bytes(const Entry& e) {
    return sizeof(FanQuad) * static_cast<size_t>(e.quad_count) + sizeof(FanTriangle) * static_cast<size_t>(e.tri_count) +
           sizeof(int) * static_cast<size_t>(e.poly_count);
  }
  void build(int node, Entry& e);
  void sync_moved();
  void build_split(int c, const FaceSplit& split, bool flip);
  unsigned char* allocate(size_t bytes);
  void drop_all();

  const Mesh& mesh_;
  std::vector<Entry> entries_;
  std::vector<Block> blocks_;      // blocks_[0 .. current_] hold records; later ones are spare
  std::vector<Block> large_;       // runs longer than a block
  size_t current_ = 0;             // block being filled (when blocks_ is not empty)
  size_t used_ = 0;                // bytes used in it
  size_t live_ = 0;                // bytes of records since the last drop_all
  size_t stale_ = 0;               // bytes of dropped records still in the blocks
  std::uint64_t revision_ = 0;     // mesh geometry the records describe
  std::vector<int> moved_scratch_;
  // One node's records while it is built, before they are copied into its run.
  std::vector<FanTriangle> triangles_;
  std::vector<FanQuad> quads_;
  std::vector<int> polygons_;
};

/// A face split into convex pieces (Mesh::face_split) takes one record in the
/// polygon run, told apart by its negative first entry:
///   [-L, next, prev, n_pieces, {m, m nodes} x n_pieces, n_sight, n_sight nodes]
/// with L the count of entries after the first. `next` and `prev` are the
/// node's face-edge neighbours; each piece holding the node lists its other
/// nodes counter-clockwise after it (a convex polygon, updated per piece edge);
/// the sight nodes are the face's corners the node sees inside the face but
/// shares no piece with (updated along the straight segment).
inline bool is_split_record(const int* r) { return *r < 0; }
inline const int* next_record(const int* r) { return r + 1 + (*r < 0 ? -*r : *r); }

/// Calls f(neighbour, length) for each face edge at `node`: both edges of each
/// triangle and quad (lengths from the records) and the two edges of each larger
/// polygon or split face (measured). An edge between two faces is visited once per face.
/// Lengths are in the mesh's internal units (Mesh::scale()).
template <class F>
void for_each_edge(const Mesh& mesh, int node, const FanCache::Span& fan, F&& f) {
  for (const FanTriangle* t = fan.tri_begin; t < fan.tri_end; ++t) {
    f(t->next, t->to_next);
    f(t->prev, t->to_prev);
  }
  for (const FanQuad* q = fan.quad_begin; q < fan.quad_end; ++q) {
    f(q->a, q->l_a);
    f(q->c, q->l_c);
  }
  const glm::dvec3& p = mesh.internal_node_position(node);
  for (const int* r = fan.poly_begin; r < fan.poly_end; r = next_record(r))
    for (const int i : {r[1], is_split_record(r) ? r[2] : r[*r]})
      f(i, glm::length(mesh.internal_node_position(i) - p));
}

}  // namespace dgpc::detail
