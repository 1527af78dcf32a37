#include "dgpc/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "polygon.h"

namespace dgpc {

namespace {

// The distance update forms fourth powers of lengths (Heron's product); beyond
// this they would overflow double arithmetic. Nothing sensible lives there.
constexpr double kMaxCoordinate = 1e60;

std::string edge_name(int a, int b) {
  return "(" + std::to_string(std::min(a, b)) + ", " + std::to_string(std::max(a, b)) + ")";
}

// Counting sort of `count` items into buckets given by `key(i)` in [0, n_keys):
// offsets (n_keys+1) and items grouped by key, each group in increasing i.
template <class Key>
void bucket(int count, int n_keys, Key key, std::vector<int>& offsets, std::vector<int>& items) {
  offsets.assign(static_cast<size_t>(n_keys) + 1, 0);
  for (int i = 0; i < count; ++i) ++offsets[key(i) + 1];
  for (int k = 0; k < n_keys; ++k) offsets[k + 1] += offsets[k];
  items.resize(count);
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (int i = 0; i < count; ++i) items[fill[key(i)]++] = i;
}

// Meshes from this many corners on build in two threads (below, a thread costs
// more than it spares).
constexpr int kParallelCorners = 1 << 16;

// a() here and b() on another thread when `parallel` (else one after the other).
// An error of a() wins over one of b(), as it would in sequence.
template <class A, class B>
void in_parallel(bool parallel, A a, B b) {
  if (!parallel) {
    a();
    b();
    return;
  }
  std::exception_ptr b_error;
  std::thread thread;
  try {
    thread = std::thread([&] {
      try {
        b();
      } catch (...) {
        b_error = std::current_exception();
      }
    });
  } catch (const std::system_error&) {  // no thread to be had: in sequence
    a();
    b();
    return;
  }
  try {
    a();
  } catch (...) {
    thread.join();
    throw;
  }
  thread.join();
  if (b_error) std::rethrow_exception(b_error);
}

}  // namespace

Mesh::Mesh(std::vector<glm::dvec3> positions, std::vector<int> face_offsets,
           std::vector<int> face_vertices, const MeshOptions& options)
    : positions_(std::move(positions)),
      face_offsets_(std::move(face_offsets)),
      face_vertices_(std::move(face_vertices)) {
  validate_input();
  choose_scale();
  build_corner_tables();
  // Each of a pair reads what came before and writes only its own results, so on
  // large meshes the second runs on a thread of its own; errors come out as they
  // would one after the other (the first's first).
  const bool large = n_corners() >= kParallelCorners;
  in_parallel(large, [&] { find_coincident_vertices(options); }, [&] { find_duplicate_faces(options); });
  match_edges(options);
  orient_pieces(options);
  // The convex split reads positions and orientations; attach_duplicates sets the
  // orientation of dropped duplicates, whose split therefore waits for it.
  in_parallel(
      large, [&] { split_nonconvex_faces(false); },
      [&] {
        build_fans(options);
        attach_duplicates();
        measure_nodes();
      });
  split_nonconvex_faces(true);
}

namespace {

// Newell's method about the first vertex keeps the sums well conditioned.
glm::dvec3 newell(const std::vector<glm::dvec3>& positions, const std::vector<int>& face_vertices, int b, int e) {
  glm::dvec3 n(0.0);
  const glm::dvec3& o = positions[face_vertices[b]];
  for (int c = b; c < e; ++c) {
    const glm::dvec3 p = positions[face_vertices[c]] - o;
    const glm::dvec3 q = positions[face_vertices[c + 1 < e ? c + 1 : b]] - o;
    n += glm::dvec3(p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x);
  }
  return n;
}

}  // namespace

glm::dvec3 Mesh::face_normal(int f) const {
  const glm::dvec3 n = newell(positions_, face_vertices_, face_begin(f), face_end(f));
  return flipped_[f] ? -n : n;
}

glm::dvec3 Mesh::internal_face_normal(int f) const {
  const glm::dvec3 n = newell(scaled_.empty() ? positions_ : scaled_, face_vertices_, face_begin(f), face_end(f));
  return flipped_[f] ? -n : n;
}

// === Internal units (see scale()): a power of two, so scaling is exact.
void Mesh::choose_scale() {
  double largest = 0.0;
  for (const glm::dvec3& p : positions_)
    largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  if (largest == 0.0 || (largest >= 0x1p-64 && largest <= 0x1p64)) return;
  int exponent = 0;
  std::frexp(largest, &exponent);  // largest = m * 2^exponent, m in [0.5, 1)
  scale_ = std::ldexp(1.0, -exponent);
  scaled_.resize(positions_.size());
  for (size_t v = 0; v < positions_.size(); ++v) scaled_[v] = positions_[v] * scale_;
}

// === Validation: everything that would make the adjacency meaningless.
void Mesh::validate_input() const {
  const int n = n_vertices();
  for (int v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) {
      const double x = positions_[v][k];
      if (!std::isfinite(x))
        throw InvalidInput("vertex " + std::to_string(v) + " has a non-finite coordinate");
      if (std::abs(x) > kMaxCoordinate)
        throw InvalidInput("vertex " + std::to_string(v) + " has a coordinate beyond 1e60");
    }
  }
  if (face_offsets_.empty()) throw InvalidInput("face_offsets is empty; it needs n_faces + 1 entries");
  if (face_offsets_.front() != 0) throw InvalidInput("face_offsets[0] must be 0");
  if (face_offsets_.back() != n_corners())
    throw InvalidInput("face_offsets ends at " + std::to_string(face_offsets_.back()) +
                       " but face_vertices has " + std::to_string(n_corners()) + " entries");
  // Offsets first, so that nothing below reads past face_vertices.
  for (int f = 0; f < n_faces(); ++f) {
    const long long size = static_cast<long long>(face_offsets_[f + 1]) - face_offsets_[f];  // any two ints
    if (size < 3)
      throw InvalidInput("face " + std::to_string(f) + " has " + std::to_string(size) +
                         " vertices; a face needs at least 3");
    if (face_offsets_[f + 1] > n_corners())
      throw InvalidInput("face_offsets[" + std::to_string(f + 1) + "] = " + std::to_string(face_offsets_[f + 1]) +
                         " exceeds the " + std::to_string(n_corners()) + " entries of face_vertices");
  }
  std::vector<int> seen;
  for (int f = 0; f < n_faces(); ++f) {
    for (int c = face_offsets_[f]; c < face_offsets_[f + 1]; ++c) {
      const int v = face_vertices_[c];
      if (v < 0 || v >= n)
        throw InvalidInput("face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                           ", out of range for " + std::to_string(n) + " vertices");
    }
    const int* fv = face_vertices_.data() + face_offsets_[f];
    const int size = face_offsets_[f + 1] - face_offsets_[f];
    int repeated = -1;
    if (size <= 8) {  // the common case: compare pairs, no allocation
      for (int a = 0; a < size && repeated < 0; ++a)
        for (int b = a + 1; b < size; ++b)
          if (fv[a] == fv[b]) repeated = fv[a];
    } else {
      seen.assign(fv, fv + size);
      std::sort(seen.begin(), seen.end());
      const auto dup = std::adjacent_find(seen.begin(), seen.end());
      if (dup != seen.end()) repeated = *dup;
    }
    if (repeated >= 0) throw InvalidInput("face " + std::to_string(f) + " repeats vertex " + std::to_string(repeated));
  }
}

void Mesh::build_corner_tables() {
  corner_face_.resize(n_corners());
  for (int f = 0; f < n_faces(); ++f)
    std::fill(corner_face_.begin() + face_offsets_[f], corner_face_.begin() + face_offsets_[f + 1], f);
  bucket(n_corners(), n_vertices(), [&](int c) { return face_vertices_[c]; }, vertex_corner_offsets_,
         vertex_corners_);
}

// === Edges: pair the corners that hold the same undirected edge.
// Bucketing by the lower endpoint keeps this linear; buckets hold one vertex's
// few edges, so the per-bucket sort is cheap.
void Mesh::match_edges(const MeshOptions& options) {
  const int nc = n_corners();
  edge_twin_.assign(nc, -1);
  // Each corner's edge endpoints, computed once: the sort below compares them often.
  std::vector<int> lo_key(nc), hi_key(nc);
  for (int f = 0; f < n_faces(); ++f) {
    const int b = face_offsets_[f], e = face_offsets_[f + 1];
    for (int c = b; c < e; ++c) {
      const int u = face_vertices_[c], w = face_vertices_[c + 1 < e ? c + 1 : b];
      lo_key[c] = std::min(u, w);
      hi_key[c] = std::max(u, w);
    }
  }
  auto hi = [&](int c) { return hi_key[c]; };
  std::vector<int> offsets, items;
  bucket(nc, n_vertices(), [&](int c) { return lo_key[c]; }, offsets, items);
  for (int v = 0; v < n_vertices(); ++v) {
    auto* b = items.data() + offsets[v];
    auto* e = items.data() + offsets[v + 1];
    if (!duplicate_of_.empty())  // dropped duplicate faces join no edge
      e = std::remove_if(b, e, [&](int c) { return duplicate_of_[corner_face_[c]] >= 0; });
    std::sort(b, e, [&](int x, int y) { return hi(x) < hi(y) || (hi(x) == hi(y) && x < y); });
    for (auto* g = b; g < e;) {
      auto* h = g + 1;
      while (h < e && hi(*h) == hi(*g)) ++h;
      const long count = h - g;
      if (positions_[v] == positions_[hi(*g)]) ++defects_.zero_length_edges;  // strict refused them as coincident
      if (count == 2) {
        edge_twin_[g[0]] = g[1];
        edge_twin_[g[1]] = g[0];
      } else if (count > 2) {
        if (options.strict)
          throw InvalidInput("edge " + edge_name(v, hi(*g)) + " is shared by " + std::to_string(count) +
                             " faces (non-manifold)");
        ++defects_.nonmanifold_edges;
      }
      g = h;
    }
  }
}

// === Orientation. Faces joined by edges that they run in opposite directions
// already agree; those form patches, which keep the caller's orientation. Patches
// are then flipped as wholes to agree across the remaining edges, breadth-first
// per piece. An edge that still disagrees (a Moebius-like piece) is cut.
void Mesh::orient_pieces(const MeshOptions& options) {
  const int nf = n_faces();
  auto same_direction = [&](int c, int t) { return face_vertices_[c] == face_vertices_[t]; };
  auto refuse = [&](int c, int t) {
    throw InvalidInput("face " + std::to_string(corner_face_[t]) + " is oriented against face " +
                       std::to_string(corner_face_[c]) + " across edge " +
                       edge_name(face_vertices_[c], face_vertices_[next_corner(c)]));
  };

  // Patches: faces joined through agreeing edges, by union-find in one pass over
  // the corners (sequential reads, unlike a breadth-first flood on large meshes).
  std::vector<int> parent(nf);
  for (int f = 0; f < nf; ++f) parent[f] = f;
  auto find = [&](int f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];  // path halving
    return f;
  };
  for (int c = 0; c < n_corners(); ++c) {
    const int t = edge_twin_[c];
    if (t < c || same_direction(c, t)) continue;  // each agreeing pair once
    const int a = find(corner_face_[c]), b = find(corner_face_[t]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the patch's lowest face
  }
  std::vector<int> patch(nf, -1), queue;
  int n_patches = 0;
  for (int f = 0; f < nf; ++f) {
    const int root = find(f);
    patch[f] = root == f ? n_patches++ : patch[root];
  }

  // Patch graph over disagreeing edges; patches numbered by their lowest face.
  std::vector<int> patch_size(n_patches, 0);
  for (int f = 0; f < nf; ++f) ++patch_size[patch[f]];
  std::vector<std::vector<int>> crossing(n_patches);  // corners c on disagreeing edges, by c's patch
  for (int c = 0; c < n_corners(); ++c) {
    const int t = edge_twin_[c];
    if (t < 0 || !same_direction(c, t)) continue;
    if (options.strict) refuse(c, t);
    if (patch[corner_face_[c]] == patch[corner_face_[t]]) {
      if (c < t) ++defects_.orientation_cuts;  // disagrees inside one patch: no flip can help
      edge_twin_[c] = -1;
      edge_twin_[t] = -1;
      continue;
    }
    crossing[patch[corner_face_[c]]].push_back(c);
  }

  std::vector<int> patch_flip(n_patches, -1);
  for (int root = 0; root < n_patches; ++root) {
    if (patch_flip[root] >= 0) continue;
    patch_flip[root] = 0;
    queue.assign(1, root);
    int n_piece = 0, n_flipped = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      const int p = queue[q];
      n_piece += patch_size[p];
      n_flipped += patch_flip[p] * patch_size[p];
      for (const int c : crossing[p]) {
        const int t = edge_twin_[c];
        if (t < 0) continue;  // already cut from the other side
        const int other = patch[corner_face_[t]];
        const int wanted = 1 - patch_flip[p];
        if (patch_flip[other] < 0) {
          patch_flip[other] = wanted;
          queue.push_back(other);
        } else if (patch_flip[other] != wanted) {
          edge_twin_[c] = -1;
          edge_twin_[t] = -1;
          ++defects_.orientation_cuts;
        }
      }
    }
    // The minority disagrees with its neighbours, whichever way the root faces.
    defects_.flipped_faces += std::min(n_flipped, n_piece - n_flipped);
  }
  flipped_.resize(nf);
  for (int f = 0; f < nf; ++f) flipped_[f] = static_cast<std::uint8_t>(patch_flip[patch[f]]);
}

