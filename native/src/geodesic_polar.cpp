#include "dgpc/geodesic_polar.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/detail/atan2_pair.h"
#include "dgpc/errors.h"
#include "local_map.h"
#include "sparse_result.h"

namespace dgpc {

namespace {

constexpr double kPi = 3.141592653589793238462643383279;
constexpr double kTwoPi = 2.0 * kPi;

enum State : std::int32_t { kUntouched = 0, kReached = 1, kFrozen = 2 };

// 4 * area of the triangle with side lengths x, y, z, by Kahan's stable Heron
// formula; negative when the lengths violate the triangle inequality.
double kahan_heron(double x, double y, double z) {
  double a = x, b = y, c = z;  // sort so that a >= b >= c
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  const double q = c - (a - b);
  if (q < 0.0) return -1.0;
  const double product = (a + (b + c)) * q * (c + (a - b)) * (a + (b - c));
  return product >= 0.0 ? std::sqrt(product) : -1.0;
}

// 2^e for -1022 <= e <= 1023, without a library call.
double pow2(int e) {
  const std::uint64_t bits = static_cast<std::uint64_t>(1023 + e) << 52;
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// theta wrapped into [0, 2*pi), for arguments within one turn of that range.
double wrap_near(double theta) {
  if (theta < 0.0) theta += kTwoPi;
  else if (theta >= kTwoPi) theta -= kTwoPi;
  return theta < kTwoPi && theta >= 0.0 ? theta : 0.0;
}

}  // namespace

// The triangle (i, j, k) of one edge update, laid out in 2D with j at the
// origin and k on the +x axis, every coordinate scaled by |e| = |v_k - v_j|:
// i sits at (x_i, y_i) / |e| with x_i = (v_i - v_j).(v_k - v_j) and
// y_i = |(v_i - v_j) x (v_k - v_j)| >= 0.
struct GeodesicPolarSolver::Geometry {
  double l_ij, l_ik, l_jk;  // edge (or chord) lengths
  double x_i, y_i;
};

GeodesicPolarSolver::GeodesicPolarSolver(const Mesh& mesh) : mesh_(mesh), nodes_(mesh.n_nodes()), fans_(mesh) {
  heap_.resize(mesh.n_nodes());
}

void GeodesicPolarSolver::reset() {
  for (const int node : touched_) nodes_[node] = NodeState{};
  touched_.clear();
  heap_.clear();
  popped_ = 0;
}

void GeodesicPolarSolver::seed(int node, double r, double theta) {
  NodeState& n = nodes_[node];
  if (n.state == kFrozen) return;  // a vertex shared by two seeded faces: first wins (same r)
  if (n.state == kUntouched) touched_.push_back(node);
  n.state = kFrozen;
  n.distance = r;
  n.angle = theta;
}

void GeodesicPolarSolver::accept(int i, double r, double theta, int pa, int pb) {
  NodeState& n = nodes_[i];
  if (n.state == kUntouched) {
    touched_.push_back(i);
    n.state = kReached;
    fans_.prefetch_entry(i);  // newly reached: it will be popped soon
  }
  // Re-expand only on a real change of r; a same-parent refresh with equal r
  // just takes the refreshed theta. Work bound: after its m-th expansion a node
  // is expanded again only if r drops by more than 2^(m-53) relative, so at most
  // 54 times (53 = double's precision), whatever the updates do on degenerate
  // input where they need not be consistent. Below m ~ 10 the threshold is far
  // under eps; a node still waiting in the heap just takes the lower key.
  const double before = n.distance;
  const int m = n.expansions;
  const bool changed = m == 0 ? r < before
                     : m < 53 ? r < before * (1.0 - pow2(m - 53)) || (r < before && heap_.contains(i))
                              : r < before && heap_.contains(i);
  n.distance = r;
  n.angle = theta;
  n.parent_a = pa;
  n.parent_b = pb;
  // Every change is pushed, whatever its distance: a limited query then pops
  // what the whole-mesh query pops, in the same order, until it stops (see propagate).
  if (changed) heap_.push_or_decrease(i, r);
}

// === The extended Euclidean update (paper eqs. 7-14) of node i from the edge
// (j, k) of its one-ring boundary, where j was just popped.
//
// The virtual source s' has distances U_j, U_k to j, k and lies below the
// axis. The update is Euclidean when the segment s'->i crosses the open edge
// (j, k) (the quadrilateral is convex); otherwise, or when s' does not exist,
// it falls back to Dijkstra's update from j or k.
//
// Acceptance follows Algorithm 1 (improve r by more than eps, relatively), with
// one refinement. r is stationary along the optimal path, so a parent's
// improvement far below eps still moves its children's theta to first order.
// An update from the same parent(s) as the current value therefore replaces it
// whenever it is lower at all, so that theta follows the parents' final values.
// (An equal value from the same parents, which the other parent's pop repeats,
// is skipped: its angle could differ only by rounding.)
//
// `sigma` is +1 when (i, j, k) runs counter-clockwise in the face's internal
// orientation, which fixes the direction of the arc from theta_j to theta_k.
//
// `nj` is j's value, read once per pop (relaxing never changes it).
__attribute__((always_inline)) inline void GeodesicPolarSolver::relax(int i, int j, const NodeState& nj, int k,
                                                                     int sigma, const Geometry& g, double eps,
                                                                     int frozen_source) {
  NodeState* const nodes = nodes_.data();
  NodeState& ni = nodes[i];
  if (ni.state == kFrozen) return;
  const double current = ni.distance;
  const double uj = nj.distance;
  const double from_j = uj + g.l_ij;
  const NodeState& nk = nodes[k];
  const double uk = k == frozen_source ? kInfinity : nk.distance;
  auto same_parents = [&](int pa, int pb) { return ni.parent_a == pa && ni.parent_b == pb; };

  if (!(uk < kInfinity)) {
    if (current > from_j * (1.0 + eps) || (from_j < current && same_parents(j, -1)))
      accept(i, from_j, nj.angle, j, -1);
    return;
  }
  const double from_k = uk + g.l_ik;
  // Two cheap lower bounds on every candidate turn away most updates of
  // vertices behind the front. First, either parent's distance minus its edge
  // (triangle inequality about s').
  if (current <= std::max(uj - g.l_ij, uk - g.l_ik)) return;

  const double len2 = g.l_jk * g.l_jk;
  // Second, the distance from s' to the segment (j, k) plus i's height over it:
  // a straight path s'->i crosses the segment, and Dijkstra's paths are longer.
  // s' is at least min(U_j, U_k) from both ends, hence at least
  // sqrt(min^2 - |e|^2 / 4) from the segment. In scaled terms, and squared:
  if (len2 > 0.0) {
    const double gap = current * g.l_jk - g.y_i;  // (current - height) * |e|
    const double near = std::min(uj, uk);
    // (near - |e|/2)(near + |e|/2), not near^2 - |e|^2/4: no cancellation when near ~ |e|/2.
    if (gap <= 0.0 || gap * gap <= len2 * ((near - 0.5 * g.l_jk) * (near + 0.5 * g.l_jk))) return;
  }
  bool euclidean = false;
  double xs = 0.0, ys = 0.0, cross_num = 0.0, dist2_scaled = 0.0;
  if (len2 > 0.0 && g.y_i > 0.0) {
    xs = 0.5 * ((uj - uk) * (uj + uk) + len2);
    // The quadrilateral (s', j, i, k) is convex only if its angles at j and at k
    // are below pi. By the law of cosines for the two angles at j (and at k) that
    // test needs no square root; the updates that fail it fall back to
    // Dijkstra's without Heron's formula. The exact crossing test below decides.
    const bool maybe_convex =
        xs * g.l_ij + g.x_i * uj > 0.0 && (len2 - xs) * g.l_ik + (len2 - g.x_i) * uk > 0.0;
    const double h = maybe_convex ? kahan_heron(uj, uk, g.l_jk) : -1.0;
    if (h >= 0.0) {
      ys = -0.5 * h;
      // s'->i crosses the open edge (j, k) iff 0 < crossing < |e|; in scaled terms:
      cross_num = xs * g.y_i - g.x_i * ys;
      if (cross_num > 0.0 && cross_num < len2 * (g.y_i - ys)) {
        euclidean = true;
        dist2_scaled = (g.x_i - xs) * (g.x_i - xs) + (g.y_i - ys) * (g.y_i - ys);  // = (r * |e|)^2
      }
    }
  }

  double candidate;
  int pa, pb;
  if (euclidean) {
    // Compare squares first; the square root is only paid for accepted updates.
    const double scaled_current = current * g.l_jk;
    const bool better = !(current < kInfinity) || scaled_current * scaled_current > dist2_scaled * (1.0 + eps) * (1.0 + eps);
    pa = std::min(j, k);
    pb = std::max(j, k);
    if (!better && !(dist2_scaled < scaled_current * scaled_current && same_parents(pa, pb))) return;
    candidate = std::sqrt(dist2_scaled) / g.l_jk;
  } else {
    candidate = std::min(from_j, from_k);
    pa = from_j <= from_k ? j : k;
    pb = -1;
    if (!(current > candidate * (1.0 + eps)) && !(candidate < current && same_parents(pa, -1))) return;
  }

  double theta;
  if (!euclidean) {
    theta = from_j <= from_k ? nj.angle : nk.angle;
  } else {
    // eq. 14: interpolate by the angle at s', along the arc whose direction the
    // geometry fixes (s' sees j -> k counter-clockwise iff (i, j, k) is clockwise).
    double phi_kj, phi_ij;
    detail::atan2_pair(-ys * len2, xs * xs - xs * len2 + ys * ys, cross_num, -xs * (g.x_i - xs) - ys * (g.y_i - ys),
                       phi_kj, phi_ij);
    const double alpha = phi_kj > 0.0 ? std::clamp(phi_ij / phi_kj, 0.0, 1.0) : 0.0;
    double delta = nk.angle - nj.angle;  // both in [0, 2*pi): bring into [-pi, pi]
    if (delta > kPi) delta -= kTwoPi;
    else if (delta < -kPi) delta += kTwoPi;
    const double expected = -sigma;
    if (delta * expected < 0.0 && std::abs(delta) > 0.5 * kPi) delta += expected * kTwoPi;
    theta = wrap_near(nj.angle + alpha * delta);
  }
  accept(i, candidate, theta, pa, pb);
}

// === A face split into convex pieces (fan_cache.h), out of line so that the
// loop over ordinary faces stays as tight: each convex piece at j is updated as a
// polygon of its own (Section 4.2), then each sight line by Dijkstra's update.
// Geodesics that bend at the face's reflex corners chain these through them.
// Lengths in internal units, like the ordinary faces'.
__attribute__((noinline)) void GeodesicPolarSolver::relax_split(int j, const NodeState& popped, const int* record,
                                                                double eps, int frozen_source) {
  const NodeState nj = popped;  // a local copy: no store through accept() can alias it
  const int pa = nj.parent_a, pb = nj.parent_b;
  const glm::dvec3& pj = mesh_.internal_node_position(j);
  const int* x = record + 4;
  for (int p = 0; p < record[3]; ++p, x += 1 + *x) {
    const int m = *x;
    const int* others = x + 1;
    const int next = others[0], prev = others[m - 1];
    for (int q = 0; q < m; ++q) {
      const int i = others[q];
      if (i == pa || i == pb) continue;
      const glm::dvec3 d = mesh_.internal_node_position(i) - pj;
      const double l_ij = glm::length(d);
      for (const int side : {+1, -1}) {
        const int k = side > 0 ? next : prev;
        if (k == i) continue;
        const glm::dvec3 e = mesh_.internal_node_position(k) - pj;
        const double l_ik = glm::length(mesh_.internal_node_position(i) - mesh_.internal_node_position(k));
        const Geometry g{l_ij, l_ik, glm::length(e), glm::dot(d, e), glm::length(glm::cross(d, e))};  // no cancellation
        relax(i, j, nj, k, side, g, eps, frozen_source);
      }
    }
  }
  for (const int* s = x + 1; s < x + 1 + *x; ++s) {
    const int i = *s;
    NodeState& ni = nodes_[i];
    if (i == pa || i == pb || ni.state == kFrozen) continue;
    const double from_j = nj.distance + glm::length(mesh_.internal_node_position(i) - pj);
    if (ni.distance > from_j * (1.0 + eps) || (from_j < ni.distance && ni.parent_a == j && ni.parent_b == -1))
      accept(i, from_j, nj.angle, j, -1);
  }
}

// === Algorithm 1: label-correcting propagation over the fan records.
//
// Where a limited query stops, and why it gives the whole-mesh values. R is
// max_distance; T is the set of nodes that must come out as in a whole-mesh
// query: r <= R (more with cover_faces, below). The partners of a node i are
// the vertices of its faces: every update of i reads two of them, the popped
// node j and the far end k of the edge (j, k), and nothing else.
//
//  (a) Same steps. Every change is pushed (accept), whatever its distance, so
//      a limited query pops exactly what the whole-mesh query pops, in the
//      same order, until it stops: the two states are bit-identical there.
//  (b) The stop. Each pop of a node i of T raises M to the largest value its
//      partners hold just after it (i's pop has given each of them a value),
//      and the query stops once the least key in the heap exceeds M. Values
//      only decrease, and accept() pushes a decrease in a limited query exactly
//      when it does in the whole-mesh one, so by then every partner of every
//      node of T has been popped with every value the whole-mesh query would
//      expand it with so far, and each update of i from (j, k) has been
//      evaluated at the later of the pops of j and k, with the present values
//      of both. That covers both ways a vertex inside R is updated late:
//      through a face whose other vertex k lies beyond R (k is a partner, so it
//      was expanded, however late its value came), and the same-parent refresh
//      after such a neighbour improves (its pop redid the update). A node of T
//      is then a fixed point of every update the whole-mesh query can apply to
//      it with the present values.
//  (c) After the stop the whole-mesh query goes on with keys above M. None of
//      those nodes is a partner of a node of T (a partner holds at most M), so
//      none of their pops updates T. A node of T could change later only after
//      one of its partners decreases, which takes a chain of updates from
//      beyond M, each landing below the key of the pop that made it. Nothing in
//      this rule bounds such chains (a Euclidean update can land up to an edge
//      below its parents); the sweep tests (every vertex of three real meshes
//      and 500 of a fourth as sources, several radii, and every fixture, with
//      and without cover_faces) check that none occurs.
//
// With cover_faces, T is the nodes with r <= C, a radius that grows from R: to
// (R + 2 h)(1 + eps) for each pop of a node of T, h the largest half perimeter
// of its faces, and at the start for the faces at the seeds. (A node popped
// beyond C that C later grows past joins T with the partners it had then: their
// values have only decreased since.) Once a vertex v
// of a face f (half perimeter h_f) is in T with r_v <= R + h_f, which holds
// for a face reaching into the disk, f's other vertices w hold r_w <= (r_v +
// h_f)(1 + eps) <= C (v's pop offered them at most r_v + |vw|, and |vw| <= h_f),
// so the whole face is reported with whole-mesh values.
template <bool kLimited>
void GeodesicPolarSolver::propagate(double eps, int frozen_source) {
  const double slack = (1.0 + eps) * (1.0 + 1e-12);
  while (!heap_.empty()) {
    if constexpr (kLimited) {
      if (heap_.top_key() > stop_) break;
    }
    const int j = heap_.pop();
    // Large meshes make this loop wait on memory: the next pop's fan starts
    // loading while this one is worked on, and this fan's node loads are issued
    // at once.
    if (!heap_.empty()) fans_.prefetch(heap_.top());
    if constexpr (kLimited) {
      // A window query: a node outside the window keeps its value, unexpanded (a
      // later decrease pushes it again, and it is tested again then).
      if (window_.active && !in_window(j, nodes_[j], 2.0)) continue;
    }
    ++popped_;
    ++nodes_[j].expansions;
    const detail::FanCache::Span fan = fans_.get(j);
    const detail::FanTriangle* const tb = fan.tri_begin;
    const detail::FanTriangle* const te = fan.tri_end;
    for (const detail::FanTriangle* t = tb; t < te; ++t) __builtin_prefetch(&nodes_[t->next]);
    for (const detail::FanQuad* q = fan.quad_begin; q < fan.quad_end; ++q) {
      __builtin_prefetch(&nodes_[q->a]);
      __builtin_prefetch(&nodes_[q->b]);
    }
    // Updating j's own parents from j is circular: where the values are
    // consistent the update reproduces (or mirrors away) the parent's value, so
    // it cannot improve it. Skipping these saves about a third of the work.
    const NodeState nj = nodes_[j];
    const int pa = nj.parent_a, pb = nj.parent_b;
    for (const detail::FanTriangle* t = tb; t < te; ++t) {
      // Triangle (j, next, prev): each other vertex from the edge at j opposite it.
      if (t->next != pa && t->next != pb)
        relax(t->next, j, nj, t->prev, -1, Geometry{t->to_next, t->next_prev, t->to_prev, t->dot, t->area2}, eps,
              frozen_source);
      if (t->prev != pa && t->prev != pb)
        relax(t->prev, j, nj, t->next, +1, Geometry{t->to_prev, t->next_prev, t->to_next, t->dot, t->area2}, eps,
              frozen_source);
    }
    // Polygons (Section 4.2): every other vertex i from the face edges at j on
    // i's one-ring boundary, i.e. those that do not touch i. Lengths across the
    // face are chords. Quads (j, a, b, c) from their records, in the same order
    // as the general loop below would take them:
    for (const detail::FanQuad* q = fan.quad_begin; q < fan.quad_end; ++q) {
      if (q->a != pa && q->a != pb)
        relax(q->a, j, nj, q->c, -1, Geometry{q->l_a, q->l_ac, q->l_c, q->dot_ac, q->cross_ac}, eps, frozen_source);
      if (q->b != pa && q->b != pb) {
        relax(q->b, j, nj, q->a, +1, Geometry{q->l_b, q->l_ab, q->l_a, q->dot_ab, q->cross_ab}, eps, frozen_source);
        relax(q->b, j, nj, q->c, -1, Geometry{q->l_b, q->l_bc, q->l_c, q->dot_cb, q->cross_cb}, eps, frozen_source);
      }
      if (q->c != pa && q->c != pb)
        relax(q->c, j, nj, q->a, +1, Geometry{q->l_c, q->l_ac, q->l_a, q->dot_ac, q->cross_ac}, eps, frozen_source);
    }
    const glm::dvec3& pj = mesh_.internal_node_position(j);
    for (const int* r = fan.poly_begin; r < fan.poly_end; r = detail::next_record(r)) {
      if (detail::is_split_record(r)) {  // a non-convex face, out of line
        relax_split(j, nj, r, eps, frozen_source);
        continue;
      }
      const int m = *r;
      const int* others = r + 1;
      const int next = others[0], prev = others[m - 1];
      for (int q = 0; q < m; ++q) {
        const int i = others[q];
        if (i == pa || i == pb) continue;
        const glm::dvec3 d = mesh_.internal_node_position(i) - pj;
        const double l_ij = glm::length(d);
        for (const int side : {+1, -1}) {
          const int k = side > 0 ? next : prev;
          if (k == i) continue;
          const glm::dvec3 e = mesh_.internal_node_position(k) - pj;
          const Geometry g{l_ij, glm::length(mesh_.internal_node_position(i) - mesh_.internal_node_position(k)), glm::length(e),
                           glm::dot(d, e), glm::length(glm::cross(d, e))};  // |i - k| without cancellation
          relax(i, j, nj, k, side, g, eps, frozen_source);
        }
      }
    }
    if constexpr (kLimited) {
      if (nj.distance <= radius_) {  // j is in T: its face vertices, just updated, must be expanded too
        stop_ = std::max(stop_, partners_max(j, fan));
        if (cover_faces_) grow_radius((max_distance_ + 2.0 * half_perimeter(j, fan)) * slack, slack);
      } else if (cover_faces_) {
        // Not in T yet, but C may grow past it later: then it joins T as popped now.
        deferred_.push_back({nj.distance, partners_max(j, fan), half_perimeter(j, fan)});
      }
    }
  }
}

// === A window query's tests. The polar point of node n, in the window's frame,
// against the rectangle grown by `grow` h, h the largest half perimeter of the
// node's faces: 2 h to expand it at a pop, 1 h to report it.
//
// Why: every vertex w of a face f that meets the rectangle lies within f's
// extent (at most h_f <= h_w) of it, so it is reported. Its value comes from
// the vertices of its faces nearer the source, which lie within an edge (at
// most h_w) of the segment from the source to w, inside the rectangle grown by
// 2 h_w (it is convex and holds the source): those are expanded, and so are the
// vertices their values come from, further in. A vertex expanded but not
// reported (in the outer h) may miss an update from beyond, so it is not
// reported. The faces meeting the rectangle then come whole, with the disk
// query's values at every corner (tested against the whole-mesh query:
// tests/native/radius_test.cpp, Window.*).
bool GeodesicPolarSolver::in_window(int node, const NodeState& n, double grow) {
  const double r = n.distance;
  if (r <= window_.inscribed) return true;
  const double c = std::cos(n.angle), s = std::sin(n.angle);
  const double u = std::abs(r * (c * window_.cos_rotation + s * window_.sin_rotation)) - window_.half_u;
  const double v = std::abs(r * (s * window_.cos_rotation - c * window_.sin_rotation)) - window_.half_v;
  if (u <= 0.0 && v <= 0.0) return true;
  const double margin = grow * half_perimeter(node, fans_.get(node));
  return u <= margin && v <= margin;
}

// With cover_faces: C grows to `radius`, and the nodes popped beyond the old C
// that it now holds join T (their half perimeters may grow C further).
void GeodesicPolarSolver::grow_radius(double radius, double slack) {
  while (radius > radius_) {
    radius_ = radius;
    stop_ = std::max(stop_, radius_);
    for (size_t k = 0; k < deferred_.size();) {
      if (deferred_[k].distance <= radius_) {
        stop_ = std::max(stop_, deferred_[k].partners_max);
        radius = std::max(radius, (max_distance_ + 2.0 * deferred_[k].half_perimeter) * slack);
        deferred_[k] = deferred_.back();
        deferred_.pop_back();
      } else {
        ++k;
      }
    }
  }
}

// === For a limited query's stop (see propagate): the largest distance held by
// a vertex of the node's faces, and the largest half perimeter of its faces.
double GeodesicPolarSolver::partners_max(int node, const detail::FanCache::Span& fan) const {
  double m = 0.0;
  for (const detail::FanTriangle* t = fan.tri_begin; t < fan.tri_end; ++t)
    m = std::max({m, nodes_[t->next].distance, nodes_[t->prev].distance});
  for (const detail::FanQuad* q = fan.quad_begin; q < fan.quad_end; ++q)
    m = std::max({m, nodes_[q->a].distance, nodes_[q->b].distance, nodes_[q->c].distance});
  if (fan.poly_begin == fan.poly_end) return m;  // no other records
  // Larger faces (and any face recorded in the polygon run), from the mesh:
  // every corner of every face of size 4 and up, whatever its record.
  for (const int* c = mesh_.node_corners_begin(node); c < mesh_.node_corners_end(node); ++c) {
    const int f = mesh_.corner_face(*c);
    if (mesh_.face_size(f) >= 4)
      for (int q = mesh_.face_begin(f); q < mesh_.face_end(f); ++q)
        m = std::max(m, nodes_[mesh_.corner_node(q)].distance);
  }
  return m;
}

double GeodesicPolarSolver::half_perimeter(int node, const detail::FanCache::Span& fan) const {
  double half = 0.0;
  for (const detail::FanTriangle* t = fan.tri_begin; t < fan.tri_end; ++t)
    half = std::max(half, 0.5 * (t->to_next + t->to_prev + t->next_prev));
  for (const detail::FanQuad* q = fan.quad_begin; q < fan.quad_end; ++q)
    half = std::max(half, 0.5 * (q->l_a + q->l_ab + q->l_bc + q->l_c));
  if (fan.poly_begin == fan.poly_end) return half;
  for (const int* c = mesh_.node_corners_begin(node); c < mesh_.node_corners_end(node); ++c)
    if (mesh_.face_size(mesh_.corner_face(*c)) >= 4) half = std::max(half, 0.5 * face_perimeter(mesh_.corner_face(*c)));
  return half;
}

double GeodesicPolarSolver::face_perimeter(int f) const {
  double perimeter = 0.0;
  for (int q = mesh_.face_begin(f); q < mesh_.face_end(f); ++q)
    perimeter +=
        glm::length(mesh_.internal_position(mesh_.corner_vertex(mesh_.next_corner(q))) -
                    mesh_.internal_position(mesh_.corner_vertex(q)));
  return perimeter;
}

PolarCoordinates GeodesicPolarSolver::compute(const Source& source, const GeodesicPolarOptions& options) {
  detail::validate_options(options);

  reset();
  fans_.sync();  // vertices moved by Mesh::update_positions
  max_distance_ = options.max_distance * mesh_.scale();  // internal units, like every distance below
  cover_faces_ = options.cover_faces;
  const detail::LocalMap map = detail::build_local_map(mesh_, source, options);
  for (const detail::Seed& s : map.seeds) seed(s.node, s.r, s.theta);
  for (const int node : touched_)
    if (node != map.frozen_source) heap_.push_or_decrease(node, nodes_[node].distance);
  window_ = Window{};
  if (options.window) {
    // Internal orientation: theta runs the other way when mirrored, so does the rotation.
    const PolarWindow& w = *options.window;
    const double rotation = map.mirror ? -w.rotation : w.rotation;
    window_ = Window{true, w.half_u * mesh_.scale(), w.half_v * mesh_.scale(),
                     std::min(w.half_u, w.half_v) * mesh_.scale(), std::cos(rotation), std::sin(rotation)};
  }
  const bool limited = max_distance_ < kInfinity || window_.active;
  radius_ = stop_ = max_distance_;
  deferred_.clear();
  if (limited && cover_faces_) {
    // The faces at the seeds (the source's faces) are met first.
    for (const int node : touched_)
      for (const int* c = mesh_.node_corners_begin(node); c < mesh_.node_corners_end(node); ++c)
        radius_ = std::max(radius_, (max_distance_ + face_perimeter(mesh_.corner_face(*c))) * (1.0 + options.eps) *
                                        (1.0 + 1e-12));
    stop_ = radius_;
  }
  if (limited) propagate<true>(options.eps, map.frozen_source);
  else propagate<false>(options.eps, map.frozen_source);
  if (limited) {
    // Report T only: r <= R, or r <= C with cover_faces (see propagate).
    reported_.clear();
    // A window query: only the expanded nodes within h of the window (see
    // in_window), and a vertex source (never popped).
    for (const int node : touched_)
      if (nodes_[node].distance <= radius_ &&
          (!window_.active || node == map.frozen_source ||
           (nodes_[node].expansions > 0 && in_window(node, nodes_[node], 1.0))))
        reported_.push_back(node);
  }

  // === Sparse result per vertex. A split vertex reports its nearest fan.
  PolarCoordinates result;
  result.frame = map.frame;
  result.resolved_source = map.resolved;
  result.mirrored = map.mirror;
  const auto order =
      detail::nearest_node_per_vertex(mesh_, limited ? reported_ : touched_, mark_,
                                      [&](int node) { return nodes_[node].distance; });
  result.vertices.resize(order.size());
  result.distance.resize(order.size());
  result.angle.resize(order.size());
  // The documented bound r >= |x - s| holds for every geodesic; rounding on
  // degenerate input (cancellation, needles) could otherwise undercut it.
  // Internal units until here, the caller's from here.
  const glm::dvec3 s = detail::source_position(mesh_, map.resolved);
  const glm::dvec3* const x = &mesh_.internal_position(0);
  const double to_caller = 1.0 / mesh_.scale();  // exact: a power of two
  for (size_t k = 0; k < order.size(); ++k) {
    const auto [vertex, node] = order[k];
    const double r = std::max(nodes_[node].distance, glm::length(x[vertex] - s)) * to_caller;
    double theta = map.mirror ? detail::wrap_angle(-nodes_[node].angle) : nodes_[node].angle;
    if (node == map.frozen_source) theta = 0.0;
    if (!std::isfinite(r) || !std::isfinite(theta))
      throw std::logic_error("dgpc internal error: non-finite result at vertex " + std::to_string(vertex));
    result.vertices[k] = vertex;
    result.distance[k] = r;
    result.angle[k] = theta;
  }
  result.stats.popped = popped_;
  result.stats.reached = static_cast<std::int64_t>(result.vertices.size());
  result.stats.step_ratio =
      result.stats.reached > 0 ? static_cast<double>(popped_) / static_cast<double>(result.stats.reached) : 0.0;
  return result;
}

PolarCoordinates geodesic_polar(const Mesh& mesh, const Source& source, const GeodesicPolarOptions& options) {
  GeodesicPolarSolver solver(mesh);
  return solver.compute(source, options);
}

}  // namespace dgpc
