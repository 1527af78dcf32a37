// Non-convex polygon faces (issue 9, item 2): geodesics inside a planar polygon
// bend at its reflex corners. Every answer here comes from an independent
// reference, Dijkstra on the visibility graph of the planar domain
// (nonconvex_shapes.h): r exact to 1e-12 of the mesh size, theta (the direction
// of the bent path's first segment) to 1e-9.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/exp_map.h"
#include "dgpc/geodesic_polar.h"
#include "dgpc/graph_distance.h"
#include "dgpc/mesh.h"
#include "dgpc/nearest.h"
#include "dgpc/sources.h"
#include "nonconvex_shapes.h"
#include "test_support.h"

namespace dgpc::test {
namespace {

using glm::dvec2;
using glm::dvec3;

constexpr double kTolR = 1e-12;
constexpr double kTolTheta = 1e-9;

dvec3 source_point(const Mesh& mesh, const Source& s) {
  if (s.kind == Source::Kind::Vertex) return mesh.position(s.vertex);
  if (s.kind == Source::Kind::Edge) return (1.0 - s.t) * mesh.position(s.edge_a) + s.t * mesh.position(s.edge_b);
  return s.point;
}

std::string describe(const Source& s) {
  if (s.kind == Source::Kind::Vertex) return "vertex " + std::to_string(s.vertex);
  if (s.kind == Source::Kind::Edge)
    return "edge (" + std::to_string(s.edge_a) + ", " + std::to_string(s.edge_b) + ") t=" + std::to_string(s.t);
  return "face " + std::to_string(s.face) + " point (" + std::to_string(s.point.x) + ", " + std::to_string(s.point.y) +
         ")";
}

// Every vertex against the reference. Returns how many vertices had a bent path.
int expect_exact(const Mesh& mesh, const Source& source) {
  const PolarCoordinates p = geodesic_polar(mesh, source);
  const dvec3 s = source_point(mesh, source);
  const std::vector<DomainPath> want = domain_paths(mesh, s);
  const double size = mesh_size(mesh);
  EXPECT_EQ(static_cast<int>(p.vertices.size()), mesh.n_vertices()) << describe(source);
  int bent = 0;
  for (size_t k = 0; k < p.vertices.size(); ++k) {
    const int v = p.vertices[k];
    const DomainPath& w = want[v];
    if (w.r > glm::length(mesh.position(v) - s) * (1 + 1e-9)) ++bent;
    EXPECT_NEAR(p.distance[k], w.r, kTolR * size) << describe(source) << ", vertex " << v;
    if (!w.theta_defined || w.r < 1e-9 * size) continue;
    const dvec3 d = w.first - s;
    const double theta = std::atan2(glm::dot(d, p.frame.e2), glm::dot(d, p.frame.e1));
    EXPECT_NEAR(angle_diff(p.angle[k], theta), 0.0, kTolTheta) << describe(source) << ", vertex " << v;
  }
  return bent;
}

// Every edge of the mesh once, as (a, b).
std::vector<std::pair<int, int>> mesh_edges(const Mesh& mesh) {
  std::vector<std::pair<int, int>> edges;
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
      const int a = mesh.corner_vertex(c), b = mesh.corner_vertex(c + 1 < mesh.face_end(f) ? c + 1 : mesh.face_begin(f));
      if (std::find(edges.begin(), edges.end(), std::make_pair(b, a)) == edges.end()) edges.push_back({a, b});
    }
  return edges;
}

// Points inside face f: a lattice of offsets from each of its corners, kept when
// strictly inside (by the reference's own test: the shortest path to itself is 0).
std::vector<dvec3> points_in_face(const Mesh& mesh, int f) {
  std::vector<dvec2> poly;
  for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c)
    poly.push_back({mesh.position(mesh.corner_vertex(c)).x, mesh.position(mesh.corner_vertex(c)).y});
  auto contains = [&](const dvec2& p) {
    int winding = 0;
    for (size_t k = 0; k < poly.size(); ++k) {
      const dvec2 a = poly[k], b = poly[(k + 1) % poly.size()];
      const double side = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
      if (a.y <= p.y) {
        if (b.y > p.y && side > 0) ++winding;
      } else if (b.y <= p.y && side < 0) {
        --winding;
      }
    }
    return winding != 0;
  };
  std::vector<dvec3> out;
  for (const dvec2& c : poly)
    for (const dvec2 off : {dvec2(0.37, 0.41), dvec2(-0.29, 0.63), dvec2(0.71, -0.23), dvec2(-0.52, -0.47)}) {
      const dvec2 p = c + off;
      if (contains(p)) out.push_back({p.x, p.y, 0.0});
    }
  return out;
}