// === Fans: walk each vertex's corners around it through manifold edges.
void Mesh::build_fans(const MeshOptions& options) {
  const int n = n_vertices();
  const int nc = n_corners();
  // The corner of the face across the edge represented by corner `rep`, at vertex v.
  auto across = [&](int rep, int v) {
    const int t = edge_twin_[rep];
    if (t < 0) return -1;
    return face_vertices_[t] == v ? t : next_corner(t);
  };
  // Counter-clockwise (internal orientation) the next face shares the incoming edge.
  auto ccw_next = [&](int c) { return across(flipped_[corner_face_[c]] ? c : prev_corner(c), face_vertices_[c]); };
  auto cw_next = [&](int c) { return across(flipped_[corner_face_[c]] ? prev_corner(c) : c, face_vertices_[c]); };

  corner_node_.assign(nc, -1);
  std::vector<int> fan_corners;
  fan_corners.reserve(nc);
  std::vector<int> fan_offsets{0};
  std::vector<int> fan_vertex;
  std::vector<std::uint8_t> fan_open;
  std::vector<int> fan_node;
  fan_offsets.reserve(static_cast<size_t>(n) + 1);
  fan_vertex.reserve(n);
  fan_open.reserve(n);
  fan_node.reserve(n);
  int n_extra = 0;

  for (int v = 0; v < n; ++v) {
    const int* vb = vertex_corners_begin(v);
    const int* ve = vertex_corners_end(v);
    const int degree = static_cast<int>(ve - vb);
    int fans_here = 0;
    for (const int* it = vb; it < ve; ++it) {
      const int c0 = *it;
      if (corner_node_[c0] >= 0) continue;
      if (!duplicate_of_.empty() && duplicate_of_[corner_face_[c0]] >= 0) continue;  // see attach_duplicates
      // Rewind clockwise to the start of an open fan, or detect a closed one.
      int start = c0;
      bool open = false;
      for (int steps = 0;; ++steps) {
        const int p = cw_next(start);
        if (p < 0) { open = true; break; }
        if (p == c0) { start = c0; break; }
        if (steps > degree) break;  // only reachable on corrupt twins; keep what we have
        start = p;
      }
      const int node = fans_here == 0 ? v : n + n_extra++;
      ++fans_here;
      int cur = start;
      for (int steps = 0; cur >= 0 && corner_node_[cur] < 0 && steps <= degree; ++steps) {
        corner_node_[cur] = node;
        fan_corners.push_back(cur);
        cur = ccw_next(cur);
      }
      fan_offsets.push_back(static_cast<int>(fan_corners.size()));
      fan_vertex.push_back(v);
      fan_open.push_back(open);
      fan_node.push_back(node);
    }
    if (fans_here > 1) {
      if (options.strict)
        throw InvalidInput("vertex " + std::to_string(v) + " joins " + std::to_string(fans_here) +
                           " separate fans of faces (non-manifold vertex)");
      ++defects_.split_vertices;
    }
  }

  // Lay the fans out by node id: node v first, extra fans after all vertices.
  const int n_nodes_total = n + n_extra;
  node_vertex_.resize(n_nodes_total);
  node_boundary_.assign(n_nodes_total, 0);
  node_corner_offsets_.assign(static_cast<size_t>(n_nodes_total) + 1, 0);
  for (int v = 0; v < n; ++v) node_vertex_[v] = v;
  for (size_t k = 0; k < fan_node.size(); ++k) {
    const int node = fan_node[k];
    node_vertex_[node] = fan_vertex[k];
    node_boundary_[node] = fan_open[k];
    node_corner_offsets_[node + 1] = fan_offsets[k + 1] - fan_offsets[k];
  }
  for (int i = 0; i < n_nodes_total; ++i) node_corner_offsets_[i + 1] += node_corner_offsets_[i];
  if (n_extra == 0) {
    // One fan per vertex, found in vertex order: already laid out by node.
    node_corners_ = std::move(fan_corners);
    return;
  }
  node_corners_.resize(fan_corners.size());
  for (size_t k = 0; k < fan_node.size(); ++k)
    std::copy(fan_corners.begin() + fan_offsets[k], fan_corners.begin() + fan_offsets[k + 1],
              node_corners_.begin() + node_corner_offsets_[fan_node[k]]);
}

}  // namespace dgpc

