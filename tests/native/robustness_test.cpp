// Issue 9, item 3: fuzzed and review findings, each from its reproducer. The
// assertions are truths (bounds, exact planar answers, invariances), not
// recorded numbers.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/exp_map.h"
#include "dgpc/geodesic_polar.h"
#include "dgpc/graph_distance.h"
#include "dgpc/mesh.h"
#include "dgpc/nearest.h"
#include "dgpc/uv.h"
#include "shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

Arrays arrays(std::vector<glm::dvec3> positions, const std::vector<std::vector<int>>& faces) {
  Arrays a;
  a.positions = std::move(positions);
  a.face_offsets = {0};
  for (const auto& f : faces) {
    a.face_vertices.insert(a.face_vertices.end(), f.begin(), f.end());
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  return a;
}

glm::dvec3 source_point(const Mesh& mesh, const Source& s) {
  if (s.kind == Source::Kind::Vertex) return mesh.position(s.vertex);
  if (s.kind == Source::Kind::Edge) return (1.0 - s.t) * mesh.position(s.edge_a) + s.t * mesh.position(s.edge_b);
  return s.point;
}

// The documented guarantees of every answer: finite, theta in [0, 2 pi), r at
// least the straight-line distance, work within 54 pops per node.
void expect_sound(const Mesh& mesh, const PolarCoordinates& p, const Source& source) {
  const glm::dvec3 s = source_point(mesh, p.resolved_source.kind == Source::Kind::Face ? p.resolved_source : source);
  for (size_t k = 0; k < p.vertices.size(); ++k) {
    ASSERT_TRUE(std::isfinite(p.distance[k]) && std::isfinite(p.angle[k]));
    EXPECT_GE(p.angle[k], 0.0);
    EXPECT_LT(p.angle[k], kTwoPi);
    EXPECT_GE(p.distance[k], glm::length(mesh.position(p.vertices[k]) - s)) << "vertex " << p.vertices[k];
  }
  EXPECT_LE(p.stats.popped, 54LL * mesh.n_nodes());
}

// The fuzzer's 8-vertex quad mesh with coincident vertices: 49M pops (10.8 s)
// before the work bound.
Arrays near_hang_mesh() {
  return arrays({{-1, 0, -1}, {1, 1, 0}, {-1, 0, 0}, {1, 1, -1}, {-1, 1, -1}, {-1, 0, 0}, {1, 1, -1}, {-1, 1, -1}},
                {{3, 0, 4, 7}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}});
}

TEST(Robustness, NearHangIsBoundedAndCoincidentVerticesAreADefect) {
  const Mesh mesh = make_mesh(near_hang_mesh());
  const Source source = Source::on_edge(3, 0, 0.37);
  const PolarCoordinates p = geodesic_polar(mesh, source);
  EXPECT_EQ(p.vertices.size(), 8u);
  expect_sound(mesh, p, source);
  EXPECT_EQ(mesh.defects().coincident_vertices, 3);  // 5 = 2, 6 = 3, 7 = 4
  EXPECT_EQ(mesh.defects().zero_length_edges, 1);    // (4, 7)
  EXPECT_TRUE(mesh.defects().any());
  expect_invalid([] { make_mesh(near_hang_mesh(), MeshOptions{true}); }, "vertices 2 and 5 coincide");
}

