#include "shapes.h"

#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <tuple>
#include <utility>

#include <glm/geometric.hpp>

namespace dgpc::test {

namespace {

constexpr double kPi = 3.141592653589793238462643383279;

void add_face(Arrays& a, std::initializer_list<int> vs) {
  for (int v : vs) a.face_vertices.push_back(v);
  a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
}

Arrays empty_arrays() {
  Arrays a;
  a.face_offsets.push_back(0);
  return a;
}

void add_grid_vertices(Arrays& a, int nx, int ny, double h) {
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) a.positions.push_back({i * h, j * h, 0.0});
}

}  // namespace

Mesh make_mesh(const Arrays& a, const MeshOptions& options) {
  return Mesh(a.positions, a.face_offsets, a.face_vertices, options);
}

Arrays triangle_grid(int nx, int ny, double h, Diagonals diagonals) {
  Arrays a = empty_arrays();
  add_grid_vertices(a, nx, ny, h);
  const int w = nx + 1;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int v00 = j * w + i, v10 = v00 + 1, v01 = v00 + w, v11 = v01 + 1;
      if (diagonals == Diagonals::Uniform || (i + j) % 2 == 0) {
        add_face(a, {v00, v10, v11});
        add_face(a, {v00, v11, v01});
      } else {
        add_face(a, {v00, v10, v01});
        add_face(a, {v10, v11, v01});
      }
    }
  }
  return a;
}

Arrays quad_grid(int nx, int ny, double h) {
  Arrays a = empty_arrays();
  add_grid_vertices(a, nx, ny, h);
  const int w = nx + 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v00 = j * w + i;
      add_face(a, {v00, v00 + 1, v00 + w + 1, v00 + w});
    }
  return a;
}

Arrays jittered_grid(int nx, int ny, double amount, unsigned seed, double h) {
  Arrays a = triangle_grid(nx, ny, h);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount * h, amount * h);
  const int w = nx + 1;
  for (int j = 1; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      a.positions[j * w + i].x += u(rng);
      a.positions[j * w + i].y += u(rng);
    }
  return a;
}

Arrays mixed_polygon_mesh(int n) {
  // Rows of cells: j % 3 == 0 quads, == 1 triangle pairs, == 2 hexagons made of
  // two cells whose middle vertices are pushed out, so every hexagon is strictly convex.
  const int nx = 2 * n, ny = 3 * n + 1;
  Arrays a = empty_arrays();
  add_grid_vertices(a, nx, ny, 1.0);
  const int w = nx + 1;
  for (int j = 2; j < ny; j += 3)
    for (int i = 1; i < nx; i += 2) {
      a.positions[j * w + i].y -= 0.25;
      a.positions[(j + 1) * w + i].y += 0.25;
    }
  for (int j = 0; j < ny; ++j) {
    if (j % 3 == 2) {
      for (int i = 0; i < nx; i += 2) {
        const int b = j * w + i, t = b + w;
        add_face(a, {b, b + 1, b + 2, t + 2, t + 1, t});
      }
      continue;
    }
    for (int i = 0; i < nx; ++i) {
      const int v00 = j * w + i, v10 = v00 + 1, v01 = v00 + w, v11 = v01 + 1;
      if (j % 3 == 0) {
        add_face(a, {v00, v10, v11, v01});
      } else {
        add_face(a, {v00, v10, v11});
        add_face(a, {v00, v11, v01});
      }
    }
  }
  return a;
}

Arrays grid_with_hole(int n, int hole, bool fill_hole) {
  Arrays a = empty_arrays();
  add_grid_vertices(a, n, n, 1.0);
  const int w = n + 1;
  const int lo = (n - hole) / 2, hi = lo + hole;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i >= lo && i < hi && j >= lo && j < hi) continue;
      const int v00 = j * w + i;
      add_face(a, {v00, v00 + 1, v00 + w + 1, v00 + w});
    }
  if (fill_hole) {
    // The hole's boundary, counter-clockwise: one convex n-gon with collinear sides.
    std::vector<int> ring;
    for (int i = lo; i < hi; ++i) ring.push_back(lo * w + i);
    for (int j = lo; j < hi; ++j) ring.push_back(j * w + hi);
    for (int i = hi; i > lo; --i) ring.push_back(hi * w + i);
    for (int j = hi; j > lo; --j) ring.push_back(j * w + lo);
    for (int v : ring) a.face_vertices.push_back(v);
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  return a;
}

