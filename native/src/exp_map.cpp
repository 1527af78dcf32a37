#include "dgpc/exp_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "local_map.h"
#include "sparse_result.h"

namespace dgpc {

namespace {

enum State : std::uint8_t { kUntouched = 0, kQueued = 1, kDone = 2 };

// Rotates the tangent pair (t1, t2) by the minimal rotation taking normal a to
// normal b (Rodrigues), then re-orthonormalises it about b. For b = -a it turns
// the pair by pi about t1 (t2 and the normal reversed), still a rotation.
void transport(glm::dvec3& t1, glm::dvec3& t2, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 axis = glm::cross(a, b);
  const double s = glm::length(axis), c = glm::dot(a, b);
  if (s > 0.0) {
    const glm::dvec3 k = axis / s;
    auto rotate = [&](const glm::dvec3& v) { return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c); };
    t1 = rotate(t1);
  }
  t1 -= glm::dot(t1, b) * b;
  const double len = glm::length(t1);
  if (len > 0.0) t1 /= len;
  t2 = glm::cross(b, t1);
}

}  // namespace

ExpMapSolver::ExpMapSolver(const Mesh& mesh)
    : mesh_(mesh), nodes_(mesh.n_nodes()), normals_(mesh.n_nodes()), has_normal_(mesh.n_nodes(), 0), fans_(mesh) {
  heap_.resize(mesh.n_nodes());
}

// Angle-weighted vertex normal of the node's fan, internal orientation.
glm::dvec3 ExpMapSolver::normal(int node) {
  if (has_normal_[node]) return normals_[node];
  const Mesh& m = mesh_;
  const glm::dvec3& p = m.internal_node_position(node);
  glm::dvec3 sum(0.0);
  for (const int* it = m.node_corners_begin(node); it < m.node_corners_end(node); ++it) {
    const int c = *it;
    const glm::dvec3 a = m.internal_position(m.corner_vertex(m.next_corner(c))) - p;
    const glm::dvec3 b = m.internal_position(m.corner_vertex(m.prev_corner(c))) - p;
    const glm::dvec3 n = m.internal_face_normal(m.corner_face(c));
    const double len = glm::length(n);
    if (len > 0.0) sum += std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * (n / len);
  }
  const double len = glm::length(sum);
  normals_[node] = len > 0.0 ? sum / len : glm::dvec3(0, 0, 1);
  has_normal_[node] = 1;
  return normals_[node];
}

