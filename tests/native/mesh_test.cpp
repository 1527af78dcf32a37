#include "dgpc/mesh.h"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/errors.h"
#include "shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

Arrays one_triangle() {
  Arrays a;
  a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.face_offsets = {0, 3};
  a.face_vertices = {0, 1, 2};
  return a;
}

// === Input errors: each names what is at fault.

TEST(MeshValidation, IndexOutOfRange) {
  Arrays a = one_triangle();
  a.face_vertices[2] = 3;
  expect_invalid([&] { make_mesh(a); }, "face 0 uses vertex 3, out of range");
  a.face_vertices[2] = -1;
  expect_invalid([&] { make_mesh(a); }, "face 0 uses vertex -1");
}

TEST(MeshValidation, FaceWithTooFewVertices) {
  Arrays a = one_triangle();
  a.face_offsets = {0, 3, 5};
  a.face_vertices = {0, 1, 2, 0, 1};
  expect_invalid([&] { make_mesh(a); }, "face 1 has 2 vertices");
}

TEST(MeshValidation, RepeatedVertexInFace) {
  Arrays a = one_triangle();
  a.positions.push_back({1, 1, 0});
  a.face_offsets = {0, 3, 7};
  a.face_vertices = {0, 1, 2, 1, 3, 2, 3};
  expect_invalid([&] { make_mesh(a); }, "face 1 repeats vertex 3");
}

TEST(MeshValidation, NonFiniteCoordinate) {
  Arrays a = one_triangle();
  a.positions[1].y = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { make_mesh(a); }, "vertex 1 has a non-finite coordinate");
  a.positions[1].y = std::numeric_limits<double>::infinity();
  expect_invalid([&] { make_mesh(a); }, "vertex 1 has a non-finite coordinate");
  a.positions[1].y = 1e61;
  expect_invalid([&] { make_mesh(a); }, "vertex 1 has a coordinate beyond");
}

TEST(MeshValidation, MalformedOffsets) {
  Arrays a = one_triangle();
  a.face_offsets = {};
  expect_invalid([&] { make_mesh(a); }, "face_offsets is empty");
  a.face_offsets = {1, 3};
  expect_invalid([&] { make_mesh(a); }, "face_offsets[0] must be 0");
  a.face_offsets = {0, 2};
  expect_invalid([&] { make_mesh(a); }, "face_offsets ends at 2");
  a.face_offsets = {0, 4, 3};
  expect_invalid([&] { make_mesh(a); }, "face_offsets[1] = 4 exceeds the 3 entries");
  a.face_offsets = {0, 3, 3};
  expect_invalid([&] { make_mesh(a); }, "face 1 has 0 vertices");
}

TEST(MeshValidation, IsolatedVerticesAndComponentsAreFine) {
  Arrays a = triangle_grid(2, 2);
  a.positions.push_back({9, 9, 9});  // isolated
  const int shift = static_cast<int>(a.positions.size());
  Arrays b = triangle_grid(1, 1);
  for (auto& p : b.positions) a.positions.push_back(p + glm::dvec3(20, 0, 0));
  for (size_t f = 1; f < b.face_offsets.size(); ++f) {
    for (int c = b.face_offsets[f - 1]; c < b.face_offsets[f]; ++c) a.face_vertices.push_back(b.face_vertices[c] + shift);
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
  }
  const Mesh mesh = make_mesh(a, MeshOptions{true});
  EXPECT_FALSE(mesh.defects().any());
  EXPECT_EQ(mesh.node_degree(shift - 1), 0);
}

// === Adjacency

TEST(MeshAdjacency, FansAreCounterClockwiseAndBoundariesDetected) {
  const Mesh mesh = make_mesh(triangle_grid(4, 3));
  EXPECT_EQ(mesh.n_nodes(), mesh.n_vertices());
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    const int i = v % 5, j = v / 5;
    const bool boundary = i == 0 || i == 4 || j == 0 || j == 3;
    EXPECT_EQ(mesh.node_is_boundary(v), boundary) << v;
    const int* fan = mesh.node_corners_begin(v);
    const int m = mesh.node_degree(v);
    for (int t = 0; t < m; ++t) {
      const int c = fan[t];
      const glm::dvec3 p = mesh.position(v);
      const glm::dvec3 a = mesh.position(mesh.corner_vertex(mesh.next_corner(c))) - p;
      const glm::dvec3 b = mesh.position(mesh.corner_vertex(mesh.prev_corner(c))) - p;
      EXPECT_GT(glm::cross(a, b).z, 0.0);  // each corner is counter-clockwise about +z
      if (t + 1 < m) {                     // consecutive corners share an edge, turning counter-clockwise
        EXPECT_EQ(mesh.corner_vertex(mesh.prev_corner(c)), mesh.corner_vertex(mesh.next_corner(fan[t + 1])));
      }
    }
  }
}

