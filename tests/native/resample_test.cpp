#include "dgpc/resample.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/exp_map.h"
#include "dgpc/nearest.h"
#include "shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

int grid_vertex(int nx, int i, int j) { return j * (nx + 1) + i; }

RelaxOptions with_radius(double radius) {
  RelaxOptions o;
  o.radius = radius;
  return o;
}

// Edge-neighbours of v.
std::vector<int> neighbours(const Mesh& m, int v) {
  std::vector<int> out;
  for (const int* c = m.vertex_corners_begin(v); c < m.vertex_corners_end(v); ++c)
    for (const int w : {m.next_corner(*c), m.prev_corner(*c)}) out.push_back(m.corner_vertex(w));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double shortest_edge_at(const Mesh& m, int v) {
  double best = kInfinity;
  for (const int u : neighbours(m, v)) best = std::min(best, glm::length(m.position(u) - m.position(v)));
  return best;
}

double max_displacement(const Mesh& m, const RelaxResult& r) {
  double d = 0.0;
  for (size_t k = 0; k < r.vertices.size(); ++k)
    d = std::max(d, glm::length(r.positions[k] - m.position(r.vertices[k])));
  return d;
}

// A rigid motion that puts z = 0 into a tilted plane.
glm::dvec3 tilt(const glm::dvec3& p) {
  const double a = 0.7, b = 0.4;
  const glm::dvec3 q(p.x, std::cos(a) * p.y - std::sin(a) * p.z, std::sin(a) * p.y + std::cos(a) * p.z);
  return glm::dvec3(std::cos(b) * q.x + std::sin(b) * q.z, q.y, -std::sin(b) * q.x + std::cos(b) * q.z) +
         glm::dvec3(3.0, -2.0, 1.5);
}
const glm::dvec3 kTiltNormal = tilt(glm::dvec3(0, 0, 1)) - tilt(glm::dvec3(0.0));
const glm::dvec3 kTiltOrigin = tilt(glm::dvec3(0.0));

TEST(Relax, PlanarMeshStaysInThePlane) {
  const Mesh mesh = make_mesh(transformed(jittered_grid(16, 16, 0.35, 7), tilt));
  for (const Source& s : {Source::at_vertex(grid_vertex(16, 8, 8)), Source::on_edge(grid_vertex(16, 8, 8),
                                                                                     grid_vertex(16, 9, 8), 0.3)}) {
    const RelaxResult r = relax(mesh, s, with_radius(5.0));
    ASSERT_GT(r.stats.moved, 20);
    EXPECT_GT(max_displacement(mesh, r), 0.05);  // it did something
    for (const glm::dvec3& x : r.positions) EXPECT_NEAR(glm::dot(x - kTiltOrigin, kTiltNormal), 0.0, 1e-12);
    EXPECT_LT(r.stats.max_surface_distance, 1e-12);
  }
}

TEST(Relax, SphereLikeMeshMovedVerticesLieOnTheOriginalFaces) {
  // An icosphere made irregular on the surface: vertices slid along it and bumped radially.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Arrays a = icosphere(3);
  for (glm::dvec3& p : a.positions) {
    p = glm::normalize(p + 0.03 * glm::dvec3(u(rng), u(rng), u(rng)));
    p *= 1.0 + 0.05 * std::sin(5.0 * p.x) * std::cos(3.0 * p.y);
  }
  const Mesh mesh = make_mesh(a);
  const SurfaceLocator locator(mesh);
  for (const int passes : {1, 3}) {
    RelaxOptions o = with_radius(0.6);
    o.passes = passes;
    const RelaxResult r = relax(mesh, Source::at_vertex(5), o);
    ASSERT_GT(r.stats.moved, 20);
    EXPECT_GT(max_displacement(mesh, r), 1e-3);
    for (size_t k = 0; k < r.vertices.size(); ++k) {
      const double d = locator.nearest(r.positions[k]).distance;
      EXPECT_LE(d, 1e-12 * shortest_edge_at(mesh, r.vertices[k])) << "vertex " << r.vertices[k];
    }
    EXPECT_LE(r.stats.max_surface_distance, 1e-12);
  }
}

TEST(Relax, PreviousSurfaceAfterSeveralPassesStaysNearTheInput) {
  Arrays a = icosphere(3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (glm::dvec3& p : a.positions) p = glm::normalize(p + 0.04 * glm::dvec3(u(rng), u(rng), u(rng)));
  const Mesh mesh = make_mesh(a);
  RelaxOptions o = with_radius(0.6);
  o.passes = 3;
  o.reproject = Reproject::Previous;
  const RelaxResult r = relax(mesh, Source::at_vertex(5), o);
  ASSERT_GT(r.stats.moved, 20);
  // Off the input by at most the chord height of the faces (edges ~0.15 on the unit sphere).
  EXPECT_GT(r.stats.max_surface_distance, 0.0);
  EXPECT_LT(r.stats.max_surface_distance, 0.01);
  EXPECT_GT(r.stats.after.min_angle, r.stats.before.min_angle);
}

TEST(Relax, DiskWrappedRoundAThinTubeKeepsVerticesInPlace) {
  // A tube whose circumference is less than the disk's diameter: the disk wraps
  // round it and its 2D image overlaps itself, so a point's 2D position is held by
  // faces of both sheets. Each vertex must be placed on a face near it, not jump
  // across the tube.
  const int segments = 12, rows = 24;
  const double radius = 0.3, h = 0.16;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Arrays a;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i < segments; ++i) {
      const double jitter = (j > 0 && j < rows) ? 1.0 : 0.0;
      const double phi = 2.0 * kPi * (i + jitter * u(rng)) / segments, z = h * (j + jitter * u(rng));
      a.positions.push_back({radius * std::cos(phi), radius * std::sin(phi), z});
    }
  a.face_offsets = {0};
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < segments; ++i) {
      const int v = j * segments + i, w = j * segments + (i + 1) % segments;
      for (const int c : {v, w, w + segments, v, w + segments, v + segments}) a.face_vertices.push_back(c);
      a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()) - 3);
      a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
    }
  const Mesh mesh = make_mesh(a);
  const RelaxResult r = relax(mesh, Source::at_vertex(12 * segments), with_radius(1.4));
  ASSERT_GT(r.stats.moved, 50);
  for (size_t k = 0; k < r.vertices.size(); ++k) {
    const int v = r.vertices[k];
    EXPECT_LT(glm::length(r.positions[k] - mesh.position(v)), 2.0 * mesh.node_max_edge(v)) << "vertex " << v;
  }
  EXPECT_GT(r.stats.after.mean_min_angle, r.stats.before.mean_min_angle);
}

