#pragma once
// Shared by the radius and sweep tests: radius-limited queries against the
// whole-mesh query from the same source.

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "test_support.h"

namespace dgpc::test {

/// A whole-mesh query, indexed for comparing radius-limited queries with it;
/// each comparison costs what the radius holds, not the mesh size.
class WholeReference {
 public:
  explicit WholeReference(const Mesh& mesh)
      : mesh_(mesh), r_(mesh.n_vertices(), kInfinity), t_(mesh.n_vertices()), mark_(mesh.n_vertices(), 0),
        split_(mesh.n_vertices(), 0) {
    for (int c = 0; c < mesh.n_corners(); ++c)
      if (mesh.corner_node(c) != mesh.corner_vertex(c)) split_[mesh.corner_vertex(c)] = 1;
  }

  /// Takes the whole-mesh query; radii compared later must not exceed `cap`.
  void set(const PolarCoordinates& whole, double cap = kInfinity) {
    for (const int v : by_distance_) r_[v] = kInfinity;
    by_distance_.clear();
    for (size_t k = 0; k < whole.vertices.size(); ++k) {
      if (!(whole.distance[k] <= cap)) continue;
      by_distance_.push_back(whole.vertices[k]);
      r_[whole.vertices[k]] = whole.distance[k];
      t_[whole.vertices[k]] = whole.angle[k];
    }
    std::sort(by_distance_.begin(), by_distance_.end(), [&](int a, int b) { return r_[a] < r_[b]; });
    cap_ = cap;
  }

  /// The README's guarantee: every vertex with r <= R (1 - 1e-12) in the
  /// whole-mesh query is in `limited` with r equal to 1e-12 relative and theta
  /// to 1e-9; with `cover_faces`, so is every vertex of every face that has
  /// such a vertex. Every vertex `limited` reports has its whole-mesh value;
  /// without `cover_faces`, it reports nothing beyond R. Returns the
  /// number of mismatches and adds a failure naming `what` and the first few.
  int compare(const PolarCoordinates& limited, double radius, bool cover_faces, const std::string& what) {
    EXPECT_LE(radius, cap_) << what;
    const double inside = radius * (1.0 - 1e-12);
    std::vector<int> required;
    for (const int v : by_distance_) {
      if (!(r_[v] <= inside)) break;
      required.push_back(v);
      mark_[v] = 1;
    }
    if (cover_faces) {
      const size_t disk = required.size();
      for (size_t k = 0; k < disk; ++k)
        for (const int* c = mesh_.vertex_corners_begin(required[k]); c < mesh_.vertex_corners_end(required[k]); ++c) {
          const int f = mesh_.corner_face(*c);
          // A face at a split vertex (bow-tie, cut) may hang on a fan other than the
          // one that vertex reports, so the per-vertex result cannot tell: skipped.
          bool at_split = false;
          for (int q = mesh_.face_begin(f); q < mesh_.face_end(f); ++q) at_split |= split_[mesh_.corner_vertex(q)] != 0;
          if (at_split) continue;
          for (int q = mesh_.face_begin(f); q < mesh_.face_end(f); ++q)
            if (!mark_[mesh_.corner_vertex(q)] && r_[mesh_.corner_vertex(q)] < kInfinity) {
              mark_[mesh_.corner_vertex(q)] = 1;
              required.push_back(mesh_.corner_vertex(q));
            }
        }
    }
    int bad = 0;
    std::ostringstream first;
    auto fail = [&](int v, const char* why, double r, double t) {
      if (++bad <= 5)
        first << "\n  vertex " << v << ": " << why << ", whole r " << r_[v] << " theta " << t_[v] << ", limited r "
              << r << " theta " << t;
    };
    size_t found = 0;
    for (size_t k = 0; k < limited.vertices.size(); ++k) {
      const int v = limited.vertices[k];
      const double r = limited.distance[k], t = limited.angle[k];
      if (!cover_faces && r > radius) fail(v, "reported beyond the radius", r, t);
      if (mark_[v]) {
        ++found;
        mark_[v] = 2;
      } else if (!(r_[v] < kInfinity)) {
        continue;  // beyond the reference's cap
      }
      // Every reported vertex, required or not, carries its whole-mesh value.
      if (std::abs(r - r_[v]) > 1e-12 * r_[v]) fail(v, "r differs", r, t);
      else if (r_[v] > 0.0 && std::abs(angle_diff(t, t_[v])) > 1e-9) fail(v, "theta differs", r, t);
    }
    if (found < required.size())
      for (const int v : required)
        if (mark_[v] != 2) fail(v, "missing", kInfinity, 0.0);
    for (const int v : required) mark_[v] = 0;
    if (bad > 0)
      ADD_FAILURE() << what << " radius " << radius << (cover_faces ? " (cover_faces)" : "") << ": " << bad
                    << " vertices differ from the whole-mesh query" << first.str();
    return bad;
  }

 private:
  const Mesh& mesh_;
  std::vector<double> r_, t_;
  std::vector<char> mark_, split_;
  std::vector<int> by_distance_;
  double cap_ = kInfinity;
};

}  // namespace dgpc::test
