#include "dgpc/uv.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/nearest.h"
#include "shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

// Decal on the z = 0 plane with up = +y: u = 0.5 + (x - x0) / S, v = 0.5 + (y - y0) / S.
TEST(DecalUv, PlanarGridIsAnalytic) {
  const Mesh mesh = make_mesh(mixed_polygon_mesh(3));
  const glm::dvec3 p(2.3, 4.6, 0.0);
  const SurfacePoint at = nearest_surface_point(mesh, p + glm::dvec3(0, 0, 0.5));
  EXPECT_NEAR(glm::length(at.point - p), 0.0, 1e-15);
  GeodesicPolarOptions options;
  options.direction = decal_right({0, 1, 0}, {0, 0, 1});
  EXPECT_NEAR(glm::length(*options.direction - glm::dvec3(1, 0, 0)), 0.0, 1e-15);
  options.max_distance = 2.0;
  options.cover_faces = true;
  const PolarCoordinates polar = geodesic_polar(mesh, at.source, options);
  for (double rotation : {0.0, 0.5}) {
    const DecalOptions decal{2.5, rotation};
    const DecalUV uv = decal_uv(mesh, polar, decal);
    ASSERT_FALSE(uv.faces.empty());
    ASSERT_EQ(uv.corners.size(), uv.uv.size());
    // Exact on every face that reaches into the radius.
    auto reaches_in = [&](int c) {
      const int f = mesh.corner_face(c);
      for (int q = mesh.face_begin(f); q < mesh.face_end(f); ++q)
        if (glm::length(mesh.position(mesh.corner_vertex(q)) - p) < options.max_distance) return true;
      return false;
    };
    for (size_t k = 0; k < uv.corners.size(); ++k) {
      if (!reaches_in(uv.corners[k])) continue;
      const glm::dvec3 d = mesh.position(mesh.corner_vertex(uv.corners[k])) - p;
      const double c = std::cos(rotation), s = std::sin(rotation);
      EXPECT_NEAR(uv.uv[k].x, 0.5 + (c * d.x + s * d.y) / decal.size, 1e-12);
      EXPECT_NEAR(uv.uv[k].y, 0.5 + (-s * d.x + c * d.y) / decal.size, 1e-12);
    }
    const FaceDistortion sigma = face_distortion(mesh, uv, polar, decal);
    ASSERT_EQ(sigma.sigma.size(), uv.faces.size());
    for (size_t f = 0, k = 0; f < sigma.sigma.size(); k += mesh.face_size(uv.faces[f]), ++f) {
      if (!reaches_in(uv.corners[k])) continue;
      EXPECT_FALSE(sigma.folded[f]);
      EXPECT_NEAR(sigma.sigma[f], 0.0, 1e-12);
    }
  }
}

TEST(DecalUv, CoversEveryFaceTheDecalTouches) {
  // Faces larger than the decal: a 2 x 2 quad grid of unit cells, decal of size 0.3
  // near an interior edge. Every face reaching into the decal's disk must be whole.
  const Mesh mesh = make_mesh(quad_grid(2, 2));
  const glm::dvec3 p(0.9, 0.5, 0.0);
  const double size = 0.3, radius = size * std::sqrt(0.5);
  GeodesicPolarOptions options;
  options.direction = glm::dvec3(1, 0, 0);
  options.max_distance = radius;
  options.cover_faces = true;
  const PolarCoordinates polar = geodesic_polar(mesh, Source::on_face(0, p), options);
  const DecalUV uv = decal_uv(mesh, polar, DecalOptions{size, 0.0});
  // The disk reaches across x = 1 into face 1; both faces are whole and exact.
  ASSERT_GE(uv.faces.size(), 2u);
  EXPECT_EQ(uv.faces[0], 0);
  EXPECT_EQ(uv.faces[1], 1);
  for (size_t k = 0; k < 8; ++k) {
    const glm::dvec3 d = mesh.position(mesh.corner_vertex(uv.corners[k])) - p;
    EXPECT_NEAR(uv.uv[k].x, 0.5 + d.x / size, 1e-12);
    EXPECT_NEAR(uv.uv[k].y, 0.5 + d.y / size, 1e-12);
  }
}