Arrays refine(const Arrays& a) {
  Arrays r = empty_arrays();
  r.positions = a.positions;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int u, int v) {
    const auto key = std::minmax(u, v);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const int id = static_cast<int>(r.positions.size());
    r.positions.push_back(0.5 * (a.positions[u] + a.positions[v]));
    mid.emplace(key, id);
    return id;
  };
  for (size_t f = 0; f + 1 < a.face_offsets.size(); ++f) {
    const int* c = a.face_vertices.data() + a.face_offsets[f];
    const int x = c[0], y = c[1], z = c[2];
    const int xy = midpoint(x, y), yz = midpoint(y, z), zx = midpoint(z, x);
    add_face(r, {x, xy, zx});
    add_face(r, {xy, y, yz});
    add_face(r, {zx, yz, z});
    add_face(r, {xy, yz, zx});
  }
  return r;
}

Arrays cone(int refinements) {
  Arrays a = empty_arrays();
  a.positions.push_back({0.0, 0.0, 1.0});
  for (int t = 0; t < 6; ++t) a.positions.push_back({std::cos(t * kPi / 3), std::sin(t * kPi / 3), 0.0});
  for (int t = 0; t < 6; ++t) add_face(a, {0, 1 + t, 1 + (t + 1) % 6});
  for (int k = 0; k < refinements; ++k) a = refine(a);
  return a;
}

Arrays hemisphere(int refinements) {
  Arrays a = cone(refinements);
  for (auto& p : a.positions) p = glm::normalize(p);
  return a;
}

Arrays cube_corner(int n) {
  Arrays a = empty_arrays();
  std::map<std::tuple<int, int, int>, int> index;
  auto vertex = [&](int x, int y, int z) {
    const auto key = std::make_tuple(x, y, z);
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const int id = static_cast<int>(a.positions.size());
    a.positions.push_back(glm::dvec3(x, y, z) / static_cast<double>(n));
    index.emplace(key, id);
    return id;
  };
  // Each square in its (u, v) coordinates with u x v along the inward normal.
  auto square = [&](auto at) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int v00 = at(i, j), v10 = at(i + 1, j), v11 = at(i + 1, j + 1), v01 = at(i, j + 1);
        add_face(a, {v00, v10, v11});
        add_face(a, {v00, v11, v01});
      }
  };
  square([&](int u, int v) { return vertex(u, v, 0); });  // z = 0: (x, y), normal +z
  square([&](int u, int v) { return vertex(v, 0, u); });  // y = 0: (z, x), normal +y
  square([&](int u, int v) { return vertex(0, u, v); });  // x = 0: (y, z), normal +x
  return a;
}

Arrays folded_grid(int nx, int ny, int fold, double angle) {
  Arrays a = triangle_grid(nx, ny, 1.0, Diagonals::Alternating);
  for (auto& p : a.positions)
    if (p.x > fold) {
      const double d = p.x - fold;
      p = {fold + d * std::cos(angle), p.y, d * std::sin(angle)};
    }
  return a;
}

glm::dvec3 ruffled_fan_rim(int t) {
  return {std::cos(t * kRuffleStep), std::sin(t * kRuffleStep), t % 2 == 0 ? kRuffleHeight : -kRuffleHeight};
}

Arrays ruffled_fan(int refinements) {
  Arrays a = empty_arrays();
  a.positions.push_back({0.0, 0.0, 0.0});
  for (int t = 0; t <= kRuffleTriangles; ++t) a.positions.push_back(ruffled_fan_rim(t));
  for (int t = 0; t < kRuffleTriangles; ++t) add_face(a, {0, 1 + t, 2 + t});
  for (int k = 0; k < refinements; ++k) a = refine(a);
  return a;
}

Arrays icosphere(int refinements) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Arrays a = empty_arrays();
  a.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (const auto& f : faces) add_face(a, {f[0], f[1], f[2]});
  for (int k = 0; k < refinements; ++k) a = refine(a);
  for (auto& p : a.positions) p = glm::normalize(p);
  return a;
}

Arrays noisy_grid(int n, double amplitude, unsigned seed) {
  Arrays a = triangle_grid(n, n, 1.0 / n, Diagonals::Alternating);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (auto& p : a.positions) p.z = u(rng);
  return a;
}

Arrays grid_with_fin() {
  Arrays a = triangle_grid(6, 6);
  const int top = static_cast<int>(a.positions.size());
  a.positions.push_back({3.5, 3.0, 1.0});
  for (int v : {3 * 7 + 3, 3 * 7 + 4, top}) a.face_vertices.push_back(v);
  a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  return a;
}