// A 5x5 quad grid with vertex 11 moved onto vertex 12, the source.
TEST(Robustness, ZeroLengthEdgeAtTheSourceKeepsThetaEuclidean) {
  Arrays a = quad_grid(4, 4);
  a.positions[11] = a.positions[12];
  const Mesh mesh = make_mesh(a);
  EXPECT_EQ(mesh.defects().coincident_vertices, 1);
  EXPECT_EQ(mesh.defects().zero_length_edges, 1);
  const PolarCoordinates p = geodesic_polar(mesh, Source::at_vertex(12));
  ASSERT_EQ(p.vertices.size(), 25u);
  // theta = 0 along the first non-degenerate edge in the usual order: face 5 is
  // (6, 7, 12, 11); after 12 comes 11 (degenerate), then 6.
  const glm::dvec3 s = mesh.position(12);
  const double base = std::atan2(mesh.position(6).y - s.y, mesh.position(6).x - s.x);
  for (size_t k = 0; k < p.vertices.size(); ++k) {
    const glm::dvec3 d = mesh.position(p.vertices[k]) - s;
    EXPECT_NEAR(p.distance[k], glm::length(d), 1e-12) << "vertex " << p.vertices[k];
    if (glm::length(d) == 0.0) continue;
    EXPECT_NEAR(angle_diff(p.angle[k], std::atan2(d.y, d.x) - base), 0.0, 1e-12) << "vertex " << p.vertices[k];
  }
  // With a direction too: theta = 0 along it.
  GeodesicPolarOptions options;
  options.direction = glm::dvec3(1, 0, 0);
  const PolarCoordinates q = geodesic_polar(mesh, Source::at_vertex(12), options);
  for (size_t k = 0; k < q.vertices.size(); ++k) {
    const glm::dvec3 d = mesh.position(q.vertices[k]) - s;
    if (glm::length(d) > 0.0) {
      EXPECT_NEAR(angle_diff(q.angle[k], std::atan2(d.y, d.x)), 0.0, 1e-12);
    }
  }
}

// Fan records measured |(b - p) - (a - p)|: 0 instead of 2 next to a vertex at -1e17.
TEST(Robustness, FarVertexCancellationKeepsTheStraightLineBound) {
  const Mesh mesh = make_mesh(arrays({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {-1e17, 1, 0}}, {{0, 1, 3}, {1, 2, 3}}));
  const PolarCoordinates p = geodesic_polar(mesh, Source::at_vertex(0));
  ASSERT_EQ(p.vertices.size(), 4u);
  EXPECT_EQ(p.distance[2], 2.0);
  EXPECT_EQ(p.distance[1], 1.0);
  expect_sound(mesh, p, Source::at_vertex(0));
}

// Small meshes with extreme, coincident and far coordinates (the fuzzer's
// alphabet): every answer is sound, and ExpMap never meets a NaN.
TEST(Robustness, ExtremeCoordinatesGiveSoundAnswers) {
  const double alphabet[] = {0.0, 1.0, -1.0, 2.0, 1e17, -1e17, 1e-300, 1e30, 1e10};
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 8);
  int meshes = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    std::vector<glm::dvec3> positions(5);
    for (auto& p : positions) p = {alphabet[pick(rng)], alphabet[pick(rng)], alphabet[pick(rng)]};
    const Mesh mesh = make_mesh(arrays(positions, {{0, 1, 2}, {1, 3, 2}, {2, 3, 4}, {0, 2, 4}}));
    ++meshes;
    GeodesicPolarSolver solver(mesh);
    ExpMapSolver expmap(mesh);
    for (int v = 0; v < 5; ++v) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " source " + std::to_string(v));
      expect_sound(mesh, solver.compute(Source::at_vertex(v)), Source::at_vertex(v));
      const PolarCoordinates e = expmap.compute(Source::at_vertex(v));
      for (size_t k = 0; k < e.vertices.size(); ++k) ASSERT_TRUE(std::isfinite(e.distance[k]));
      if (HasFailure()) return;
    }
  }
  EXPECT_EQ(meshes, 1500);
}

