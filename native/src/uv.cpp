#include "dgpc/uv.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "sparse_result.h"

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

namespace {

// The decal's reach on the mesh: a vertex -> entry lookup for the reached
// vertices, each one's square uv, and the faces whose every vertex was reached
// (sorted). The lookup and a mark per face live in scratch kept per thread and
// reset where they were set, so that a decal costs what it covers, not the mesh.
class Reach {
 public:
  Reach(const Mesh& mesh, const PolarCoordinates& polar, const DecalOptions& options)
      : vs_(validated(mesh, polar, options)), lookup_(mesh, vs_) {
    // Each reached vertex's uv once; its corners copy it. Divided by the size (not
    // multiplied by its reciprocal, which overflows first).
    vertex_uv.resize(vs_.size());
    for (size_t k = 0; k < vs_.size(); ++k) {
      const double a = polar.angle[k] - options.rotation;
      vertex_uv[k] = {0.5 + polar.distance[k] * std::cos(a) / options.size,
                      0.5 + polar.distance[k] * std::sin(a) / options.size};
      if (!(std::isfinite(vertex_uv[k].x) && std::isfinite(vertex_uv[k].y)))
        throw InvalidInput("decal size " + number_text(options.size) + " is too small: the uv of vertex " +
                           std::to_string(vs_[k]) + " overflows");
    }
    // Faces around the reached vertices, each once, then those whose every vertex was reached.
    std::vector<int> around;
    around.reserve(vs_.size() + vs_.size() / 4);
    {
      struct Unmark {  // also if an allocation throws
        std::vector<int>& faces;
        ~Unmark() { for (const int f : faces) seen_[f] = 0; }
      } unmark{around};
      for (const int v : vs_)
        for (const int* it = mesh.vertex_corners_begin(v); it < mesh.vertex_corners_end(v); ++it) {
          const int f = mesh.corner_face(*it);
          if (seen_[f]) continue;
          around.push_back(f);
          seen_[f] = 1;
        }
    }
    faces.reserve(around.size());
    for (const int f : around) {
      bool all = true;
      for (int c = mesh.face_begin(f); c < mesh.face_end(f) && all; ++c) all = slots_[mesh.corner_vertex(c)] >= 0;
      if (all) faces.push_back(f);
    }
    detail::sort_indices(faces, mesh.n_faces());
  }
  Reach(const Reach&) = delete;
  Reach& operator=(const Reach&) = delete;

  /// The entry of a reached vertex in polar.vertices, and its square uv.
  int slot(int vertex) const { return slots_[vertex]; }
  const glm::dvec2& uv(int vertex) const { return vertex_uv[slots_[vertex]]; }

  std::vector<glm::dvec2> vertex_uv;  // per entry of polar.vertices
  std::vector<int> faces;             // whole faces, sorted

 private:
  static const std::vector<int>& validated(const Mesh& mesh, const PolarCoordinates& polar,
                                           const DecalOptions& options) {
    if (!(options.size > 0.0) || !std::isfinite(options.size))
      throw InvalidInput("decal size must be finite and > 0, got " + number_text(options.size));
    if (!std::isfinite(options.rotation)) throw InvalidInput("decal rotation must be finite");
    const std::vector<int>& vs = polar.vertices;
    if (polar.distance.size() != vs.size() || polar.angle.size() != vs.size())
      throw InvalidInput("polar coordinates are inconsistent: vertices, distance and angle differ in length");
    for (const int v : vs)
      if (v < 0 || v >= mesh.n_vertices())
        throw InvalidInput("polar coordinates name vertex " + std::to_string(v) + ", out of range for this mesh's " +
                           std::to_string(mesh.n_vertices()) + " vertices (computed on another mesh?)");
    return vs;
  }
  // Sets the lookup on construction and clears it on destruction, also when the
  // rest of Reach's constructor throws (a member is destroyed then, the Reach not).
  struct Lookup {
    const std::vector<int>& vs;
    Lookup(const Mesh& mesh, const std::vector<int>& vertices) : vs(vertices) {
      if (slots_.size() < static_cast<size_t>(mesh.n_vertices())) slots_.assign(mesh.n_vertices(), -1);
      if (seen_.size() < static_cast<size_t>(mesh.n_faces())) seen_.assign(mesh.n_faces(), 0);
      for (size_t k = 0; k < vs.size(); ++k) slots_[vs[k]] = static_cast<int>(k);
    }
    ~Lookup() {
      for (const int v : vs) slots_[v] = -1;
    }
  };

  const std::vector<int>& vs_;
  Lookup lookup_;
  static thread_local std::vector<int> slots_;
  static thread_local std::vector<char> seen_;
};

thread_local std::vector<int> Reach::slots_;
thread_local std::vector<char> Reach::seen_;

}  // namespace

