#include "dgpc/geodesic_polar.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/errors.h"
#include "dgpc/graph_distance.h"
#include "shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

constexpr double kExact = 1e-12;

void expect_planar_vertex_source(const Mesh& mesh, int s) {
  SCOPED_TRACE("vertex source " + std::to_string(s));
  const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(s));
  const glm::dvec3 dir = mesh.position(default_reference_vertex(mesh, s)) - mesh.position(s);
  expect_polar(mesh, result, planar_expected(mesh, mesh.position(s), dir), kExact, kExact);
}

void expect_planar_edge_source(const Mesh& mesh, int a, int b, double t) {
  SCOPED_TRACE("edge source " + std::to_string(a) + "-" + std::to_string(b));
  const PolarCoordinates result = geodesic_polar(mesh, Source::on_edge(a, b, t));
  const glm::dvec3 p = (1 - t) * mesh.position(a) + t * mesh.position(b);
  expect_polar(mesh, result, planar_expected(mesh, p, mesh.position(b) - mesh.position(a)), kExact, kExact);
}

void expect_planar_face_source(const Mesh& mesh, int f, glm::dvec3 p) {
  SCOPED_TRACE("face source " + std::to_string(f));
  const PolarCoordinates result = geodesic_polar(mesh, Source::on_face(f, p));
  EXPECT_EQ(result.resolved_source.kind, Source::Kind::Face);
  const glm::dvec3 dir = mesh.position(mesh.corner_vertex(mesh.face_begin(f) + 1)) -
                         mesh.position(mesh.corner_vertex(mesh.face_begin(f)));
  expect_polar(mesh, result, planar_expected(mesh, p, dir), kExact, kExact);
}

std::string source_name(const Source& s) {
  switch (s.kind) {
    case Source::Kind::Vertex: return "vertex source " + std::to_string(s.vertex);
    case Source::Kind::Edge: return "edge source " + std::to_string(s.edge_a) + "-" + std::to_string(s.edge_b);
    case Source::Kind::Face: return "face source " + std::to_string(s.face);
  }
  return "";
}

glm::dvec3 face_point(const Mesh& mesh, int f, double wobble) {
  // A point strictly inside a convex face: a weighted average of its vertices.
  glm::dvec3 p(0.0);
  double total = 0.0;
  for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
    const double w = 1.0 + wobble * (c - mesh.face_begin(f));
    p += w * mesh.position(mesh.corner_vertex(c));
    total += w;
  }
  return p / total;
}

// Interior, boundary-edge and corner vertices; an interior and a boundary edge;
// two face points.
void expect_planar_exact(const Mesh& mesh, int interior, int boundary, int corner) {
  expect_planar_vertex_source(mesh, interior);
  expect_planar_vertex_source(mesh, boundary);
  expect_planar_vertex_source(mesh, corner);
  for (int c : {mesh.vertex_corners_begin(interior)[0], mesh.vertex_corners_begin(boundary)[0]}) {
    const int a = mesh.corner_vertex(c), b = mesh.corner_vertex(mesh.next_corner(c));
    expect_planar_edge_source(mesh, a, b, 0.3);
  }
  expect_planar_face_source(mesh, 0, face_point(mesh, 0, 0.3));
  const int mid = mesh.n_faces() / 2;
  expect_planar_face_source(mesh, mid, face_point(mesh, mid, 0.7));
}

// === Planar meshes: Euclidean polar coordinates, to 1e-12.

TEST(PlanarExact, UniformTriangleGrid) {
  const Mesh mesh = make_mesh(triangle_grid(8, 6));
  expect_planar_exact(mesh, 3 * 9 + 4, 5, 0);
}

TEST(PlanarExact, AlternatingDiagonals) {
  const Mesh mesh = make_mesh(triangle_grid(8, 8, 0.25, Diagonals::Alternating));
  expect_planar_exact(mesh, 4 * 9 + 3, 9 * 4, 8);
}

TEST(PlanarExact, QuadGrid) {
  const Mesh mesh = make_mesh(quad_grid(7, 6));
  expect_planar_exact(mesh, 3 * 8 + 3, 3, 7 * 8 - 1);
}

