// libFuzzer target: a Mesh built from decoded bytes, then queries on it with one
// reused solver (DGPC or ExpMap). The decoding keeps most inputs valid so that
// the fuzzer spends its time in the adjacency and the propagation:
//
//   byte            n_vertices = 3 + b % 14
//   per coordinate  selector s: s < 240: the lattice value (s % 9 - 4) / 2
//                   (coincident points, collinear and flat faces come often);
//                   else 8 raw bytes as a double (any bit pattern: NaN, 1e300, ...)
//   byte            n_faces = 1 + b % 24
//   per face        size byte: < 160 a triangle, < 230 a quad, else 5 to 8 corners;
//                   per corner a byte % n_vertices (255: a raw int, any index)
//   byte            flags: strict mesh, ExpMap instead of DGPC, cover_faces, a direction
//   twice           a source (vertex / edge + t / face + barycentric point on a
//                   triangle of the face's fan) and a radius (0: whole mesh)
//
// Anything but a result or dgpc::InvalidInput is a finding, and so is a NaN or a
// negative distance in a result.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <fuzzer/FuzzedDataProvider.h>

#include "dgpc/errors.h"
#include "dgpc/exp_map.h"
#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "dgpc/sources.h"

namespace {

double coordinate(FuzzedDataProvider& in) {
  const std::uint8_t s = in.ConsumeIntegral<std::uint8_t>();
  if (s < 240) return (s % 9 - 4) * 0.5;
  std::uint64_t bits = in.ConsumeIntegral<std::uint64_t>();
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

dgpc::Source source(FuzzedDataProvider& in, const dgpc::Mesh& mesh) {
  const int n = mesh.n_vertices(), nf = mesh.n_faces();
  switch (in.ConsumeIntegral<std::uint8_t>() % 3) {
    case 0:
      return dgpc::Source::at_vertex(in.ConsumeIntegral<std::uint8_t>() % (n + 1));  // n: out of range
    case 1: {
      const int a = in.ConsumeIntegral<std::uint8_t>() % n, b = in.ConsumeIntegral<std::uint8_t>() % n;
      return dgpc::Source::on_edge(a, b, in.ConsumeProbability<double>());
    }
    default: {
      const int f = in.ConsumeIntegral<std::uint8_t>() % nf;
      const int size = mesh.face_size(f);
      const int k = 1 + in.ConsumeIntegral<std::uint8_t>() % (size - 2);
      double u = in.ConsumeProbability<double>(), v = in.ConsumeProbability<double>();
      if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
      const glm::dvec3 p0 = mesh.position(mesh.corner_vertex(mesh.face_begin(f)));
      const glm::dvec3 p1 = mesh.position(mesh.corner_vertex(mesh.face_begin(f) + k));
      const glm::dvec3 p2 = mesh.position(mesh.corner_vertex(mesh.face_begin(f) + k + 1));
      return dgpc::Source::on_face(f, p0 + u * (p1 - p0) + v * (p2 - p0));
    }
  }
}

template <class Solver>
void query(FuzzedDataProvider& in, const dgpc::Mesh& mesh, Solver& solver, bool cover, bool direction) {
  const dgpc::Source s = source(in, mesh);
  dgpc::GeodesicPolarOptions options;
  const std::uint8_t r = in.ConsumeIntegral<std::uint8_t>();
  if (r != 0) options.max_distance = r / 32.0;
  options.cover_faces = cover;
  if (direction) options.direction = glm::dvec3(coordinate(in), coordinate(in), coordinate(in));
  try {
    const dgpc::PolarCoordinates pc = solver.compute(s, options);
    for (std::size_t k = 0; k < pc.vertices.size(); ++k)
      if (!(pc.distance[k] >= 0.0) || std::isnan(pc.angle[k])) std::abort();  // NaN or negative
  } catch (const dgpc::InvalidInput&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const int n = 3 + in.ConsumeIntegral<std::uint8_t>() % 14;
  std::vector<glm::dvec3> positions(n);
  for (glm::dvec3& p : positions) p = glm::dvec3(coordinate(in), coordinate(in), coordinate(in));
  const int n_faces = 1 + in.ConsumeIntegral<std::uint8_t>() % 24;
  std::vector<int> offsets{0}, corners;
  for (int f = 0; f < n_faces; ++f) {
    const std::uint8_t s = in.ConsumeIntegral<std::uint8_t>();
    const int face_size = s < 160 ? 3 : s < 230 ? 4 : 5 + s % 4;
    for (int c = 0; c < face_size; ++c) {
      const std::uint8_t v = in.ConsumeIntegral<std::uint8_t>();
      corners.push_back(v == 255 ? in.ConsumeIntegral<int>() : v % n);
    }
    offsets.push_back(static_cast<int>(corners.size()));
  }
  const std::uint8_t flags = in.ConsumeIntegral<std::uint8_t>();
  dgpc::MeshOptions mesh_options;
  mesh_options.strict = flags & 1;
  try {
    const dgpc::Mesh mesh(std::move(positions), std::move(offsets), std::move(corners), mesh_options);
    if (flags & 2) {
      dgpc::ExpMapSolver solver(mesh);
      for (int q = 0; q < 2; ++q) query(in, mesh, solver, flags & 4, flags & 8);
    } else {
      dgpc::GeodesicPolarSolver solver(mesh);
      for (int q = 0; q < 2; ++q) query(in, mesh, solver, flags & 4, flags & 8);
    }
  } catch (const dgpc::InvalidInput&) {
  }
  return 0;
}
