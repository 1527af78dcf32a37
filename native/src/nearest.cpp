#include "dgpc/nearest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "polygon.h"

namespace dgpc {

namespace {

// Closest point of triangle (a, b, c) to p, by the Voronoi regions of its
// vertices, edges and interior (barycentric coordinates from dot products).
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Degenerate (collinear) triangle: the nearest of its three edges.
    glm::dvec3 best = a;
    for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const glm::dvec3 e = v - u;
      const double len2 = glm::dot(e, e);
      const glm::dvec3 q = len2 > 0.0 ? u + std::clamp(glm::dot(p - u, e) / len2, 0.0, 1.0) * e : u;
      if (glm::dot(q - p, q - p) < glm::dot(best - p, best - p)) best = q;
    }
    return best;
  }
  return a + ab * (vb / sum) + ac * (vc / sum);
}


// Closest point of polygon f (four or more vertices) to p, in the plane the face
// source maps it into (polygon.h): the projection when it falls inside the
// polygon, convex or not, else the nearest point of its boundary. For a planar
// face that is exact; for a non-planar one it is a point the face source accepts.
glm::dvec3 closest_on_polygon(const Mesh& mesh, int f, const glm::dvec3& p) {
  const int b = mesh.face_begin(f), n = mesh.face_size(f);
  auto pos = [&](int k) -> const glm::dvec3& { return mesh.position(mesh.corner_vertex(b + k)); };
  const detail::PolygonFrame plane = detail::polygon_frame(mesh, f);
  if (!plane.degenerate()) {
    const glm::dvec2 q = plane.flat(p);
    if (detail::polygon_contains(n, [&](int k) { return plane.flat(pos(k)); }, q)) return plane.lift(q);
  }
  glm::dvec3 best = pos(0);
  for (int k = 0; k < n; ++k) {
    const glm::dvec3& u = pos(k);
    const glm::dvec3 e = pos(k + 1 < n ? k + 1 : 0) - u;
    const double len2 = glm::dot(e, e);
    const glm::dvec3 x = len2 > 0.0 ? u + std::clamp(glm::dot(p - u, e) / len2, 0.0, 1.0) * e : u;
    if (glm::dot(x - p, x - p) < glm::dot(best - p, best - p)) best = x;
  }
  return best;
}

// Offers face f to the running best (squared distance best2).
void visit_face(const Mesh& mesh, int f, const glm::dvec3& query, SurfacePoint& best, double& best2) {
  const int b = mesh.face_begin(f);
  const glm::dvec3 q = mesh.face_size(f) == 3
                           ? closest_on_triangle(query, mesh.position(mesh.corner_vertex(b)),
                                                 mesh.position(mesh.corner_vertex(b + 1)),
                                                 mesh.position(mesh.corner_vertex(b + 2)))
                           : closest_on_polygon(mesh, f, query);
  const double d2 = glm::dot(q - query, q - query);
  if (d2 < best2 || (d2 == best2 && f < best.face)) {  // ties go to the lowest face, as in the linear pass
    best2 = d2;
    best.face = f;
    best.point = q;
  }
}

// The bounding box of face f's vertices.
void vertex_box(const Mesh& mesh, int f, glm::dvec3& lo, glm::dvec3& hi) {
  lo = hi = mesh.position(mesh.corner_vertex(mesh.face_begin(f)));
  for (int c = mesh.face_begin(f) + 1; c < mesh.face_end(f); ++c) {
    lo = glm::min(lo, mesh.position(mesh.corner_vertex(c)));
    hi = glm::max(hi, mesh.position(mesh.corner_vertex(c)));
  }
}

// The box that holds every point visit_face can return for face f: a polygon's
// nearest point may be lifted into its best-fit plane, so its vertices' box grows
// by their largest offset from that plane (zero when flat).
void face_box(const Mesh& mesh, int f, glm::dvec3& lo, glm::dvec3& hi) {
  vertex_box(mesh, f, lo, hi);
  if (mesh.face_size(f) <= 3) return;
  const detail::PolygonFrame plane = detail::polygon_frame(mesh, f);
  double offset = 0.0;
  for (int c = mesh.face_begin(f); c < mesh.face_end(f) && !plane.degenerate(); ++c)
    offset = std::max(offset, std::abs(glm::dot(mesh.position(mesh.corner_vertex(c)) - plane.origin, plane.normal)));
  offset *= 1.0 + 1e-9;
  lo -= glm::dvec3(offset);
  hi += glm::dvec3(offset);
}

void check_query(const glm::dvec3& query, double snap_tolerance) {
  if (!(std::isfinite(query.x) && std::isfinite(query.y) && std::isfinite(query.z)))
    throw InvalidInput("query point is not finite");
  // The bound on mesh coordinates (Mesh): squared distances and the products of
  // the closest-point tests stay finite within it.
  if (std::max({std::abs(query.x), std::abs(query.y), std::abs(query.z)}) > 1e60)
    throw InvalidInput("query point has a coordinate beyond 1e60, the bound for mesh coordinates");
  if (!(snap_tolerance >= 0.0 && snap_tolerance < 0.5))
    throw InvalidInput("snap_tolerance must be in [0, 0.5), got " + number_text(snap_tolerance));
}

