// Real meshes from Debian's libcgal-demo (fetched by scripts/fetch_meshes.sh
// into DGPC_MESH_DIR): every vertex query finite and within its bounds, and the
// local disk around each sampled vertex consistent with the edge-graph bound.

#include <cmath>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/geodesic_polar.h"
#include "dgpc/graph_distance.h"
#include "dgpc/mesh.h"
#include "dgpc/mesh_io.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

class RealMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(RealMesh, QueriesAreFiniteAndBounded) {
  const std::string path = std::string(DGPC_MESH_DIR) + "/" + GetParam();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "not fetched: " << path;
  MeshArrays a = read_mesh(path);
  const Mesh mesh(std::move(a.positions), std::move(a.face_offsets), std::move(a.face_vertices));
  const double size = mesh_size(mesh);
  GeodesicPolarSolver solver(mesh);
  GraphDistanceSolver graph(mesh);
  GeodesicPolarOptions options;
  options.max_distance = 0.1 * size;
  const int step = std::max(1, mesh.n_vertices() / 40);
  for (int s = 0; s < mesh.n_vertices(); s += step) {
    const PolarCoordinates result = solver.compute(Source::at_vertex(s), options);
    const GraphDistances bound = graph.compute(s);
    size_t b = 0;
    for (size_t k = 0; k < result.vertices.size(); ++k) {
      const int v = result.vertices[k];
      ASSERT_TRUE(std::isfinite(result.distance[k]) && std::isfinite(result.angle[k]));
      ASSERT_GE(result.angle[k], 0.0);
      ASSERT_LT(result.angle[k], kTwoPi);
      EXPECT_GE(result.distance[k], glm::length(mesh.position(v) - mesh.position(s)) * (1 - 1e-9)) << s << "->" << v;
      while (b < bound.vertices.size() && bound.vertices[b] < v) ++b;
      ASSERT_LT(b, bound.vertices.size());
      // Within the radius every vertex on the edge path was expanded, so the
      // path bounds r; beyond it, values come from unexpanded vertices.
      if (bound.distance[b] < options.max_distance) {
        EXPECT_LE(result.distance[k], bound.distance[b] * (1 + 1e-9)) << s << "->" << v;
      }
    }
    EXPECT_EQ(result.distance[std::lower_bound(result.vertices.begin(), result.vertices.end(), s) -
                              result.vertices.begin()],
              0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Cgal, RealMesh, ::testing::Values("bunny00.off", "elephant.off", "eight.off", "fandisk.off"),
                         [](const auto& info) { return info.param.substr(0, info.param.find('.')); });

}  // namespace
}  // namespace dgpc::test