// sigma = log(area 3D / area UV) of a geodesic polar map from the source. By
// the Jacobi equation the map's area element is sqrt(G) = r - K r^3 / 6 + ...,
// and by comparison sqrt(G) <= r where the Gaussian curvature K >= 0 and >= r
// where K <= 0: a sphere's faces are compressed (sigma < 0, about log(sin r / r)),
// a saddle's stretched (sigma > 0, about -K r^2 / 6). Each sign is asserted on
// every face far enough out (all vertices at r >= 0.4, where |sigma| ~ r^2 / 6 is
// above the faces' O(h) error); near the source |sigma| stays below the smooth
// value at the farthest such face reaches, r = 0.4 + 2h = 0.6 (h <= 0.1 here).
struct DistortionByDistance {
  std::vector<double> sigma;  // faces whose vertices all lie at r >= 0.4
  double max_abs_near = 0.0;  // the largest |sigma| of the other faces
  int folded = 0;
};

DistortionByDistance distortion_by_distance(const Mesh& mesh, int source, double max_distance) {
  GeodesicPolarOptions options;
  options.direction = decal_right({0, 1, 0}, {0, 0, 1});
  options.max_distance = max_distance;
  const PolarCoordinates polar = geodesic_polar(mesh, Source::at_vertex(source), options);
  const DecalOptions decal{2.0, 0.0};
  const DecalUV uv = decal_uv(mesh, polar, decal);
  const FaceDistortion sigma = face_distortion(mesh, uv, polar, decal);
  std::vector<double> r(mesh.n_vertices(), -1.0);
  for (size_t k = 0; k < polar.vertices.size(); ++k) r[polar.vertices[k]] = polar.distance[k];
  DistortionByDistance out;
  for (size_t f = 0; f < uv.faces.size(); ++f) {
    out.folded += sigma.folded[f];
    double nearest = kInfinity;
    for (int c = mesh.face_begin(uv.faces[f]); c < mesh.face_end(uv.faces[f]); ++c)
      nearest = std::min(nearest, r[mesh.corner_vertex(c)]);
    if (nearest >= 0.4) out.sigma.push_back(sigma.sigma[f]);
    else out.max_abs_near = std::max(out.max_abs_near, std::abs(sigma.sigma[f]));
  }
  return out;
}

TEST(DecalUv, CurvedSurfaceHasPositiveAndNegativeDistortion) {
  // Unit hemisphere, K = 1, from the pole: log(sin 0.4 / 0.4) = -0.027 at r = 0.4.
  const DistortionByDistance sphere = distortion_by_distance(make_mesh(hemisphere(4)), 0, 1.2);
  EXPECT_EQ(sphere.folded, 0);
  ASSERT_GT(sphere.sigma.size(), 100u);
  for (double sigma : sphere.sigma) EXPECT_LT(sigma, 0.0);
  EXPECT_LT(*std::min_element(sphere.sigma.begin(), sphere.sigma.end()), std::log(std::sin(1.0) / 1.0));
  // The saddle z = (x^2 - y^2) / 2, K = -1 at the saddle point (-1/(1 + x^2 + y^2)^2
  // elsewhere): sigma ~ r^2 / 6 = 0.027 at r = 0.4.
  const int n = 32;
  const DistortionByDistance saddle_map = distortion_by_distance(make_mesh(saddle(n, 0.5)), (n / 2) * (n + 1) + n / 2, 0.9);
  EXPECT_EQ(saddle_map.folded, 0);
  ASSERT_GT(saddle_map.sigma.size(), 100u);
  for (double sigma : saddle_map.sigma) EXPECT_GT(sigma, 0.0);
  // Near the source both maps are close to isometric: |K| r^2 / 6 at r = 0.6.
  EXPECT_LT(sphere.max_abs_near, 0.6 * 0.6 / 6);
  EXPECT_LT(saddle_map.max_abs_near, 0.6 * 0.6 / 6);
}