SurfacePoint finish(const Mesh& mesh, SurfacePoint best, double best2, double snap_tolerance) {
  best.distance = std::sqrt(best2);
  best.source = snap_face_point(mesh, best.face, best.point, snap_tolerance);
  return best;
}

}  // namespace

SurfacePoint nearest_surface_point(const Mesh& mesh, const glm::dvec3& query, double snap_tolerance) {
  if (mesh.n_faces() == 0) throw InvalidInput("the mesh has no faces");
  check_query(query, snap_tolerance);
  // Faces whose box lies beyond the best distance found so far are skipped: a
  // box test instead of a closest point per face. The box must hold every point
  // visit_face can return: the vertices' box for a triangle; for a larger
  // polygon, whose point may be lifted into its best-fit plane, that box grown
  // by its diagonal (no vertex is farther than that from the plane). The faces
  // at the nearest face vertex go first, so that the bound is tight from the
  // start; the slack absorbs rounding, and ties are all visited, so the result
  // is exactly the plain pass's.
  int nearest_vertex = -1;
  double vertex2 = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.n_vertices(); ++v) {
    if (mesh.vertex_corners_begin(v) == mesh.vertex_corners_end(v)) continue;  // isolated: not on the surface
    const glm::dvec3 d = mesh.position(v) - query;
    if (glm::dot(d, d) < vertex2) {
      vertex2 = glm::dot(d, d);
      nearest_vertex = v;
    }
  }
  if (nearest_vertex < 0) throw InvalidInput("the mesh has no faces with finite distances to the query");
  SurfacePoint best;
  best.face = std::numeric_limits<int>::max();
  double best2 = std::numeric_limits<double>::infinity();
  for (const int* c = mesh.vertex_corners_begin(nearest_vertex); c < mesh.vertex_corners_end(nearest_vertex); ++c)
    visit_face(mesh, mesh.corner_face(*c), query, best, best2);
  constexpr double kSlack = 1.0 + 1e-9;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    glm::dvec3 lo, hi;
    vertex_box(mesh, f, lo, hi);
    if (mesh.face_size(f) > 3) {
      const glm::dvec3 grow(glm::length(hi - lo));
      lo -= grow;
      hi += grow;
    }
    const glm::dvec3 gap = glm::max(glm::max(lo - query, query - hi), glm::dvec3(0.0));
    if (glm::dot(gap, gap) > best2 * kSlack) continue;
    visit_face(mesh, f, query, best, best2);
  }
  return finish(mesh, best, best2, snap_tolerance);
}

// === Uniform grid: cells about the size of an average face, each listing the
// faces whose bounding box overlaps it.
SurfaceLocator::SurfaceLocator(const Mesh& mesh) : mesh_(mesh) {
  const int nf = mesh.n_faces();
  if (nf == 0) throw InvalidInput("the mesh has no faces");
  std::vector<glm::dvec3> lo(nf), hi(nf);
  glm::dvec3 box_lo(std::numeric_limits<double>::infinity()), box_hi(-std::numeric_limits<double>::infinity());
  double extent_sum = 0.0;
  for (int f = 0; f < nf; ++f) {
    face_box(mesh, f, lo[f], hi[f]);
    box_lo = glm::min(box_lo, lo[f]);
    box_hi = glm::max(box_hi, hi[f]);
    const glm::dvec3 d = hi[f] - lo[f];
    extent_sum += std::max({d.x, d.y, d.z});
  }
  const glm::dvec3 size = box_hi - box_lo;
  const double longest = std::max({size.x, size.y, size.z});
  // Cells of about one average face, but never more than ~4M of them.
  cell_ = std::max(extent_sum / nf, longest / 160.0);
  if (!(cell_ > 0.0)) cell_ = longest > 0.0 ? longest : 1.0;
  origin_ = box_lo;
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, std::min(4096, static_cast<int>(size[k] / cell_) + 1));
  auto cell_of = [&](const glm::dvec3& p, int k) {
    return std::clamp(static_cast<int>((p[k] - origin_[k]) / cell_), 0, dims_[k] - 1);
  };
  const size_t n_cells = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
  cell_offsets_.assign(n_cells + 1, 0);
  auto for_cells = [&](int f, auto&& body) {
    for (int z = cell_of(lo[f], 2); z <= cell_of(hi[f], 2); ++z)
      for (int y = cell_of(lo[f], 1); y <= cell_of(hi[f], 1); ++y)
        for (int x = cell_of(lo[f], 0); x <= cell_of(hi[f], 0); ++x)
          body((static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x);
  };
  for (int f = 0; f < nf; ++f) for_cells(f, [&](size_t cell) { ++cell_offsets_[cell + 1]; });
  for (size_t c = 0; c < n_cells; ++c) cell_offsets_[c + 1] += cell_offsets_[c];
  cell_faces_.resize(cell_offsets_[n_cells]);
  std::vector<int> fill(cell_offsets_.begin(), cell_offsets_.end() - 1);
  for (int f = 0; f < nf; ++f) for_cells(f, [&](size_t cell) { cell_faces_[fill[cell]++] = f; });
  revision_ = mesh.geometry_revision();
}

