// Undefined behaviour that the clang ASan + UBSan build (scripts/sanitize.sh) found.
// In the ordinary Release build these tests pass either way; under the sanitizers,
// which abort on the first finding (-fno-sanitize-recover=all), each one failed
// before its fix.

#include <climits>
#include <cmath>

#include <gtest/gtest.h>

#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

// Mesh::validate_input measured a face as offsets[f + 1] - offsets[f] in int:
// an offset of -2^31 after a positive one overflowed (signed overflow).
TEST(SanitizerFindings, FaceOffsetOfIntMinIsRefusedWithoutOverflow) {
  Arrays a;
  a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  a.face_offsets = {0, 3, INT_MIN, 6};
  a.face_vertices = {0, 1, 2, 1, 3, 2};
  expect_invalid([&] { make_mesh(a); }, "face 1 has -2147483651 vertices");
}

// FanCache::prefetch formed triangles_.data() + e.tri_begin for a built fan with no
// triangles: on an all-quad mesh triangles_ is empty and data() is null. The second
// query of a solver prefetches fans built by the first (clang's UBSan:
// "applying zero offset to null pointer").
TEST(SanitizerFindings, ReusedSolverOnAllQuadMesh) {
  const Mesh mesh = make_mesh(quad_grid(4, 4));
  GeodesicPolarSolver solver(mesh);
  for (int query = 0; query < 3; ++query) {
    const int s = 6 + query;  // interior vertices (i, j) = (1 + query, 1)
    const PolarCoordinates pc = solver.compute(Source::at_vertex(s));
    ASSERT_EQ(pc.vertices.size(), 25u);
    for (std::size_t k = 0; k < pc.vertices.size(); ++k) {
      const glm::dvec3 d = mesh.position(pc.vertices[k]) - mesh.position(s);
      EXPECT_NEAR(pc.distance[k], std::hypot(d.x, d.y), 1e-12) << "query " << query << ", vertex " << pc.vertices[k];
    }
  }
}

}  // namespace
}  // namespace dgpc::test