// Two copies of a face cut every edge of both: a face source there reached only
// its own 4 vertices. The lower-index copy is kept, the other dropped.
TEST(Robustness, DuplicateFacesAreDroppedAndStayExact) {
  for (const bool reversed : {false, true}) {
    SCOPED_TRACE(reversed ? "reversed copy" : "same cycle");
    Arrays a = quad_grid(4, 4);
    std::vector<int> copy(a.face_vertices.begin() + a.face_offsets[5], a.face_vertices.begin() + a.face_offsets[6]);
    if (reversed) std::reverse(copy.begin(), copy.end());
    a.face_vertices.insert(a.face_vertices.end(), copy.begin(), copy.end());
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
    const Mesh mesh = make_mesh(a);
    EXPECT_EQ(mesh.defects().duplicate_faces, 1);
    EXPECT_EQ(mesh.defects().nonmanifold_edges, 0);
    EXPECT_EQ(mesh.duplicate_of(16), 5);
    EXPECT_EQ(mesh.n_faces(), 17);  // the caller's faces, unchanged
    const glm::dvec3 point(1.4, 1.3, 0.0);  // inside face 5 = (6, 7, 12, 11)
    for (const int f : {5, 16}) {
      const PolarCoordinates p = geodesic_polar(mesh, Source::on_face(f, point));
      ASSERT_EQ(p.vertices.size(), 25u) << "face source on face " << f;
      const bool mirror = f == 16 && reversed;  // theta runs counter-clockwise about the source face
      expect_polar(mesh, p, planar_expected(mesh, point, mesh.position(7) - mesh.position(6), mirror), 1e-12,
                   1e-12);
    }
    // An edge source picked on either copy: both sides of the edge seeded, exact.
    const glm::dvec3 on_edge = 0.7 * mesh.position(6) + 0.3 * mesh.position(7);
    for (const int f : {5, 16}) {
      const PolarCoordinates p = geodesic_polar(mesh, Source::on_edge(6, 7, 0.3, f));
      ASSERT_EQ(p.vertices.size(), 25u) << "edge source picked on face " << f;
      const bool mirror = f == 16 && reversed;
      expect_polar(mesh, p, planar_expected(mesh, on_edge, mesh.position(7) - mesh.position(6), mirror), 1e-12,
                   1e-12);
    }
    expect_invalid([&] { make_mesh(a, MeshOptions{true}); }, "face 16 duplicates face 5");
  }
}

// Jittered, curved grid with its largest coordinate 1, scaled by s.
Arrays scaled_grid(double s) {
  Arrays a = jittered_grid(6, 6, 0.2, 3);
  for (auto& p : a.positions) {
    p = p / 6.0;
    p.z = 0.1 * std::sin(3.0 * p.x) * std::cos(2.0 * p.y);
    p *= s;
  }
  return a;
}

// A grid scaled by 1e-80 had theta errors of 1.7e-4, by 1e-300 r = 0.
TEST(Robustness, ResultsAreScaleInvariant) {
  const Mesh unit = make_mesh(scaled_grid(1.0));
  const glm::dvec3 inside = (unit.position(14) + unit.position(15) + unit.position(22)) / 3.0;
  const std::vector<Source> sources = {Source::at_vertex(24), Source::on_edge(24, 25, 0.3),
                                       Source::on_face(0, glm::dvec3(0.0))};
  for (const double s : {1e-80, 1e-300, 1e60}) {
    SCOPED_TRACE("scale " + std::to_string(std::log10(s)));
    const Mesh mesh = make_mesh(scaled_grid(s));
    for (Source source : sources) {
      int face = 0;
      if (source.kind == Source::Kind::Face) {
        // The face holding `inside`, by the nearest-point query on the unit mesh.
        face = nearest_surface_point(unit, inside).face;
        source = Source::on_face(face, inside);
      }
      Source scaled_source = source;
      scaled_source.point = source.point * s;
      const PolarCoordinates a = geodesic_polar(unit, source);
      const PolarCoordinates b = geodesic_polar(mesh, scaled_source);
      ASSERT_EQ(a.vertices, b.vertices);
      for (size_t k = 0; k < a.vertices.size(); ++k) {
        EXPECT_NEAR(b.distance[k] / s, a.distance[k], 1e-12 * std::max(1.0, a.distance[k]));
        EXPECT_NEAR(angle_diff(b.angle[k], a.angle[k]), 0.0, 1e-12);
      }
      const PolarCoordinates ea = exp_map(unit, source), eb = exp_map(mesh, scaled_source);
      ASSERT_EQ(ea.vertices, eb.vertices);
      for (size_t k = 0; k < ea.vertices.size(); ++k) {
        EXPECT_NEAR(eb.distance[k] / s, ea.distance[k], 1e-12);
        EXPECT_NEAR(angle_diff(eb.angle[k], ea.angle[k]), 0.0, 1e-12);
      }
    }
    GraphDistanceSolver ga(unit), gb(mesh);
    const GraphDistances da = ga.compute(24), db = gb.compute(24);
    for (size_t k = 0; k < da.vertices.size(); ++k) EXPECT_NEAR(db.distance[k] / s, da.distance[k], 1e-12);
    // A radius in the caller's units.
    GeodesicPolarOptions options, unit_options;
    options.max_distance = 0.2 * s;
    unit_options.max_distance = 0.2;
    EXPECT_EQ(geodesic_polar(mesh, Source::at_vertex(24), options).vertices.size(),
              geodesic_polar(unit, Source::at_vertex(24), unit_options).vertices.size());
  }
}

