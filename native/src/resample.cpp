#include "dgpc/resample.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "dgpc/errors.h"
#include "dgpc/nearest.h"

namespace dgpc {

namespace {

constexpr double kPi = 3.141592653589793238462643383279;
constexpr double kDegrees = 180.0 / kPi;

// Angle at p between the edges to a and b, degrees; 0 when an edge is degenerate.
double corner_angle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 u = a - p, v = b - p;
  const double s = glm::length(glm::cross(u, v)), c = glm::dot(u, v);
  return s == 0.0 && c == 0.0 ? 0.0 : std::atan2(s, c) * kDegrees;
}

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// Barycentric coordinates of x in the 2D triangle (a0, a1, a2), either winding;
// false when it is degenerate.
bool barycentric(const glm::dvec2& x, const glm::dvec2& a0, const glm::dvec2& a1, const glm::dvec2& a2, double w[3]) {
  const double d = cross2(a1 - a0, a2 - a0);
  if (!(d != 0.0) || !std::isfinite(d)) return false;
  w[1] = cross2(x - a0, a2 - a0) / d;
  w[2] = cross2(a1 - a0, x - a0) / d;
  w[0] = 1.0 - w[1] - w[2];
  return true;
}

// Twice the signed area of the 2D polygon corner(0..n-1).
template <class Corner>
double signed_area2(int n, const Corner& corner) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += cross2(corner(k), corner(k + 1 < n ? k + 1 : 0));
  return sum;
}