TEST(PlanarExact, JitteredTriangleGrid) {
  // Seeds 14 and 15 pin the default eps = 1e-12: there a vertex first gets a
  // Dijkstra value from a nearly collinear neighbour, which the exact update later
  // improves by less than 1e-9 relatively. With eps = 1e-9 it keeps that
  // neighbour's theta, off by up to 2e-5 (from vertex 33, and from vertex 0).
  for (unsigned seed : {1u, 2u, 3u, 14u, 15u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Mesh mesh = make_mesh(jittered_grid(10, 10, 0.22, seed));
    expect_planar_exact(mesh, 5 * 11 + 5, 11 * 3, 10);
    expect_planar_vertex_source(mesh, 0);
  }
}

TEST(PlanarExact, MixedTrianglesQuadsHexagons) {
  const Mesh mesh = make_mesh(mixed_polygon_mesh(3));
  // Vertex 5 * 7 + 2 sits where hexagons, quads and triangles meet.
  expect_planar_exact(mesh, 5 * 7 + 2, 7 * 4, 6);
}

TEST(PlanarExact, HoleFilledByPolygonFace) {
  const Mesh mesh = make_mesh(grid_with_hole(10, 4, true));
  expect_planar_exact(mesh, 2 * 11 + 2, 5, 0);
  expect_planar_face_source(mesh, mesh.n_faces() - 1, {4.2, 5.7, 0.0});  // inside the n-gon
}

// Distance from a point to the square [lo, hi]^2.
double distance_to_square(double x, double y, double lo, double hi) {
  const double dx = std::max({lo - x, 0.0, x - hi}), dy = std::max({lo - y, 0.0, y - hi});
  return std::hypot(dx, dy);
}

TEST(PlanarExact, OpenHoleExactWhereVisible) {
  const int n = 12, hole = 4;
  const Mesh mesh = make_mesh(grid_with_hole(n, hole, false));
  const double lo = (n - hole) / 2, hi = lo + hole;
  for (int s : {1 * 13 + 1, 6 * 13 + 2, 12}) {
    SCOPED_TRACE(s);
    const glm::dvec3 p = mesh.position(s);
    const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(s));
    const auto euclid = planar_expected(mesh, p, mesh.position(default_reference_vertex(mesh, s)) - p);
    // Exact where the straight segment keeps two cells away from the hole; never shorter elsewhere.
    expect_polar(mesh, result, [&](int v) {
      Expected e = euclid(v);
      const glm::dvec3 q = mesh.position(v);
      double clearance = kInfinity;
      for (int k = 0; k <= 400; ++k) {
        const glm::dvec3 x = p + (q - p) * (k / 400.0);
        clearance = std::min(clearance, distance_to_square(x.x, x.y, lo, hi));
      }
      e.check = clearance >= 2.0;
      return e;
    }, kExact, kExact, true);
    for (size_t k = 0; k < result.vertices.size(); ++k)
      EXPECT_GE(result.distance[k], euclid(result.vertices[k]).r * (1 - 1e-12));
    EXPECT_EQ(result.vertices.size(), 13u * 13u - 9u);  // all but the isolated vertices inside the hole
  }
}

// === Star-shaped, non-planar meshes: geodesics unfold to straight lines.

TEST(StarShapedExact, ConeApexAtSeveralRefinements) {
  for (int k = 0; k <= 4; ++k) {
    SCOPED_TRACE("refinements " + std::to_string(k));
    const Mesh mesh = make_mesh(cone(k));
    const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(0));
    expect_polar(mesh, result, [&](int v) { return cone_apex_expected(mesh.position(v)); }, kExact, kExact);
  }
}

TEST(StarShapedExact, CubeCorner) {
  for (int n : {1, 3, 6}) {
    const Mesh mesh = make_mesh(cube_corner(n));
    const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(0));
    expect_polar(mesh, result, [&](int v) { return cube_corner_expected(mesh.position(v)); }, kExact, kExact);
  }
}

// A boundary vertex whose corner angles sum to more than 2*pi (the ruffled fan's
// apex, a saddle-like vertex cut open): its fan is scaled onto the full turn, and
// with flat faces around it r and theta are exact at every refinement.
TEST(StarShapedExact, BoundaryVertexWithExcessAngleIsScaledOntoTheFullTurn) {
  for (int k = 0; k <= 2; ++k) {
    SCOPED_TRACE("refinements " + std::to_string(k));
    const Mesh mesh = make_mesh(ruffled_fan(k));
    ASSERT_TRUE(mesh.node_is_boundary(0));
    const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(0));
    expect_polar(mesh, result, [&](int v) { return ruffled_fan_expected(mesh.position(v)); }, kExact, kExact);

    // A given direction along the last boundary edge: the scaled fan ends at
    // 2*pi there, so theta = 0 lies along it as along the first edge, and the
    // result is the default one. The direction falls into the boundary gap, which
    // the scaling closes; without the gap's own ray it would interpolate across it.
    GeodesicPolarOptions options;
    options.direction = ruffled_fan_rim(kRuffleTriangles);
    const PolarCoordinates along_last = geodesic_polar(mesh, Source::at_vertex(0), options);
    expect_polar(mesh, along_last, [&](int v) { return ruffled_fan_expected(mesh.position(v)); }, kExact, kExact);
    // And strictly inside the gap (between the two boundary edges' projections).
    options.direction = ruffled_fan_rim(0) + ruffled_fan_rim(kRuffleTriangles);
    const PolarCoordinates in_gap = geodesic_polar(mesh, Source::at_vertex(0), options);
    expect_polar(mesh, in_gap, [&](int v) { return ruffled_fan_expected(mesh.position(v)); }, kExact, kExact);
  }
}

// Cube corner seen from a point s = (sx, 0, 0) on the x axis, in the unfolding
// onto z = 0: the y = 0 face goes to (x, -z); the x = 0 face has two unfoldings,
// across the y axis (-z, y) and across the z axis (-y, -z); the shorter wins.
// `ambiguous` marks x = 0 vertices near the cut locus, where both are nearly equal.
Expected corner_from_axis(const glm::dvec3& p, double sx, double theta_ref, double cut_margin) {
  glm::dvec2 q;
  Expected e;
  if (p.z == 0.0) {
    q = {p.x, p.y};
  } else if (p.y == 0.0) {
    q = {p.x, -p.z};
  } else {
    const glm::dvec2 a(-p.z, p.y), b(-p.y, -p.z), s(sx, 0.0);
    q = glm::length(a - s) <= glm::length(b - s) ? a : b;
    e.check_theta = std::abs(p.y - p.z) > cut_margin;
  }
  e.r = std::hypot(q.x - sx, q.y);
  e.theta = std::atan2(q.y, q.x - sx) - theta_ref;
  return e;
}

