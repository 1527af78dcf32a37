// The sweep: every vertex of eight, elephant and fandisk as the source, and 500
// fixed-seed sources on bunny00 (libcgal-demo meshes, scripts/fetch_meshes.sh).
// Per source, the whole-mesh query has no NaN and lies between the straight
// line and the edge path; and radius-limited queries of several radii (one with
// cover_faces, as decals use it) equal it inside the radius. The whole-mesh
// query per source serves all its radius checks. Release only: it is the size
// of a benchmark.

#include <cmath>
#include <filesystem>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/geodesic_polar.h"
#include "dgpc/graph_distance.h"
#include "dgpc/mesh.h"
#include "dgpc/mesh_io.h"
#include "radius_check.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

// Every vertex as the source, except on bunny00: 500 of its 37,706 (fixed seed).
// fandisk, the largest share, runs as two tests (even and odd sources) so that
// ctest -j2 can balance it.
struct SweepCase {
  std::string file;
  int shard, shards;
};

class RealMeshSweep : public ::testing::TestWithParam<SweepCase> {};

TEST_P(RealMeshSweep, WholeIsBoundedAndRadiusEqualsWhole) {
  const std::string path = std::string(DGPC_MESH_DIR) + "/" + GetParam().file;
  const int samples = GetParam().file == "bunny00.off" ? 500 : 0;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "not fetched: " << path;
  MeshArrays a = read_mesh(path);
  const Mesh mesh(std::move(a.positions), std::move(a.face_offsets), std::move(a.face_vertices));
  const int n = mesh.n_vertices();
  double edge_sum = 0.0;
  int edges = 0;
  for (int c = 0; c < mesh.n_corners(); ++c, ++edges)
    edge_sum += glm::length(mesh.position(mesh.corner_vertex(mesh.next_corner(c))) -
                            mesh.position(mesh.corner_vertex(c)));
  const double h = edge_sum / edges;  // mean edge length

  std::vector<int> sources;
  if (samples == 0) {
    for (int v = GetParam().shard; v < n; v += GetParam().shards) sources.push_back(v);
  } else {
    std::mt19937 rng(20121);  // fixed seed
    std::uniform_int_distribution<int> pick(0, n - 1);
    for (int k = 0; k < samples; ++k) sources.push_back(pick(rng));
  }

  GeodesicPolarSolver solver(mesh);
  GraphDistanceSolver graph(mesh);
  std::vector<double> path_length(n);
  WholeReference reference(mesh);
  int bad_bounds = 0, bad_radius = 0;
  for (const int s : sources) {
    const PolarCoordinates whole = solver.compute(Source::at_vertex(s));
    reference.set(whole, 12.0 * h);
    const GraphDistances edge_path = graph.compute(s);
    std::fill(path_length.begin(), path_length.end(), kInfinity);
    for (size_t k = 0; k < edge_path.vertices.size(); ++k) path_length[edge_path.vertices[k]] = edge_path.distance[k];
    for (size_t k = 0; k < whole.vertices.size(); ++k) {
      const int v = whole.vertices[k];
      const double r = whole.distance[k], theta = whole.angle[k];
      const double line = glm::length(mesh.position(v) - mesh.position(s));
      const bool ok = std::isfinite(r) && std::isfinite(theta) && theta >= 0.0 && theta < kTwoPi &&
                      r >= line * (1.0 - 1e-12) && r <= path_length[v] * (1.0 + 1e-12);
      if (!ok && ++bad_bounds <= 5)
        ADD_FAILURE() << "source " << s << " vertex " << v << ": r " << r << " theta " << theta << ", straight line "
                      << line << ", edge path " << path_length[v];
    }
    for (const double radius : {2.5 * h, 6.0 * h, 12.0 * h}) {
      GeodesicPolarOptions options;
      options.max_distance = radius;
      bad_radius +=
          reference.compare(solver.compute(Source::at_vertex(s), options), radius, false, "source " + std::to_string(s)) >
          0;
    }
    GeodesicPolarOptions decal;
    decal.max_distance = 6.0 * h;
    decal.cover_faces = true;
    bad_radius += reference.compare(solver.compute(Source::at_vertex(s), decal), decal.max_distance, true,
                                    "source " + std::to_string(s)) > 0;
    if (bad_radius > 10) FAIL() << "stopping after " << bad_radius << " failed radius queries";
  }
  EXPECT_EQ(bad_bounds, 0);
  EXPECT_EQ(bad_radius, 0);
}

void PrintTo(const SweepCase& c, std::ostream* os) { *os << c.file << " " << c.shard << "/" << c.shards; }

INSTANTIATE_TEST_SUITE_P(Cgal, RealMeshSweep,
                         ::testing::Values(SweepCase{"eight.off", 0, 1}, SweepCase{"elephant.off", 0, 1},
                                           SweepCase{"fandisk.off", 0, 2}, SweepCase{"fandisk.off", 1, 2},
                                           SweepCase{"bunny00.off", 0, 1}),
                         [](const auto& info) {
                           const SweepCase& c = info.param;
                           return c.file.substr(0, c.file.find('.')) +
                                  (c.shards > 1 ? "_" + std::to_string(c.shard) : std::string());
                         });

}  // namespace
}  // namespace dgpc::test