TEST(DecalUv, BadArgumentsAreRefused) {
  expect_invalid([] { decal_right({0, 0, 2}, {0, 0, 1}); }, "parallel to the surface normal");
  const Mesh mesh = make_mesh(triangle_grid(2, 2));
  const PolarCoordinates polar = geodesic_polar(mesh, Source::at_vertex(4));
  expect_invalid([&] { decal_uv(mesh, polar, DecalOptions{0.0, 0.0}); }, "decal size must be finite and > 0");
  expect_invalid([&] { decal_uv(mesh, polar, DecalOptions{INFINITY, 0.0}); }, "decal size must be finite and > 0");
  expect_invalid([&] { decal_uv(mesh, polar, DecalOptions{1.0, NAN}); }, "decal rotation must be finite");
  // Polar input that no query returns: arrays of different lengths, or vertices
  // of another, larger mesh.
  for (int which = 0; which < 2; ++which) {
    PolarCoordinates broken = polar;
    (which == 0 ? broken.distance : broken.angle).pop_back();
    expect_invalid([&] { decal_uv(mesh, broken, DecalOptions{1.0, 0.0}); },
                   "polar coordinates are inconsistent: vertices, distance and angle differ in length");
  }
  const Mesh larger = make_mesh(triangle_grid(4, 4));
  const PolarCoordinates other = geodesic_polar(larger, Source::at_vertex(20));
  expect_invalid([&] { decal_uv(mesh, other, DecalOptions{1.0, 0.0}); },
                 "polar coordinates name vertex 9, out of range for this mesh's 9 vertices (computed on another mesh?)");
  PolarCoordinates negative = polar;
  negative.vertices[0] = -1;
  expect_invalid([&] { decal_uv(mesh, negative, DecalOptions{1.0, 0.0}); }, "polar coordinates name vertex -1");
  // decal_uv leaves no state behind after refusing: the next call is exact.
  const DecalUV uv = decal_uv(mesh, polar, DecalOptions{2.0, 0.0});
  EXPECT_EQ(uv.faces.size(), 8u);
}

TEST(NearestSurfacePoint, ProjectsAndSnaps) {
  const Mesh mesh = make_mesh(triangle_grid(4, 4));
  const SurfacePoint inside = nearest_surface_point(mesh, {1.7, 1.2, -3.0});
  EXPECT_NEAR(glm::length(inside.point - glm::dvec3(1.7, 1.2, 0.0)), 0.0, 1e-15);
  EXPECT_NEAR(inside.distance, 3.0, 1e-15);
  EXPECT_EQ(inside.source.kind, Source::Kind::Face);
  const SurfacePoint vertex = nearest_surface_point(mesh, {2.0 + 1e-9, 2.0, 0.4});
  EXPECT_EQ(vertex.source.kind, Source::Kind::Vertex);
  EXPECT_EQ(vertex.source.vertex, 12);
  const SurfacePoint edge = nearest_surface_point(mesh, {2.5, 2.0 - 1e-9, 0.1});
  EXPECT_EQ(edge.source.kind, Source::Kind::Edge);
  const SurfacePoint outside = nearest_surface_point(mesh, {-1.0, -1.0, 0.0});  // beyond the corner
  EXPECT_EQ(outside.source.kind, Source::Kind::Vertex);
  EXPECT_EQ(outside.source.vertex, 0);
  const Mesh polygons = make_mesh(mixed_polygon_mesh(2));
  const SurfacePoint hex = nearest_surface_point(polygons, {1.0, 2.5, 1.0});
  EXPECT_EQ(polygons.face_size(hex.face), 6);
  EXPECT_NEAR(glm::length(hex.point - glm::dvec3(1.0, 2.5, 0.0)), 0.0, 1e-15);
  expect_invalid([&] { nearest_surface_point(mesh, {NAN, 0, 0}); }, "not finite");
  for (double tolerance : {-0.1, 0.5, std::nan("")}) {
    expect_invalid([&] { nearest_surface_point(mesh, {1, 1, 1}, tolerance); }, "snap_tolerance must be in [0, 0.5)");
    expect_invalid([&] { SurfaceLocator(mesh).nearest({1, 1, 1}, tolerance); }, "snap_tolerance must be in [0, 0.5)");
  }
}