// Ear clipping of a simple polygon given counter-clockwise: triangles as corner
// triples appended to `out`. Falls back to a fan from corner 0 when the polygon is
// not simple (no ear left), so that every corner still belongs to some triangle.
void ear_clip(const std::vector<glm::dvec2>& pts, std::vector<int>& out) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> ring(n);
  for (int k = 0; k < n; ++k) ring[k] = k;
  const size_t start = out.size();
  while (ring.size() > 3) {
    const int m = static_cast<int>(ring.size());
    bool clipped = false;
    for (int k = 0; k < m && !clipped; ++k) {
      const int ia = ring[(k + m - 1) % m], ib = ring[k], ic = ring[(k + 1) % m];
      const glm::dvec2 a = pts[ia], b = pts[ib], c = pts[ic];
      if (!(cross2(b - a, c - b) > 0.0)) continue;  // reflex or flat corner
      bool empty = true;
      for (const int j : ring) {
        if (j == ia || j == ib || j == ic) continue;
        const glm::dvec2 q = pts[j];
        if (cross2(b - a, q - a) >= 0.0 && cross2(c - b, q - b) >= 0.0 && cross2(a - c, q - c) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.insert(out.end(), {ia, ib, ic});
      ring.erase(ring.begin() + k);
      clipped = true;
    }
    if (!clipped) {  // not simple: a fan instead
      out.resize(start);
      for (int k = 1; k + 1 < n; ++k) out.insert(out.end(), {0, k, k + 1});
      return;
    }
  }
  out.insert(out.end(), {ring[0], ring[1], ring[2]});
}

void validate(const Mesh& mesh, const RelaxOptions& o) {
  if (!(o.radius > 0.0) || !std::isfinite(o.radius))
    throw InvalidInput("radius must be a finite number > 0, got " + std::to_string(o.radius));
  if (!(o.beta > 0.0 && o.beta <= 1.0)) throw InvalidInput("beta must be in (0, 1], got " + std::to_string(o.beta));
  if (o.iterations < 1) throw InvalidInput("iterations must be >= 1, got " + std::to_string(o.iterations));
  if (o.passes < 1) throw InvalidInput("passes must be >= 1, got " + std::to_string(o.passes));
  for (const int v : o.movable)
    if (v < 0 || v >= mesh.n_vertices())
      throw InvalidInput("movable vertex " + std::to_string(v) + " is out of range for " +
                         std::to_string(mesh.n_vertices()) + " vertices");
}

// A vertex whose faces do not form one closed, consistently oriented fan: it stays.
bool is_mesh_boundary(const Mesh& m, int v) {
  if (m.vertex_corners_begin(v) == m.vertex_corners_end(v)) return true;
  if (m.node_is_boundary(v)) return true;
  for (const int* c = m.vertex_corners_begin(v); c < m.vertex_corners_end(v); ++c)
    if (m.corner_node(*c) != v) return true;  // split (bow-tie) vertex
  return false;
}

// === One pass on mesh m: its positions are both the polar map's and the surface sampled.
struct PassOutput {
  std::vector<int> disk;  // vertices with r <= radius
  std::vector<int> faces;  // faces with a vertex in the disk
  std::vector<int> measured;  // those with a vertex that is not fixed
  std::vector<int> reached;
  std::vector<int> moved;
  std::vector<glm::dvec3> positions;
  std::vector<int> sampled_face;  // face each moved vertex was interpolated in
  int fixed = 0, foldovers = 0, outside = 0;
};

struct ImageFace {
  int face;
  bool folded;
  bool has_image;
  int tri_begin = 0, tri_count = 0;  // into the pass's triangle list (corner offsets within the face)
};

PassOutput run_pass(const Mesh& m, GeodesicPolarSolver& polar, const Source& source, const RelaxOptions& o,
                    const std::vector<char>& allowed, bool restricted, std::vector<int>& slot,
                    std::vector<int>& face_slot) {
  PassOutput out;
  GeodesicPolarOptions go;
  go.max_distance = o.radius;
  const PolarCoordinates pc = polar.compute(source, go);
  const int nr = static_cast<int>(pc.vertices.size());
  out.reached = pc.vertices;

  // === 2D positions (r cos theta, r sin theta)
  std::vector<glm::dvec2> p(nr);
  std::vector<char> in_disk(nr);
  for (int k = 0; k < nr; ++k) {
    slot[pc.vertices[k]] = k;
    p[k] = pc.distance[k] * glm::dvec2(std::cos(pc.angle[k]), std::sin(pc.angle[k]));
    in_disk[k] = pc.distance[k] <= o.radius;
    if (in_disk[k]) out.disk.push_back(pc.vertices[k]);
  }

  // === Faces at the disk and their 2D images. theta runs counter-clockwise in
  // the internal orientation unless mirrored, so an unfolded face's image, taken
  // in the caller's corner order, has the sign below.
  std::vector<ImageFace> images;
  std::vector<int> tris;  // corner offsets (0..k-1) within the face, three per triangle
  std::vector<glm::dvec2> corner2;
  for (const int v : out.disk)
    for (const int* c = m.vertex_corners_begin(v); c < m.vertex_corners_end(v); ++c) {
      const int f = m.corner_face(*c);
      if (face_slot[f] >= 0) continue;
      face_slot[f] = static_cast<int>(images.size());
      out.faces.push_back(f);
      ImageFace img{f, false, true};
      const int b = m.face_begin(f), n = m.face_size(f);
      corner2.resize(n);
      for (int k = 0; k < n && img.has_image; ++k) {
        const int s = slot[m.corner_vertex(b + k)];
        if (s < 0) img.has_image = false;
        else corner2[k] = p[s];
      }
      if (img.has_image) {
        const double sign = (m.is_flipped(f) != pc.mirrored) ? -1.0 : 1.0;
        const double area = sign * signed_area2(n, [&](int k) { return corner2[k]; });
        img.folded = !(area > 0.0);
        img.tri_begin = static_cast<int>(tris.size());
        if (n == 3) {
          tris.insert(tris.end(), {0, 1, 2});
        } else if (!img.folded) {
          // A polygon is split only here, in its 2D image, counter-clockwise.
          if (sign < 0.0) std::reverse(corner2.begin(), corner2.end());
          const size_t first = tris.size();
          ear_clip(corner2, tris);
          if (sign < 0.0)
            for (size_t t = first; t < tris.size(); ++t) tris[t] = n - 1 - tris[t];
        }
        img.tri_count = (static_cast<int>(tris.size()) - img.tri_begin) / 3;
      }
      images.push_back(img);
    }

  // === Which disk vertices may move
  enum Status : char { kFixed, kFolded, kFree };
  std::vector<char> status(nr, kFixed);
  for (const int v : out.disk) {
    const int k = slot[v];
    bool fixed = (restricted && !allowed[v]) || is_mesh_boundary(m, v);
    bool folded = false;
    for (const int* c = m.vertex_corners_begin(v); c < m.vertex_corners_end(v) && !fixed; ++c) {
      const ImageFace& img = images[face_slot[m.corner_face(*c)]];
      if (!img.has_image) fixed = true;
      folded = folded || img.folded;
      for (const int w : {m.next_corner(*c), m.prev_corner(*c)}) {
        const int s = slot[m.corner_vertex(w)];
        if (s < 0 || !in_disk[s]) fixed = true;  // on the disk's boundary
      }
    }
    status[k] = fixed ? kFixed : folded ? kFolded : kFree;
    if (fixed) ++out.fixed;
    else if (folded) ++out.foldovers;
  }
  // The faces measured: those with a vertex that was free to move.
  for (const int f : out.faces) {
    bool movable = false;
    for (int c = m.face_begin(f); c < m.face_end(f) && !movable; ++c) {
      const int s = slot[m.corner_vertex(c)];
      movable = s >= 0 && in_disk[s] && status[s] != kFixed;
    }
    if (movable) out.measured.push_back(f);
  }

  // Neighbours of the free vertices: their fan is one closed, consistently
  // oriented node, so each corner's next vertex (internal orientation) is one
  // neighbour, each once.
  std::vector<int> free_slots, nbr_offsets{0}, nbrs;
  for (const int v : out.disk) {
    if (status[slot[v]] != kFree) continue;
    free_slots.push_back(slot[v]);
    for (const int* c = m.node_corners_begin(v); c < m.node_corners_end(v); ++c) {
      const bool flip = m.is_flipped(m.corner_face(*c));
      nbrs.push_back(slot[m.corner_vertex(flip ? m.prev_corner(*c) : m.next_corner(*c))]);
    }
    nbr_offsets.push_back(static_cast<int>(nbrs.size()));
  }

  // === Eq. 16, Jacobi steps: p_i += beta * (mean of neighbours - p_i)
  std::vector<glm::dvec2> q = p, next = p;
  for (int it = 0; it < o.iterations; ++it) {
    for (size_t i = 0; i < free_slots.size(); ++i) {
      glm::dvec2 sum(0.0);
      for (int j = nbr_offsets[i]; j < nbr_offsets[i + 1]; ++j) sum += q[nbrs[j]];
      const int k = free_slots[i];
      next[k] = q[k] + o.beta * (sum / static_cast<double>(nbr_offsets[i + 1] - nbr_offsets[i]) - q[k]);
    }
    for (const int k : free_slots) q[k] = next[k];
  }

  // === Eq. 17: locate each new point among the faces' images and interpolate the
  // face's 3D corners. The search walks out from the vertex's own faces ring by ring
  // and takes the first ring that holds the point: where the disk's image overlaps
  // itself (a thin part, wrapped round by the disk), a face far away on the surface
  // may hold the same 2D point, and the vertex must not jump there.
  constexpr double kInside = -1e-12;  // barycentric slack: points on a shared edge count for both faces
  constexpr int kMaxRings = 6;
  std::vector<int> seen(images.size(), -1), ring, next_ring;
  for (const int k : free_slots) {
    const int v = pc.vertices[k];
    const glm::dvec2 x = q[k];
    bool in_folded = false;
    double best_margin = -kInfinity;
    int best_face = -1;
    int best_corner[3] = {0, 0, 0};
    double best_w[3] = {0, 0, 0};
    ring.clear();
    for (const int* c = m.vertex_corners_begin(v); c < m.vertex_corners_end(v); ++c) {
      const int i = face_slot[m.corner_face(*c)];
      if (i >= 0 && seen[i] != k) seen[i] = k, ring.push_back(i);
    }
    for (int r = 0; r < kMaxRings && best_face < 0 && !ring.empty(); ++r) {
      for (const int i : ring) {
        const ImageFace& img = images[i];
        if (!img.has_image) continue;
        const int b = m.face_begin(img.face), n = m.face_size(img.face);
        auto at = [&](int corner) { return p[slot[m.corner_vertex(b + corner)]]; };
        if (img.folded) {
          // Inside a folded image (either winding) and no unfolded one, the inverse
          // map has no value there: stay. Where an unfolded face of the same ring holds
          // the point too, that face's 3D triangle is used.
          for (int t = 1; t + 1 < n && !in_folded; ++t) {
            double w[3];
            in_folded = barycentric(x, at(0), at(t), at(t + 1), w) && std::min({w[0], w[1], w[2]}) >= kInside;
          }
          continue;
        }
        for (int t = 0; t < img.tri_count; ++t) {
          const int* tc = &tris[img.tri_begin + 3 * t];
          double w[3];
          if (!barycentric(x, at(tc[0]), at(tc[1]), at(tc[2]), w)) continue;
          const double margin = std::min({w[0], w[1], w[2]});
          if (margin >= kInside && margin > best_margin) {
            best_margin = margin;
            best_face = img.face;
            for (int j = 0; j < 3; ++j) best_corner[j] = b + tc[j], best_w[j] = w[j];
          }
        }
      }
      if (best_face >= 0 || in_folded) break;
      // The next ring: faces at the vertices of this one (those with an image).
      next_ring.clear();
      for (const int i : ring)
        for (int c = m.face_begin(images[i].face); c < m.face_end(images[i].face); ++c) {
          const int u = m.corner_vertex(c);
          for (const int* e = m.vertex_corners_begin(u); e < m.vertex_corners_end(u); ++e) {
            const int j = face_slot[m.corner_face(*e)];
            if (j >= 0 && seen[j] != k) seen[j] = k, next_ring.push_back(j);
          }
        }
      std::swap(ring, next_ring);
    }
    if (best_face < 0) {
      ++(in_folded ? out.foldovers : out.outside);
      continue;
    }
    // Clamp the slack away so that the point is a convex combination of the corners.
    double w[3];
    double total = 0.0;
    for (int j = 0; j < 3; ++j) total += (w[j] = std::max(best_w[j], 0.0));
    glm::dvec3 pos(0.0);
    for (int j = 0; j < 3; ++j) pos += (w[j] / total) * m.position(m.corner_vertex(best_corner[j]));
    out.moved.push_back(v);
    out.positions.push_back(pos);
    out.sampled_face.push_back(best_face);
  }

  for (const int v : pc.vertices) slot[v] = -1;
  for (const int f : out.faces) face_slot[f] = -1;
  return out;
}

// The source on the region copy (local vertex and face numbers).
Source map_source(const Source& s, const std::vector<int>& vertex_map, const std::vector<int>& face_map) {
  Source out = s;
  auto vm = [&](int v) { return v >= 0 ? vertex_map[v] : -1; };
  out.vertex = vm(s.vertex);
  out.edge_a = vm(s.edge_a);
  out.edge_b = vm(s.edge_b);
  out.face = s.face >= 0 ? face_map[s.face] : -1;
  return out;
}

}  // namespace