TEST(BoundarySource, CurvedOpenMeshVertexAndEdge) {
  // The published code runs the ring along the boundary loop here and is 36% off.
  const int n = 6;
  const Mesh mesh = make_mesh(cube_corner(n));
  int s = -1, next = -1;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    if (mesh.position(v) == glm::dvec3(1, 0, 0)) s = v;
    if (mesh.position(v) == glm::dvec3(1.0 - 1.0 / n, 0, 0)) next = v;
  }
  ASSERT_GE(s, 0);
  ASSERT_TRUE(mesh.node_is_boundary(s));
  const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(s));
  // Default direction: toward (1, 1/n, 0), i.e. +y in the unfolding.
  expect_polar(mesh, result, [&](int v) { return corner_from_axis(mesh.position(v), 1.0, kPi / 2, 2.0 / n); },
               kExact, kExact);
  // A point on the x-axis edge: the hinge of the z = 0 and y = 0 faces. Along a->b is -x.
  const PolarCoordinates on_edge = geodesic_polar(mesh, Source::on_edge(s, next, 0.25));
  const double sx = 1.0 - 0.25 / n;
  expect_polar(mesh, on_edge, [&](int v) { return corner_from_axis(mesh.position(v), sx, kPi, 2.0 / n); }, kExact,
               kExact);
}

TEST(HingeSource, FoldedGridIsExactFromTheFold) {
  // The published code seeds one face of the edge and is 23% off across it.
  const Mesh mesh = make_mesh(folded_grid(8, 6, 4, 1.1));
  // Unfold: a vertex at arc length u from the fold line lies at x = 4 + u in the plane.
  auto unfold = [&](int v) {
    const glm::dvec3 p = mesh.position(v);
    return p.x > 4.0 || p.z > 0.0 ? glm::dvec3(4.0 + std::hypot(p.x - 4.0, p.z), p.y, 0.0) : p;
  };
  const int a = 2 * 9 + 4, b = 3 * 9 + 4;  // an edge on the fold
  for (double t : {0.5, 0.1}) {
    const PolarCoordinates result = geodesic_polar(mesh, Source::on_edge(a, b, t));
    const glm::dvec3 p = (1 - t) * unfold(a) + t * unfold(b);
    expect_polar(mesh, result, [&](int v) {
      const glm::dvec3 d = unfold(v) - p;
      Expected e;
      e.r = std::hypot(d.x, d.y);
      e.theta = std::atan2(d.y, d.x) - kPi / 2;  // a -> b is +y
      return e;
    }, kExact, kExact);
  }
  // Vertex and face sources on either side are exact too.
  for (int s : {a, 3 * 9 + 2, 3 * 9 + 7}) {
    const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(s));
    const glm::dvec3 p = unfold(s), ref = unfold(default_reference_vertex(mesh, s)) - p;
    expect_polar(mesh, result, [&](int v) {
      const glm::dvec3 d = unfold(v) - p;
      Expected e;
      e.r = std::hypot(d.x, d.y);
      e.theta = std::atan2(d.y, d.x) - std::atan2(ref.y, ref.x);
      return e;
    }, kExact, kExact);
  }
}

TEST(HingeSource, NonPlanarQuadSeedsAreNotShortenedBeyondIt) {
  // An edge source s on a non-planar quad (corner v2 lifted by h), with a planar
  // strip beyond its far edge v3-v2 folded back over the quad, so the straight
  // line to a strip vertex w is far shorter than any path on the surface.
  // Whatever surface spans the quad, a path from s to w crosses the segment
  // [v3, v2] at some p and is at least |s - p| + |p - w| long (straight lines;
  // the strip is planar and convex): r(w) may not undercut that bound. (It meets
  // it here: the fan of segments from s over [v3, v2] unfolds with the strip.)
  // Seeds measured in the quad's plane, shorter than in space, carry their
  // shortfall into the strip, where the clamp r >= |w - s| does not reach it.
  const double h = 0.8;
  const glm::dvec3 v0(0, 0, 0), v1(1, 0, 0), v2(1, 1, h), v3(0, 1, 0);
  const glm::dvec3 along = glm::normalize(v2 - v3);
  glm::dvec3 dir(0, -0.6, 1);  // up and back over the quad, across v3-v2
  dir = glm::normalize(dir - glm::dot(dir, along) * along);
  // Strip vertices: 4 = v3 + dir, 5 = v2 + dir, 6 = v3 + 2 dir, 7 = v2 + 2 dir.
  const Mesh mesh({v0, v1, v2, v3, v3 + dir, v2 + dir, v3 + 2.0 * dir, v2 + 2.0 * dir}, {0, 4, 7, 10, 13, 16},
                  {0, 1, 2, 3, 3, 2, 5, 3, 5, 4, 4, 5, 7, 4, 7, 6});
  for (double t : {0.5, 0.2, 0.8}) {
    SCOPED_TRACE("t = " + std::to_string(t));
    const PolarCoordinates result = geodesic_polar(mesh, Source::on_edge(0, 1, t));
    const glm::dvec3 s = (1 - t) * v0 + t * v1;
    int strip_vertices = 0;
    for (size_t i = 0; i < result.vertices.size(); ++i) {
      const int w = result.vertices[i];
      if (w < 4) continue;
      ++strip_vertices;
      const glm::dvec3 q = mesh.position(w);
      auto through = [&](double a) {
        const glm::dvec3 p = v3 + a * (v2 - v3);
        return glm::length(p - s) + glm::length(q - p);
      };
      double lo = 0.0, hi = 1.0;  // the sum is convex in a: ternary search
      for (int k = 0; k < 200; ++k) {
        const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
        if (through(m1) < through(m2))
          hi = m2;
        else
          lo = m1;
      }
      const double bound = through(0.5 * (lo + hi));
      ASSERT_GT(bound, glm::length(q - s) + 0.5);  // the clamp alone cannot enforce it
      EXPECT_GE(result.distance[i], bound - 1e-9) << "strip vertex " << w;
    }
    EXPECT_EQ(strip_vertices, 4);
  }
}