TEST(NearestSurfacePoint, IsolatedVerticesAreNotOnTheSurface) {
  Arrays a = triangle_grid(4, 4);
  a.positions.push_back({1.5, 1.5, 2.0});  // isolated, nearer to the query than any face
  const Mesh mesh = make_mesh(a);
  const SurfacePoint hit = nearest_surface_point(mesh, {1.5, 1.5, 2.5});
  EXPECT_NEAR(glm::length(hit.point - glm::dvec3(1.5, 1.5, 0.0)), 0.0, 1e-15);
  EXPECT_NEAR(hit.distance, 2.5, 1e-15);
  EXPECT_EQ(hit.face, SurfaceLocator(mesh).nearest({1.5, 1.5, 2.5}).face);
}

// The plain answer: each face on its own (a one-face mesh measures it exactly as
// the whole mesh does), the nearest of them, lowest face on ties.
SurfacePoint nearest_face_by_face(const Arrays& a, const glm::dvec3& q) {
  SurfacePoint best;
  for (size_t f = 0; f + 1 < a.face_offsets.size(); ++f) {
    Arrays one{a.positions, {0}, {}};
    for (int c = a.face_offsets[f]; c < a.face_offsets[f + 1]; ++c) one.face_vertices.push_back(a.face_vertices[c]);
    one.face_offsets.push_back(static_cast<int>(one.face_vertices.size()));
    const SurfacePoint hit = nearest_surface_point(make_mesh(one), q);
    if (best.face < 0 || hit.distance < best.distance) {
      best = hit;
      best.face = static_cast<int>(f);
    }
  }
  return best;
}

TEST(NearestSurfacePoint, NonPlanarQuadsDoNotHideNearerFaces) {
  // A quad far from flat, and a triangle under its corner (1, 0, 0): the quad's
  // point, lifted into its best-fit plane, is farther than its nearest vertex,
  // and the triangle's vertex straight below the query is the answer.
  Arrays a;
  a.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5}, {0, 1, 0}, {0.9, 0.1, -0.35}, {1.9, 0.1, -0.35}, {0.9, -0.9, -0.35}};
  a.face_offsets = {0, 4, 7};
  a.face_vertices = {0, 1, 2, 3, 4, 5, 6};
  const glm::dvec3 q(0.9, 0.1, -0.1);
  const Mesh mesh = make_mesh(a);
  const SurfacePoint hit = nearest_surface_point(mesh, q);
  EXPECT_EQ(hit.face, 1);
  EXPECT_NEAR(hit.distance, 0.25, 1e-15);
  EXPECT_EQ(SurfaceLocator(mesh).nearest(q).face, 1);

  // A bumpy quad grid: both queries give the face-by-face answer.
  Arrays bumpy = quad_grid(6, 6, 0.1);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  for (glm::dvec3& p : bumpy.positions) p.z = u(rng);
  const Mesh grid = make_mesh(bumpy);
  const SurfaceLocator locator(grid);
  std::uniform_real_distribution<double> x(-0.1, 0.7), z(-0.15, 0.15);
  for (int k = 0; k < 300; ++k) {
    const glm::dvec3 p(x(rng), x(rng), z(rng));
    const SurfacePoint plain = nearest_face_by_face(bumpy, p);
    EXPECT_EQ(nearest_surface_point(grid, p).distance, plain.distance) << "query " << k;
    EXPECT_EQ(locator.nearest(p).distance, plain.distance) << "query " << k;
  }
}