// All source kinds on the faces and vertices accepted by `use` (by position).
int expect_exact_everywhere(const Arrays& arrays, const std::function<bool(const dvec3&)>& use = nullptr) {
  const Mesh mesh = make_mesh(arrays);
  auto ok = [&](const dvec3& p) { return !use || use(p); };
  int bent = 0;
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (ok(mesh.position(v))) bent += expect_exact(mesh, Source::at_vertex(v));
  for (const auto& [a, b] : mesh_edges(mesh))
    for (const double t : {0.3, 0.5, 0.8})
      if (ok((1 - t) * mesh.position(a) + t * mesh.position(b))) bent += expect_exact(mesh, Source::on_edge(a, b, t));
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (const dvec3& p : points_in_face(mesh, f))
      if (ok(p)) bent += expect_exact(mesh, Source::on_face(f, p));
  return bent;
}

// === The example: the L from the corner next to the notch.
TEST(NonConvex, LFromCornerNextToNotch) {
  const Mesh mesh = make_mesh(l_face());
  const PolarCoordinates p = geodesic_polar(mesh, Source::at_vertex(2));  // (2, 1)
  // (1, 2) is corner 4: around the reflex corner (1, 1), 1 + 1 = 2, not the chord sqrt(2).
  const auto at = std::find(p.vertices.begin(), p.vertices.end(), 4) - p.vertices.begin();
  EXPECT_NEAR(p.distance[at], 2.0, 1e-15);
  // Its direction is that of the first segment, toward (1, 1): opposite the default e1 = toward (1, 1)... i.e. 0.
  const dvec3 first = mesh.position(3) - mesh.position(2);
  EXPECT_NEAR(angle_diff(p.angle[at], std::atan2(glm::dot(first, p.frame.e2), glm::dot(first, p.frame.e1))), 0.0,
              1e-15);
}

// === Single non-convex faces, every source kind.
TEST(NonConvex, LFace) { EXPECT_GT(expect_exact_everywhere(l_face()), 0); }
TEST(NonConvex, UFace) { EXPECT_GT(expect_exact_everywhere(u_face()), 0); }
TEST(NonConvex, CombFace) {
  EXPECT_GT(expect_exact_everywhere(comb_face(3)), 0);
  EXPECT_GT(expect_exact_everywhere(comb_face(5)), 0);
}
TEST(NonConvex, DartQuad) { EXPECT_GT(expect_exact_everywhere(dart_quad()), 0); }

// Seeded random star-shaped faces: corners in general position, many sight lines.
TEST(NonConvex, RandomStarFaces) {
  int bent = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) bent += expect_exact_everywhere(star_face(6 + 2 * static_cast<int>(seed), seed));
  EXPECT_GT(bent, 0);
}

// Sheared and scaled out of the lattice: no corner collinear with the others by accident.
TEST(NonConvex, SkewedCombAndU) {
  auto skew = [](const dvec3& p) { return dvec3(1.3 * p.x + 0.35 * p.y, 0.1 * p.x + 0.8 * p.y, 0.0); };
  EXPECT_GT(expect_exact_everywhere(transformed(comb_face(4), skew)), 0);
  EXPECT_GT(expect_exact_everywhere(transformed(u_face(), skew)), 0);
}

// === Inside larger planar meshes.
// The L with its notch filled, in a square of quads and triangles: every geodesic
// is straight, also through the L and from its reflex corner.
TEST(NonConvex, LInsideSquareIsEuclidean) {
  EXPECT_EQ(expect_exact_everywhere(l_in_square()), 0);
}