TEST(Relax, UniformGridsDoNotMove) {
  for (const Arrays& a : {triangle_grid(16, 16), quad_grid(16, 16), transformed(triangle_grid(16, 16), tilt)}) {
    const Mesh mesh = make_mesh(a);
    RelaxOptions o = with_radius(5.5);
    o.iterations = 30;
    o.beta = 1.0;
    const RelaxResult r = relax(mesh, Source::at_vertex(grid_vertex(16, 8, 8)), o);
    ASSERT_GT(r.stats.moved, 40);
    EXPECT_LE(max_displacement(mesh, r), 1e-12);
  }
}

TEST(Relax, JitteredGridMinimumAngleIncreases) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    const Mesh mesh = make_mesh(jittered_grid(16, 16, 0.3, seed));
    RelaxOptions o = with_radius(6.0);
    const RelaxResult r = relax(mesh, Source::at_vertex(grid_vertex(16, 8, 8)), o);
    EXPECT_GT(r.stats.after.min_angle, r.stats.before.min_angle) << "seed " << seed;
    EXPECT_GT(r.stats.after.mean_min_angle, r.stats.before.mean_min_angle);
    EXPECT_GT(r.stats.after.mean_radius_ratio, r.stats.before.mean_radius_ratio);
    // The statistics are the quality measures of the same faces.
    std::vector<int> faces;
    for (int f = 0; f < mesh.n_faces(); ++f) {
      bool near = false;
      for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c)
        near = near || glm::length(mesh.position(mesh.corner_vertex(c)) - mesh.position(grid_vertex(16, 8, 8))) < 7.5;
      if (near) faces.push_back(f);
    }
    const FaceQuality all_before = face_quality(mesh, faces);
    EXPECT_GE(r.stats.before.min_angle, all_before.min_angle);
  }
}

