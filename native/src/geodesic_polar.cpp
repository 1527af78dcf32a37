#include "dgpc/geodesic_polar.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "local_map.h"

namespace dgpc {

namespace {

constexpr double kPi = 3.141592653589793238462643383279;
constexpr double kTwoPi = 2.0 * kPi;

enum State : std::uint8_t { kUntouched = 0, kReached = 1, kFrozen = 2 };

// 4 * area of the triangle with side lengths x, y, z, by Kahan's stable Heron
// formula; negative when the lengths violate the triangle inequality.
double kahan_heron(double x, double y, double z) {
  // Sort so that a >= b >= c.
  double a = x, b = y, c = z;
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  const double q = c - (a - b);
  if (q < 0.0) return -1.0;
  const double product = (a + (b + c)) * q * (c + (a - b)) * (a + (b - c));
  return product >= 0.0 ? std::sqrt(product) : -1.0;
}

// theta wrapped into [0, 2*pi), for arguments within one turn of that range.
double wrap_near(double theta) {
  if (theta < 0.0) theta += kTwoPi;
  else if (theta >= kTwoPi) theta -= kTwoPi;
  return theta < kTwoPi && theta >= 0.0 ? theta : 0.0;
}

}  // namespace

GeodesicPolarSolver::GeodesicPolarSolver(const Mesh& mesh)
    : mesh_(mesh),
      distance_(mesh.n_nodes(), kInfinity),
      angle_(mesh.n_nodes(), 0.0),
      state_(mesh.n_nodes(), kUntouched),
      parent_(mesh.n_nodes()) {
  heap_.resize(mesh.n_nodes());
}

void GeodesicPolarSolver::reset() {
  for (const int node : touched_) {
    distance_[node] = kInfinity;
    angle_[node] = 0.0;
    state_[node] = kUntouched;
  }
  touched_.clear();
  heap_.clear();
  popped_ = 0;
}

void GeodesicPolarSolver::push(int node) { heap_.push_or_decrease(node, distance_[node]); }

void GeodesicPolarSolver::seed(int node, double r, double theta) {
  if (state_[node] == kFrozen) return;  // a vertex shared by two seeded faces: first wins (same r)
  if (state_[node] == kUntouched) touched_.push_back(node);
  state_[node] = kFrozen;
  distance_[node] = r;
  angle_[node] = theta;
}

void GeodesicPolarSolver::accept(int i, double r, double theta, double max_distance, int pa, int pb) {
  if (state_[i] == kUntouched) {
    touched_.push_back(i);
    state_[i] = kReached;
  }
  // Re-expand only on a real change of r; a same-parent refresh with equal r
  // just takes the refreshed theta.
  const bool changed = r < distance_[i];
  distance_[i] = r;
  angle_[i] = theta;
  parent_[i] = {pa, pb};
  if (changed && r < max_distance) push(i);
}

// === The extended Euclidean update (paper eqs. 7-14) of node i from the edge
// (j, k) of its one-ring boundary, where j was just popped.
//
// Worked in a 2D frame of the triangle (i, j, k): j at the origin, k on the
// +x axis, i above it. The virtual source s' has distances U_j, U_k to j, k and
// lies below the axis. The update is Euclidean when the segment s'->i crosses
// the open edge (j, k) (the quadrilateral is convex); otherwise, or when s'
// does not exist, it falls back to Dijkstra's update from j or k.
//
// `sigma` is +1 when (i, j, k) runs counter-clockwise in the face's internal
// orientation, which fixes the direction of the arc from theta_j to theta_k.
void GeodesicPolarSolver::relax_from_edge(int i, int j, int k, int sigma, double eps, double max_distance,
                                          int frozen_source) {
  if (state_[i] == kFrozen) return;
  const glm::dvec3& pi = mesh_.node_position(i);
  const glm::dvec3& pj = mesh_.node_position(j);
  const double uj = distance_[j];
  const double from_j = uj + glm::length(pi - pj);
  const double uk = k == frozen_source ? kInfinity : distance_[k];

  if (!(uk < kInfinity)) {
    if (improves(i, from_j, eps, j, -1)) accept(i, from_j, angle_[j], max_distance, j, -1);
    return;
  }
  const glm::dvec3& pk = mesh_.node_position(k);
  const double from_k = uk + glm::length(pi - pk);
  // Every candidate is at least the farther parent's distance minus its edge
  // (triangle inequality about s'); vertices behind the front usually fail here.
  const double current = distance_[i];
  if (current <= std::max(uj - (from_j - uj), uk - (from_k - uk))) return;

  // All 2D coordinates below are scaled by |e| = |v_k - v_j|, which saves the divisions.
  const glm::dvec3 e = pk - pj;
  const glm::dvec3 d = pi - pj;
  const double len2 = glm::dot(e, e);
  double candidate = std::min(from_j, from_k);
  bool euclidean = false;
  double xs = 0.0, ys = 0.0, xi = 0.0, yi = 0.0, cross_num = 0.0;
  if (len2 > 0.0) {
    xi = glm::dot(d, e);
    yi = glm::length(glm::cross(d, e));
    const double h = kahan_heron(uj, uk, std::sqrt(len2));
    if (h >= 0.0 && yi > 0.0) {
      xs = 0.5 * ((uj - uk) * (uj + uk) + len2);
      ys = -0.5 * h;
      // s'->i crosses the open edge (j, k) iff 0 < crossing < |e|; in scaled terms:
      cross_num = xs * yi - xi * ys;
      if (cross_num > 0.0 && cross_num < len2 * (yi - ys)) {
        candidate = std::sqrt((xi - xs) * (xi - xs) + (yi - ys) * (yi - ys)) / std::sqrt(len2);
        euclidean = true;
      }
    }
  }
  const int pa = euclidean ? std::min(j, k) : (from_j <= from_k ? j : k);
  const int pb = euclidean ? std::max(j, k) : -1;
  if (!improves(i, candidate, eps, pa, pb)) return;

  double theta;
  if (!euclidean) {
    theta = from_j <= from_k ? angle_[j] : angle_[k];
  } else {
    // eq. 14: interpolate by the angle at s', along the arc whose direction the
    // geometry fixes (s' sees j -> k counter-clockwise iff (i, j, k) is clockwise).
    const double phi_kj = std::atan2(-ys * len2, xs * xs - xs * len2 + ys * ys);
    const double phi_ij = std::atan2(cross_num, -xs * (xi - xs) - ys * (yi - ys));
    const double alpha = phi_kj > 0.0 ? std::clamp(phi_ij / phi_kj, 0.0, 1.0) : 0.0;
    double delta = angle_[k] - angle_[j];  // both in [0, 2*pi): bring into [-pi, pi]
    if (delta > kPi) delta -= kTwoPi;
    else if (delta < -kPi) delta += kTwoPi;
    const double expected = -sigma;
    if (delta * expected < 0.0 && std::abs(delta) > 0.5 * kPi) delta += expected * kTwoPi;
    theta = wrap_near(angle_[j] + alpha * delta);
  }
  accept(i, candidate, theta, max_distance, pa, pb);
}

// Algorithm 1's test, plus one refinement. r is stationary along the optimal
// path, so a parent's improvement far below eps still moves its children's
// theta to first order. An update from the same parent(s) as the current value
// therefore always replaces it unless it is worse, so that theta stays a
// function of the parents' final values.
bool GeodesicPolarSolver::improves(int i, double candidate, double eps, int pa, int pb) const {
  const double current = distance_[i];
  if (current > candidate * (1.0 + eps)) return true;
  return parent_[i].a == pa && parent_[i].b == pb && candidate <= current;
}

// === Algorithm 1: label-correcting propagation over the flattened fan rings.
void GeodesicPolarSolver::propagate(double max_distance, double eps, int frozen_source) {
  while (!heap_.empty()) {
    const int j = heap_.pop();
    ++popped_;
    const int* r = mesh_.node_ring_begin(j);
    const int* const end = mesh_.node_ring_end(j);
    while (r < end) {
      const int m = *r++;  // the face's other nodes, counter-clockwise after j
      const int next = r[0], prev = r[m - 1];
      if (m == 2) {
        // Triangle (j, next, prev): each other vertex from the edge at j opposite it.
        relax_from_edge(next, j, prev, -1, eps, max_distance, frozen_source);
        relax_from_edge(prev, j, next, +1, eps, max_distance, frozen_source);
      } else {
        // Polygon (Section 4.2): every other vertex i from the face edges at j
        // on i's one-ring boundary, i.e. those that do not touch i.
        for (int t = 0; t < m; ++t) {
          if (t != 0) relax_from_edge(r[t], j, next, +1, eps, max_distance, frozen_source);
          if (t != m - 1) relax_from_edge(r[t], j, prev, -1, eps, max_distance, frozen_source);
        }
      }
      r += m;
    }
  }
}

PolarCoordinates GeodesicPolarSolver::compute(const Source& source, const GeodesicPolarOptions& options) {
  if (!(options.eps >= 0.0) || !std::isfinite(options.eps))
    throw InvalidInput("eps must be finite and >= 0, got " + std::to_string(options.eps));
  if (!(options.max_distance > 0.0))
    throw InvalidInput("max_distance must be > 0, got " + std::to_string(options.max_distance));
  if (!(options.snap_tolerance >= 0.0 && options.snap_tolerance < 0.5))
    throw InvalidInput("snap_tolerance must be in [0, 0.5), got " + std::to_string(options.snap_tolerance));
  if (options.direction) {
    const glm::dvec3& d = *options.direction;
    if (!(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z)) || glm::length(d) == 0.0)
      throw InvalidInput("direction must be a finite, non-zero vector");
  }