namespace dgpc {

// === Coincident vertices: vertices of faces at exactly the position of a
// lower-index one, found by hashing the coordinates' bits (-0 taken as +0).
void Mesh::find_coincident_vertices(const MeshOptions& options) {
  const int n = n_vertices();
  auto used = [&](int v) { return vertex_corner_offsets_[v + 1] > vertex_corner_offsets_[v]; };
  auto bits = [](double x) {
    std::uint64_t b;
    x += 0.0;  // -0.0 + 0.0 = +0.0
    std::memcpy(&b, &x, sizeof b);
    return b;
  };
  // splitmix64's finaliser: every input bit reaches the high bits used as the slot
  // (coordinates like small integers have all-zero low mantissa bits).
  auto mix = [](std::uint64_t h) {
    h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
    return h ^ (h >> 31);
  };
  int log_size = 4;
  while ((size_t{1} << log_size) < 2 * static_cast<size_t>(n)) ++log_size;
  const size_t size = size_t{1} << log_size;
  // Slot entries are (tag << 32) | v, the tag being the hash's low 32 bits (the
  // slot comes from its high bits): positions are compared only when tags agree,
  // and equal positions have equal hashes. Slots are random reads of a large
  // table, so each is prefetched kAhead vertices before it is probed.
  constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  constexpr int kAhead = 16;
  std::vector<std::uint64_t> table(size, kEmpty);
  auto hash = [&](int v) {
    const glm::dvec3& p = positions_[v];
    return mix(mix(mix(bits(p.x)) ^ bits(p.y)) ^ bits(p.z));
  };
  std::uint64_t ahead[kAhead];
  for (int v = 0; v < std::min(n, kAhead); ++v) {
    ahead[v] = hash(v);
    __builtin_prefetch(&table[ahead[v] >> (64 - log_size)]);
  }
  for (int v = 0; v < n; ++v) {
    const std::uint64_t h = ahead[v % kAhead];
    if (v + kAhead < n) {
      const std::uint64_t g = hash(v + kAhead);
      ahead[v % kAhead] = g;
      __builtin_prefetch(&table[g >> (64 - log_size)]);
    }
    if (!used(v)) continue;
    const glm::dvec3& p = positions_[v];
    const std::uint64_t tag = h & 0xFFFFFFFFull;
    for (size_t at = h >> (64 - log_size);; at = (at + 1) & (size - 1)) {
      const std::uint64_t entry = table[at];
      if (entry == kEmpty) {
        table[at] = (tag << 32) | static_cast<std::uint32_t>(v);
        break;
      }
      const int other = static_cast<int>(entry & 0xFFFFFFFFull);
      if ((entry >> 32) == tag && positions_[other] == p) {
        if (options.strict)
          throw InvalidInput("vertices " + std::to_string(other) + " and " + std::to_string(v) +
                             " coincide (same position)");
        ++defects_.coincident_vertices;
        break;
      }
    }
  }
}

// === Duplicate faces: the same vertex cycle as a lower-index face, in either
// direction. Faces are bucketed by their lowest vertex and compared as cycles
// read from it, towards its lower neighbour.
void Mesh::find_duplicate_faces(const MeshOptions& options) {
  const int nf = n_faces();
  std::vector<int> start(nf);
  std::vector<signed char> dir(nf);
  for (int f = 0; f < nf; ++f) {
    const int b = face_offsets_[f], size = face_offsets_[f + 1] - b;
    int s = 0;
    for (int k = 1; k < size; ++k)
      if (face_vertices_[b + k] < face_vertices_[b + s]) s = k;
    start[f] = s;
    dir[f] = face_vertices_[b + (s + 1) % size] < face_vertices_[b + (s + size - 1) % size] ? 1 : -1;
  }
  auto at = [&](int f, int k) {
    const int b = face_offsets_[f], size = face_offsets_[f + 1] - b;
    return face_vertices_[b + ((start[f] + dir[f] * k) % size + size) % size];
  };
  auto less = [&](int f, int g) {
    const int sf = face_size(f), sg = face_size(g);
    if (sf != sg) return sf < sg;
    for (int k = 0; k < sf; ++k)
      if (at(f, k) != at(g, k)) return at(f, k) < at(g, k);
    return f < g;
  };
  std::vector<int> offsets, items;
  bucket(nf, n_vertices(), [&](int f) { return at(f, 0); }, offsets, items);
  for (int v = 0; v < n_vertices(); ++v) {
    int* b = items.data() + offsets[v];
    int* e = items.data() + offsets[v + 1];
    if (e - b < 2) continue;
    std::sort(b, e, less);
    for (int* g = b + 1; g < e; ++g) {
      const int kept = duplicate_of(g[-1]) >= 0 ? duplicate_of(g[-1]) : g[-1];
      bool same = face_size(kept) == face_size(*g);
      for (int k = 0; same && k < face_size(*g); ++k) same = at(kept, k) == at(*g, k);
      if (!same) continue;
      if (options.strict)
        throw InvalidInput("face " + std::to_string(*g) + " duplicates face " + std::to_string(kept) +
                           " (same vertices)");
      if (duplicate_of_.empty()) duplicate_of_.assign(nf, -1);
      duplicate_of_[*g] = kept;
      ++defects_.duplicate_faces;
    }
  }
}

// Dropped duplicates: their corners take the kept copy's nodes, and their
// orientation is the kept copy's (reversed if they run the other way).
void Mesh::attach_duplicates() {
  if (duplicate_of_.empty()) return;
  for (int f = 0; f < n_faces(); ++f) {
    const int kept = duplicate_of_[f];
    if (kept < 0) continue;
    for (int c = face_begin(f); c < face_end(f); ++c)
      for (int k = face_begin(kept); k < face_end(kept); ++k)
        if (face_vertices_[k] == face_vertices_[c]) corner_node_[c] = corner_node_[k];
    // Same direction iff the successor of the first corner is the same vertex in both.
    const int v0 = face_vertices_[face_begin(f)], v1 = face_vertices_[face_begin(f) + 1];
    int k0 = face_begin(kept);
    while (face_vertices_[k0] != v0) ++k0;
    const bool reversed = face_vertices_[next_corner(k0)] != v1;
    flipped_[f] = static_cast<std::uint8_t>(flipped_[kept] ^ reversed);
  }
}

// === Per-node data the propagation reads directly: the longest face edge.
void Mesh::measure_nodes() {
  const int nn = n_nodes();
  node_max_edge_.assign(nn, 0.0);
  for (int c = 0; c < n_corners(); ++c) {
    // An edge between two faces once: its twin's corners are in the same fans.
    if (edge_twin_[c] >= 0 && edge_twin_[c] < c) continue;
    const int n = next_corner(c);
    const double len = glm::length(internal_position(face_vertices_[n]) - internal_position(face_vertices_[c])) / scale_;
    double& a = node_max_edge_[corner_node_[c]];
    double& b = node_max_edge_[corner_node_[n]];
    a = std::max(a, len);
    b = std::max(b, len);
  }
}

}  // namespace dgpc

