#include "test_support.h"

#include <algorithm>
#include <vector>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "shapes.h"

namespace dgpc::test {

double mesh_size(const Mesh& mesh) {
  glm::dvec3 lo(kInfinity), hi(-kInfinity);
  for (const auto& p : mesh.positions()) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return glm::length(hi - lo);
}

int default_reference_vertex(const Mesh& mesh, int v) {
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c)
      if (mesh.corner_vertex(c) == v) return mesh.corner_vertex(c + 1 < mesh.face_end(f) ? c + 1 : mesh.face_begin(f));
  return -1;
}

std::function<Expected(int)> planar_expected(const Mesh& mesh, glm::dvec3 p, glm::dvec3 dir, bool mirror) {
  const double theta0 = std::atan2(dir.y, dir.x);
  return [&mesh, p, theta0, mirror](int v) {
    const glm::dvec3 d = mesh.position(v) - p;
    Expected e;
    e.r = std::hypot(d.x, d.y);
    e.theta = (mirror ? -1.0 : 1.0) * (std::atan2(d.y, d.x) - theta0);
    return e;
  };
}

Expected cone_apex_expected(const glm::dvec3& p) {
  const double gamma = std::acos(0.75);  // apex angle of each of the six faces
  const double scale = kTwoPi / (6 * gamma);
  const glm::dvec3 apex(0, 0, 1);
  const double azimuth = std::fmod(std::atan2(p.y, p.x) + kTwoPi, kTwoPi);
  const int t = std::min(5, static_cast<int>(azimuth / (kPi / 3)));
  const glm::dvec3 a = glm::dvec3(std::cos(t * kPi / 3), std::sin(t * kPi / 3), 0.0) - apex, d = p - apex;
  Expected e;
  e.r = glm::length(d);
  e.theta = scale * (t * gamma + std::atan2(glm::length(glm::cross(a, d)), glm::dot(a, d)));
  return e;
}

Expected cube_corner_expected(const glm::dvec3& p) {
  Expected e;
  e.r = glm::length(p);
  const double s = 4.0 / 3.0;
  if (p.z == 0.0) e.theta = s * std::atan2(p.y, p.x);
  else if (p.x == 0.0) e.theta = s * (kPi / 2 + std::atan2(p.z, p.y));
  else e.theta = s * (kPi + std::atan2(p.x, p.z));
  return e;
}

Expected ruffled_fan_expected(const glm::dvec3& p) {
  auto corner = [](const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
  };
  double total = 0.0;
  for (int t = 0; t < kRuffleTriangles; ++t) total += corner(ruffled_fan_rim(t), ruffled_fan_rim(t + 1));
  // Each face projects onto its own azimuth sector [t, t + 1) * kRuffleStep.
  double azimuth = std::fmod(std::atan2(p.y, p.x) + kTwoPi, kTwoPi);
  if (azimuth > kRuffleTriangles * kRuffleStep + 0.5 * (kTwoPi - kRuffleTriangles * kRuffleStep)) azimuth = 0.0;  // -0
  const int sector = std::clamp(static_cast<int>(azimuth / kRuffleStep), 0, kRuffleTriangles - 1);
  double before = 0.0;
  for (int t = 0; t < sector; ++t) before += corner(ruffled_fan_rim(t), ruffled_fan_rim(t + 1));
  Expected e;
  e.r = glm::length(p);
  e.theta = kTwoPi / total * (before + corner(ruffled_fan_rim(sector), p));
  return e;
}

void expect_polar(const Mesh& mesh, const PolarCoordinates& result, const std::function<Expected(int)>& expected,
                  double tol_r, double tol_theta, bool require_all) {
  const double size = mesh_size(mesh);
  ASSERT_EQ(result.vertices.size(), result.distance.size());
  ASSERT_EQ(result.vertices.size(), result.angle.size());
  if (require_all) {
    std::vector<int> want;
    for (int v = 0; v < mesh.n_vertices(); ++v)
      if (expected(v).check && mesh.vertex_corners_begin(v) != mesh.vertex_corners_end(v)) want.push_back(v);
    for (int v : want)
      EXPECT_TRUE(std::binary_search(result.vertices.begin(), result.vertices.end(), v)) << "vertex " << v << " unreached";
  }
  double worst_r = 0.0, worst_theta = 0.0;
  int worst_r_v = -1, worst_theta_v = -1;
  for (size_t k = 0; k < result.vertices.size(); ++k) {
    const int v = result.vertices[k];
    const Expected e = expected(v);
    if (!e.check) continue;
    const double dr = std::abs(result.distance[k] - e.r);
    if (dr > worst_r) worst_r = dr, worst_r_v = v;
    if (e.check_theta && e.r > 0.0) {
      const double dt = std::abs(angle_diff(result.angle[k], e.theta));
      if (dt > worst_theta) worst_theta = dt, worst_theta_v = v;
    }
  }
  EXPECT_LE(worst_r, tol_r * size) << "worst distance error at vertex " << worst_r_v;
  EXPECT_LE(worst_theta, tol_theta) << "worst angle error at vertex " << worst_theta_v;
}

void expect_invalid(const std::function<void()>& body, const std::string& needle) {
  try {
    body();
    ADD_FAILURE() << "expected InvalidInput containing '" << needle << "'";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
  }
}

}  // namespace dgpc::test