TEST(Relax, DiskAndMeshBoundariesNeverMove) {
  const Mesh mesh = make_mesh(jittered_grid(12, 12, 0.3, 11));
  // Near the mesh's border, so that the disk holds mesh-boundary vertices too.
  const Source s = Source::at_vertex(grid_vertex(12, 2, 6));
  const RelaxOptions o = with_radius(4.0);
  const RelaxResult r = relax(mesh, s, o);
  GeodesicPolarOptions go;
  go.max_distance = o.radius;
  const PolarCoordinates pc = geodesic_polar(mesh, s, go);
  std::vector<double> r_of(mesh.n_vertices(), kInfinity);
  for (size_t k = 0; k < pc.vertices.size(); ++k) r_of[pc.vertices[k]] = pc.distance[k];
  ASSERT_GT(r.stats.moved, 10);
  int disk_boundary = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    if (r_of[v] > o.radius) continue;
    bool on_boundary = false;
    for (const int u : neighbours(mesh, v)) on_boundary = on_boundary || r_of[u] > o.radius;
    disk_boundary += on_boundary;
  }
  EXPECT_GT(disk_boundary, 0);
  for (const int v : r.vertices) {
    EXPECT_LE(r_of[v], o.radius) << "vertex " << v << " outside the disk moved";
    EXPECT_FALSE(mesh.node_is_boundary(v)) << "mesh-boundary vertex " << v << " moved";
    for (const int u : neighbours(mesh, v)) EXPECT_LE(r_of[u], o.radius) << "disk-boundary vertex " << v << " moved";
  }
  EXPECT_EQ(r.stats.kept, r.stats.disk - r.stats.moved);
  EXPECT_EQ(r.stats.kept, r.stats.fixed + r.stats.foldovers + r.stats.outside);
}

TEST(Relax, OnlyMovableVerticesMove) {
  const Mesh mesh = make_mesh(jittered_grid(12, 12, 0.3, 4));
  RelaxOptions o = with_radius(5.0);
  for (int i = 5; i <= 7; ++i)
    for (int j = 5; j <= 7; ++j) o.movable.push_back(grid_vertex(12, i, j));
  const RelaxResult r = relax(mesh, Source::at_vertex(grid_vertex(12, 6, 6)), o);
  EXPECT_EQ(r.stats.moved, 9);
  for (const int v : r.vertices) EXPECT_NE(std::find(o.movable.begin(), o.movable.end(), v), o.movable.end());
}

TEST(Relax, FoldOversAreCountedAndLeftInPlace) {
  // A planar grid with one vertex pushed across its neighbour's edges: the faces
  // around it overlap in the plane, and so do their 2D images.
  Arrays a = triangle_grid(12, 12);
  const int bad = grid_vertex(12, 6, 6);
  a.positions[bad] += glm::dvec3(1.4, 0.3, 0.0);
  const Mesh mesh = make_mesh(a);
  const RelaxResult r = relax(mesh, Source::at_vertex(grid_vertex(12, 4, 6)), with_radius(4.5));
  EXPECT_GT(r.stats.foldovers, 0);
  EXPECT_EQ(std::find(r.vertices.begin(), r.vertices.end(), bad), r.vertices.end()) << "the folded vertex moved";
  for (const glm::dvec3& x : r.positions) EXPECT_NEAR(x.z, 0.0, 1e-15);
  EXPECT_EQ(r.stats.kept, r.stats.fixed + r.stats.foldovers + r.stats.outside);
  // Every vertex of a face whose 2D image (the polar map) is folded stays.
  GeodesicPolarOptions go;
  go.max_distance = 4.5;
  const PolarCoordinates pc = geodesic_polar(mesh, Source::at_vertex(grid_vertex(12, 4, 6)), go);
  std::vector<glm::dvec2> image(mesh.n_vertices(), glm::dvec2(kInfinity));
  for (size_t k = 0; k < pc.vertices.size(); ++k)
    image[pc.vertices[k]] = pc.distance[k] * glm::dvec2(std::cos(pc.angle[k]), std::sin(pc.angle[k]));
  int folded_faces = 0;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const int b = mesh.face_begin(f);
    const glm::dvec2 p0 = image[mesh.corner_vertex(b)], p1 = image[mesh.corner_vertex(b + 1)],
                     p2 = image[mesh.corner_vertex(b + 2)];
    const double area = (p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x);
    if (!std::isfinite(area) || area > 0.0) continue;
    ++folded_faces;
    for (int q = b; q < b + 3; ++q) {
      const int v = mesh.corner_vertex(q);
      EXPECT_EQ(std::find(r.vertices.begin(), r.vertices.end(), v), r.vertices.end()) << "vertex " << v;
    }
  }
  EXPECT_GT(folded_faces, 0);
}