// === Hemisphere: errors against the smooth sphere shrink under refinement.

TEST(Hemisphere, ErrorsDecreaseUnderRefinement) {
  double previous_r = kInfinity, previous_theta = kInfinity;
  for (int k = 1; k <= 5; ++k) {
    const Mesh mesh = make_mesh(hemisphere(k));
    const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(0));
    ASSERT_EQ(static_cast<int>(result.vertices.size()), mesh.n_vertices());
    double max_r = 0.0, max_theta = 0.0;
    for (size_t i = 0; i < result.vertices.size(); ++i) {
      const glm::dvec3 p = mesh.position(result.vertices[i]);
      const double r = std::atan2(std::hypot(p.x, p.y), p.z);
      max_r = std::max(max_r, std::abs(result.distance[i] - r));
      if (r > 0) max_theta = std::max(max_theta, std::abs(angle_diff(result.angle[i], std::atan2(p.y, p.x))));
    }
    RecordProperty("max_r_" + std::to_string(k), std::to_string(max_r));
    EXPECT_LT(max_r, previous_r) << "refinement " << k;
    EXPECT_LT(max_theta, previous_theta) << "refinement " << k;
    previous_r = max_r;
    previous_theta = max_theta;
  }
  // Bounds that any convergent method meets at ~3k vertices: under 1% of the
  // hemisphere's radius pi/2 and a few hundredths of a radian.
  EXPECT_LT(previous_r, 0.01 * kPi / 2);
  EXPECT_LT(previous_theta, 0.05);
}

// === Invariance under rigid motion and uniform scaling.

TEST(Invariance, RigidMotionAndScaling) {
  const Arrays base = noisy_grid(12, 0.05, 5);
  const Mesh mesh = make_mesh(base);
  const double size = mesh_size(mesh);
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  const double angle = 0.7;
  for (double scale : {1.0, 1e-3, 3.7, 1e4}) {
    const auto motion = [&](const glm::dvec3& p) {
      // Rodrigues rotation, then scale and translate.
      const glm::dvec3 r = p * std::cos(angle) + glm::cross(axis, p) * std::sin(angle) +
                           axis * glm::dot(axis, p) * (1 - std::cos(angle));
      // The offset scales too: a translation much larger than the mesh would
      // cost input precision, not test the algorithm.
      return scale * (r + glm::dvec3(5.0, -2.0, 11.0));
    };
    const Mesh moved = make_mesh(transformed(base, motion));
    const std::vector<Source> sources = {Source::at_vertex(6 * 13 + 6), Source::on_edge(6 * 13 + 6, 6 * 13 + 7, 0.4),
                                         Source::on_face(100, face_point(mesh, 100, 0.2)),
                                         Source::at_vertex(0)};
    for (const Source& s : sources) {
      Source ms = s;
      ms.point = motion(s.point);
      const PolarCoordinates a = geodesic_polar(mesh, s);
      const PolarCoordinates b = geodesic_polar(moved, ms);
      ASSERT_EQ(a.vertices, b.vertices);
      for (size_t k = 0; k < a.vertices.size(); ++k) {
        EXPECT_NEAR(a.distance[k], b.distance[k] / scale, 1e-12 * size) << "vertex " << a.vertices[k];
        EXPECT_NEAR(angle_diff(a.angle[k], b.angle[k]), 0.0, 1e-12) << "vertex " << a.vertices[k];
      }
    }
  }
}

// === Base direction and orientation.

TEST(Direction, GivenDirectionRotatesTheta) {
  const Mesh mesh = make_mesh(triangle_grid(6, 6));
  const int s = 3 * 7 + 3;
  GeodesicPolarOptions options;
  options.direction = glm::dvec3(1.0, 1.0, 0.7);  // projected into the tangent plane: (1, 1, 0)
  const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(s), options);
  expect_polar(mesh, result, planar_expected(mesh, mesh.position(s), {1, 1, 0}), kExact, kExact);
  EXPECT_NEAR(glm::length(result.frame.e1 - glm::normalize(glm::dvec3(1, 1, 0))), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(result.frame.normal - glm::dvec3(0, 0, 1)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(result.frame.e2 - glm::normalize(glm::dvec3(-1, 1, 0))), 0.0, 1e-15);

  const PolarCoordinates on_edge = geodesic_polar(mesh, Source::on_edge(s, s + 1, 0.5), options);
  expect_polar(mesh, on_edge, planar_expected(mesh, mesh.position(s) + glm::dvec3(0.5, 0, 0), {1, 1, 0}), kExact,
               kExact);
  const glm::dvec3 p = face_point(mesh, 7, 0.1);
  const PolarCoordinates on_face = geodesic_polar(mesh, Source::on_face(7, p), options);
  expect_polar(mesh, on_face, planar_expected(mesh, p, {1, 1, 0}), kExact, kExact);

  // On a boundary vertex the direction may point into the open gap.
  options.direction = glm::dvec3(0.0, -1.0, 0.0);
  const PolarCoordinates boundary = geodesic_polar(mesh, Source::at_vertex(3), options);
  expect_polar(mesh, boundary, planar_expected(mesh, mesh.position(3), {0, -1, 0}), kExact, kExact);
}