TEST(NearestSurfacePoint, NonConvexPolygonGivesAValidFaceSource) {
  // An L-shaped hexagon (face 0, first vertex at its reflex-side corner) and the
  // quad filling its notch: a fan from the hexagon's first vertex would cover the notch.
  Arrays a;
  a.positions = {{2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}, {0, 0, 0}, {2, 0, 0}, {2, 2, 0}};
  a.face_offsets = {0, 6, 10};
  a.face_vertices = {0, 1, 2, 3, 4, 5, 1, 0, 6, 2};
  const Mesh mesh = make_mesh(a);
  for (const glm::dvec3 q : {glm::dvec3(1.4, 1.6, 0.5), glm::dvec3(0.5, 1.5, -0.2), glm::dvec3(1.5, 0.5, 0.3)}) {
    const SurfacePoint hit = nearest_surface_point(mesh, q);
    EXPECT_NEAR(glm::length(hit.point - glm::dvec3(q.x, q.y, 0.0)), 0.0, 1e-15);
    EXPECT_EQ(hit.face, q.x > 1 && q.y > 1 ? 1 : 0);
    const PolarCoordinates polar = geodesic_polar(mesh, hit.source);  // a valid source: no throw
    for (size_t k = 0; k < polar.vertices.size(); ++k)
      EXPECT_NEAR(polar.distance[k], glm::length(mesh.position(polar.vertices[k]) - hit.point), 1e-12);
  }
}

TEST(SurfaceLocator, AgreesWithTheLinearPass) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const NamedMesh& fixture : all_fixtures()) {
    SCOPED_TRACE(fixture.name);
    const Mesh mesh = make_mesh(fixture.arrays);
    const SurfaceLocator locator(mesh);
    const double size = mesh_size(mesh);
    const glm::dvec3 centre = 0.5 * (mesh.position(0) + mesh.position(mesh.n_vertices() - 1));
    for (int k = 0; k < 40; ++k) {
      const glm::dvec3 q = centre + size * glm::dvec3(u(rng), u(rng), u(rng)) * (k < 20 ? 0.3 : 1.0);
      const SurfacePoint a = nearest_surface_point(mesh, q), b = locator.nearest(q);
      EXPECT_EQ(a.distance, b.distance) << "query " << k;
      EXPECT_EQ(a.face, b.face) << "query " << k;
    }
  }
  expect_invalid([] { SurfaceLocator(make_mesh(Arrays{{{0, 0, 0}}, {0}, {}})); }, "the mesh has no faces");
}