// A U and a comb on rows of quads and triangles, gaps open. Sources below the
// arms (in the strip and the base): the faces below are seen straight, the arms
// around the reflex corners; propagation enters the non-convex face from outside.
TEST(NonConvex, UOnStripFromBelow) {
  EXPECT_GT(expect_exact_everywhere(u_on_strip(), [](const dvec3& p) { return p.y <= 1.0; }), 0);
}
TEST(NonConvex, CombOnStripFromBelow) {
  EXPECT_GT(expect_exact_everywhere(comb_on_strip(3), [](const dvec3& p) { return p.y <= 1.0; }), 0);
}

// Sources in an arm: the whole U face is still exact (the strip beyond it is
// reached around a corner, where DGPC's usual virtual source approximates).
TEST(NonConvex, UOnStripFromAnArmIsExactInTheFace) {
  const Mesh mesh = make_mesh(u_on_strip());
  for (const dvec3 point : {dvec3(0.5, 1.7, 0), dvec3(2.6, 1.2, 0), dvec3(0.2, 0.9, 0)}) {
    const Source source = Source::on_face(0, point);
    const PolarCoordinates p = geodesic_polar(mesh, source);
    const std::vector<DomainPath> want = domain_paths(mesh, point);
    for (int c = mesh.face_begin(0); c < mesh.face_end(0); ++c) {
      const int v = mesh.corner_vertex(c);
      const auto k = std::find(p.vertices.begin(), p.vertices.end(), v) - p.vertices.begin();
      ASSERT_LT(k, static_cast<long>(p.vertices.size()));
      EXPECT_NEAR(p.distance[k], want[v].r, kTolR * mesh_size(mesh)) << describe(source) << ", vertex " << v;
    }
  }
}

// Faces given clockwise: all of them (the caller's orientation mirrored), or only
// the non-convex one (its neighbours' orientation wins, so it is flipped inside).
TEST(NonConvex, ReversedCornerOrder) {
  auto reversed = [](Arrays a, bool only_first) {
    for (int f = 0; f + 1 < static_cast<int>(a.face_offsets.size()); ++f)
      if (!only_first || f == 0)
        std::reverse(a.face_vertices.begin() + a.face_offsets[f], a.face_vertices.begin() + a.face_offsets[f + 1]);
    return a;
  };
  auto below_arms = [](const dvec3& p) { return p.y <= 1.0; };
  for (const bool only_first : {false, true}) {
    // Face 0 is the non-convex one; with only it reversed, put it last so that
    // a convex face fixes the orientation.
    Arrays u = reversed(u_on_strip(), only_first);
    if (only_first) {
      Arrays moved;
      const int n_faces = static_cast<int>(u.face_offsets.size()) - 1;
      moved.positions = u.positions;
      moved.face_offsets.push_back(0);
      for (int g = 1; g <= n_faces; ++g) {
        const int f = g % n_faces;
        moved.face_vertices.insert(moved.face_vertices.end(), u.face_vertices.begin() + u.face_offsets[f],
                                   u.face_vertices.begin() + u.face_offsets[f + 1]);
        moved.face_offsets.push_back(static_cast<int>(moved.face_vertices.size()));
      }
      u = moved;
      EXPECT_TRUE(make_mesh(u).is_flipped(n_faces - 1));
    }
    EXPECT_GT(expect_exact_everywhere(u, below_arms), 0);
    EXPECT_GT(expect_exact_everywhere(reversed(comb_face(3), false)), 0);
  }
}

// === The mesh stays the caller's: faces, sizes and face sources on their indices.
TEST(NonConvex, MeshIsNotTriangulated) {
  const Arrays a = comb_on_strip(3);
  const Mesh mesh = make_mesh(a);
  ASSERT_EQ(mesh.n_faces(), static_cast<int>(a.face_offsets.size()) - 1);
  for (int f = 0; f < mesh.n_faces(); ++f) EXPECT_EQ(mesh.face_size(f), a.face_offsets[f + 1] - a.face_offsets[f]);
  EXPECT_NE(mesh.face_split(0), nullptr);  // the comb
  for (int f = 1; f < mesh.n_faces(); ++f) EXPECT_EQ(mesh.face_split(f), nullptr);
  GeodesicPolarOptions options;
  options.cover_faces = true;
  options.max_distance = 1.5;
  const PolarCoordinates p = geodesic_polar(mesh, Source::on_face(0, dvec3(0.5, 2.5, 0)), options);
  EXPECT_EQ(p.resolved_source.kind, Source::Kind::Face);
  EXPECT_EQ(p.resolved_source.face, 0);
}

