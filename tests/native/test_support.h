#pragma once
// Shared checks for the native tests.

#include <cmath>
#include <functional>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"

namespace dgpc::test {

constexpr double kPi = 3.141592653589793238462643383279;
constexpr double kTwoPi = 2.0 * kPi;

/// Signed difference of two angles, in [-pi, pi].
inline double angle_diff(double a, double b) { return std::remainder(a - b, kTwoPi); }

/// Largest distance between two vertices of the mesh's bounding box: "mesh size".
double mesh_size(const Mesh& mesh);

/// The vertex after `v` in the lowest-index face containing it (the default base direction).
int default_reference_vertex(const Mesh& mesh, int v);

/// Expected polar coordinates of a vertex, or nothing to skip it.
struct Expected {
  bool check = true;
  double r = 0.0;
  double theta = 0.0;
  bool check_theta = true;
};

/// Compares every reached vertex with `expected(v)`; r within `tol_r` * mesh size,
/// theta within `tol_theta` radians. Fails if a vertex is unreached and `require_all`.
void expect_polar(const Mesh& mesh, const PolarCoordinates& result, const std::function<Expected(int)>& expected,
                  double tol_r, double tol_theta, bool require_all = true);

/// Euclidean polar coordinates in the z = 0 plane about p, theta = 0 along `dir`,
/// counter-clockwise about +z (or clockwise when `mirror`).
std::function<Expected(int)> planar_expected(const Mesh& mesh, glm::dvec3 p, glm::dvec3 dir, bool mirror = false);

/// The six-faced cone (shapes.h cone()) from its apex: r = |p - apex|, theta the
/// unfolded angle, scaled by 2*pi over the six apex angles.
Expected cone_apex_expected(const glm::dvec3& p);

/// The cube corner (shapes.h cube_corner()) from the corner: the three right
/// angles scaled by 4/3.
Expected cube_corner_expected(const glm::dvec3& p);

/// The ruffled fan (shapes.h ruffled_fan()) from its apex: r = |p|, theta the
/// unfolded angle from R_0, scaled by 2*pi over the (more than 2*pi) corner angles.
Expected ruffled_fan_expected(const glm::dvec3& p);

/// Calls `body` and expects InvalidInput whose message contains `needle`.
void expect_invalid(const std::function<void()>& body, const std::string& needle);

}  // namespace dgpc::test