TEST(Direction, ParallelToNormalIsRefused) {
  const Mesh mesh = make_mesh(triangle_grid(3, 3));
  GeodesicPolarOptions options;
  options.direction = glm::dvec3(0, 0, 2);
  for (const Source& s : {Source::at_vertex(5), Source::on_edge(5, 6, 0.5), Source::on_face(3, face_point(mesh, 3, 0))})
    expect_invalid([&] { geodesic_polar(mesh, s, options); }, "parallel to the surface normal");
}

TEST(Direction, ThetaFollowsTheCallersOrientation) {
  // Reverse every face: theta must now run clockwise about +z.
  Arrays a = triangle_grid(5, 5);
  for (size_t f = 1; f < a.face_offsets.size(); ++f)
    std::reverse(a.face_vertices.begin() + a.face_offsets[f - 1], a.face_vertices.begin() + a.face_offsets[f]);
  const Mesh mesh = make_mesh(a);
  EXPECT_EQ(mesh.defects().flipped_faces, 0);
  const int s = 2 * 6 + 2;
  const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(s));
  const glm::dvec3 ref = mesh.position(default_reference_vertex(mesh, s)) - mesh.position(s);
  expect_polar(mesh, result, planar_expected(mesh, mesh.position(s), ref, true), kExact, kExact);
  EXPECT_NEAR(result.frame.normal.z, -1.0, 1e-15);
}

// === Tolerated defects leave the clean side exact.

TEST(Defects, FinFlippedFaceAndBowTieStayExactOnTheCleanSide) {
  {
    const Arrays a = grid_with_fin();
    const int top = 49;
    const Mesh mesh = make_mesh(a);
    for (int s : {8, 24}) {  // away from the fin, and on it
      const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(s));
      const glm::dvec3 ref = mesh.position(default_reference_vertex(mesh, s)) - mesh.position(s);
      const auto grid = planar_expected(mesh, mesh.position(s), ref);
      expect_polar(mesh, result, [&](int v) {
        Expected e = grid(v);
        e.check = v != top;
        return e;
      }, kExact, kExact);
    }
  }
  {
    Arrays a = triangle_grid(6, 6);
    std::swap(a.face_vertices[3 * 40 + 1], a.face_vertices[3 * 40 + 2]);
    const Mesh mesh = make_mesh(a);
    ASSERT_EQ(mesh.defects().flipped_faces, 1);
    expect_planar_vertex_source(mesh, 8);
  }
  {
    // Source at a vertex whose lowest-index face is the flipped one (face 0 at
    // vertex 0): theta follows that face's clockwise orientation.
    Arrays a = triangle_grid(6, 6);
    std::swap(a.face_vertices[1], a.face_vertices[2]);
    const Mesh mesh = make_mesh(a);
    ASSERT_EQ(mesh.defects().flipped_faces, 1);
    const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(0));
    const glm::dvec3 ref = mesh.position(default_reference_vertex(mesh, 0)) - mesh.position(0);
    expect_polar(mesh, result, planar_expected(mesh, mesh.position(0), ref, true), kExact, kExact);
  }
  {
    // Bow-tie: two grids sharing vertex 15. A source in the first grid is exact
    // there; the second grid is cut off at the split vertex.
    const Mesh mesh = make_mesh(bowtie());
    const int base = 16;
    ASSERT_EQ(mesh.defects().split_vertices, 1);
    const PolarCoordinates result = geodesic_polar(mesh, Source::at_vertex(5));
    const glm::dvec3 ref = mesh.position(default_reference_vertex(mesh, 5)) - mesh.position(5);
    const auto grid = planar_expected(mesh, mesh.position(5), ref);
    expect_polar(mesh, result, [&](int v) {
      Expected e = grid(v);
      e.check = v < base;
      return e;
    }, kExact, kExact);
    EXPECT_EQ(static_cast<int>(result.vertices.size()), base);
  }
}

