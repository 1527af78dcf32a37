#include "nonconvex_shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <utility>

#include <glm/geometric.hpp>

namespace dgpc::test {

namespace {

using glm::dvec2;
using glm::dvec3;

double orient(const dvec2& a, const dvec2& b, const dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}
bool opposite(double x, double y) { return (x > 0 && y < 0) || (x < 0 && y > 0); }
dvec2 xy(const dvec3& p) { return {p.x, p.y}; }

std::vector<dvec2> box(int x0, int y0) {
  return {{x0, y0}, {x0 + 1, y0}, {x0 + 1, y0 + 1}, {x0, y0 + 1}};
}

// Unit cell (x0, y0) as a quad, or as two triangles (either diagonal).
void add_cell(std::vector<std::vector<dvec2>>& faces, int x0, int y0, int kind) {
  const std::vector<dvec2> c = box(x0, y0);
  if (kind == 0) faces.push_back(c);
  else if (kind == 1) faces.insert(faces.end(), {{c[0], c[1], c[2]}, {c[0], c[2], c[3]}});
  else faces.insert(faces.end(), {{c[0], c[1], c[3]}, {c[1], c[2], c[3]}});
}

std::vector<dvec2> comb_corners(int teeth, bool base_points) {
  std::vector<dvec2> c{{0, 0}};
  if (base_points)
    for (int x = 1; x < 2 * teeth - 1; ++x) c.push_back({x, 0});
  c.push_back({2 * teeth - 1, 0});
  for (int k = teeth - 1; k >= 0; --k) {
    if (k < teeth - 1) c.push_back({2 * k + 1, 1});
    c.push_back({2 * k + 1, 3});
    c.push_back({2 * k, 3});
    if (k > 0) c.push_back({2 * k, 1});
  }
  return c;
}

}  // namespace

Arrays planar_faces(const std::vector<std::vector<dvec2>>& faces) {
  Arrays a;
  a.face_offsets.push_back(0);
  std::map<std::pair<double, double>, int> index;
  for (const auto& face : faces) {
    for (const dvec2& p : face) {
      const auto key = std::make_pair(p.x, p.y);
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, static_cast<int>(a.positions.size())).first;
        a.positions.push_back({p.x, p.y, 0.0});
      }
      a.face_vertices.push_back(it->second);
    }
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  return a;
}