  reset();
  detail::LocalMap map = detail::build_local_map(mesh_, source, options);
  for (const detail::Seed& s : map.seeds) seed(s.node, s.r, s.theta);
  for (const int node : touched_)
    if (node != map.frozen_source && distance_[node] < options.max_distance) push(node);
  propagate(options.max_distance, options.eps, map.frozen_source);

  // === Sparse result per vertex. A split vertex reports its nearest fan.
  PolarCoordinates result;
  result.frame = map.frame;
  result.resolved_source = map.resolved;
  std::vector<std::pair<int, int>> order;  // (vertex, node)
  order.reserve(touched_.size());
  for (const int node : touched_) order.emplace_back(mesh_.node_vertex(node), node);
  std::sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && distance_[a.second] < distance_[b.second]);
  });
  result.vertices.reserve(order.size());
  result.distance.reserve(order.size());
  result.angle.reserve(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && order[k].first == order[k - 1].first) continue;
    const int node = order[k].second;
    const double r = distance_[node];
    double theta = map.mirror ? detail::wrap_angle(-angle_[node]) : angle_[node];
    if (node == map.frozen_source) theta = 0.0;
    if (!std::isfinite(r) || !std::isfinite(theta))
      throw std::logic_error("dgpc internal error: non-finite result at vertex " + std::to_string(order[k].first));
    result.vertices.push_back(order[k].first);
    result.distance.push_back(r);
    result.angle.push_back(theta);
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