// === Vertex-source angles at a reflex corner: its corner angle is 3*pi/2 > pi,
// and with the notch filled the angle sum is 2*pi: theta is the Euclidean angle.
TEST(NonConvex, ReflexCornerAngles) {
  const Mesh mesh = make_mesh(l_in_square());
  int reflex = -1;
  for (int v = 0; v < mesh.n_vertices(); ++v)
    if (mesh.position(v) == dvec3(1, 1, 0)) reflex = v;
  ASSERT_GE(reflex, 0);
  const PolarCoordinates p = geodesic_polar(mesh, Source::at_vertex(reflex));
  for (size_t k = 0; k < p.vertices.size(); ++k) {
    const dvec3 d = mesh.position(p.vertices[k]) - mesh.position(reflex);
    if (glm::length(d) == 0.0) continue;
    EXPECT_NEAR(angle_diff(p.angle[k], std::atan2(glm::dot(d, p.frame.e2), glm::dot(d, p.frame.e1))), 0.0, 1e-12)
        << "vertex " << p.vertices[k];
  }
  // Alone, the L's reflex corner is a boundary vertex of angle 3*pi/2 < 2*pi: not scaled.
  const Mesh alone = make_mesh(l_face());
  const PolarCoordinates q = geodesic_polar(alone, Source::at_vertex(3));
  for (size_t k = 0; k < q.vertices.size(); ++k) {
    const dvec3 d = alone.position(q.vertices[k]) - alone.position(3);
    if (glm::length(d) == 0.0) continue;
    EXPECT_NEAR(angle_diff(q.angle[k], std::atan2(glm::dot(d, q.frame.e2), glm::dot(d, q.frame.e1))), 0.0, 1e-12);
  }
}

// === Rigid motion (and mirrored input order) changes nothing.
TEST(NonConvex, RigidMotionInvariance) {
  const dvec3 axis = glm::normalize(dvec3(0.3, -0.5, 0.8));
  const double angle = 1.1;
  auto rotate = [&](const dvec3& p) {
    return p * std::cos(angle) + glm::cross(axis, p) * std::sin(angle) +
           axis * glm::dot(axis, p) * (1 - std::cos(angle)) + dvec3(4.0, -2.5, 7.0);
  };
  for (const Arrays& a : {comb_on_strip(3), l_in_square(), u_face()}) {
    const Mesh m0 = make_mesh(a), m1 = make_mesh(transformed(a, rotate));
    std::vector<std::pair<Source, Source>> sources;
    for (int v = 0; v < m0.n_vertices(); v += 3) sources.push_back({Source::at_vertex(v), Source::at_vertex(v)});
    const auto edges = mesh_edges(m0);
    for (size_t e = 0; e < edges.size(); e += 4)
      sources.push_back({Source::on_edge(edges[e].first, edges[e].second, 0.3),
                         Source::on_edge(edges[e].first, edges[e].second, 0.3)});
    for (const dvec3& p : points_in_face(m0, 0)) sources.push_back({Source::on_face(0, p), Source::on_face(0, rotate(p))});
    for (const auto& [s0, s1] : sources) {
      const PolarCoordinates p0 = geodesic_polar(m0, s0), p1 = geodesic_polar(m1, s1);
      ASSERT_EQ(p0.vertices, p1.vertices) << describe(s0);
      for (size_t k = 0; k < p0.vertices.size(); ++k) {
        EXPECT_NEAR(p1.distance[k], p0.distance[k], 1e-12 * mesh_size(m0)) << describe(s0);
        EXPECT_NEAR(angle_diff(p1.angle[k], p0.angle[k]), 0.0, kTolTheta) << describe(s0);
      }
    }
  }
}