PolarCoordinates ExpMapSolver::compute(const Source& source, const GeodesicPolarOptions& options) {
  detail::validate_options(options);
  fans_.sync();  // vertices moved by Mesh::update_positions
  if (normals_revision_ != mesh_.geometry_revision()) {
    std::fill(has_normal_.begin(), has_normal_.end(), 0);
    normals_revision_ = mesh_.geometry_revision();
  }
  for (const int node : touched_) nodes_[node] = NodeState{};
  touched_.clear();
  heap_.clear();

  const detail::LocalMap map = detail::build_local_map(mesh_, source, options);
  // Work in the internal orientation, like the seeds' angles.
  const glm::dvec3 n0 = map.mirror ? -map.frame.normal : map.frame.normal;
  const glm::dvec3 e1 = map.frame.e1, e2 = glm::cross(n0, e1);
  auto touch = [&](int node) {
    if (nodes_[node].state == kUntouched) touched_.push_back(node);
  };
  for (const detail::Seed& s : map.seeds) {
    NodeState& n = nodes_[s.node];
    if (n.state != kUntouched) continue;
    touch(s.node);
    n.key = s.r;
    n.u = {s.r * std::cos(s.theta), s.r * std::sin(s.theta)};
    n.t1 = e1;
    n.t2 = e2;
    transport(n.t1, n.t2, n0, normal(s.node));
    n.parent = -2;  // seed
    n.state = kQueued;
    heap_.push_or_decrease(s.node, n.key);
  }

  std::int64_t popped = 0;
  while (!heap_.empty()) {
    const int q = heap_.pop();
    NodeState& nq = nodes_[q];
    ++popped;
    if (!heap_.empty()) fans_.prefetch(heap_.top());  // as the DGPC solver does
    const detail::FanCache::Span fan = fans_.get(q);
    const glm::dvec3& pq = mesh_.internal_node_position(q);
    if (nq.parent != -2) {
      // Upwind average over processed neighbours, weighted by inverse distance.
      // q's frame is the source frame rotated by the minimal rotation taking the
      // source normal to q's normal (Schmidt et al. 2006, Sec. 3), as the seeds'
      // are: it depends on q's normal only, not on the Dijkstra path to q. (A frame
      // chained along the tree picks up the path's holonomy.)
      nq.t1 = e1;
      nq.t2 = e2;
      transport(nq.t1, nq.t2, n0, normal(q));
      glm::dvec2 sum(0.0), same(0.0);
      double weights = 0.0;
      int n_same = 0;
      auto offer = [&](int r) {
        const NodeState& nr = nodes_[r];
        if (nr.state != kDone) return;
        const glm::dvec3 d = pq - mesh_.internal_node_position(r);
        const double len = glm::length(d);
        if (!(len > 0.0)) {  // a coincident neighbour: its estimate is q's (an infinite weight)
          same += nr.u;
          ++n_same;
          return;
        }
        const double w = 1.0 / len;
        sum += w * (nr.u + glm::dvec2(glm::dot(d, nr.t1), glm::dot(d, nr.t2)));
        weights += w;
      };
      detail::for_each_edge(mesh_, q, fan, [&](int r, double) { offer(r); });
      nq.u = n_same > 0 ? same / static_cast<double>(n_same) : weights > 0.0 ? sum / weights : nodes_[nq.parent].u;
    }
    nq.state = kDone;
    if (!(nq.key < options.max_distance * mesh_.scale())) continue;  // beyond the radius: a value, no expansion
    auto relax = [&](int r, double len) {
      NodeState& nr = nodes_[r];
      if (nr.state == kDone) return;
      const double candidate = nq.key + len;
      if (candidate < nr.key) {
        touch(r);
        nr.key = candidate;
        nr.parent = q;
        nr.state = kQueued;
        heap_.push_or_decrease(r, candidate);
      }
    };
    detail::for_each_edge(mesh_, q, fan, relax);
  }

  PolarCoordinates result;
  result.frame = map.frame;
  result.resolved_source = map.resolved;
  result.mirrored = map.mirror;
  const auto order = detail::nearest_node_per_vertex(mesh_, touched_, mark_,
                                                     [&](int node) { return glm::length(nodes_[node].u); });
  for (const auto& [vertex, node] : order) {
    const glm::dvec2 u = nodes_[node].u;
    const double r = glm::length(u) / mesh_.scale();  // internal units to the caller's
    double theta = node == map.frozen_source || !(r > 0.0) ? 0.0 : detail::wrap_angle(std::atan2(u.y, u.x));
    if (map.mirror) theta = detail::wrap_angle(-theta);
    if (!std::isfinite(r) || !std::isfinite(theta))
      throw std::logic_error("dgpc internal error: non-finite exp-map result at vertex " + std::to_string(vertex));
    result.vertices.push_back(vertex);
    result.distance.push_back(r);
    result.angle.push_back(theta);
  }
  result.stats.popped = popped;
  result.stats.reached = static_cast<std::int64_t>(result.vertices.size());
  result.stats.step_ratio = result.stats.reached > 0 ? static_cast<double>(popped) / result.stats.reached : 0.0;
  return result;
}

PolarCoordinates exp_map(const Mesh& mesh, const Source& source, const GeodesicPolarOptions& options) {
  ExpMapSolver solver(mesh);
  return solver.compute(source, options);
}

}  // namespace dgpc
