// A radius changes nothing inside it: radius-limited queries against the
// whole-mesh query from the same source, on every fixture and a real mesh,
// with several radii, with and without cover_faces.

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "dgpc/errors.h"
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

// === Window queries (the live preview's), against the whole-mesh query with the
// same direction. The claim: a vertex whose whole-mesh polar point lies within
// the window grown by h (the largest half perimeter of its faces) is reported
// with its whole-mesh value, and so is every vertex of every face whose corners
// all lie so. (Its shortest path keeps its theta and shortens its r, so it stays
// inside; that is what the window expands.) A vertex beyond, whose shortest path
// leaves the window (behind a cut locus), may be reported with the value of a
// path inside it: not checked.
int compare_window(const Mesh& mesh, const PolarCoordinates& whole, const PolarCoordinates& windowed,
                   const PolarWindow& w, const std::string& what) {
  const int n = mesh.n_vertices();
  std::vector<double> r(n, kInfinity), t(n, 0.0), h(n, 0.0);
  for (size_t k = 0; k < whole.vertices.size(); ++k) r[whole.vertices[k]] = whole.distance[k], t[whole.vertices[k]] = whole.angle[k];
  std::vector<char> split(n, 0), inside(n, 0), required(n, 0), found(n, 0);
  for (int c = 0; c < mesh.n_corners(); ++c)
    if (mesh.corner_node(c) != mesh.corner_vertex(c)) split[mesh.corner_vertex(c)] = 1;
  std::vector<double> half(mesh.n_faces(), 0.0);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c)
      half[f] += 0.5 * glm::length(mesh.position(mesh.corner_vertex(mesh.next_corner(c))) - mesh.position(mesh.corner_vertex(c)));
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) h[mesh.corner_vertex(c)] = std::max(h[mesh.corner_vertex(c)], half[f]);
  }
  auto within = [&](int v, double grow) {
    if (!(r[v] < kInfinity)) return false;
    const double u = std::abs(r[v] * std::cos(t[v] - w.rotation)) - w.half_u;
    const double q = std::abs(r[v] * std::sin(t[v] - w.rotation)) - w.half_v;
    return u <= grow && q <= grow;
  };
  for (int v = 0; v < n; ++v) inside[v] = !split[v] && within(v, (1.0 - 1e-9) * h[v]);
  for (int v = 0; v < n; ++v) required[v] = inside[v] && within(v, 0.0);
  for (int f = 0; f < mesh.n_faces(); ++f) {
    bool all = true, meets = false;
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
      const int v = mesh.corner_vertex(c);
      all = all && !split[v] && within(v, (1.0 - 1e-9) * half[f]);
      meets = meets || within(v, 0.0);
    }
    if (all && meets)
      for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) required[mesh.corner_vertex(c)] = 1;
  }
  int bad = 0;
  std::ostringstream first;
  auto fail = [&](int v, const char* why, double rl, double tl) {
    if (++bad <= 5)
      first << "\n  vertex " << v << ": " << why << ", whole r " << r[v] << " theta " << t[v] << ", window r " << rl
            << " theta " << tl;
  };
  for (size_t k = 0; k < windowed.vertices.size(); ++k) {
    const int v = windowed.vertices[k];
    found[v] = 1;
    if (!required[v]) continue;
    const double rl = windowed.distance[k], tl = windowed.angle[k];
    if (std::abs(rl - r[v]) > 1e-12 * r[v]) fail(v, "r differs", rl, tl);
    else if (r[v] > 0.0 && std::abs(angle_diff(tl, t[v])) > 1e-9) fail(v, "theta differs", rl, tl);
  }
  for (int v = 0; v < n; ++v)
    if (required[v] && !found[v]) fail(v, "missing", kInfinity, 0.0);
  if (bad > 0)
    ADD_FAILURE() << what << " window " << w.half_u << " x " << w.half_v << " rotated " << w.rotation << ": " << bad
                  << " vertices differ from the whole-mesh query" << first.str();
  return bad;
}

