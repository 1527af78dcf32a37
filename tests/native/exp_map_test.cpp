#include "dgpc/exp_map.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

// On a plane every tangent plane is the same and frames transport trivially,
// so the exponential map is exact there too.
TEST(ExpMap, EuclideanOnPlanes) {
  for (const Arrays& a : {triangle_grid(8, 6, 0.5), jittered_grid(10, 10, 0.22, 3), mixed_polygon_mesh(2)}) {
    const Mesh mesh = make_mesh(a);
    const int s = mesh.n_vertices() / 2 + 3;
    const glm::dvec3 p = mesh.position(s);
    const glm::dvec3 ref = mesh.position(default_reference_vertex(mesh, s)) - p;
    const PolarCoordinates r = exp_map(mesh, Source::at_vertex(s));
    EXPECT_EQ(static_cast<int>(r.vertices.size()), mesh.n_vertices());
    expect_polar(mesh, r, [&](int v) {
      const glm::dvec3 d = mesh.position(v) - p;
      Expected e;
      e.r = std::hypot(d.x, d.y);
      e.theta = std::atan2(d.y, d.x) - std::atan2(ref.y, ref.x);
      return e;
    }, 1e-12, 1e-12);
    // Face points and given directions follow the same conventions as DGPC.
    const int f = mesh.n_faces() / 3;
    glm::dvec3 q(0.0);
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) q += mesh.position(mesh.corner_vertex(c));
    q /= static_cast<double>(mesh.face_size(f));
    GeodesicPolarOptions options;
    options.direction = glm::dvec3(0.0, 1.0, 0.0);
    const PolarCoordinates a1 = exp_map(mesh, Source::on_face(f, q), options);
    const PolarCoordinates a2 = geodesic_polar(mesh, Source::on_face(f, q), options);
    ASSERT_EQ(a1.vertices, a2.vertices);
    for (size_t k = 0; k < a1.vertices.size(); ++k) {
      EXPECT_NEAR(a1.distance[k], a2.distance[k], 1e-12 * mesh_size(mesh));
      EXPECT_NEAR(angle_diff(a1.angle[k], a2.angle[k]), 0.0, 1e-12);
    }
  }
}

// Near the source on a smooth surface both approximate the same exponential map.
TEST(ExpMap, AgreesWithDgpcNearTheSourceOnSmoothMeshes) {
  for (const Arrays& a : {hemisphere(4), icosphere(4)}) {
    const Mesh mesh = make_mesh(a);
    GeodesicPolarOptions options;
    options.max_distance = 0.3;
    const PolarCoordinates e = exp_map(mesh, Source::at_vertex(0), options);
    const PolarCoordinates d = geodesic_polar(mesh, Source::at_vertex(0), options);
    size_t compared = 0;
    for (size_t k = 0, m = 0; k < e.vertices.size(); ++k) {
      while (m < d.vertices.size() && d.vertices[m] < e.vertices[k]) ++m;
      if (m == d.vertices.size() || d.vertices[m] != e.vertices[k] || d.distance[m] > 0.25 || d.distance[m] == 0) continue;
      EXPECT_NEAR(e.distance[k], d.distance[m], 0.02 * d.distance[m]) << e.vertices[k];
      EXPECT_NEAR(angle_diff(e.angle[k], d.angle[m]), 0.0, 0.05) << e.vertices[k];
      ++compared;
    }
    EXPECT_GT(compared, 20u);
  }
}

TEST(ExpMap, FiniteOnEveryFixture) {
  for (const NamedMesh& fixture : all_fixtures()) {
    SCOPED_TRACE(fixture.name);
    const Mesh mesh = make_mesh(fixture.arrays);
    ExpMapSolver solver(mesh);
    for (const Source& s : {Source::at_vertex(0), Source::at_vertex(mesh.n_vertices() / 2),
                            Source::on_edge(mesh.corner_vertex(0), mesh.corner_vertex(1), 0.4)}) {
      const PolarCoordinates r = solver.compute(s);
      ASSERT_FALSE(r.vertices.empty());
      for (size_t k = 0; k < r.vertices.size(); ++k) {
        ASSERT_TRUE(std::isfinite(r.distance[k]) && std::isfinite(r.angle[k]));
        EXPECT_GE(r.angle[k], 0.0);
        EXPECT_LT(r.angle[k], kTwoPi);
      }
    }
  }
}

TEST(ExpMap, RefusesWhatDgpcRefuses) {
  const Mesh mesh = make_mesh(triangle_grid(3, 3));
  GeodesicPolarOptions bad;
  bad.max_distance = -1.0;
  expect_invalid([&] { exp_map(mesh, Source::at_vertex(0), bad); }, "max_distance must be > 0");
  expect_invalid([&] { exp_map(mesh, Source::at_vertex(99)); }, "source vertex 99 is out of range");
}

}  // namespace
}  // namespace dgpc::test