size_t SurfaceLocator::cell_index(const glm::dvec3& p, int k) const {
  return static_cast<size_t>(std::clamp(static_cast<int>(std::clamp((p[k] - origin_[k]) / cell_, -1.0, 1e9)), 0,
                                        dims_[k] - 1));
}

// After Mesh::update_positions: each face at a moved vertex is added to the cells
// its box overlaps now. Cells that still list it from before are harmless (they
// only offer a face whose true distance is measured), so nothing is removed and
// the grid is not rebuilt; the grid's extent stays, boxes beyond it clamp onto
// its outer cells as at construction.
void SurfaceLocator::refresh() const {
  std::lock_guard<std::mutex> lock(refresh_mutex_);
  const std::uint64_t now = mesh_.geometry_revision();
  if (revision_.load() == now) return;
  moved_scratch_.clear();
  std::vector<int> faces;
  if (mesh_.moved_since(revision_.load(), moved_scratch_)) {
    for (const int v : moved_scratch_)
      for (const int* c = mesh_.vertex_corners_begin(v); c < mesh_.vertex_corners_end(v); ++c)
        faces.push_back(mesh_.corner_face(*c));
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  } else {
    faces.resize(mesh_.n_faces());
    for (int f = 0; f < mesh_.n_faces(); ++f) faces[f] = f;
  }
  for (const int f : faces) {
    glm::dvec3 lo, hi;
    face_box(mesh_, f, lo, hi);
    for (size_t z = cell_index(lo, 2); z <= cell_index(hi, 2); ++z)
      for (size_t y = cell_index(lo, 1); y <= cell_index(hi, 1); ++y)
        for (size_t x = cell_index(lo, 0); x <= cell_index(hi, 0); ++x) {
          const size_t cell = (z * dims_[1] + y) * dims_[0] + x;
          const int* b = cell_faces_.data() + cell_offsets_[cell];
          const int* e = cell_faces_.data() + cell_offsets_[cell + 1];
          if (std::binary_search(b, e, f)) continue;  // listed from construction (in face order)
          std::vector<int>& extra = extra_faces_[cell];
          if (std::find(extra.begin(), extra.end(), f) == extra.end()) extra.push_back(f);
        }
  }
  revision_.store(now, std::memory_order_release);
}

// Shells of cells around the query's cell, nearest first: a cell k shells away
// is at least (k - 1) cells from the query (also when the query lies outside
// the grid and is clamped onto it), so the search stops once that exceeds the best.
SurfacePoint SurfaceLocator::nearest(const glm::dvec3& query, double snap_tolerance) const {
  check_query(query, snap_tolerance);
  if (revision_.load(std::memory_order_acquire) != mesh_.geometry_revision()) refresh();
  int start[3];
  for (int k = 0; k < 3; ++k)
    start[k] = static_cast<int>(std::clamp((query[k] - origin_[k]) / cell_, 0.0, static_cast<double>(dims_[k] - 1)));
  SurfacePoint best;
  double best2 = std::numeric_limits<double>::infinity();
  const int max_shell = std::max({dims_[0], dims_[1], dims_[2]});
  for (int shell = 0; shell <= max_shell; ++shell) {
    const double reach = (shell - 1) * cell_;
    if (shell > 1 && reach * reach > best2) break;
    for (int z = start[2] - shell; z <= start[2] + shell; ++z) {
      if (z < 0 || z >= dims_[2]) continue;
      for (int y = start[1] - shell; y <= start[1] + shell; ++y) {
        if (y < 0 || y >= dims_[1]) continue;
        const bool face_zy = std::abs(z - start[2]) == shell || std::abs(y - start[1]) == shell;
        for (int x = start[0] - shell; x <= start[0] + shell; x += (face_zy || shell == 0) ? 1 : 2 * shell) {
          if (x < 0 || x >= dims_[0]) continue;
          const size_t cell = (static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x;
          for (int k = cell_offsets_[cell]; k < cell_offsets_[cell + 1]; ++k)
            visit_face(mesh_, cell_faces_[k], query, best, best2);
          if (!extra_faces_.empty()) {
            const auto it = extra_faces_.find(cell);
            if (it != extra_faces_.end())
              for (const int f : it->second) visit_face(mesh_, f, query, best, best2);
          }
        }
      }
    }
  }
  return finish(mesh_, best, best2, snap_tolerance);
}


glm::dvec3 closest_point_on_face(const Mesh& mesh, int f, const glm::dvec3& query) {
  if (f < 0 || f >= mesh.n_faces())
    throw InvalidInput("face " + std::to_string(f) + " is out of range for " + std::to_string(mesh.n_faces()) +
                       " faces");
  SurfacePoint best;
  best.face = std::numeric_limits<int>::max();
  double best2 = std::numeric_limits<double>::infinity();
  visit_face(mesh, f, query, best, best2);
  return best.point;
}

}  // namespace dgpc
