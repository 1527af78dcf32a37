// The "Magic Wand" dab (issue 11): the core's part of one local resampling, DGPC
// in the disk, eq. 16's smoothing, eq. 17's reprojection and Mesh::update_positions,
// on jittered triangle grids of growing size, the disk holding ~`disk` vertices.
//
//   dgpc_bench_relax [--dabs K] [--disk N] [--sizes n1,n2,...] [--quality]
//
// --quality also measures the before/after face quality per dab (the CLI's and
// the operator's statistics; a brush skips it).
// Prints CSV: mesh,n_vertices,radius,dabs,disk_vertices,moved,relax_ms,update_ms,dab_ms,dab_ms_max,dab_cpu_ms
// where the *_ms are wall-clock medians over K dabs along a stroke (each dab applied before the
// next, as a brush does) after one warm-up dab; dab_ms = relax_ms + update_ms per dab,
// dab_ms_max the slowest dab and dab_cpu_ms the median of the thread's CPU time per dab.
// The cost must not grow with the mesh: compare the rows of one run.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <time.h>

#include "dgpc/mesh.h"
#include "dgpc/resample.h"

namespace {

// (n+1)^2 vertices on the unit square, interior ones jittered by 0.3 h (seeded).
dgpc::Mesh jittered_grid(int n) {
  std::vector<glm::dvec3> positions;
  std::vector<int> offsets{0}, corners;
  const double h = 1.0 / n;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.3 * h, 0.3 * h);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool interior = i > 0 && j > 0 && i < n && j < n;
      positions.push_back({i * h + (interior ? u(rng) : 0.0), j * h + (interior ? u(rng) : 0.0), 0.0});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i;
      for (int c : {v, v + 1, v + n + 2}) corners.push_back(c);
      offsets.push_back(static_cast<int>(corners.size()));
      for (int c : {v, v + n + 2, v + n + 1}) corners.push_back(c);
      offsets.push_back(static_cast<int>(corners.size()));
    }
  return dgpc::Mesh(std::move(positions), std::move(offsets), std::move(corners));
}

// This thread's CPU time: on a shared, overloaded host the wall clock also counts
// the time the scheduler gave to others.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int dabs = 60, disk = 2000;
  bool quality = false;
  std::vector<int> sizes{316, 1000};  // ~100k and ~1M vertices
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--quality") quality = true;
    else if (a == "--dabs" && k + 1 < argc) dabs = std::max(1, std::atoi(argv[++k]));
    else if (a == "--disk" && k + 1 < argc) disk = std::max(10, std::atoi(argv[++k]));
    else if (a == "--sizes" && k + 1 < argc) {
      sizes.clear();
      for (std::string s = argv[++k]; !s.empty();) {
        const size_t comma = s.find(',');
        sizes.push_back(std::atoi(s.substr(0, comma).c_str()));
        s = comma == std::string::npos ? "" : s.substr(comma + 1);
      }
    } else {
      std::fprintf(stderr, "usage: dgpc_bench_relax [--dabs K] [--disk N] [--sizes n1,n2,...] [--quality]\n");
      return 2;
    }
  }
  std::printf("mesh,n_vertices,radius,dabs,disk_vertices,moved,relax_ms,update_ms,dab_ms,dab_ms_max,dab_cpu_ms\n");
  for (const int n : sizes) {
    dgpc::Mesh mesh = jittered_grid(n);
    const double h = 1.0 / n;
    dgpc::RelaxOptions options;
    options.radius = std::sqrt(disk / 3.141592653589793) * h;  // pi R^2 / h^2 vertices in the disk
    options.measure_quality = quality;
    dgpc::RelaxSolver solver(mesh);
    std::vector<double> relax_ms, update_ms, total, cpu;
    double disk_sum = 0.0, moved_sum = 0.0;
    for (int d = -1; d < dabs; ++d) {
      // A stroke across the middle: dabs a fifth of the radius apart.
      const double x = 0.5 - 0.1 * options.radius * dabs + 0.2 * options.radius * std::max(d, 0);
      const int i = std::clamp(static_cast<int>(std::lround(x * n)), 1, n - 1);
      const dgpc::Source source = dgpc::Source::at_vertex((n / 2) * (n + 1) + i);
      const double c0 = thread_cpu_ms();
      const auto t0 = std::chrono::steady_clock::now();
      const dgpc::RelaxResult r = solver.compute(source, options);
      const auto t1 = std::chrono::steady_clock::now();
      mesh.update_positions(r.vertices, r.positions);
      const auto t2 = std::chrono::steady_clock::now();
      const double c1 = thread_cpu_ms();
      if (d < 0) continue;  // warm-up
      cpu.push_back(c1 - c0);
      relax_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      update_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      total.push_back(relax_ms.back() + update_ms.back());
      disk_sum += r.stats.disk;
      moved_sum += r.stats.moved;
    }
    std::printf("grid%d,%d,%.6g,%d,%.0f,%.0f,%.3f,%.3f,%.3f,%.3f,%.3f\n", n, mesh.n_vertices(), options.radius, dabs,
                disk_sum / dabs, moved_sum / dabs, median(relax_ms), median(update_ms), median(total),
                *std::max_element(total.begin(), total.end()), median(cpu));
    std::fflush(stdout);
  }
  return 0;
}
