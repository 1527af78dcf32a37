// The first query at a place versus the same query again (issue 8 item 5,
// issue 10 item 2): a solver builds each node's fan record the first time it
// expands the node, so a decal stamped at a new place costs more than one
// stamped again where the solver has been.
//
//   dgpc_bench_fresh [N [quad|tri]]   (default 1000 and both: N x N quads, (N+1)^2 vertices)
//
// On an N x N quad grid and on the same grid with each quad split into two
// triangles, one solver queries 9 places 0.3 apart (disks of radius
// 0.074 x side, 0.1 x the diagonal decal with its margin, which do not
// overlap): first each place fresh, then each again warm. Prints CSV:
// grid,kind,median_ms,min_ms,max_ms,reached. Under callgrind the instruction
// counts of the two kinds are the inclusive costs of fresh_query and warm_query:
//
//   valgrind --tool=callgrind --callgrind-out-file=cg.out dgpc_bench_fresh 1000 quad
//   callgrind_annotate --inclusive=yes cg.out | grep -E "fresh_query|warm_query"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "wave_grid.h"

namespace {

// One stamp's query: a disk of geodesic radius `radius` around a vertex, with
// the faces it touches covered (as the add-on's stamp asks).
__attribute__((noinline)) long query(dgpc::GeodesicPolarSolver& solver, int vertex, double radius) {
  dgpc::GeodesicPolarOptions options;
  options.max_distance = radius;
  options.cover_faces = true;
  const dgpc::PolarCoordinates polar = solver.compute(dgpc::Source::at_vertex(vertex), options);
  return static_cast<long>(polar.vertices.size());
}
// Two wrappers (the counters keep the linker from folding them into one).
volatile int fresh_count = 0, warm_count = 0;
__attribute__((noinline)) long fresh_query(dgpc::GeodesicPolarSolver& s, int v, double r) {
  fresh_count = fresh_count + 1;
  return query(s, v, r);
}
__attribute__((noinline)) long warm_query(dgpc::GeodesicPolarSolver& s, int v, double r) {
  warm_count = warm_count + 2;
  return query(s, v, r);
}

void print(const char* grid_name, const char* kind, std::vector<double> ms, long reached) {
  std::sort(ms.begin(), ms.end());
  std::printf("%s,%s,%.2f,%.2f,%.2f,%ld\n", grid_name, kind, ms[ms.size() / 2], ms.front(), ms.back(), reached);
}

void bench(int n, bool triangles) {
  const dgpc::Mesh mesh = wave_grid(n, triangles);
  const double radius = 0.5 * std::hypot(0.1 * std::sqrt(2.0), 0.1 * std::sqrt(2.0)) * 1.05;
  std::vector<int> places;
  for (const double y : {0.2, 0.5, 0.8})
    for (const double x : {0.2, 0.5, 0.8})
      places.push_back(static_cast<int>(std::lround(y * n)) * (n + 1) + static_cast<int>(std::lround(x * n)));
  dgpc::GeodesicPolarSolver solver(mesh);
  const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  std::vector<double> fresh, warm;
  long reached = 0;
  for (const int v : places) {
    const auto t0 = std::chrono::steady_clock::now();
    reached = fresh_query(solver, v, radius);
    fresh.push_back(ms(t0, std::chrono::steady_clock::now()));
  }
  for (const int v : places) {
    const auto t0 = std::chrono::steady_clock::now();
    if (warm_query(solver, v, radius) <= 0) std::abort();
    warm.push_back(ms(t0, std::chrono::steady_clock::now()));
  }
  char name[64];
  std::snprintf(name, sizeof name, "%s%d", triangles ? "tri" : "quad", n);
  print(name, "fresh", fresh, reached);
  print(name, "warm", warm, reached);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1000;
  const std::string only = argc > 2 ? argv[2] : "";
  if (n < 10 || (!only.empty() && only != "quad" && only != "tri")) {
    std::fprintf(stderr, "usage: dgpc_bench_fresh [N >= 10 [quad|tri]]\n");
    return 2;
  }
  std::printf("grid,kind,median_ms,min_ms,max_ms,reached\n");
  if (only != "tri") bench(n, false);
  if (only != "quad") bench(n, true);
  return 0;
}