TEST(Defects, MoebiusStripIsCutAndTheCleanSideIsExact) {
  // A flat strip glued into a Moebius strip by two twist triangles: the one
  // orientation cut falls on the edge (0, 9) at x = 0, between the strip and the
  // twist. The strip is a convex rectangle, so every geodesic from a point on it
  // is straight, and no path through the twist is shorter than the straight line.
  const int nx = 8, w = nx + 1;
  const Mesh mesh = make_mesh(flat_moebius(nx));
  ASSERT_EQ(mesh.defects().orientation_cuts, 1);
  expect_invalid([&] { make_mesh(flat_moebius(nx), MeshOptions{true}); }, "is oriented against face");
  GeodesicPolarSolver solver(mesh);
  for (int s : {4, w + 3, w + 6}) {
    SCOPED_TRACE("vertex source " + std::to_string(s));
    const glm::dvec3 ref = mesh.position(default_reference_vertex(mesh, s)) - mesh.position(s);
    expect_polar(mesh, solver.compute(Source::at_vertex(s)), planar_expected(mesh, mesh.position(s), ref), kExact,
                 kExact);
  }
  {
    SCOPED_TRACE("edge source");
    const PolarCoordinates on_edge = solver.compute(Source::on_edge(3, 4, 0.25));
    expect_polar(mesh, on_edge, planar_expected(mesh, {3.25, 0.0, 0.0}, {1, 0, 0}), kExact, kExact);
  }
  {
    SCOPED_TRACE("face source");
    const int f = 2 * 5;  // the strip's cell 5, lower triangle (5, 6, 15)
    const glm::dvec3 p = face_point(mesh, f, 0.3);
    const PolarCoordinates on_face = solver.compute(Source::on_face(f, p));
    const glm::dvec3 dir = mesh.position(mesh.corner_vertex(mesh.face_begin(f) + 1)) -
                           mesh.position(mesh.corner_vertex(mesh.face_begin(f)));
    expect_polar(mesh, on_face, planar_expected(mesh, p, dir), kExact, kExact);
  }
}

TEST(Defects, FaceHintPicksTheSideOfAFin) {
  // The fin of grid_with_fin() moved to face 0, on the grid's interior edge (24, 25):
  // without a hint the vertex's lowest-index face (the fin) decides; with one, the grid.
  const Arrays grid = grid_with_fin();
  Arrays a;
  a.positions = grid.positions;
  a.face_offsets = {0};
  const int n_faces = static_cast<int>(grid.face_offsets.size()) - 1;
  for (int f : {n_faces - 1}) {
    for (int c = grid.face_offsets[f]; c < grid.face_offsets[f + 1]; ++c) a.face_vertices.push_back(grid.face_vertices[c]);
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  for (int f = 0; f + 1 < n_faces; ++f) {
    for (int c = grid.face_offsets[f]; c < grid.face_offsets[f + 1]; ++c) a.face_vertices.push_back(grid.face_vertices[c]);
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  const Mesh mesh = make_mesh(a);
  EXPECT_LE(geodesic_polar(mesh, Source::at_vertex(24)).vertices.size(), 3u);
  int grid_face = -1;  // a grid face on the edge (24, 25)
  for (int f = 1; f < mesh.n_faces() && grid_face < 0; ++f) {
    int hits = 0;
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) hits += mesh.corner_vertex(c) == 24 || mesh.corner_vertex(c) == 25;
    if (hits == 2) grid_face = f;
  }
  for (const Source& s : {Source::at_vertex(24, grid_face), Source::on_edge(24, 25, 0.5, grid_face)}) {
    const PolarCoordinates result = geodesic_polar(mesh, s);
    EXPECT_EQ(result.vertices.size(), 49u);
    const glm::dvec3 p = s.kind == Source::Kind::Vertex ? mesh.position(24) : 0.5 * (mesh.position(24) + mesh.position(25));
    for (size_t k = 0; k < result.vertices.size(); ++k) {
      const glm::dvec3 d = mesh.position(result.vertices[k]) - p;
      EXPECT_NEAR(result.distance[k], std::hypot(d.x, d.y), 1e-12);
    }
  }
  // A face point snapped to the vertex keeps its face as the hint.
  const glm::dvec3 near24 = mesh.position(24) + glm::dvec3(1e-9, 1e-9, 0.0);
  const Source snapped = snap_face_point(mesh, grid_face, near24, 1e-6);
  EXPECT_EQ(snapped.kind, Source::Kind::Vertex);
  EXPECT_EQ(snapped.face, grid_face);
}

// === Sweep: every fixture, every source kind; all values finite and bounded.

TEST(Sweep, EveryFixtureEverySourceKind) {
  for (const NamedMesh& fixture : all_fixtures()) {
    SCOPED_TRACE(fixture.name);
    const Mesh mesh = make_mesh(fixture.arrays);
    const double size = mesh_size(mesh);
    GeodesicPolarSolver solver(mesh);
    GraphDistanceSolver graph(mesh);
    std::vector<Source> sources;
    for (int v : {0, mesh.n_vertices() / 2, mesh.n_vertices() - 1}) sources.push_back(Source::at_vertex(v));
    for (int f : {0, mesh.n_faces() / 3, mesh.n_faces() - 1}) {
      const int c = mesh.face_begin(f);
      sources.push_back(Source::on_edge(mesh.corner_vertex(c), mesh.corner_vertex(c + 1), 0.37));
      sources.push_back(Source::on_face(f, face_point(mesh, f, 0.25)));
    }
    for (const Source& s : sources) {
      SCOPED_TRACE(source_name(s));
      const PolarCoordinates result = solver.compute(s);
      ASSERT_FALSE(result.vertices.empty());
      // Upper bound: a seeded vertex's r plus the edge-path distance from it.
      std::vector<std::pair<int, double>> seeds;
      glm::dvec3 p;
      const Source& rs = result.resolved_source;
      if (rs.kind == Source::Kind::Vertex) {
        p = mesh.position(rs.vertex);
        seeds.push_back({rs.vertex, 0.0});
      } else {
        p = rs.kind == Source::Kind::Edge ? (1 - rs.t) * mesh.position(rs.edge_a) + rs.t * mesh.position(rs.edge_b)
                                          : rs.point;
        const std::vector<int> ends =
            rs.kind == Source::Kind::Edge ? std::vector<int>{rs.edge_a, rs.edge_b} : std::vector<int>{};
        for (int v : ends) seeds.push_back({v, glm::length(mesh.position(v) - p)});
        if (rs.kind == Source::Kind::Face)
          for (int c = mesh.face_begin(rs.face); c < mesh.face_end(rs.face); ++c)
            seeds.push_back({mesh.corner_vertex(c), glm::length(mesh.position(mesh.corner_vertex(c)) - p)});
      }
      // The edge graph starts from a vertex's first fan; at a split vertex that
      // may not be the fan the source seeds, so those seeds give no bound.
      std::vector<char> split(mesh.n_vertices(), 0);
      for (int node = mesh.n_vertices(); node < mesh.n_nodes(); ++node) split[mesh.node_vertex(node)] = 1;
      std::map<int, double> bound;
      for (const auto& [v, r0] : seeds) {
        if (split[v]) continue;
        const GraphDistances g = graph.compute(v);
        for (size_t k = 0; k < g.vertices.size(); ++k) {
          auto it = bound.find(g.vertices[k]);
          const double b = r0 + g.distance[k];
          if (it == bound.end() || b < it->second) bound[g.vertices[k]] = b;
        }
      }
      for (size_t k = 0; k < result.vertices.size(); ++k) {
        const int v = result.vertices[k];
        const double r = result.distance[k], theta = result.angle[k];
        ASSERT_TRUE(std::isfinite(r) && std::isfinite(theta)) << "vertex " << v;
        EXPECT_GE(theta, 0.0);
        EXPECT_LT(theta, kTwoPi);
        // Lower bound on any surface, flat or not: the straight line through space.
        EXPECT_GE(r, glm::length(mesh.position(v) - p) - 1e-9 * size) << "vertex " << v;
        auto it = bound.find(v);
        if (it != bound.end()) {
          EXPECT_LE(r, it->second * (1 + 1e-9) + 1e-12 * size) << "vertex " << v;
        }
      }
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_TRUE(std::isfinite(result.frame.e1[axis]) && std::isfinite(result.frame.e2[axis]) &&
                    std::isfinite(result.frame.normal[axis]));
      }
    }
  }
}