TEST(Relax, BadArgumentsGiveClearErrors) {
  const Mesh mesh = make_mesh(triangle_grid(4, 4));
  const Source s = Source::at_vertex(12);
  auto bad = [&](auto edit, const std::string& needle) {
    RelaxOptions o = with_radius(1.0);
    edit(o);
    expect_invalid([&] { relax(mesh, s, o); }, needle);
  };
  bad([](RelaxOptions& o) { o.beta = 0.0; }, "beta must be in (0, 1]");
  bad([](RelaxOptions& o) { o.beta = 1.5; }, "beta must be in (0, 1]");
  bad([](RelaxOptions& o) { o.beta = std::nan(""); }, "beta must be in (0, 1]");
  bad([](RelaxOptions& o) { o.radius = -1.0; }, "radius must be a finite number > 0");
  bad([](RelaxOptions& o) { o.radius = 0.0; }, "radius must be a finite number > 0");
  bad([](RelaxOptions& o) { o.iterations = 0; }, "iterations must be >= 1");
  bad([](RelaxOptions& o) { o.passes = 0; }, "passes must be >= 1");
  bad([](RelaxOptions& o) { o.movable = {99}; }, "movable vertex 99 is out of range");
  expect_invalid([&] { relax(mesh, Source::at_vertex(99), with_radius(1.0)); }, "99");
}

TEST(Relax, PolygonMeshesWork) {
  // Hexagons, quads and triangles, and a quad grid whose hole is one 16-gon, made irregular in the plane.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  for (Arrays a : {mixed_polygon_mesh(4), grid_with_hole(12, 4, true)}) {
    Arrays plain = a;
    const Mesh plain_mesh = make_mesh(plain);
    for (int v = 0; v < plain_mesh.n_vertices(); ++v)
      if (!plain_mesh.node_is_boundary(v)) a.positions[v] += glm::dvec3(u(rng), u(rng), 0.0);
    a = transformed(a, tilt);
    const Mesh mesh = make_mesh(a);
    const SurfaceLocator locator(mesh);
    glm::dvec3 centre(0.0);
    for (const glm::dvec3& p : a.positions) centre += p / static_cast<double>(a.positions.size());
    for (const int passes : {1, 2}) {
      RelaxOptions o = with_radius(4.0);
      o.passes = passes;
      const RelaxResult r = relax(mesh, locator.nearest(centre).source, o);
      ASSERT_GT(r.stats.moved, 10);
      for (size_t k = 0; k < r.vertices.size(); ++k) {
        EXPECT_NEAR(glm::dot(r.positions[k] - kTiltOrigin, kTiltNormal), 0.0, 1e-12);
        EXPECT_LE(locator.nearest(r.positions[k]).distance, 1e-12);  // inside the outline
      }
      EXPECT_GT(r.stats.after.min_angle, 1.0);
    }
  }
}

TEST(Relax, FaceSourceWorks) {
  const Mesh mesh = make_mesh(jittered_grid(12, 12, 0.3, 2));
  const SurfaceLocator locator(mesh);
  const SurfacePoint at = locator.nearest(glm::dvec3(6.3, 5.7, 1.0));
  ASSERT_EQ(at.source.kind, Source::Kind::Face);
  for (const int passes : {1, 2}) {
    RelaxOptions o = with_radius(3.0);
    o.passes = passes;
    const RelaxResult r = relax(mesh, at.source, o);
    EXPECT_GT(r.stats.moved, 5);
    EXPECT_GT(r.stats.after.mean_min_angle, r.stats.before.mean_min_angle);
  }
}