// The preview on a plane: a 2 x 1 rectangle around p, exact UVs, only the faces
// meeting it, each vertex once, lifted along +z, a fan of triangles per face.
TEST(DecalPreview, PlanarRectangleLiftAndTriangles) {
  const Mesh mesh = make_mesh(mixed_polygon_mesh(3));
  const glm::dvec3 p(2.3, 4.6, 0.0);
  const SurfacePoint at = nearest_surface_point(mesh, p);
  GeodesicPolarOptions options;
  options.direction = decal_right({0, 1, 0}, {0, 0, 1});
  options.max_distance = 0.5 * std::hypot(2.0, 1.0) * 1.05;
  options.cover_faces = true;
  const PolarCoordinates polar = geodesic_polar(mesh, at.source, options);
  for (bool mirror : {false, true}) {
    PreviewOptions preview;
    preview.size = 2.0;
    preview.aspect = 2.0;
    preview.mirror = mirror;
    preview.lift = 0.01;
    const DecalPreview out = decal_preview(mesh, polar, preview);
    ASSERT_FALSE(out.faces.empty());
    ASSERT_EQ(out.uv.size(), out.vertices.size());
    ASSERT_EQ(out.positions.size(), out.vertices.size());
    // Each vertex once, and exactly the vertices of the drawn faces.
    std::vector<int> where(mesh.n_vertices(), -1);
    for (size_t k = 0; k < out.vertices.size(); ++k) {
      EXPECT_EQ(where[out.vertices[k]], -1) << "vertex " << out.vertices[k] << " twice";
      where[out.vertices[k]] = static_cast<int>(k);
    }
    size_t triangles = 0;
    std::vector<char> used(out.vertices.size(), 0);
    for (const int f : out.faces) {
      triangles += mesh.face_size(f) - 2;
      for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
        ASSERT_GE(where[mesh.corner_vertex(c)], 0) << "face " << f << " has a corner not drawn";
        used[where[mesh.corner_vertex(c)]] = 1;
      }
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), 1), static_cast<long>(out.vertices.size()));
    EXPECT_EQ(out.triangles.size(), 3 * triangles);
    // The fans over each face's corners, in face order.
    size_t t = 0;
    for (const int f : out.faces)
      for (int q = 1; q + 1 < mesh.face_size(f); ++q, t += 3) {
        const int b = mesh.face_begin(f);
        EXPECT_EQ(out.triangles[t], where[mesh.corner_vertex(b)]);
        EXPECT_EQ(out.triangles[t + 1], where[mesh.corner_vertex(b + q)]);
        EXPECT_EQ(out.triangles[t + 2], where[mesh.corner_vertex(b + q + 1)]);
      }
    for (size_t k = 0; k < out.vertices.size(); ++k) {
      const glm::dvec3 x = mesh.position(out.vertices[k]);
      const double u = 0.5 + (x.x - p.x) / 2.0, v = 0.5 + (x.y - p.y) / 1.0;
      EXPECT_NEAR(out.uv[k].x, mirror ? 1.0 - u : u, 1e-5);
      EXPECT_NEAR(out.uv[k].y, v, 1e-5);
      EXPECT_NEAR(out.positions[k].x, x.x, 1e-5);
      EXPECT_NEAR(out.positions[k].z, 0.01, 1e-6);  // lifted to the source normal's side
    }
    for (const int f : out.faces) {
      double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9;
      for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
        const glm::dvec3 x = mesh.position(mesh.corner_vertex(c));
        const double u = 0.5 + (x.x - p.x) / 2.0, v = 0.5 + (x.y - p.y) / 1.0;
        lo_u = std::min(lo_u, u), hi_u = std::max(hi_u, u), lo_v = std::min(lo_v, v), hi_v = std::max(hi_v, v);
      }
      EXPECT_TRUE(lo_u <= 1.0 && hi_u >= 0.0 && lo_v <= 1.0 && hi_v >= 0.0) << "face " << f << " misses the image";
    }
    for (const int q : out.triangles) EXPECT_LT(q, static_cast<int>(out.vertices.size()));
    // Every covered face that meets the rectangle is there.
    const DecalUV all = decal_uv(mesh, polar, DecalOptions{2.0, 0.0});
    size_t meeting = 0;
    for (size_t j = 0, q = 0; j < all.faces.size(); q += mesh.face_size(all.faces[j]), ++j) {
      double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9;
      for (int t = 0; t < mesh.face_size(all.faces[j]); ++t) {
        const double u = all.uv[q + t].x, v = 0.5 + (all.uv[q + t].y - 0.5) * 2.0;
        lo_u = std::min(lo_u, u), hi_u = std::max(hi_u, u), lo_v = std::min(lo_v, v), hi_v = std::max(hi_v, v);
      }
      meeting += lo_u <= 1.0 && hi_u >= 0.0 && lo_v <= 1.0 && hi_v >= 0.0;
    }
    EXPECT_EQ(out.faces.size(), meeting);
  }
  PreviewOptions bad;
  bad.aspect = 0.0;
  expect_invalid([&] { decal_preview(mesh, polar, bad); }, "decal aspect must be finite and > 0");
}

}  // namespace
}  // namespace dgpc::test