TEST(MeshAdjacency, PolygonFacesKeepTheirSize) {
  const Mesh mesh = make_mesh(mixed_polygon_mesh(2));
  int hexagons = 0, quads = 0, triangles = 0;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    hexagons += mesh.face_size(f) == 6;
    quads += mesh.face_size(f) == 4;
    triangles += mesh.face_size(f) == 3;
  }
  EXPECT_GT(hexagons, 0);
  EXPECT_GT(quads, 0);
  EXPECT_GT(triangles, 0);
  EXPECT_FALSE(mesh.defects().any());
}

// === Tolerated defects: counted, and refused in strict mode.

TEST(MeshDefects, NonManifoldEdgeIsCut) {
  const Mesh mesh = make_mesh(grid_with_fin());
  EXPECT_EQ(mesh.defects().nonmanifold_edges, 1);
  EXPECT_EQ(mesh.defects().split_vertices, 2);  // the fin's corners at the edge form their own fans
  expect_invalid([&] { make_mesh(grid_with_fin(), MeshOptions{true}); }, "edge (24, 25) is shared by 3 faces");
}

TEST(MeshDefects, FlippedFaceIsReorientedWithoutTouchingInput) {
  Arrays a = triangle_grid(4, 4);
  std::swap(a.face_vertices[3 * 10 + 1], a.face_vertices[3 * 10 + 2]);
  const Mesh mesh = make_mesh(a);
  EXPECT_EQ(mesh.defects().flipped_faces, 1);
  EXPECT_TRUE(mesh.is_flipped(10));
  EXPECT_EQ(mesh.corner_vertex(3 * 10 + 1), a.face_vertices[3 * 10 + 1]);  // caller order kept
  EXPECT_EQ(mesh.n_nodes(), mesh.n_vertices());
  expect_invalid([&] { make_mesh(a, MeshOptions{true}); }, "is oriented against face");
}

TEST(MeshDefects, BowTieVertexIsSplit) {
  const Mesh mesh = make_mesh(bowtie());
  EXPECT_EQ(mesh.defects().split_vertices, 1);
  EXPECT_EQ(mesh.n_nodes(), mesh.n_vertices() + 1);
  EXPECT_EQ(mesh.node_vertex(mesh.n_vertices()), 15);
  expect_invalid([&] { make_mesh(bowtie(), MeshOptions{true}); }, "vertex 15 joins 2 separate fans");
}

TEST(MeshDefects, NonOrientablePieceIsCut) {
  const Mesh mesh = make_mesh(moebius(12));
  EXPECT_EQ(mesh.defects().orientation_cuts, 1);
  expect_invalid([&] { make_mesh(moebius(12), MeshOptions{true}); }, "is oriented against face");
}

}  // namespace
}  // namespace dgpc::test