// === The reusable solver: local queries cost what they touch.

TEST(Solver, ReuseGivesFreshResultsAndLocalQueriesStayLocal) {
  const Mesh mesh = make_mesh(triangle_grid(120, 120, 0.01));
  GeodesicPolarSolver solver(mesh);
  const Source center = Source::at_vertex(60 * 121 + 60);
  const PolarCoordinates full = solver.compute(center);
  EXPECT_EQ(static_cast<int>(full.vertices.size()), mesh.n_vertices());
  GeodesicPolarOptions local;
  local.max_distance = 0.05;
  const PolarCoordinates small = solver.compute(center, local);
  EXPECT_LT(small.vertices.size(), 200u);
  EXPECT_LE(small.stats.popped, 2 * static_cast<std::int64_t>(small.vertices.size()));  // the disk and one ring
  const PolarCoordinates fresh = geodesic_polar(mesh, center, local);
  EXPECT_EQ(small.vertices, fresh.vertices);
  EXPECT_EQ(small.distance, fresh.distance);
  EXPECT_EQ(small.angle, fresh.angle);
  // Inside the radius the values are the exact ones; beyond it nothing is expanded.
  const auto euclid = planar_expected(mesh, mesh.position(60 * 121 + 60),
                                      mesh.position(default_reference_vertex(mesh, 60 * 121 + 60)) -
                                          mesh.position(60 * 121 + 60));
  for (size_t k = 0; k < small.vertices.size(); ++k) {
    const Expected e = euclid(small.vertices[k]);
    EXPECT_LT(small.distance[k], local.max_distance + 0.02);
    if (e.r < local.max_distance - 0.02) {
      EXPECT_NEAR(small.distance[k], e.r, 1e-14);
    }
  }
  EXPECT_GT(full.stats.step_ratio, 0.0);
  EXPECT_LE(full.stats.step_ratio, 1.1);
}

// === Bad sources and options are refused, naming what is wrong.