TEST(Quality, KnownTriangles) {
  const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0.5, std::sqrt(3.0) / 2.0, 0);
  EXPECT_NEAR(triangle_min_angle(a, b, c), 60.0, 1e-12);
  EXPECT_NEAR(triangle_radius_ratio(a, b, c), 1.0, 1e-12);
  EXPECT_NEAR(triangle_min_angle(a, b, glm::dvec3(0, 1, 0)), 45.0, 1e-12);
  // Right isosceles: r_in = (2 - sqrt 2) / 2, r_out = sqrt(2) / 2.
  EXPECT_NEAR(triangle_radius_ratio(a, b, glm::dvec3(0, 1, 0)), 2.0 * (2.0 - std::sqrt(2.0)) / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(triangle_radius_ratio(a, b, glm::dvec3(2, 0, 0)), 0.0);
  const Mesh square = make_mesh(quad_grid(1, 1));
  EXPECT_NEAR(polygon_angle_deviation(square, 0), 0.0, 1e-12);
  const FaceQuality q = face_quality(square, {0});
  EXPECT_NEAR(q.min_angle, 90.0, 1e-12);
  EXPECT_EQ(q.triangles, 0);
}

// === Mesh::update_positions

TEST(UpdatePositions, SameResultsAsRebuildingTheMesh) {
  Arrays a = jittered_grid(14, 14, 0.3, 21);
  Mesh mesh = make_mesh(a);
  GeodesicPolarSolver polar(mesh);
  ExpMapSolver expmap(mesh);
  const SurfaceLocator locator(mesh);
  RelaxSolver relaxer(mesh);
  GeodesicPolarOptions go;
  go.max_distance = 6.0;
  const Source centre = Source::at_vertex(grid_vertex(14, 7, 7));
  // Warm every cache before moving anything.
  polar.compute(centre, go);
  expmap.compute(centre, go);
  locator.nearest(glm::dvec3(3, 3, 1));
  for (const Source& s : {centre, Source::at_vertex(grid_vertex(14, 5, 8))}) {
    const RelaxResult r = relaxer.compute(s, with_radius(4.0));
    ASSERT_GT(r.stats.moved, 10);
    mesh.update_positions(r.vertices, r.positions);
    for (size_t k = 0; k < r.vertices.size(); ++k) a.positions[r.vertices[k]] = r.positions[k];
  }
  // Also a big displacement that changes which grid cells faces overlap.
  mesh.update_positions({grid_vertex(14, 3, 3)}, {glm::dvec3(9.5, 10.2, 3.0)});
  a.positions[grid_vertex(14, 3, 3)] = glm::dvec3(9.5, 10.2, 3.0);
  const Mesh rebuilt = make_mesh(a);

  for (int node = 0; node < mesh.n_nodes(); ++node) EXPECT_EQ(mesh.node_max_edge(node), rebuilt.node_max_edge(node));
  const PolarCoordinates p1 = polar.compute(centre, go), p2 = geodesic_polar(rebuilt, centre, go);
  EXPECT_EQ(p1.vertices, p2.vertices);
  EXPECT_EQ(p1.distance, p2.distance);
  EXPECT_EQ(p1.angle, p2.angle);
  const PolarCoordinates e1 = expmap.compute(centre, go), e2 = exp_map(rebuilt, centre, go);
  EXPECT_EQ(e1.distance, e2.distance);
  EXPECT_EQ(e1.angle, e2.angle);
  const RelaxResult r1 = relaxer.compute(centre, with_radius(4.0)), r2 = relax(rebuilt, centre, with_radius(4.0));
  EXPECT_EQ(r1.vertices, r2.vertices);
  for (size_t k = 0; k < r1.positions.size() && k < r2.positions.size(); ++k)
    EXPECT_EQ(r1.positions[k], r2.positions[k]);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 15.0);
  for (int k = 0; k < 300; ++k) {
    const glm::dvec3 q(u(rng), u(rng), 0.1 * u(rng));
    const SurfacePoint s1 = locator.nearest(q), s2 = nearest_surface_point(rebuilt, q);
    EXPECT_EQ(s1.distance, s2.distance) << "query " << k;
  }
  // The moved vertex itself is found where it is now.
  EXPECT_NEAR(locator.nearest(glm::dvec3(9.5, 10.2, 3.0)).distance, 0.0, 1e-15);
}