namespace dgpc::test {
namespace {

// A quad (0,0) (2,0) (1+t, 1) ... whose corner 2 turns by a relative `turn`
// (left for turn > 0, right, i.e. reflex, for turn < 0), tilted out of the xy
// plane so that no coordinate is special; with `reversed`, its corners run the
// other way.
Arrays nearly_straight_quad(double turn, bool reversed) {
  // Corners 1, 2, 3 lie nearly on a line: 2 sits off the chord 1-3 by `turn`.
  std::vector<glm::dvec3> flat = {{0, 0, 0}, {2, 0, 0}, {1.0 + turn, 1.0 + turn, 0}, {0, 2, 0}};
  Arrays a;
  for (const glm::dvec3& p : flat) a.positions.push_back({p.x, p.y * 0.8, p.y * 0.6 + 0.1 * p.x});
  a.face_offsets = {0, 4};
  a.face_vertices = reversed ? std::vector<int>{3, 2, 1, 0} : std::vector<int>{0, 1, 2, 3};
  return a;
}

// The fast convexity test before the convex split may only spare faces that the
// split would keep whole: faces a hair from convex either way take the full test.
TEST(MeshNonConvex, NearlyStraightCornersAreSplitOnlyWhenReflex) {
  for (const bool reversed : {false, true}) {
    for (const double turn : {1e-2, 1e-7, 1e-9}) {
      EXPECT_EQ(make_mesh(nearly_straight_quad(turn, reversed)).face_split(0), nullptr)
          << "convex by " << turn << (reversed ? ", reversed" : "");
      EXPECT_NE(make_mesh(nearly_straight_quad(-turn, reversed)).face_split(0), nullptr)
          << "reflex by " << turn << (reversed ? ", reversed" : "");
    }
  }
}

// A face flipped to agree with its neighbour is split (or not) as it was given.
TEST(MeshNonConvex, FlippedFacesKeepTheirSplit) {
  for (const double turn : {1e-2, -1e-2, 1e-7, -1e-7}) {
    Arrays a = nearly_straight_quad(turn, false);
    // Face 0, a triangle on the quad's edge (0, 1) in the same direction, sets the
    // orientation: the quad (face 1) is flipped.
    a.positions.push_back({1.0, -1.0, 0.1});
    a.face_offsets = {0, 3, 7};
    a.face_vertices.insert(a.face_vertices.begin(), {0, 1, 4});
    const Mesh mesh = make_mesh(a);
    ASSERT_TRUE(mesh.is_flipped(1));
    EXPECT_EQ(mesh.face_split(1) != nullptr, turn < 0) << "turn " << turn;
  }
}

// Large meshes build in two threads (mesh.cpp, in_parallel): the same defects,
// splits and first error as a small mesh built in one. A 130 x 130 quad grid
// (67,600 corners) gets an L-shaped hexagon beside it, a dropped duplicate of that
// hexagon (split after the orientations are final), and a vertex at the position
// of vertex 0.
Arrays large_grid_with_defects() {
  Arrays a = quad_grid(130, 130);
  const int n = static_cast<int>(a.positions.size());
  for (const glm::dvec3 p : {glm::dvec3{-3, 0, 0}, {-1, 0, 0}, {-1, 1, 0}, {-2, 1, 0}, {-2, 2, 0}, {-3, 2, 0}})
    a.positions.push_back(p);
  a.positions.push_back(a.positions[0]);  // coincides with vertex 0
  a.positions.push_back({-1, -2, 0});
  a.positions.push_back({-2, -2, 0});
  const int corners = static_cast<int>(a.face_vertices.size());
  for (int k = 0; k < 6; ++k) a.face_vertices.push_back(n + k);  // the L
  for (int k = 0; k < 6; ++k) a.face_vertices.push_back(n + k);  // its duplicate
  for (const int v : {n + 6, n + 7, n + 8}) a.face_vertices.push_back(v);
  a.face_offsets.push_back(corners + 6);
  a.face_offsets.push_back(corners + 12);
  a.face_offsets.push_back(corners + 15);
  return a;
}

TEST(MeshParallelBuild, LargeMeshesFindTheSameDefectsAndSplits) {
  const Arrays a = large_grid_with_defects();
  ASSERT_GE(a.face_vertices.size(), size_t{1} << 16);
  const Mesh mesh = make_mesh(a);
  EXPECT_EQ(mesh.defects().coincident_vertices, 1);
  EXPECT_EQ(mesh.defects().duplicate_faces, 1);
  const int l = mesh.n_faces() - 3;
  EXPECT_EQ(mesh.duplicate_of(l + 1), l);
  EXPECT_NE(mesh.face_split(l), nullptr);
  EXPECT_NE(mesh.face_split(l + 1), nullptr);  // the dropped duplicate, split in the second pass
  EXPECT_EQ(mesh.face_split(0), nullptr);
  // Strict: the coincident vertex is reported, as the first of the pair in sequence.
  MeshOptions strict;
  strict.strict = true;
  const int n = static_cast<int>(a.positions.size());
  expect_invalid([&] { make_mesh(a, strict); }, "vertices 0 and " + std::to_string(n - 3) + " coincide");
  // Without the coincidence, the duplicate face is what strict refuses.
  Arrays b = a;
  b.positions[n - 3] = {-1, -1, 0};
  expect_invalid([&] { make_mesh(b, strict); }, "duplicates face " + std::to_string(l));
}

}  // namespace
}  // namespace dgpc::test