TEST(Validation, SourcesAndOptions) {
  const Mesh mesh = make_mesh(triangle_grid(3, 3));
  expect_invalid([&] { geodesic_polar(mesh, Source::at_vertex(16)); }, "source vertex 16 is out of range");
  expect_invalid([&] { geodesic_polar(mesh, Source::on_edge(0, 16, 0.5)); }, "out of range");
  expect_invalid([&] { geodesic_polar(mesh, Source::on_edge(0, 15, 0.5)); }, "vertices 0 and 15 share no edge");
  expect_invalid([&] { geodesic_polar(mesh, Source::on_edge(0, 1, 1.5)); }, "outside [0, 1]");
  expect_invalid([&] { geodesic_polar(mesh, Source::on_face(18, {0, 0, 0})); }, "face source 18 is out of range");
  expect_invalid([&] { geodesic_polar(mesh, Source::on_face(0, {0.5, 0.1, 0.3})); }, "away from the plane of face 0");
  expect_invalid([&] { geodesic_polar(mesh, Source::on_face(0, {0.1, 0.5, 0.0})); }, "outside face 0");
  GeodesicPolarOptions bad;
  bad.eps = -1;
  expect_invalid([&] { geodesic_polar(mesh, Source::at_vertex(0), bad); }, "eps must be");
  bad = {};
  bad.max_distance = 0;
  expect_invalid([&] { geodesic_polar(mesh, Source::at_vertex(0), bad); }, "max_distance must be > 0");
  bad = {};
  bad.direction = glm::dvec3(0.0);
  expect_invalid([&] { geodesic_polar(mesh, Source::at_vertex(0), bad); }, "direction must be");
  bad = {};
  bad.direction = glm::dvec3(NAN, 0.0, 1.0);
  expect_invalid([&] { geodesic_polar(mesh, Source::at_vertex(0), bad); }, "direction must be a finite");
  bad = {};
  bad.eps = INFINITY;
  expect_invalid([&] { geodesic_polar(mesh, Source::at_vertex(0), bad); }, "eps must be finite and >= 0");
  for (double tolerance : {-1e-9, 0.5, std::nan("")}) {
    bad = {};
    bad.snap_tolerance = tolerance;
    expect_invalid([&] { geodesic_polar(mesh, Source::on_face(0, {0.5, 0.25, 0.0}), bad); },
                   "snap_tolerance must be in [0, 0.5)");
  }
  Source unknown = Source::at_vertex(0);
  unknown.kind = static_cast<Source::Kind>(7);  // not one of the three kinds (an enum class holds any int)
  expect_invalid([&] { geodesic_polar(mesh, unknown); }, "unknown source kind");
  bad = {};
  bad.snap_tolerance = 0.499;  // just below the limit is accepted
  EXPECT_NO_THROW(geodesic_polar(mesh, Source::at_vertex(0), bad));
}

TEST(Snapping, FacePointsNearVerticesAndEdgesSnapRelatively) {
  for (double h : {1.0, 1e-4, 1e5}) {
    const Mesh mesh = make_mesh(triangle_grid(4, 4, h));
    // Face 0 is (0, 1, 6): points within 1e-6 of the local edge length snap.
    const PolarCoordinates at_vertex = geodesic_polar(mesh, Source::on_face(0, {h * 1e-8, h * 0.5e-8, 0}));
    EXPECT_EQ(at_vertex.resolved_source.kind, Source::Kind::Vertex);
    EXPECT_EQ(at_vertex.resolved_source.vertex, 0);
    const PolarCoordinates at_edge = geodesic_polar(mesh, Source::on_face(0, {h * 0.5, h * 1e-8, 0}));
    EXPECT_EQ(at_edge.resolved_source.kind, Source::Kind::Edge);
    EXPECT_NEAR(at_edge.resolved_source.t, 0.5, 1e-12);
    const PolarCoordinates inside = geodesic_polar(mesh, Source::on_face(0, {h * 0.5, h * 1e-3, 0}));
    EXPECT_EQ(inside.resolved_source.kind, Source::Kind::Face);
  }
}

}  // namespace
}  // namespace dgpc::test

namespace dgpc::test {
namespace {

// A node whose fan records are longer than one of the fan cache's blocks (2 MiB:
// here 50,000 triangles) gets a run of its own; reused by a second query, and
// dropped and rebuilt when Mesh::update_positions moves it. A planar fan: every
// rim vertex lies at distance exactly the radius, at its polar angle.
TEST(FanCache, FanLongerThanABlockIsExactReusedAndRefreshed) {
  const int n = 50000;
  const double kTwoPi = 6.283185307179586;
  Arrays a;
  a.positions.push_back(glm::dvec3(0.0));
  for (int k = 0; k < n; ++k) a.positions.push_back(glm::dvec3(std::cos(kTwoPi * k / n), std::sin(kTwoPi * k / n), 0.0));
  a.face_offsets.push_back(0);
  for (int k = 0; k < n; ++k) {
    a.face_vertices.insert(a.face_vertices.end(), {0, 1 + k, 1 + (k + 1) % n});
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  Mesh mesh = make_mesh(a);
  GeodesicPolarSolver solver(mesh);
  const auto expect_rim_at = [&](const PolarCoordinates& pc, double radius) {
    ASSERT_EQ(pc.vertices.size(), static_cast<size_t>(n + 1));
    for (size_t e = 0; e < pc.vertices.size(); ++e) {
      const int v = pc.vertices[e];
      if (v == 0) {
        EXPECT_EQ(pc.distance[e], 0.0);
        continue;
      }
      EXPECT_NEAR(pc.distance[e], radius, 1e-12 * radius) << "vertex " << v;
      EXPECT_NEAR(pc.angle[e], kTwoPi * (v - 1) / n, 1e-9) << "vertex " << v;
    }
  };
  const PolarCoordinates first = solver.compute(Source::at_vertex(0));
  expect_rim_at(first, 1.0);
  const PolarCoordinates again = solver.compute(Source::at_vertex(0));
  EXPECT_EQ(again.vertices, first.vertices);
  EXPECT_EQ(again.distance, first.distance);
  EXPECT_EQ(again.angle, first.angle);
  std::vector<int> all(a.positions.size());
  std::vector<glm::dvec3> doubled(a.positions.size());
  for (size_t v = 0; v < all.size(); ++v) {
    all[v] = static_cast<int>(v);
    doubled[v] = 2.0 * a.positions[v];
  }
  mesh.update_positions(all, doubled);
  expect_rim_at(solver.compute(Source::at_vertex(0)), 2.0);
}

}  // namespace
}  // namespace dgpc::test