TEST(UpdatePositions, FacesTurningNonConvexAndBackAreSplitAsOnARebuild) {
  // A quad grid's vertex pushed far enough to make the quads around it non-convex
  // (darts), then pulled back: each time the warmed solver must agree with a new mesh.
  Arrays a = quad_grid(6, 6);
  Mesh mesh = make_mesh(a);
  GeodesicPolarSolver polar(mesh);
  const Source s = Source::at_vertex(grid_vertex(6, 1, 1));
  polar.compute(s);
  const int v = grid_vertex(6, 3, 3);
  for (const glm::dvec3& p : {glm::dvec3(3.9, 3.9, 0.0), glm::dvec3(3.1, 2.9, 0.0)}) {
    mesh.update_positions({v}, {p});
    a.positions[v] = p;
    const Mesh rebuilt = make_mesh(a);
    int split = 0;
    for (int f = 0; f < mesh.n_faces(); ++f) {
      EXPECT_EQ(mesh.face_split(f) != nullptr, rebuilt.face_split(f) != nullptr) << "face " << f;
      split += mesh.face_split(f) != nullptr;
    }
    if (p.x > 3.5) EXPECT_GT(split, 0);
    else EXPECT_EQ(split, 0);
    const PolarCoordinates p1 = polar.compute(s), p2 = geodesic_polar(rebuilt, s);
    EXPECT_EQ(p1.distance, p2.distance);
    EXPECT_EQ(p1.angle, p2.angle);
  }
}

// Internal units (Mesh::scale()) follow a move: at 1e-300 and 1e59 the warmed
// solver agrees bit for bit with a new mesh (the same scale), also where the
// move makes quads non-convex; and a move far beyond the scale's range makes
// the mesh choose its scale again, as a rebuild does.
TEST(UpdatePositions, InternalUnitsFollowTheMove) {
  for (const double s : {1e-300, 1e59}) {
    SCOPED_TRACE("scale " + std::to_string(std::log10(s)));
    Arrays a = transformed(quad_grid(6, 6), [s](const glm::dvec3& p) { return p * s; });
    Mesh mesh = make_mesh(a);
    GeodesicPolarSolver polar(mesh);
    const Source source = Source::at_vertex(grid_vertex(6, 1, 1));
    polar.compute(source);
    const int v = grid_vertex(6, 3, 3);
    for (const glm::dvec3& p : {glm::dvec3(3.9, 3.9, 0.0) * s, glm::dvec3(3.1, 2.9, 0.3) * s,
                                glm::dvec3(2.0 * s, 1.0 * s, s < 1.0 ? 1e50 * s : 0.5 * s)}) {
      mesh.update_positions({v}, {p});
      a.positions[v] = p;
      const Mesh rebuilt = make_mesh(a);
      EXPECT_EQ(mesh.scale(), rebuilt.scale());
      for (int f = 0; f < mesh.n_faces(); ++f)
        EXPECT_EQ(mesh.face_split(f) != nullptr, rebuilt.face_split(f) != nullptr) << "face " << f;
      for (int node = 0; node < mesh.n_nodes(); ++node)
        EXPECT_EQ(mesh.node_max_edge(node), rebuilt.node_max_edge(node));
      const PolarCoordinates p1 = polar.compute(source), p2 = geodesic_polar(rebuilt, source);
      EXPECT_EQ(p1.distance, p2.distance);
      EXPECT_EQ(p1.angle, p2.angle);
    }
  }
}

TEST(UpdatePositions, BadInputMovesNothing) {
  Mesh mesh = make_mesh(triangle_grid(3, 3));
  const glm::dvec3 before = mesh.position(5);
  expect_invalid([&] { mesh.update_positions({5, 16}, {glm::dvec3(1), glm::dvec3(2)}); }, "vertex 16 is out of range");
  expect_invalid([&] { mesh.update_positions({5}, {glm::dvec3(std::nan(""))}); }, "entry 0 (vertex 5)");
  expect_invalid([&] { mesh.update_positions({5}, {}); }, "1 indices but 0 positions");
  EXPECT_EQ(mesh.position(5), before);
  EXPECT_EQ(mesh.geometry_revision(), 0u);
}

}  // namespace
}  // namespace dgpc::test