DecalUV decal_uv(const Mesh& mesh, const PolarCoordinates& polar, const DecalOptions& options) {
  Reach reach(mesh, polar, options);
  DecalUV out;
  size_t corners = 0;
  for (const int f : reach.faces) corners += static_cast<size_t>(mesh.face_size(f));
  out.corners.reserve(corners);
  out.uv.reserve(corners);
  for (const int f : reach.faces)
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
      out.corners.push_back(c);
      out.uv.push_back(reach.uv(mesh.corner_vertex(c)));
    }
  out.faces = std::move(reach.faces);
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
  // decal_uv's faces and square uvs, read straight from the reach (no corner arrays in between).
  const Reach square(mesh, polar, DecalOptions{options.size, options.rotation});
  // The square of side `size` scaled onto the rectangle: the short side spans [0, 1] too.
  const double su = options.aspect >= 1.0 ? 1.0 : 1.0 / options.aspect;
  const double sv = options.aspect >= 1.0 ? options.aspect : 1.0;
  const double near = 0.5 * (1.0 + options.margin);
  auto rect_uv = [&](int slot) {
    const glm::dvec2& q = square.vertex_uv[slot];
    glm::dvec2 uv{0.5 + (q.x - 0.5) * su, 0.5 + (q.y - 0.5) * sv};
    if (options.mirror) uv.x = 1.0 - uv.x;
    return uv;
  };
  DecalPreview out;
  size_t triangles = 0;
  for (const int f : square.faces) triangles += static_cast<size_t>(mesh.face_size(f) - 2);
  out.faces.reserve(square.faces.size());
  out.vertices.reserve(polar.vertices.size());
  out.uv.reserve(polar.vertices.size());
  out.triangles.reserve(3 * triangles);
  std::vector<int> index(polar.vertices.size(), -1);  // per reach slot: its entry in out.vertices
  std::vector<glm::dvec3> normals;                    // per entry: the sum of its drawn faces' unit normals
  normals.reserve(polar.vertices.size());
  glm::dvec3 total(0.0);
  std::vector<int> slots, corner;  // the face's corners: reach slots, then entries in out.vertices
  for (const int f : square.faces) {
    const int n = mesh.face_size(f), begin = mesh.face_begin(f);
    slots.resize(n);
    for (int t = 0; t < n; ++t) slots[t] = square.slot(mesh.corner_vertex(begin + t));
    // Folded as face_distortion has it: the UV polygon's signed area against theta's orientation.
    double area = 0.0;
    for (int t = 0; t < n; ++t) {
      const glm::dvec2& a = square.vertex_uv[slots[t]];
      const glm::dvec2& b = square.vertex_uv[slots[t + 1 < n ? t + 1 : 0]];
      area += a.x * b.y - a.y * b.x;
    }
    const double orient = (mesh.is_flipped(f) ? -1.0 : 1.0) * (polar.mirrored ? -1.0 : 1.0);
    const bool folded = !(area * orient > 0.0);
    double lo_u = 1e300, lo_v = 1e300, hi_u = -1e300, hi_v = -1e300, reach = 1e300;
    for (int t = 0; t < n; ++t) {
      const glm::dvec2 uv = rect_uv(slots[t]);
      lo_u = std::min(lo_u, uv.x), hi_u = std::max(hi_u, uv.x);
      lo_v = std::min(lo_v, uv.y), hi_v = std::max(hi_v, uv.y);
      reach = std::min(reach, std::max(std::abs(uv.x - 0.5), std::abs(uv.y - 0.5)));
    }
    const bool meets = lo_u <= 1.0 && lo_v <= 1.0 && hi_u >= 0.0 && hi_v >= 0.0;
    if (!meets || (folded && reach > near)) continue;
    glm::dvec3 normal = mesh.face_normal(f);
    const double len = glm::length(normal);
    normal = len > 0.0 ? normal * ((mesh.is_flipped(f) ? -1.0 : 1.0) / len) : glm::dvec3(0.0);
    total += normal;
    corner.clear();
    for (int t = 0; t < n; ++t) {
      int& at = index[slots[t]];
      if (at < 0) {
        at = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.corner_vertex(begin + t));
        const glm::dvec2 uv = rect_uv(slots[t]);
        out.uv.emplace_back(static_cast<float>(uv.x), static_cast<float>(uv.y));
        normals.emplace_back(0.0);
      }
      normals[at] += normal;
      corner.push_back(at);
    }
    for (int t = 1; t + 1 < n; ++t) out.triangles.insert(out.triangles.end(), {corner[0], corner[t], corner[t + 1]});
    out.faces.push_back(f);
  }
  // One side for the whole decal: the side of the normal at the source.
  const double side = glm::dot(total, polar.frame.normal) < 0.0 ? -options.lift : options.lift;
  out.positions.reserve(out.vertices.size());
  for (size_t k = 0; k < out.vertices.size(); ++k) {
    const double len = glm::length(normals[k]);
    const glm::dvec3 normal = len > 0.0 ? normals[k] / len : glm::dvec3(0.0);
    out.positions.emplace_back(glm::vec3(mesh.position(out.vertices[k]) + side * normal));
  }
  return out;
}

}  // namespace dgpc
