// DGPC against a plain edge-graph Dijkstra on the same meshes, in the same run.
//
//   dgpc_bench [--repeat K] [--quick] [MESH.off|MESH.obj ...]
//
// Prints CSV: method,mesh,n_vertices,max_distance,reached,ms,vertices_per_ms,step_ratio,popped
// where ms is the median of K runs after one warm-up run, and popped the heap
// pops of one run (a local DGPC query pops a ring beyond the disk it reports). Ratios between rows
// of one run are the figures to quote; absolute times drift on shared machines.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "dgpc/exp_map.h"
#include "dgpc/geodesic_polar.h"
#include "dgpc/graph_distance.h"
#include "dgpc/mesh.h"
#include "dgpc/mesh_io.h"

namespace {

using dgpc::Mesh;

Mesh grid(int n) {
  std::vector<glm::dvec3> positions;
  std::vector<int> offsets{0}, corners;
  const double h = 1.0 / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) positions.push_back({i * h, j * h, 0.0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i;
      for (int c : {v, v + 1, v + n + 2}) corners.push_back(c);
      offsets.push_back(static_cast<int>(corners.size()));
      for (int c : {v, v + n + 2, v + n + 1}) corners.push_back(c);
      offsets.push_back(static_cast<int>(corners.size()));
    }
  return Mesh(std::move(positions), std::move(offsets), std::move(corners));
}

// UV sphere without poles' fans collapsing: latitude rings of quads split into
// triangles, plus a fan at each pole.
Mesh sphere(int rings, int segments) {
  const double pi = 3.141592653589793;
  std::vector<glm::dvec3> positions{{0, 0, 1}};
  std::vector<int> offsets{0}, corners;
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double th = pi * r / rings, ph = 2 * pi * (s + 0.5 * (r % 2)) / segments;
      positions.push_back({std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)});
    }
  positions.push_back({0, 0, -1});
  auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  auto tri = [&](int a, int b, int c) {
    corners.insert(corners.end(), {a, b, c});
    offsets.push_back(static_cast<int>(corners.size()));
  };
  for (int s = 0; s < segments; ++s) tri(0, ring(1, s), ring(1, s + 1));
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const int shift = r % 2;
      tri(ring(r, s), ring(r + 1, s + shift), ring(r + 1, s + 1 + shift));
      tri(ring(r, s), ring(r + 1, s + 1 + shift), ring(r, s + 1));
    }
  const int south = static_cast<int>(positions.size()) - 1;
  for (int s = 0; s < segments; ++s) tri(south, ring(rings - 1, s + 1), ring(rings - 1, s));
  return Mesh(std::move(positions), std::move(offsets), std::move(corners));
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double time_ms(const std::function<void()>& body) {
  const auto t0 = std::chrono::steady_clock::now();
  body();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The methods alternate, so that machine drift hits all alike and their
// ratios stay meaningful; each gets a warm-up run first.
void run(const std::string& name, const Mesh& mesh, int source, double radius, int repeat) {
  dgpc::GeodesicPolarSolver solver(mesh);
  dgpc::ExpMapSolver expmap(mesh);
  dgpc::GraphDistanceSolver graph(mesh);
  dgpc::GeodesicPolarOptions options;
  options.max_distance = radius;
  dgpc::PolarCoordinates polar, exp;
  dgpc::GraphDistances plain;
  auto run_dgpc = [&] { polar = solver.compute(dgpc::Source::at_vertex(source), options); };
  auto run_exp = [&] { exp = expmap.compute(dgpc::Source::at_vertex(source), options); };
  auto run_plain = [&] { plain = graph.compute(source, radius); };
  run_dgpc();
  run_exp();
  run_plain();
  std::vector<double> t_dgpc, t_exp, t_plain;
  for (int k = 0; k < repeat; ++k) {
    t_dgpc.push_back(time_ms(run_dgpc));
    t_exp.push_back(time_ms(run_exp));
    t_plain.push_back(time_ms(run_plain));
  }
  const double a = median(t_dgpc), b = median(t_plain), e = median(t_exp);
  const std::string r = std::isinf(radius) ? "inf" : std::to_string(radius);
  std::printf("dgpc,%s,%d,%s,%zu,%.3f,%.0f,%.4f,%lld\n", name.c_str(), mesh.n_vertices(), r.c_str(),
              polar.vertices.size(), a, polar.vertices.size() / a, polar.stats.step_ratio,
              static_cast<long long>(polar.stats.popped));
  std::printf("expmap,%s,%d,%s,%zu,%.3f,%.0f,%.4f,%lld\n", name.c_str(), mesh.n_vertices(), r.c_str(),
              exp.vertices.size(), e, exp.vertices.size() / e, exp.stats.step_ratio,
              static_cast<long long>(exp.stats.popped));
  std::printf("dijkstra,%s,%d,%s,%zu,%.3f,%.0f,%.4f,%lld\n", name.c_str(), mesh.n_vertices(), r.c_str(),
              plain.vertices.size(), b, plain.vertices.size() / b,
              static_cast<double>(plain.popped) / plain.vertices.size(), static_cast<long long>(plain.popped));
  std::fflush(stdout);
}

// A vertex near the centre of the bounding box, and a radius that reaches
// about `target` vertices on a uniform mesh of this density.
int central_vertex(const Mesh& mesh) {
  glm::dvec3 c(0.0);
  for (const auto& p : mesh.positions()) c += p;
  c /= static_cast<double>(mesh.n_vertices());
  int best = 0;
  for (int v = 1; v < mesh.n_vertices(); ++v)
    if (glm::length(mesh.position(v) - c) < glm::length(mesh.position(best) - c)) best = v;
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 7;
  bool quick = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--quick") quick = true;
    else files.push_back(a);
  }
  std::printf("method,mesh,n_vertices,max_distance,reached,ms,vertices_per_ms,step_ratio,popped\n");
  const double inf = dgpc::kInfinity;

  // Whole-mesh runs.
  {
    const Mesh g = grid(quick ? 99 : 316);  // 100,489 vertices
    run("grid", g, central_vertex(g), inf, repeat);
  }
  {
    const Mesh s = sphere(quick ? 100 : 400, quick ? 200 : 400);  // ~160k vertices
    run("sphere", s, 0, inf, repeat);
  }
  // Local queries of a fixed size (~1,000 vertices) on a small and a huge mesh:
  // the cost must not depend on the mesh size.
  for (const int n : {99, quick ? 499 : 1413}) {
    const Mesh g = grid(n);
    const double h = 1.0 / n;
    run("grid_local", g, central_vertex(g), 18.0 * h, repeat * 5);
  }
  for (const std::string& path : files) {
    dgpc::MeshArrays a = dgpc::read_mesh(path);
    const Mesh m(std::move(a.positions), std::move(a.face_offsets), std::move(a.face_vertices));
    const std::string name = path.substr(path.find_last_of('/') + 1);
    run(name, m, central_vertex(m), inf, repeat);
  }
  return 0;
}