TEST(Robustness, OptionsAndDirectionsOutOfScale) {
  const Mesh mesh = make_mesh(quad_grid(4, 4));
  GeodesicPolarOptions options;
  options.eps = 1e308;  // reached 6 of 25 vertices
  expect_invalid([&] { geodesic_polar(mesh, Source::at_vertex(12), options); }, "eps must be");
  options.eps = 2e-3;
  expect_invalid([&] { geodesic_polar(mesh, Source::at_vertex(12), options); }, "at most 1e-3");
  options.eps = 1e-3;
  EXPECT_EQ(geodesic_polar(mesh, Source::at_vertex(12), options).vertices.size(), 25u);

  // --direction 1e200 0 0 overflowed to "parallel to the normal".
  for (const Source& source : {Source::at_vertex(12), Source::on_edge(12, 13, 0.5), Source::on_face(5, {1.5, 1.5, 0})}) {
    GeodesicPolarOptions unit, huge, tiny;
    unit.direction = glm::dvec3(1, 0, 0);
    huge.direction = glm::dvec3(1e200, 0, 0);
    tiny.direction = glm::dvec3(1e-300, 0, 0);
    const PolarCoordinates a = geodesic_polar(mesh, source, unit);
    for (const auto& o : {huge, tiny}) {
      const PolarCoordinates b = geodesic_polar(mesh, source, o);
      EXPECT_EQ(a.angle, b.angle);
      EXPECT_EQ(a.frame.e1, b.frame.e1);
    }
  }
  EXPECT_EQ(decal_right({0, 1e200, 1e200}, {0, 0, 1}), glm::dvec3(1, 0, 0));  // |up| overflowed
  EXPECT_EQ(decal_right({0, 1e-300, 0}, {0, 0, 1e-300}), glm::dvec3(1, 0, 0));

  // decal_uv(size=1e-160) gave sigma = -inf: sigma does not depend on the size.
  const PolarCoordinates p = geodesic_polar(mesh, Source::at_vertex(12));
  const DecalUV uv1 = decal_uv(mesh, p, DecalOptions{1.0, 0.0});
  const FaceDistortion d1 = face_distortion(mesh, uv1, p, DecalOptions{1.0, 0.0});
  for (const double size : {1e-160, 1e-300}) {
    const DecalOptions o{size, 0.0};
    const DecalUV uv = decal_uv(mesh, p, o);
    const FaceDistortion d = face_distortion(mesh, uv, p, o);
    ASSERT_EQ(d.sigma.size(), d1.sigma.size());
    for (size_t k = 0; k < d.sigma.size(); ++k) {
      EXPECT_NEAR(d.sigma[k], d1.sigma[k], 1e-12) << "size " << size;
      EXPECT_FALSE(d.folded[k]);
    }
  }
  expect_invalid([&] { decal_uv(mesh, p, DecalOptions{1e-320, 0.0}); }, "too small");
}

// nearest_surface_point far away (1e200) read vertex index -1 (ASan).
TEST(Robustness, NearestFarAwayIsRefused) {
  const Mesh mesh = make_mesh(quad_grid(2, 2));
  expect_invalid([&] { nearest_surface_point(mesh, {1e200, 0, 0}); }, "beyond 1e60");
  const SurfaceLocator locator(mesh);
  expect_invalid([&] { locator.nearest({0, -1e200, 0}); }, "beyond 1e60");
  // The bound itself is fine (all faces are equally near at this precision).
  const SurfacePoint far = nearest_surface_point(mesh, {1e60, 0.5, 0});
  EXPECT_TRUE(far.face >= 0 && far.face < mesh.n_faces());
  EXPECT_NEAR(far.distance / 1e60, 1.0, 1e-12);
}

}  // namespace
}  // namespace dgpc::test
