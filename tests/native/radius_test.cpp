// A radius changes nothing inside it: radius-limited queries against the
// whole-mesh query from the same source, on every fixture and a real mesh,
// with several radii, with and without cover_faces.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "dgpc/mesh_io.h"
#include "radius_check.h"
#include "shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

// The reproducer of issue 9: eight.off (libcgal-demo), source 164. Vertex 218
// has r 0.094566 in the whole-mesh query; a radius of 0.1243 used to give it
// 0.112172 with theta = 0, through a triangle whose third vertex lies beyond R.
TEST(Radius, EightSource164KeepsVertex218) {
  const std::string path = std::string(DGPC_MESH_DIR) + "/eight.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "not fetched: " << path;
  MeshArrays a = read_mesh(path);
  const Mesh mesh(std::move(a.positions), std::move(a.face_offsets), std::move(a.face_vertices));
  GeodesicPolarSolver solver(mesh);
  const PolarCoordinates whole = solver.compute(Source::at_vertex(164));
  GeodesicPolarOptions options;
  options.max_distance = 0.1243;
  const PolarCoordinates limited = solver.compute(Source::at_vertex(164), options);
  auto at = [](const PolarCoordinates& p, int v) {
    const auto it = std::lower_bound(p.vertices.begin(), p.vertices.end(), v);
    return it != p.vertices.end() && *it == v ? it - p.vertices.begin() : -1;
  };
  const auto w = at(whole, 218), l = at(limited, 218);
  ASSERT_GE(w, 0);
  ASSERT_GE(l, 0);
  EXPECT_NEAR(whole.distance[w], 0.094566, 5e-7);
  EXPECT_NEAR(limited.distance[l], whole.distance[w], 1e-12 * whole.distance[w]);
  EXPECT_NEAR(angle_diff(limited.angle[l], whole.angle[w]), 0.0, 1e-9);
  WholeReference reference(mesh);
  reference.set(whole);
  reference.compare(limited, options.max_distance, false, "eight.off source 164");
  options.cover_faces = true;
  reference.compare(solver.compute(Source::at_vertex(164), options), options.max_distance, true, "eight.off source 164");
}

// Every fixture, every vertex as the source (and an edge and a face point),
// radii from a few edges to most of the mesh, with and without cover_faces.
TEST(Radius, EveryFixtureEqualsTheWholeMesh) {
  for (const NamedMesh& named : all_fixtures()) {
    SCOPED_TRACE(named.name);
    const Mesh mesh = make_mesh(named.arrays);
    const double size = mesh_size(mesh);
    GeodesicPolarSolver solver(mesh);
    std::vector<Source> sources;
    for (int v = 0; v < mesh.n_vertices(); ++v) sources.push_back(Source::at_vertex(v));
    const int c = mesh.face_begin(mesh.n_faces() / 2);
    sources.push_back(Source::on_edge(mesh.corner_vertex(c), mesh.corner_vertex(c + 1), 0.3));
    glm::dvec3 centroid(0.0);
    for (int q = mesh.face_begin(mesh.n_faces() / 3); q < mesh.face_end(mesh.n_faces() / 3); ++q)
      centroid += mesh.position(mesh.corner_vertex(q));
    sources.push_back(Source::on_face(mesh.n_faces() / 3, centroid / double(mesh.face_size(mesh.n_faces() / 3))));
    WholeReference reference(mesh);
    int bad = 0;
    for (const Source& source : sources) {
      reference.set(solver.compute(source));
      for (const double fraction : {0.07, 0.15, 0.3, 0.6}) {
        for (const bool cover : {false, true}) {
          GeodesicPolarOptions options;
          options.max_distance = fraction * size;
          options.cover_faces = cover;
          bad += reference.compare(solver.compute(source, options), options.max_distance, cover, named.name);
          if (bad > 20) FAIL() << "too many failures";
        }
      }
    }
  }
}

// Meshes with tolerated defects (a split bow-tie vertex, a fin on an interior
// edge, a Moebius strip's cut), and a coarse eps: the same equality, each
// against the whole-mesh query with the same options.
TEST(Radius, DefectMeshesAndACoarseEpsEqualTheWholeMesh) {
  const std::vector<NamedMesh> meshes{{"bowtie", bowtie()}, {"fin", grid_with_fin()}, {"moebius", moebius(12)}};
  for (const NamedMesh& named : meshes) {
    SCOPED_TRACE(named.name);
    const Mesh mesh = make_mesh(named.arrays);
    const double size = mesh_size(mesh);
    GeodesicPolarSolver solver(mesh);
    WholeReference reference(mesh);
    int bad = 0;
    for (const double eps : {1e-12, 1e-4}) {
      for (int v = 0; v < mesh.n_vertices(); ++v) {
        GeodesicPolarOptions options;
        options.eps = eps;
        reference.set(solver.compute(Source::at_vertex(v), options));
        for (const double fraction : {0.1, 0.25, 0.5}) {
          for (const bool cover : {false, true}) {
            options.max_distance = fraction * size;
            options.cover_faces = cover;
            bad += reference.compare(solver.compute(Source::at_vertex(v), options), options.max_distance, cover,
                                     named.name + " eps " + std::to_string(eps));
            if (bad > 20) FAIL() << "too many failures";
          }
        }
      }
    }
  }
}

// The reported disk stays local: on a fine grid a small radius pops a few
// hundred nodes, and the disk comes out exact (the plane's geodesics are straight).
TEST(Radius, SmallRadiusOnALargeGridStaysLocalAndExact) {
  const Mesh mesh = make_mesh(jittered_grid(200, 200, 0.3, 5, 0.01));
  GeodesicPolarSolver solver(mesh);
  const int s = 100 * 201 + 100;
  GeodesicPolarOptions options;
  options.max_distance = 0.1;
  const PolarCoordinates local = solver.compute(Source::at_vertex(s), options);
  EXPECT_GT(local.vertices.size(), 250u);
  EXPECT_LT(local.stats.popped, 3 * static_cast<std::int64_t>(local.vertices.size()));
  WholeReference reference(mesh);
  reference.set(solver.compute(Source::at_vertex(s)));
  EXPECT_EQ(reference.compare(local, options.max_distance, false, "jittered grid"), 0);
  for (size_t k = 0; k < local.vertices.size(); ++k) {
    const glm::dvec3 d = mesh.position(local.vertices[k]) - mesh.position(s);
    EXPECT_NEAR(local.distance[k], std::hypot(d.x, d.y), 1e-14);
  }
}

}  // namespace
}  // namespace dgpc::test