namespace dgpc {

// Whether face f turns left at every corner by far more than split_polygon's
// tolerance, seen along the Newell normal N of its corners in the caller's order
// (the normal of polygon_frame_ccw, which is the caller's order whether or not
// the face is flipped): for each corner,
// (u x v) . N > 1e-6 |u| |v| |N| with u, v its incoming and outgoing edges. In the
// best-fit plane the turn is (u x v) . N / |N| up to rounding (the projection
// drops only the components along N), and projected edges are no longer than u
// and v: split_polygon would find no reflex corner and keep the face whole.
// Squared, so that no square root is taken.
bool Mesh::clearly_convex(int f) const {
  const int b = face_begin(f), size = face_size(f);
  constexpr int kMaxCorners = 8;  // larger faces take split_polygon's own test
  if (size > kMaxCorners) return false;
  glm::dvec3 q[kMaxCorners];  // each corner position read once, relative to the first (as newell())
  const glm::dvec3& o = internal_position(face_vertices_[b]);
  for (int k = 0; k < size; ++k) q[k] = internal_position(face_vertices_[b + k]) - o;
  glm::dvec3 n(0.0);
  for (int k = 0; k < size; ++k) {
    const glm::dvec3& p = q[k];
    const glm::dvec3& r = q[k + 1 < size ? k + 1 : 0];
    n += glm::dvec3(p.y * r.z - p.z * r.y, p.z * r.x - p.x * r.z, p.x * r.y - p.y * r.x);
  }
  const double nn = glm::dot(n, n);
  if (!(nn > 0.0)) return false;
  constexpr double kMargin2 = 1e-12;  // (1e-6)^2
  glm::dvec3 u = q[0] - q[size - 1];
  for (int k = 0; k < size; ++k) {
    const glm::dvec3 v = q[k + 1 < size ? k + 1 : 0] - q[k];
    const double d = glm::dot(glm::cross(u, v), n);
    if (!(d > 0.0) || d * d <= kMargin2 * glm::dot(u, u) * glm::dot(v, v) * nn) return false;
    u = v;
  }
  return true;
}

// === Non-convex faces: Section 4.2's per-face-edge update is exact for convex
// polygons only (a chord between two corners may leave the face). Such faces
// are split in their best-fit plane into convex pieces, once, here, in internal
// units (a power-of-two scaling: the same split at any scale, no underflow).
void Mesh::split_nonconvex_faces(bool dropped_duplicates) {
  if (dropped_duplicates && duplicate_of_.empty()) return;
  std::vector<glm::dvec2> flat;
  for (int f = 0; f < n_faces(); ++f) {
    if (face_size(f) < 4) continue;  // triangles are convex
    if ((duplicate_of(f) >= 0) != dropped_duplicates) continue;  // the other pass's face
    if (clearly_convex(f)) continue;  // most faces of real meshes: no frame, no projection
    const detail::PolygonFrame frame = detail::polygon_frame_ccw(*this, f);
    if (frame.degenerate()) continue;
    flat.clear();
    for (int c = face_begin(f); c < face_end(f); ++c) flat.push_back(frame.flat(internal_position(face_vertices_[c])));
    detail::FaceSplit split;
    if (!detail::split_polygon(flat, split)) continue;
    if (face_split_index_.empty()) face_split_index_.assign(n_faces(), -1);
    face_split_index_[f] = static_cast<int>(face_splits_.size());
    face_splits_.push_back(std::move(split));
  }
}

}  // namespace dgpc
