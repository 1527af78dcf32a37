#include "dgpc/uv.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"

namespace dgpc {

namespace {

// v scaled by its largest component (zero stays zero), so that products neither overflow nor underflow.
glm::dvec3 unit_max(const glm::dvec3& v) {
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  return m > 0.0 ? v / m : v;
}

}  // namespace

glm::dvec3 decal_right(const glm::dvec3& up_in, const glm::dvec3& normal_in) {
  for (const glm::dvec3* v : {&up_in, &normal_in})
    if (!(std::isfinite(v->x) && std::isfinite(v->y) && std::isfinite(v->z)))
      throw InvalidInput("up and normal must be finite");
  const glm::dvec3 up = unit_max(up_in), normal = unit_max(normal_in);
  const glm::dvec3 right = glm::cross(up, normal);
  const double len = glm::length(right);
  if (!(len > 1e-9 * glm::length(up) * glm::length(normal)))
    throw InvalidInput("up direction is zero or parallel to the surface normal at the source");
  return right / len;
}

DecalUV decal_uv(const Mesh& mesh, const PolarCoordinates& polar, const DecalOptions& options) {
  if (!(options.size > 0.0) || !std::isfinite(options.size))
    throw InvalidInput("decal size must be finite and > 0, got " + number_text(options.size));
  if (!std::isfinite(options.rotation)) throw InvalidInput("decal rotation must be finite");
  const auto& vs = polar.vertices;
  if (polar.distance.size() != vs.size() || polar.angle.size() != vs.size())
    throw InvalidInput("polar coordinates are inconsistent: vertices, distance and angle differ in length");
  for (const int v : vs)
    if (v < 0 || v >= mesh.n_vertices())
      throw InvalidInput("polar coordinates name vertex " + std::to_string(v) + ", out of range for this mesh's " +
                         std::to_string(mesh.n_vertices()) + " vertices (computed on another mesh?)");
  // Vertex -> entry lookup and a mark per face, in scratch kept per thread and
  // reset where it was set, so that a decal costs what it covers, not the mesh.
  thread_local std::vector<int> slots;
  thread_local std::vector<char> seen;
  if (slots.size() < static_cast<size_t>(mesh.n_vertices())) slots.assign(mesh.n_vertices(), -1);
  if (seen.size() < static_cast<size_t>(mesh.n_faces())) seen.assign(mesh.n_faces(), 0);
  for (size_t k = 0; k < vs.size(); ++k) slots[vs[k]] = static_cast<int>(k);
  struct Reset {  // also if an allocation below throws
    const std::vector<int>& vs;
    ~Reset() { for (const int v : vs) slots[v] = -1; }
  } reset{vs};
  auto slot = [&](int v) { return slots[v]; };

  // === Faces around the reached vertices whose every vertex was reached.
  DecalUV out;
  {
    struct Unmark {  // also if an allocation throws
      std::vector<int>& faces;
      ~Unmark() { for (const int f : faces) seen[f] = 0; }
    } unmark{out.faces};
    for (const int v : vs)
      for (const int* it = mesh.vertex_corners_begin(v); it < mesh.vertex_corners_end(v); ++it) {
        const int f = mesh.corner_face(*it);
        if (seen[f]) continue;
        out.faces.push_back(f);
        seen[f] = 1;
      }
  }
  std::sort(out.faces.begin(), out.faces.end());
  // Each reached vertex's uv once; its corners copy it. Divided by the size (not
  // multiplied by its reciprocal, which overflows first).
  std::vector<glm::dvec2> vertex_uv(vs.size());
  for (size_t k = 0; k < vs.size(); ++k) {
    const double a = polar.angle[k] - options.rotation;
    vertex_uv[k] = {0.5 + polar.distance[k] * std::cos(a) / options.size,
                    0.5 + polar.distance[k] * std::sin(a) / options.size};
    if (!(std::isfinite(vertex_uv[k].x) && std::isfinite(vertex_uv[k].y)))
      throw InvalidInput("decal size " + number_text(options.size) + " is too small: the uv of vertex " +
                         std::to_string(vs[k]) + " overflows");
  }
  std::vector<int> covered;
  covered.reserve(out.faces.size());
  for (const int f : out.faces) {
    bool all = true;
    for (int c = mesh.face_begin(f); c < mesh.face_end(f) && all; ++c) all = slot(mesh.corner_vertex(c)) >= 0;
    if (!all) continue;
    covered.push_back(f);
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
      out.corners.push_back(c);
      out.uv.push_back(vertex_uv[slot(mesh.corner_vertex(c))]);
    }
  }
  out.faces = std::move(covered);
  return out;
}