// === Non-planar: judged and split in the best-fit plane; lengths are 3D chords.
TEST(NonConvex, NonPlanarLBendsAtItsReflexCorner) {
  const Arrays a = transformed(l_face(), [](const dvec3& p) { return dvec3(p.x, p.y, 0.05 * p.x * p.y); });
  const Mesh mesh = make_mesh(a);
  ASSERT_NE(mesh.face_split(0), nullptr);
  const PolarCoordinates p = geodesic_polar(mesh, Source::at_vertex(2));
  for (size_t k = 0; k < p.vertices.size(); ++k) {
    const int v = p.vertices[k];
    EXPECT_TRUE(std::isfinite(p.distance[k]) && std::isfinite(p.angle[k]));
    EXPECT_GE(p.distance[k], glm::length(mesh.position(v) - mesh.position(2)) * (1 - 1e-15));
  }
  const auto at = std::find(p.vertices.begin(), p.vertices.end(), 4) - p.vertices.begin();
  EXPECT_NEAR(p.distance[at],
              glm::length(mesh.position(3) - mesh.position(2)) + glm::length(mesh.position(4) - mesh.position(3)),
              1e-14);
}

// The edge-graph Dijkstra and ExpMap read a split face's two edges at each
// corner from the same fan records: they reach every vertex, along edges only.
TEST(NonConvex, EdgeGraphAndExpMapKeepTheFaceEdges) {
  const Mesh mesh = make_mesh(comb_on_strip(3));
  const int n = mesh.n_vertices();
  // Edge-path distances by a plain Bellman-Ford over the mesh's edges.
  std::vector<double> want(n, kInfinity);
  want[0] = 0.0;
  for (int pass = 0; pass < n; ++pass)
    for (const auto& [a, b] : mesh_edges(mesh)) {
      const double l = glm::length(mesh.position(a) - mesh.position(b));
      want[b] = std::min(want[b], want[a] + l);
      want[a] = std::min(want[a], want[b] + l);
    }
  GraphDistanceSolver graph(mesh);
  const GraphDistances d = graph.compute(0);
  ASSERT_EQ(static_cast<int>(d.vertices.size()), n);
  for (size_t k = 0; k < d.vertices.size(); ++k) EXPECT_NEAR(d.distance[k], want[d.vertices[k]], 1e-12);
  EXPECT_EQ(static_cast<int>(exp_map(mesh, Source::at_vertex(0)).vertices.size()), n);
}

// The nearest point to a query over the notch lies on the L's boundary, not in the notch.
TEST(NonConvex, NearestPointOutsideTheNotch) {
  const Mesh mesh = make_mesh(l_face());
  const SurfacePoint p = nearest_surface_point(mesh, dvec3(1.6, 1.7, 0.3));
  EXPECT_EQ(p.face, 0);
  EXPECT_NEAR(p.distance, std::hypot(0.6, 0.3), 1e-15);
  EXPECT_NEAR(p.point.x, 1.0, 1e-15);
  EXPECT_NEAR(p.point.y, 1.7, 1e-15);
}

// Splitting costs O(n^2) corner pairs: faces of more than 2048 corners keep the chords.
TEST(NonConvex, HugeFaceIsNotSplit) {
  EXPECT_NE(make_mesh(comb_face(512)).face_split(0), nullptr);  // 2048 corners
  EXPECT_EQ(make_mesh(comb_face(513)).face_split(0), nullptr);
}