Arrays l_face() { return planar_faces({{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}}); }
Arrays u_face() { return planar_faces({{{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}}); }
Arrays comb_face(int teeth) { return planar_faces({comb_corners(teeth, false)}); }
Arrays dart_quad() { return planar_faces({{{0, 0}, {3, 1}, {0, 2}, {1, 1}}}); }

Arrays star_face(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radius(0.25, 1.0), jitter(-0.3, 0.3);
  std::vector<dvec2> corners;
  for (int k = 0; k < n; ++k) {
    const double a = 6.283185307179586 * (k + jitter(rng)) / n, r = radius(rng);
    corners.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return planar_faces({corners});
}

Arrays l_in_square() {
  std::vector<std::vector<dvec2>> faces{{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 1}}};
  faces.push_back(box(1, 1));  // the notch
  for (int y = -1; y < 3; ++y)
    for (int x = -1; x < 3; ++x) {
      const bool in_l = x >= 0 && x <= 1 && y >= 0 && y <= 1;
      if (!in_l) add_cell(faces, x, y, (x + 2 * y + 4) % 3);
    }
  return planar_faces(faces);
}

Arrays u_on_strip() {
  std::vector<std::vector<dvec2>> faces{
      {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}};
  for (int y = -2; y < 0; ++y)
    for (int x = 0; x < 3; ++x) add_cell(faces, x, y, (x + y + 3) % 3);
  return planar_faces(faces);
}

Arrays comb_on_strip(int teeth) {
  std::vector<std::vector<dvec2>> faces{comb_corners(teeth, true)};
  for (int x = 0; x < 2 * teeth - 1; ++x) add_cell(faces, x, -1, x % 3);
  return planar_faces(faces);
}

std::vector<DomainPath> domain_paths(const Mesh& mesh, const dvec3& source) {
  // === The domain's boundary: edges of one face.
  std::map<std::pair<int, int>, int> uses;
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
      const int a = mesh.corner_vertex(c), b = mesh.corner_vertex(c + 1 < mesh.face_end(f) ? c + 1 : mesh.face_begin(f));
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::pair<dvec2, dvec2>> boundary, edges;
  std::vector<dvec2> boundary_corners;
  for (const auto& [edge, count] : uses) {
    edges.push_back({xy(mesh.position(edge.first)), xy(mesh.position(edge.second))});
    if (count == 1) {
      boundary.push_back({xy(mesh.position(edge.first)), xy(mesh.position(edge.second))});
      boundary_corners.push_back(boundary.back().first);
      boundary_corners.push_back(boundary.back().second);
    }
  }
  auto inside = [&](const dvec2& p) {  // in the closed domain: on an edge, or inside a face
    for (const auto& [a, b] : edges) {
      const dvec2 e = b - a;
      const double u = std::clamp(glm::dot(p - a, e) / glm::dot(e, e), 0.0, 1.0);
      if (glm::length(a + u * e - p) < 1e-12) return true;
    }
    for (int f = 0; f < mesh.n_faces(); ++f) {
      int winding = 0;
      for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
        const dvec2 a = xy(mesh.position(mesh.corner_vertex(c)));
        const dvec2 b = xy(mesh.position(mesh.corner_vertex(c + 1 < mesh.face_end(f) ? c + 1 : mesh.face_begin(f))));
        if (a.y <= p.y) {
          if (b.y > p.y && orient(a, b, p) > 0) ++winding;
        } else if (b.y <= p.y && orient(a, b, p) < 0) {
          --winding;
        }
      }
      if (winding != 0) return true;
    }
    return false;
  };
  // A straight segment inside the domain: it crosses no boundary edge, passes
  // through no boundary corner (within 1e-12; conservative: the path through it
  // is as long), and its points at 1/4, 1/2, 3/4 are inside.
  auto sees = [&](const dvec2& p, const dvec2& q) {
    if (p == q) return true;
    auto near = [](const dvec2& a, const dvec2& b, const dvec2& x) {  // x on [a, b], up to rounding
      const dvec2 e = b - a;
      const double u = std::clamp(glm::dot(x - a, e) / glm::dot(e, e), 0.0, 1.0);
      return glm::length(a + u * e - x) < 1e-12;
    };
    for (const auto& [a, b] : boundary)
      if (!near(a, b, p) && !near(a, b, q) && opposite(orient(p, q, a), orient(p, q, b)) &&
          opposite(orient(a, b, p), orient(a, b, q)))
        return false;
    for (const dvec2& w : boundary_corners)
      if (glm::length(w - p) > 1e-12 && glm::length(w - q) > 1e-12 && near(p, q, w)) return false;
    return inside(0.25 * (3.0 * p + q)) && inside(0.5 * (p + q)) && inside(0.25 * (p + 3.0 * q));
  };

  // === Dijkstra on the visibility graph: node n is the source.
  const int n = mesh.n_vertices();
  std::vector<dvec2> node(n + 1);
  for (int v = 0; v < n; ++v) node[v] = xy(mesh.position(v));
  node[n] = xy(source);
  std::vector<std::vector<char>> visible(n + 1, std::vector<char>(n + 1, 0));
  for (int a = 0; a <= n; ++a)
    for (int b = a + 1; b <= n; ++b) visible[a][b] = visible[b][a] = sees(node[a], node[b]);
  std::vector<double> dist(n + 1, std::numeric_limits<double>::infinity());
  std::vector<char> done(n + 1, 0);
  std::vector<int> order;
  dist[n] = 0.0;
  for (int step = 0; step <= n; ++step) {
    int best = -1;
    for (int a = 0; a <= n; ++a)
      if (!done[a] && (best < 0 || dist[a] < dist[best])) best = a;
    if (best < 0 || !std::isfinite(dist[best])) break;
    done[best] = 1;
    order.push_back(best);
    for (int b = 0; b <= n; ++b)
      if (visible[best][b] && !done[b]) dist[b] = std::min(dist[b], dist[best] + glm::length(node[b] - node[best]));
  }
  // === First directions along every shortest path (tight edges), in pop order.
  std::vector<std::vector<dvec2>> firsts(n + 1);
  for (const int t : order) {
    if (t == n) continue;
    for (const int u : order) {
      if (u == t || !visible[u][t] || dist[u] >= dist[t]) continue;
      if (std::abs(dist[u] + glm::length(node[t] - node[u]) - dist[t]) > 1e-10) continue;
      if (u == n) firsts[t].push_back(glm::normalize(node[t] - node[n]));
      else firsts[t].insert(firsts[t].end(), firsts[u].begin(), firsts[u].end());
    }
    std::vector<dvec2> unique;  // one entry per direction
    for (const dvec2& d : firsts[t])
      if (std::none_of(unique.begin(), unique.end(), [&](const dvec2& e) { return glm::length(d - e) <= 1e-10; }))
        unique.push_back(d);
    firsts[t] = std::move(unique);
  }
  std::vector<DomainPath> out(n);
  for (int v = 0; v < n; ++v) {
    out[v].r = dist[v];
    if (firsts[v].empty()) {
      out[v].first = source;
      continue;
    }
    out[v].first = source + dvec3(firsts[v][0], 0.0);
    for (const dvec2& d : firsts[v])
      if (glm::length(d - firsts[v][0]) > 1e-10) out[v].theta_defined = false;
  }
  return out;
}

}  // namespace dgpc::test