Arrays bowtie() {
  // Two 3x3 grids touching at one vertex: A's corner (3,3) is B's corner (0,0).
  Arrays a = triangle_grid(3, 3);
  Arrays b = triangle_grid(3, 3);
  const int shared = 15;
  std::vector<int> remap(b.positions.size());
  for (size_t v = 0; v < b.positions.size(); ++v) {
    if (v == 0) {
      remap[v] = shared;
      continue;
    }
    remap[v] = static_cast<int>(a.positions.size());
    a.positions.push_back(b.positions[v] + glm::dvec3(3, 3, 0));
  }
  for (size_t f = 1; f < b.face_offsets.size(); ++f) {
    for (int c = b.face_offsets[f - 1]; c < b.face_offsets[f]; ++c) a.face_vertices.push_back(remap[b.face_vertices[c]]);
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  return a;
}

Arrays moebius(int n) {
  Arrays a;
  a.face_offsets = {0};
  for (int i = 0; i < n; ++i) {
    const double u = 2.0 * kPi * i / n;
    for (int s : {-1, 1}) {
      const double w = 0.3 * s;
      a.positions.push_back({(1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u),
                             w * std::sin(u / 2)});
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1;
    int b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
    if (i == n - 1) std::swap(b0, b1);  // the half twist
    for (int v : {a0, b0, b1, a1}) a.face_vertices.push_back(v);
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  return a;
}

Arrays flat_moebius(int nx) {
  Arrays a = triangle_grid(nx, 1);
  const int w = nx + 1;
  const int s = 0, r = w, p = nx, q = w + nx;  // (0,0), (0,1), (nx,0), (nx,1)
  add_face(a, {p, r, s});
  add_face(a, {p, s, q});
  return a;
}

Arrays saddle(int n, double curvature) {
  Arrays a = triangle_grid(n, n, 2.0 / n);
  for (auto& p : a.positions) {
    p.x -= 1.0;
    p.y -= 1.0;
    p.z = curvature * (p.x * p.x - p.y * p.y);
  }
  return a;
}

Arrays transformed(const Arrays& a, const std::function<glm::dvec3(const glm::dvec3&)>& map) {
  Arrays b = a;
  for (auto& p : b.positions) p = map(p);
  return b;
}

std::vector<NamedMesh> all_fixtures() {
  std::vector<NamedMesh> out;
  out.push_back({"triangle_grid", triangle_grid(6, 5)});
  out.push_back({"alternating_grid", triangle_grid(6, 6, 0.5, Diagonals::Alternating)});
  out.push_back({"quad_grid", quad_grid(5, 7)});
  out.push_back({"jittered_grid", jittered_grid(8, 8, 0.2, 7)});
  out.push_back({"mixed_polygons", mixed_polygon_mesh(2)});
  out.push_back({"hole_open", grid_with_hole(8, 2, false)});
  out.push_back({"hole_filled", grid_with_hole(8, 4, true)});
  out.push_back({"cone", cone(2)});
  out.push_back({"hemisphere", hemisphere(3)});
  out.push_back({"cube_corner", cube_corner(3)});
  out.push_back({"folded_grid", folded_grid(6, 4, 3, 1.0)});
  out.push_back({"icosphere", icosphere(2)});
  out.push_back({"noisy_grid", noisy_grid(8, 0.01, 3)});
  out.push_back({"ruffled_fan", ruffled_fan(2)});
  out.push_back({"flat_moebius", flat_moebius(8)});
  out.push_back({"moebius", moebius(12)});
  {
    // Degenerate triangles: a vertex moved onto its neighbour's edge line (zero area),
    // another onto its neighbour (zero-length edge), a column squashed into needles.
    Arrays a = triangle_grid(6, 6);
    a.positions[2 * 7 + 2] = {2.0, 3.0, 0.0};
    a.positions[4 * 7 + 4] = a.positions[4 * 7 + 5];
    for (int j = 0; j <= 6; ++j) a.positions[j * 7 + 1].x = a.positions[j * 7].x + 1e-9;
    out.push_back({"degenerate_grid", a});
  }
  {
    Arrays a = quad_grid(5, 5);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (auto& p : a.positions) p.z = u(rng);
    out.push_back({"nonplanar_quads", a});
    Arrays b = mixed_polygon_mesh(2);
    for (auto& p : b.positions) p.z = u(rng);
    out.push_back({"nonplanar_polygons", b});
  }
  return out;
}

}  // namespace dgpc::test
