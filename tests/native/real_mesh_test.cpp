// Real meshes from Debian's libcgal-demo (fetched by scripts/fetch_meshes.sh
// into DGPC_MESH_DIR): queries from vertices, edge points and face points are
// finite and within their bounds, and the local disk around each sampled source
// is consistent with the edge-graph bound. A missing mesh skips the test, unless
// DGPC_REQUIRE_FIXTURES=1 (scripts/test.sh, which fetched them): then it fails.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/geodesic_polar.h"
#include "dgpc/graph_distance.h"
#include "dgpc/mesh.h"
#include "dgpc/mesh_io.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

bool fixtures_required() {
  const char* v = std::getenv("DGPC_REQUIRE_FIXTURES");
  return v != nullptr && std::string(v) == "1";
}

class RealMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(RealMesh, QueriesAreFiniteAndBounded) {
  const std::string path = std::string(DGPC_MESH_DIR) + "/" + GetParam();
  if (!std::filesystem::exists(path)) {
    if (fixtures_required()) FAIL() << "missing (scripts/fetch_meshes.sh fetches it): " << path;
    GTEST_SKIP() << "not fetched: " << path;
  }
  MeshArrays a = read_mesh(path);
  const Mesh mesh(std::move(a.positions), std::move(a.face_offsets), std::move(a.face_vertices));
  const double size = mesh_size(mesh);
  GeodesicPolarSolver solver(mesh);
  GraphDistanceSolver graph(mesh);
  GeodesicPolarOptions options;
  options.max_distance = 0.1 * size;
  const int step = std::max(1, mesh.n_vertices() / 40);
  int edges = 0, faces = 0;
  std::vector<double> bound(mesh.n_vertices(), kInfinity);  // least seed distance + edge path, per vertex
  std::vector<int> bounded;                                 // where bound is set
  for (int s = 0; s < mesh.n_vertices(); s += step) {
    // A vertex, a point on one of its edges and a point inside one of its faces.
    const int c = mesh.vertex_corners_begin(s)[0], f = mesh.corner_face(c);
    const int next = mesh.corner_vertex(mesh.next_corner(c));
    glm::dvec3 centre(0.0);
    for (int k = mesh.face_begin(f); k < mesh.face_end(f); ++k) centre += mesh.position(mesh.corner_vertex(k));
    centre /= static_cast<double>(mesh.face_size(f));
    const glm::dvec3 inside = 0.7 * centre + 0.3 * mesh.position(s);
    for (const Source& source : {Source::at_vertex(s), Source::on_edge(s, next, 0.37), Source::on_face(f, inside)}) {
      const PolarCoordinates result = solver.compute(source, options);
      const Source& rs = result.resolved_source;
      edges += rs.kind == Source::Kind::Edge;
      faces += rs.kind == Source::Kind::Face;
      // The source point, and the vertices it seeds with their straight distances:
      // the upper bound is the least seed distance plus the edge path from there.
      glm::dvec3 p = mesh.position(s);
      std::vector<std::pair<int, double>> seeds{{s, 0.0}};
      if (rs.kind == Source::Kind::Edge) {
        p = (1 - rs.t) * mesh.position(rs.edge_a) + rs.t * mesh.position(rs.edge_b);
        seeds = {{rs.edge_a, glm::length(mesh.position(rs.edge_a) - p)},
                 {rs.edge_b, glm::length(mesh.position(rs.edge_b) - p)}};
      } else if (rs.kind == Source::Kind::Face) {
        p = rs.point;
        seeds.clear();
        for (int k = mesh.face_begin(f); k < mesh.face_end(f); ++k)
          seeds.push_back({mesh.corner_vertex(k), glm::length(mesh.position(mesh.corner_vertex(k)) - p)});
      }
      for (const int v : bounded) bound[v] = kInfinity;
      bounded.clear();
      for (const auto& [v, r0] : seeds) {
        const GraphDistances g = graph.compute(v, options.max_distance);
        for (size_t k = 0; k < g.vertices.size(); ++k) {
          bounded.push_back(g.vertices[k]);
          bound[g.vertices[k]] = std::min(bound[g.vertices[k]], r0 + g.distance[k]);
        }
      }
      for (size_t k = 0; k < result.vertices.size(); ++k) {
        const int v = result.vertices[k];
        ASSERT_TRUE(std::isfinite(result.distance[k]) && std::isfinite(result.angle[k]));
        ASSERT_GE(result.angle[k], 0.0);
        ASSERT_LT(result.angle[k], kTwoPi);
        EXPECT_GE(result.distance[k], glm::length(mesh.position(v) - p) * (1 - 1e-9) - 1e-12 * size)
            << "source at vertex " << s << " (kind " << static_cast<int>(rs.kind) << ") -> " << v;
        // Within the radius every vertex on the edge path was expanded, so the
        // path bounds r; beyond it, values come from unexpanded vertices.
        if (bound[v] < options.max_distance) {
          EXPECT_LE(result.distance[k], bound[v] * (1 + 1e-9) + 1e-12 * size)
              << "source at vertex " << s << " (kind " << static_cast<int>(rs.kind) << ") -> " << v;
        }
      }
      if (rs.kind == Source::Kind::Vertex) {
        const auto at = std::lower_bound(result.vertices.begin(), result.vertices.end(), s);
        ASSERT_TRUE(at != result.vertices.end() && *at == s);
        EXPECT_EQ(result.distance[at - result.vertices.begin()], 0.0);
      }
    }
  }
  // The edge and face points really were edge and face sources (not snapped away).
  EXPECT_GT(edges, 0);
  EXPECT_GT(faces, 0);
}

INSTANTIATE_TEST_SUITE_P(Cgal, RealMesh, ::testing::Values("bunny00.off", "elephant.off", "eight.off", "fandisk.off"),
                         [](const auto& info) { return info.param.substr(0, info.param.find('.')); });

}  // namespace
}  // namespace dgpc::test
