#include "dgpc/detail/fan_cache.h"

#include <algorithm>
#include <cstring>
#include <new>

#include <glm/geometric.hpp>

namespace dgpc::detail {

namespace {

constexpr size_t kLine = 64;

unsigned char* allocate_aligned(size_t bytes) {
  return static_cast<unsigned char*>(::operator new(bytes, std::align_val_t{kLine}));
}
void free_aligned(unsigned char* p) { ::operator delete(p, std::align_val_t{kLine}); }

}  // namespace

FanCache::~FanCache() {
  for (const Block& b : blocks_) free_aligned(b.data);
  for (const Block& b : large_) free_aligned(b.data);
}

unsigned char* FanCache::allocate(size_t bytes) {
  bytes = (bytes + kLine - 1) / kLine * kLine;
  live_ += bytes;
  if (bytes > kBlockBytes) {
    large_.push_back({allocate_aligned(bytes), bytes});
    return large_.back().data;
  }
  if (blocks_.empty() || used_ + bytes > kBlockBytes) {
    if (!blocks_.empty()) ++current_;
    if (current_ == blocks_.size()) {
      blocks_.reserve(blocks_.size() + 1);  // no leak if push_back throws
      blocks_.push_back({allocate_aligned(kBlockBytes), kBlockBytes});
    }
    used_ = 0;
  }
  unsigned char* p = blocks_[current_].data + used_;
  used_ += bytes;
  return p;
}

void FanCache::drop_all() {
  std::fill(entries_.begin(), entries_.end(), Entry{});
  for (const Block& b : large_) free_aligned(b.data);
  large_.clear();
  current_ = 0;
  used_ = 0;
  live_ = 0;
  stale_ = 0;
}

void FanCache::build(int node, Entry& e) {
  const Mesh& m = mesh_;
  triangles_.clear();
  quads_.clear();
  polygons_.clear();
  const glm::dvec3& p = m.internal_node_position(node);
  for (const int* it = m.node_corners_begin(node); it < m.node_corners_end(node); ++it) {
    const int c = *it;
    const int f = m.corner_face(c);
    const bool flip = m.is_flipped(f);
    auto onext = [&](int w) { return flip ? m.prev_corner(w) : m.next_corner(w); };
    if (m.face_size(f) == 3) {
      const int cn = onext(c), cp = onext(cn);
      const glm::dvec3& pa = m.internal_position(m.corner_vertex(cn));
      const glm::dvec3& pb = m.internal_position(m.corner_vertex(cp));
      const glm::dvec3 a = pa - p, b = pb - p;
      // The far edge from the positions, not as (b - p) - (a - p): far from p
      // those differences have lost the low bits (cancellation).
      triangles_.push_back(FanTriangle{m.corner_node(cn), m.corner_node(cp), glm::length(a), glm::length(b),
                                       glm::length(pb - pa), glm::length(glm::cross(a, b)), glm::dot(a, b)});
      continue;
    }
    if (const FaceSplit* split = m.face_split(f)) {
      build_split(c, *split, flip);
      continue;
    }
    if (m.face_size(f) == 4) {
      const int ca = onext(c), cb = onext(ca), cc = onext(cb);
      const glm::dvec3& pa = m.internal_position(m.corner_vertex(ca));
      const glm::dvec3& pb = m.internal_position(m.corner_vertex(cb));
      const glm::dvec3& pd = m.internal_position(m.corner_vertex(cc));
      const glm::dvec3 a = pa - p, b = pb - p, d = pd - p;
      quads_.push_back(FanQuad{m.corner_node(ca), m.corner_node(cb), m.corner_node(cc), glm::length(a),
                               glm::length(b), glm::length(d), glm::length(pb - pa), glm::length(pd - pb),
                               glm::length(pd - pa), glm::dot(a, b), glm::length(glm::cross(a, b)), glm::dot(d, b),
                               glm::length(glm::cross(d, b)), glm::dot(a, d), glm::length(glm::cross(a, d))});
      continue;
    }
    polygons_.push_back(m.face_size(f) - 1);
    for (int w = onext(c); w != c; w = onext(w)) polygons_.push_back(m.corner_node(w));
  }
  Entry built;
  built.quad_count = static_cast<int>(quads_.size());
  built.tri_count = static_cast<int>(triangles_.size());
  built.poly_count = static_cast<int>(polygons_.size());
  unsigned char* run = allocate(record_bytes(built));
  unsigned char* at = run;
  const size_t quad_bytes = sizeof(FanQuad) * quads_.size(), tri_bytes = sizeof(FanTriangle) * triangles_.size();
  if (quad_bytes) std::memcpy(at, quads_.data(), quad_bytes);
  at += quad_bytes;
  if (tri_bytes) std::memcpy(at, triangles_.data(), tri_bytes);
  at += tri_bytes;
  if (!polygons_.empty()) std::memcpy(at, polygons_.data(), sizeof(int) * polygons_.size());
  built.run = run;
  e = built;
}

// A moved vertex changes the records of every node on its faces. Dropped records
// stay in the blocks until they outnumber the live ones; then all are dropped
// and rebuilt lazily (in the same blocks), so the blocks stay within twice what is in use.
void FanCache::sync_moved() {
  const Mesh& m = mesh_;
  moved_scratch_.clear();
  bool dropped_all = !m.moved_since(revision_, moved_scratch_);
  if (!dropped_all) {
    for (const int v : moved_scratch_)
      for (const int* c = m.vertex_corners_begin(v); c < m.vertex_corners_end(v); ++c) {
        const int f = m.corner_face(*c);
        for (int w = m.face_begin(f); w < m.face_end(f); ++w) {
          Entry& e = entries_[m.corner_node(w)];
          if (!e.run) continue;
          stale_ += (record_bytes(e) + 63) / 64 * 64;  // as allocate() pads it
          e = Entry{};
        }
      }
    dropped_all = stale_ > kBlockBytes && 2 * stale_ > live_;
  }
  if (dropped_all) drop_all();
  revision_ = m.geometry_revision();
}

// A split face's record (fan_cache.h): its pieces and sight lines at corner c.
__attribute__((noinline)) void FanCache::build_split(int c, const FaceSplit& split, bool flip) {
  const Mesh& m = mesh_;
  const int f = m.corner_face(c), begin = m.face_begin(f), size = m.face_size(f);
  const int k = c - begin;
  auto node_of = [&](int local) { return m.corner_node(begin + local); };
  const size_t head = polygons_.size();
  polygons_.push_back(0);  // -L, filled in below
  polygons_.push_back(node_of(flip ? (k + size - 1) % size : (k + 1) % size));
  polygons_.push_back(node_of(flip ? (k + 1) % size : (k + size - 1) % size));
  const size_t count_at = polygons_.size();
  polygons_.push_back(0);
  for (int u = split.corner_piece_offsets[k]; u < split.corner_piece_offsets[k + 1]; ++u) {
    const int p = split.corner_pieces[u];
    const int* pc = split.piece_corners.data() + split.piece_offsets[p];
    const int pm = split.piece_offsets[p + 1] - split.piece_offsets[p];
    const int t = static_cast<int>(std::find(pc, pc + pm, k) - pc);
    ++polygons_[count_at];
    polygons_.push_back(pm - 1);
    for (int s = 1; s < pm; ++s) polygons_.push_back(node_of(pc[flip ? (t + pm - s) % pm : (t + s) % pm]));
  }
  polygons_.push_back(split.sight_offsets[k + 1] - split.sight_offsets[k]);
  for (int s = split.sight_offsets[k]; s < split.sight_offsets[k + 1]; ++s)
    polygons_.push_back(node_of(split.sight_corners[s]));
  polygons_[head] = -static_cast<int>(polygons_.size() - head - 1);
}

}  // namespace dgpc::detail