// A self-intersecting (bow-tie) quad is not split: it keeps the chords, and stays finite.
TEST(NonConvex, SelfIntersectingFaceIsNotSplit) {
  const Mesh mesh = make_mesh(planar_faces({{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}));
  EXPECT_EQ(mesh.face_split(0), nullptr);
  const PolarCoordinates p = geodesic_polar(mesh, Source::at_vertex(0));
  for (const double r : p.distance) EXPECT_TRUE(std::isfinite(r));
}


// === Scale: a power-of-two internal scale (Mesh::scale()) makes the split, the
// seeds and the propagation the same at any size. In the caller's units the
// split's cross products underflow at 1e-300 (the face kept its chords). The
// shape is first brought within [-1, 1] (coordinates beyond 1e60 are refused).
void expect_scale_invariant(const Arrays& shape, bool face_sources = true) {
  const Mesh original = make_mesh(shape);
  std::vector<Source> sources;
  for (int v = 0; v < original.n_vertices(); ++v) sources.push_back(Source::at_vertex(v));
  for (const auto& [u, w] : mesh_edges(original)) sources.push_back(Source::on_edge(u, w, 0.3));
  for (int f = 0; f < original.n_faces() && face_sources; ++f)
    for (const dvec3& p : points_in_face(original, f)) sources.push_back(Source::on_face(f, p / 8.0));
  const Arrays a = transformed(shape, [](const dvec3& p) { return p / 8.0; });  // every shape here is within 8
  const Mesh unit = make_mesh(a);
  // Whole-mesh queries, and ones within a radius covering its faces (in the
  // caller's units; the stop reads face perimeters).
  auto limited = [](double radius) {
    GeodesicPolarOptions options;
    options.max_distance = radius;
    options.cover_faces = true;
    return options;
  };
  std::vector<PolarCoordinates> want, want_limited;
  for (const Source& source : sources) {
    want.push_back(geodesic_polar(unit, source));
    want_limited.push_back(geodesic_polar(unit, source, limited(0.15)));
  }
  for (const double s : {1e-80, 1e-300, 1e60}) {
    SCOPED_TRACE("scale 1e" + std::to_string(static_cast<int>(std::lround(std::log10(s)))));
    const Mesh mesh = make_mesh(transformed(a, [s](const dvec3& p) { return p * s; }));
    for (int f = 0; f < unit.n_faces(); ++f)
      EXPECT_EQ(mesh.face_split(f) != nullptr, unit.face_split(f) != nullptr) << "face " << f;
    for (size_t i = 0; i < sources.size(); ++i) {
      Source source = sources[i];
      source.point = source.point * s;
      for (const bool whole : {true, false}) {
        const PolarCoordinates p =
            whole ? geodesic_polar(mesh, source) : geodesic_polar(mesh, source, limited(0.15 * s));
        const PolarCoordinates& q = whole ? want[i] : want_limited[i];
        ASSERT_EQ(p.vertices, q.vertices) << describe(sources[i]) << (whole ? "" : ", within a radius");
        for (size_t k = 0; k < p.vertices.size(); ++k) {
          EXPECT_NEAR(p.distance[k] / s, q.distance[k], 1e-12 * std::max(1.0, q.distance[k]))
              << describe(sources[i]) << ", vertex " << p.vertices[k];
          EXPECT_NEAR(angle_diff(p.angle[k], q.angle[k]), 0.0, kTolTheta)
              << describe(sources[i]) << ", vertex " << p.vertices[k];
        }
      }
    }
  }
}

// A U face with a quad on its right arm, [2,3] x [2,3]. With `coincident`, the
// quad starts at vertex 10, a copy of the arm's inner top corner 3 = (2, 2):
// a zero-length edge 10 -> 3 at that corner.
Arrays u_with_roof(bool coincident) {
  Arrays a = planar_faces({{{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}},
                           {{2, 2}, {3, 2}, {3, 3}, {2, 3}}});
  if (coincident) {
    a.positions.push_back(a.positions[3]);
    a.face_vertices.insert(a.face_vertices.begin() + a.face_offsets[1], 10);
    a.face_offsets[2] += 1;
  }
  return a;
}

TEST(NonConvex, ScaleInvariance) {
  expect_scale_invariant(l_in_square());
  expect_scale_invariant(comb_on_strip(3));
  expect_scale_invariant(u_face());
  expect_scale_invariant(u_with_roof(true));
  // Non-planar (points_in_face lie in z = 0, off this face): vertex and edge sources.
  expect_scale_invariant(transformed(l_face(), [](const dvec3& p) { return dvec3(p.x, p.y, 0.05 * p.x * p.y); }),
                         false);
}

// === Input defects next to a split face. A zero-length edge at the source:
// the vertex's sectors merge the coincident corners' faces, and in the U face
// only the corners seen inside it are seeded: (1, 2) is 3 away around the
// reflex corners, not the chord 1 across the gap.
TEST(NonConvex, ZeroLengthEdgeAtACornerOfASplitFace) {
  const Mesh mesh = make_mesh(u_with_roof(true));
  const Mesh plain = make_mesh(u_with_roof(false));
  EXPECT_EQ(mesh.defects().zero_length_edges, 1);
  EXPECT_EQ(mesh.defects().coincident_vertices, 1);
  ASSERT_NE(mesh.face_split(0), nullptr);
  const std::vector<DomainPath> want = domain_paths(plain, plain.position(3));
  for (const int v : {3, 10}) {
    SCOPED_TRACE("source vertex " + std::to_string(v));
    const PolarCoordinates p = geodesic_polar(mesh, Source::at_vertex(v));
    ASSERT_EQ(p.vertices.size(), 11u);
    for (size_t k = 0; k < p.vertices.size(); ++k) {
      const int u = p.vertices[k];
      const DomainPath& w = want[u == 10 ? 3 : u];
      EXPECT_NEAR(p.distance[k], w.r, kTolR * mesh_size(mesh)) << "vertex " << u;
      if (!w.theta_defined || w.r == 0.0) continue;
      const dvec3 d = w.first - plain.position(3);
      EXPECT_NEAR(angle_diff(p.angle[k], std::atan2(glm::dot(d, p.frame.e2), glm::dot(d, p.frame.e1))), 0.0,
                  kTolTheta)
          << "vertex " << u;
    }
    const auto at = std::find(p.vertices.begin(), p.vertices.end(), 6) - p.vertices.begin();
    EXPECT_NEAR(p.distance[at], 3.0, 1e-12);
  }
}

// A duplicate of the non-convex face (same cycle or reversed) is dropped: every
// source, on either copy, gives the answers of the mesh without it.
TEST(NonConvex, DuplicateOfASplitFace) {
  for (const bool reversed : {false, true}) {
    SCOPED_TRACE(reversed ? "reversed copy" : "same cycle");
    const Arrays base = l_in_square();
    Arrays a = base;
    std::vector<int> copy(a.face_vertices.begin() + a.face_offsets[0], a.face_vertices.begin() + a.face_offsets[1]);
    if (reversed) std::reverse(copy.begin(), copy.end());
    a.face_vertices.insert(a.face_vertices.end(), copy.begin(), copy.end());
    a.face_offsets.push_back(static_cast<int>(a.face_vertices.size()));
    const Mesh mesh = make_mesh(a), plain = make_mesh(base);
    const int dup = mesh.n_faces() - 1;
    EXPECT_EQ(mesh.defects().duplicate_faces, 1);
    EXPECT_EQ(mesh.duplicate_of(dup), 0);
    ASSERT_NE(mesh.face_split(0), nullptr);
    std::vector<Source> sources;
    for (int v = 0; v < mesh.n_vertices(); ++v) sources.push_back(Source::at_vertex(v, dup));
    for (int c = mesh.face_begin(0); c < mesh.face_end(0); ++c) {
      const int u = mesh.corner_vertex(c);
      const int w = mesh.corner_vertex(c + 1 < mesh.face_end(0) ? c + 1 : mesh.face_begin(0));
      for (const int f : {0, dup}) sources.push_back(Source::on_edge(u, w, 0.3, f));
    }
    for (const dvec3& p : points_in_face(plain, 0))
      for (const int f : {0, dup}) sources.push_back(Source::on_face(f, p));
    for (const Source& source : sources) {
      const PolarCoordinates p = geodesic_polar(mesh, source);
      const dvec3 s = source_point(mesh, source);
      const std::vector<DomainPath> want = domain_paths(plain, s);
      ASSERT_EQ(static_cast<int>(p.vertices.size()), mesh.n_vertices()) << describe(source);
      for (size_t k = 0; k < p.vertices.size(); ++k) {
        const DomainPath& w = want[p.vertices[k]];
        EXPECT_NEAR(p.distance[k], w.r, kTolR * mesh_size(mesh)) << describe(source) << ", vertex " << p.vertices[k];
        if (!w.theta_defined || w.r < 1e-9) continue;
        const dvec3 d = w.first - s;
        EXPECT_NEAR(angle_diff(p.angle[k], std::atan2(glm::dot(d, p.frame.e2), glm::dot(d, p.frame.e1))), 0.0,
                    kTolTheta)
            << describe(source) << ", vertex " << p.vertices[k];
      }
    }
  }
}

}  // namespace
}  // namespace dgpc::test