// Every fixture, every vertex as the source, windows from a few edges to most of
// the mesh, square and long, rotated, with the disk around them (as the add-on
// asks) and without one.
TEST(Window, EveryFixtureEqualsTheWholeMeshOnTheFacesItMeets) {
  for (const NamedMesh& named : all_fixtures()) {
    SCOPED_TRACE(named.name);
    const Mesh mesh = make_mesh(named.arrays);
    const double size = mesh_size(mesh);
    GeodesicPolarSolver solver(mesh);
    int bad = 0;
    for (int v = 0; v < mesh.n_vertices(); ++v) {
      GeodesicPolarOptions options;
      try {
        options.direction = glm::dvec3(0.3, 1.0, 0.2);
        (void)solver.compute(Source::at_vertex(v), options);
      } catch (const InvalidInput&) {
        options.direction.reset();  // parallel to the normal there
      }
      const PolarCoordinates whole = solver.compute(Source::at_vertex(v), options);
      for (const double fraction : {0.05, 0.15, 0.4}) {
        for (const PolarWindow w : {PolarWindow{fraction * size, fraction * size, 0.0},
                                    PolarWindow{fraction * size, 0.4 * fraction * size, 0.7}}) {
          for (const bool disk : {true, false}) {
            GeodesicPolarOptions limited = options;
            limited.window = w;
            limited.cover_faces = disk;
            if (disk) limited.max_distance = std::hypot(w.half_u, w.half_v);
            bad += compare_window(mesh, whole, solver.compute(Source::at_vertex(v), limited), w,
                                  named.name + " vertex " + std::to_string(v) + (disk ? " (disk)" : ""));
            if (bad > 20) FAIL() << "too many failures";
          }
        }
      }
    }
  }
}

// Real meshes with curvature and cut loci: fixed-seed sources, decal-like windows.
// Not bunny00: on its ill-shaped triangles theta drifts along chains of parents
// by more than the 2 h border. With it here, 8 of its 80 windows fail at a few
// vertices each (r up to 3e-3 relative, theta up to 0.18 off the disk query's
// values in the first five reported per window); an 8 h border still leaves one
// (README, "Guarantees").
TEST(Window, RealMeshesEqualTheWholeMeshOnTheFacesItMeets) {
  for (const char* name : {"eight.off", "elephant.off", "fandisk.off"}) {
    const std::string path = std::string(DGPC_MESH_DIR) + "/" + name;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "not fetched: " << path;
    MeshArrays a = read_mesh(path);
    const Mesh mesh(std::move(a.positions), std::move(a.face_offsets), std::move(a.face_vertices));
    const double size = mesh_size(mesh);
    GeodesicPolarSolver solver(mesh);
    int bad = 0;
    for (int q = 0; q < 60; ++q) {
      const int v = static_cast<int>((static_cast<long long>(q) * 7919 + 13) % mesh.n_vertices());
      const PolarCoordinates whole = solver.compute(Source::at_vertex(v));
      for (const double fraction : {0.03, 0.1}) {
        const PolarWindow w{fraction * size, 0.6 * fraction * size, 0.3 * q};
        GeodesicPolarOptions limited;
        limited.window = w;
        limited.cover_faces = true;
        limited.max_distance = std::hypot(w.half_u, w.half_v);
        bad += compare_window(mesh, whole, solver.compute(Source::at_vertex(v), limited), w,
                              std::string(name) + " vertex " + std::to_string(v));
        if (bad > 20) FAIL() << "too many failures";
      }
    }
  }
}

// A window costs its area: on a fine grid a square window pops about the square's
// vertices, not its circumscribed disk's, and the plane's values come out exact.
TEST(Window, PopsTheSquareNotItsDisk) {
  const Mesh mesh = make_mesh(jittered_grid(200, 200, 0.3, 5, 0.01));
  GeodesicPolarSolver solver(mesh);
  const int s = 100 * 201 + 100;
  GeodesicPolarOptions disk;
  disk.max_distance = 0.2 * std::sqrt(2.0);
  disk.cover_faces = true;
  const PolarCoordinates round = solver.compute(Source::at_vertex(s), disk);
  GeodesicPolarOptions square = disk;
  square.window = PolarWindow{0.2, 0.2, 0.0};
  const PolarCoordinates local = solver.compute(Source::at_vertex(s), square);
  // The square is 2/pi of its disk; its 2 h border adds a little.
  EXPECT_LT(local.stats.popped, 0.75 * static_cast<double>(round.stats.popped));
  EXPECT_GT(static_cast<double>(local.vertices.size()), 0.9 * (0.4 / 0.01) * (0.4 / 0.01));  // the square's vertices
  for (size_t k = 0; k < local.vertices.size(); ++k) {
    const glm::dvec3 d = mesh.position(local.vertices[k]) - mesh.position(s);
    EXPECT_NEAR(local.distance[k], std::hypot(d.x, d.y), 1e-14);
  }
  GeodesicPolarOptions bad = square;
  bad.window = PolarWindow{0.0, 0.2, 0.0};
  expect_invalid([&] { solver.compute(Source::at_vertex(s), bad); }, "window half extents must be finite and > 0");
  bad.window = PolarWindow{0.2, 0.2, std::nan("")};
  expect_invalid([&] { solver.compute(Source::at_vertex(s), bad); }, "window rotation must be finite");
}

}  // namespace
}  // namespace dgpc::test