FaceDistortion face_distortion(const Mesh& mesh, const DecalUV& uv, const PolarCoordinates& polar,
                               const DecalOptions& options) {
  FaceDistortion out;
  out.sigma.reserve(uv.faces.size());
  out.folded.reserve(uv.faces.size());
  size_t k = 0;  // uv.corners runs through the faces in order
  for (const int f : uv.faces) {
    const int n = mesh.face_size(f);
    // Shoelace in the caller's corner order, in world units: corners about the
    // decal's centre times the size, so that neither the uv range nor size^2
    // under- or overflows, and the centre's 0.5 does not cancel digits.
    double area_uv = 0.0;
    for (int t = 0; t < n; ++t) {
      const glm::dvec2 a = (uv.uv[k + t] - 0.5) * options.size;
      const glm::dvec2 b = (uv.uv[k + (t + 1) % n] - 0.5) * options.size;
      area_uv += 0.5 * (a.x * b.y - a.y * b.x);
    }
    k += n;
    // Orient like theta: positive when the face runs counter-clockwise in the polar map.
    const double orient = (mesh.is_flipped(f) ? -1.0 : 1.0) * (polar.mirrored ? -1.0 : 1.0);
    area_uv *= orient;
    const double area_3d = 0.5 * glm::length(mesh.face_normal(f));
    const bool folded = !(area_uv > 0.0);
    out.folded.push_back(folded);
    out.sigma.push_back(folded || !(area_3d > 0.0) ? 0.0 : std::log(area_3d / area_uv));
  }
  return out;
}

DecalPreview decal_preview(const Mesh& mesh, const PolarCoordinates& polar, const PreviewOptions& options) {
  if (!(options.aspect > 0.0) || !std::isfinite(options.aspect))
    throw InvalidInput("decal aspect must be finite and > 0, got " + std::to_string(options.aspect));
  if (!std::isfinite(options.lift)) throw InvalidInput("preview lift must be finite");
  const DecalUV square = decal_uv(mesh, polar, DecalOptions{options.size, options.rotation});
  // The square of side `size` scaled onto the rectangle: the short side spans [0, 1] too.
  const double su = options.aspect >= 1.0 ? 1.0 : 1.0 / options.aspect;
  const double sv = options.aspect >= 1.0 ? options.aspect : 1.0;
  const double near = 0.5 * (1.0 + options.margin);
  DecalPreview out;
  std::vector<glm::dvec3> normals;  // per kept face, oriented as the mesh's pieces are
  glm::dvec3 total(0.0);
  size_t k = 0;
  for (const int f : square.faces) {
    const int n = mesh.face_size(f);
    // Folded as face_distortion has it: the UV polygon's signed area against theta's orientation.
    double area = 0.0;
    for (int t = 0; t < n; ++t) {
      const glm::dvec2& a = square.uv[k + t];
      const glm::dvec2& b = square.uv[k + (t + 1) % n];
      area += a.x * b.y - a.y * b.x;
    }
    const double orient = (mesh.is_flipped(f) ? -1.0 : 1.0) * (polar.mirrored ? -1.0 : 1.0);
    const bool folded = !(area * orient > 0.0);
    double lo_u = 1e300, lo_v = 1e300, hi_u = -1e300, hi_v = -1e300, reach = 1e300;
    for (int t = 0; t < n; ++t) {
      glm::dvec2 uv = square.uv[k + t];
      uv = {0.5 + (uv.x - 0.5) * su, 0.5 + (uv.y - 0.5) * sv};
      if (options.mirror) uv.x = 1.0 - uv.x;
      lo_u = std::min(lo_u, uv.x), hi_u = std::max(hi_u, uv.x);
      lo_v = std::min(lo_v, uv.y), hi_v = std::max(hi_v, uv.y);
      reach = std::min(reach, std::max(std::abs(uv.x - 0.5), std::abs(uv.y - 0.5)));
    }
    const bool meets = lo_u <= 1.0 && lo_v <= 1.0 && hi_u >= 0.0 && hi_v >= 0.0;
    if (meets && (!folded || reach <= near)) {
      const size_t first = out.uv.size();
      for (int t = 0; t < n; ++t) {
        glm::dvec2 uv = square.uv[k + t];
        uv = {0.5 + (uv.x - 0.5) * su, 0.5 + (uv.y - 0.5) * sv};
        if (options.mirror) uv.x = 1.0 - uv.x;
        out.uv.emplace_back(static_cast<float>(uv.x), static_cast<float>(uv.y));
      }
      for (int t = 1; t + 1 < n; ++t)
        out.triangles.insert(out.triangles.end(), {static_cast<int>(first), static_cast<int>(first) + t,
                                                   static_cast<int>(first) + t + 1});
      glm::dvec3 normal = mesh.face_normal(f);
      const double len = glm::length(normal);
      normal = len > 0.0 ? normal * ((mesh.is_flipped(f) ? -1.0 : 1.0) / len) : glm::dvec3(0.0);
      total += normal;
      normals.push_back(normal);
      out.faces.push_back(f);
    }
    k += n;
  }
  // One side for the whole decal: the side of the normal at the source.
  const double side = glm::dot(total, polar.frame.normal) < 0.0 ? -options.lift : options.lift;
  out.positions.reserve(out.uv.size());
  for (size_t j = 0; j < out.faces.size(); ++j) {
    const int f = out.faces[j];
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c)
      out.positions.emplace_back(glm::vec3(mesh.position(mesh.corner_vertex(c)) + side * normals[j]));
  }
  return out;
}

}  // namespace dgpc