// === Quality
double triangle_min_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  return std::min({corner_angle(a, b, c), corner_angle(b, c, a), corner_angle(c, a, b)});
}

double triangle_radius_ratio(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  // r_in = 2A / (la + lb + lc), r_out = la lb lc / (4A): 2 r_in / r_out = 16 A^2 / (perimeter * la lb lc).
  const double la = glm::length(b - c), lb = glm::length(c - a), lc = glm::length(a - b);
  const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
  const double denominator = (la + lb + lc) * la * lb * lc;
  return denominator > 0.0 ? std::min(1.0, 16.0 * area * area / denominator) : 0.0;
}

double polygon_angle_deviation(const Mesh& mesh, int f) {
  const int b = mesh.face_begin(f), n = mesh.face_size(f);
  const double regular = (n - 2) * 180.0 / n;
  auto pos = [&](int k) -> const glm::dvec3& { return mesh.position(mesh.corner_vertex(b + (k + n) % n)); };
  double worst = 0.0;
  for (int k = 0; k < n; ++k) worst = std::max(worst, std::abs(corner_angle(pos(k), pos(k - 1), pos(k + 1)) - regular));
  return worst;
}

FaceQuality face_quality(const Mesh& mesh, const std::vector<int>& faces, const std::vector<int>& moved,
                         const std::vector<glm::dvec3>& moved_positions) {
  if (moved.size() != moved_positions.size())
    throw InvalidInput("face_quality: " + std::to_string(moved.size()) + " moved vertices but " +
                       std::to_string(moved_positions.size()) + " positions");
  // Positions with the moved vertices substituted: sorted pairs, looked up per corner.
  std::vector<std::pair<int, glm::dvec3>> override_at;
  for (size_t k = 0; k < moved.size(); ++k) {
    if (moved[k] < 0 || moved[k] >= mesh.n_vertices())
      throw InvalidInput("face_quality: vertex " + std::to_string(moved[k]) + " is out of range");
    override_at.emplace_back(moved[k], moved_positions[k]);
  }
  std::stable_sort(override_at.begin(), override_at.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  auto pos = [&](int v) -> glm::dvec3 {
    const auto it = std::upper_bound(override_at.begin(), override_at.end(), v,
                                     [](int value, const auto& e) { return value < e.first; });
    return it != override_at.begin() && (it - 1)->first == v ? (it - 1)->second : mesh.position(v);
  };
  FaceQuality q;
  double sum_angle = 0.0, sum_ratio = 0.0;
  std::vector<glm::dvec3> corners;
  for (const int f : faces) {
    if (f < 0 || f >= mesh.n_faces())
      throw InvalidInput("face_quality: face " + std::to_string(f) + " is out of range");
    const int n = mesh.face_size(f);
    corners.resize(n);
    for (int k = 0; k < n; ++k) corners[k] = pos(mesh.corner_vertex(mesh.face_begin(f) + k));
    double smallest = 180.0, deviation = 0.0;
    const double regular = (n - 2) * 180.0 / n;
    for (int k = 0; k < n; ++k) {
      const double a = corner_angle(corners[k], corners[(k + n - 1) % n], corners[(k + 1) % n]);
      smallest = std::min(smallest, a);
      deviation = std::max(deviation, std::abs(a - regular));
    }
    ++q.faces;
    sum_angle += smallest;
    q.min_angle = std::min(q.min_angle, smallest);
    q.max_angle_deviation = std::max(q.max_angle_deviation, deviation);
    if (n == 3) {
      const double ratio = triangle_radius_ratio(corners[0], corners[1], corners[2]);
      ++q.triangles;
      sum_ratio += ratio;
      q.min_radius_ratio = std::min(q.min_radius_ratio, ratio);
    }
  }
  if (q.faces > 0) q.mean_min_angle = sum_angle / q.faces;
  if (q.triangles > 0) q.mean_radius_ratio = sum_ratio / q.triangles;
  return q;
}

// === Resampling
RelaxSolver::RelaxSolver(const Mesh& mesh)
    : mesh_(mesh),
      polar_(mesh),
      vertex_slot_(mesh.n_vertices(), -1),
      face_slot_(mesh.n_faces(), -1),
      movable_mark_(mesh.n_vertices(), 0) {}

RelaxResult RelaxSolver::compute(const Source& source, const RelaxOptions& options) {
  validate(mesh_, options);
  const Mesh& m = mesh_;
  // Only the listed vertices may move: marked for this query, unmarked after it.
  for (const int v : options.movable) movable_mark_[v] = 1;
  PassOutput first;
  try {
    first = run_pass(m, polar_, source, options, movable_mark_, !options.movable.empty(), vertex_slot_, face_slot_);
  } catch (...) {
    for (const int v : options.movable) movable_mark_[v] = 0;
    throw;
  }

  RelaxResult result;
  RelaxStats& st = result.stats;
  st.disk = static_cast<int>(first.disk.size());
  st.fixed = first.fixed;
  st.foldovers = first.foldovers;
  st.outside = first.outside;
  const std::vector<int> faces = first.measured;

  if (options.passes == 1) {
    // Sorted by vertex (the disk is in vertex order already).
    result.vertices = std::move(first.moved);
    result.positions = std::move(first.positions);
    for (size_t k = 0; k < result.vertices.size(); ++k) {
      const glm::dvec3& x = result.positions[k];
      const double d = glm::length(x - closest_point_on_face(m, first.sampled_face[k], x));
      st.max_surface_distance = std::max(st.max_surface_distance, d);
      st.mean_surface_distance += d;
    }
  } else {
    // === Later passes on a copy of the region: the faces at every reached vertex.
    std::vector<int> region_faces;
    for (const int v : first.reached)
      for (const int* c = m.vertex_corners_begin(v); c < m.vertex_corners_end(v); ++c)
        region_faces.push_back(m.corner_face(*c));
    std::sort(region_faces.begin(), region_faces.end());
    region_faces.erase(std::unique(region_faces.begin(), region_faces.end()), region_faces.end());
    std::vector<int> vertex_map(m.n_vertices(), -1), face_map(m.n_faces(), -1), local_vertex;
    std::vector<int> offsets{0}, corners;
    for (const int f : region_faces) {
      face_map[f] = static_cast<int>(offsets.size()) - 1;
      for (int c = m.face_begin(f); c < m.face_end(f); ++c) {
        const int v = m.corner_vertex(c);
        if (vertex_map[v] < 0) {
          vertex_map[v] = static_cast<int>(local_vertex.size());
          local_vertex.push_back(v);
        }
        corners.push_back(vertex_map[v]);
      }
      offsets.push_back(static_cast<int>(corners.size()));
    }
    std::vector<glm::dvec3> original(local_vertex.size());
    for (size_t k = 0; k < local_vertex.size(); ++k) original[k] = m.position(local_vertex[k]);
    const Mesh reference(original, offsets, corners);
    const SurfaceLocator reference_locator(reference);
    Mesh region(original, offsets, corners);
    // Vertices fixed on the whole mesh stay fixed on the copy (its outline is new boundary anyway).
    std::vector<char> local_allowed(local_vertex.size(), 0), moved_ever(local_vertex.size(), 0);
    for (size_t k = 0; k < local_vertex.size(); ++k) {
      const int v = local_vertex[k];
      local_allowed[k] = (options.movable.empty() || movable_mark_[v]) && !is_mesh_boundary(m, v);
    }
    std::vector<int> moved_local;
    for (const int v : first.moved) moved_local.push_back(vertex_map[v]), moved_ever[vertex_map[v]] = 1;
    region.update_positions(moved_local, first.positions);

    GeodesicPolarSolver local_polar(region);
    std::vector<int> local_slot(region.n_vertices(), -1), local_face_slot(region.n_faces(), -1);
    const Source local_source = map_source(source, vertex_map, face_map);
    for (int pass = 1; pass < options.passes; ++pass) {
      Source s = local_source;
      if (s.kind == Source::Kind::Face) s.point = closest_point_on_face(region, s.face, s.point);
      PassOutput out = run_pass(region, local_polar, s, options, local_allowed, true, local_slot, local_face_slot);
      if (options.reproject == Reproject::Original)
        for (glm::dvec3& x : out.positions) x = reference_locator.nearest(x).point;
      for (const int v : out.moved) moved_ever[v] = 1;
      region.update_positions(out.moved, out.positions);
      st.fixed = out.fixed;
      st.foldovers = out.foldovers;
      st.outside = out.outside;
    }
    for (size_t k = 0; k < local_vertex.size(); ++k) {
      if (!moved_ever[k]) continue;
      result.vertices.push_back(local_vertex[k]);
      result.positions.push_back(region.position(static_cast<int>(k)));
    }
    std::vector<size_t> order(result.vertices.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return result.vertices[a] < result.vertices[b]; });
    std::vector<int> vs;
    std::vector<glm::dvec3> ps;
    for (const size_t k : order) vs.push_back(result.vertices[k]), ps.push_back(result.positions[k]);
    result.vertices = std::move(vs);
    result.positions = std::move(ps);
    for (const glm::dvec3& x : result.positions) {
      const double d = reference_locator.nearest(x).distance;
      st.max_surface_distance = std::max(st.max_surface_distance, d);
      st.mean_surface_distance += d;
    }
  }
  for (const int v : options.movable) movable_mark_[v] = 0;
  st.moved = static_cast<int>(result.vertices.size());
  st.kept = std::max(0, st.disk - st.moved);
  if (st.moved > 0) st.mean_surface_distance /= st.moved;
  if (options.measure_quality) {
    st.before = face_quality(m, faces);
    st.after = face_quality(m, faces, result.vertices, result.positions);
  }
  return result;
}

RelaxResult relax(const Mesh& mesh, const Source& source, const RelaxOptions& options) {
  RelaxSolver solver(mesh);
  return solver.compute(source, options);
}

}  // namespace dgpc
