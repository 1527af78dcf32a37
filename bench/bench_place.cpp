// Live placement's core cost per mouse move (issue 10): the reused solver's
// decal query and the preview pass, on the wave grid of
// blender_scripts/bench_place.py (N x N quads, decal 0.1 x the diagonal, 40
// moves along the same path after 2 warm-up moves).
//
//   dgpc_bench_place [N ...]          (default 316 1000)
//   DGPC_BENCH_ONLY=window dgpc_bench_place 1000    (one query kind alone)
//
// Prints CSV: n_vertices,part,median_ms,min_ms,max_ms,reached,popped.
// Without Python, Blender or a GPU, so that the solver can be profiled alone
// (perf, callgrind). Quote ratios of one run; absolute times drift on shared machines.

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
#include "dgpc/uv.h"

namespace {

struct Stats {
  std::vector<double> ms;
  void add(double v) { ms.push_back(v); }
  void print(int n_vertices, const char* part, long reached, long popped) {
    std::vector<double> v = ms;
    std::sort(v.begin(), v.end());
    std::printf("%d,%s,%.2f,%.2f,%.2f,%ld,%ld\n", n_vertices, part, v[v.size() / 2], v.front(), v.back(), reached,
                popped);
  }
};

void bench(int n, int moves) {
  const dgpc::Mesh mesh = wave_grid(n);
  const double diag = std::sqrt(2.0 + 0.06 * 0.06);
  const double size = 0.1 * diag, margin = 0.05;
  const double radius = 0.5 * std::hypot(size, size) * (1.0 + margin);  // decal_logic.reach_radius, aspect 1
  dgpc::GeodesicPolarSolver solver(mesh);
  struct Part {
    Stats dgpc, preview, total;
    long reached = 0, popped = 0;
  } parts[2];
  // DGPC_BENCH_ROUNDS=R walks the path R times (for profilers: the queries then outweigh the set-up).
  const char* rounds_env = std::getenv("DGPC_BENCH_ROUNDS");
  const int rounds = rounds_env ? std::max(1, std::atoi(rounds_env)) : 1;
  // DGPC_BENCH_ONLY=disk or window: that query alone (its solver then builds the fan
  // records of the nodes it meets first, as in the add-on), no comparison.
  const char* only_env = std::getenv("DGPC_BENCH_ONLY");
  const int only = !only_env ? -1 : std::string(only_env) == "window" ? 1 : 0;
  for (int step = 0; step < rounds * (moves + 2); ++step) {
    const int k = step % (moves + 2);
    const double x = 0.35 + 0.3 * k / moves, y = 0.45 + 0.1 * std::sin(k / 5.0);
    const int i = std::min(n - 1, static_cast<int>(x * n)), j = std::min(n - 1, static_cast<int>(y * n));
    const int face = j * n + i;
    // The point on the face: the mean of its corners plus a fraction along its diagonal.
    glm::dvec3 p(0.0);
    for (int c = mesh.face_begin(face); c < mesh.face_end(face); ++c) p += mesh.position(mesh.corner_vertex(c));
    p *= 0.25;
    const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    const dgpc::PreviewOptions shown{size, 0.0, 1.0, false, margin, 1e-3 * size};
    // The same move twice, in alternating order: the disk query (the stamp's) and
    // the window query (the preview's), each with its preview pass.
    std::vector<int> faces[2];
    for (int pass = 0; pass < 2; ++pass) {
      const bool windowed = only >= 0 ? only == 1 : (pass + step) % 2 == 1;
      if (only >= 0 && pass == 1) break;
      const auto t0 = std::chrono::steady_clock::now();
      dgpc::GeodesicPolarOptions probe;
      probe.max_distance = 1e-300;
      const dgpc::PolarCoordinates at = solver.compute(dgpc::Source::on_face(face, p), probe);
      dgpc::GeodesicPolarOptions options;
      options.max_distance = radius;
      options.cover_faces = true;
      options.direction = dgpc::decal_right({0.0, 1.0, 0.0}, at.frame.normal);
      if (windowed) options.window = dgpc::PolarWindow{0.5 * size * (1.0 + margin), 0.5 * size * (1.0 + margin), 0.0};
      const dgpc::PolarCoordinates polar = solver.compute(dgpc::Source::on_face(face, p), options);
      const auto t1 = std::chrono::steady_clock::now();
      const dgpc::DecalPreview preview = dgpc::decal_preview(mesh, polar, shown);
      const auto t2 = std::chrono::steady_clock::now();
      if (preview.faces.empty()) std::abort();
      faces[windowed] = preview.faces;
      if (step < 2) continue;
      Part& part = parts[windowed];
      part.dgpc.add(ms(t0, t1));
      part.preview.add(ms(t1, t2));
      part.total.add(ms(t0, t2));
      part.reached = static_cast<long>(polar.vertices.size());
      part.popped = polar.stats.popped;
    }
    if (only < 0 && faces[0] != faces[1]) {
      std::fprintf(stderr, "move %d: the window query's preview differs from the disk query's\n", k);
      std::exit(1);
    }
  }
  const int nv = mesh.n_vertices();
  for (int windowed = 0; windowed < 2; ++windowed) {
    Part& part = parts[windowed];
    if (part.dgpc.ms.empty()) continue;
    const std::string name = windowed ? "_window" : "_disk";
    part.dgpc.print(nv, ("dgpc" + name).c_str(), part.reached, part.popped);
    part.preview.print(nv, ("preview" + name).c_str(), part.reached, part.popped);
    part.total.print(nv, ("total" + name).c_str(), part.reached, part.popped);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) sizes.push_back(std::atoi(argv[a]));
  if (sizes.empty()) sizes = {316, 1000};
  std::printf("n_vertices,part,median_ms,min_ms,max_ms,reached,popped\n");
  for (const int n : sizes) bench(n, 40);
  return 0;
}
