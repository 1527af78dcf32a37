#include "local_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "dgpc/errors.h"
#include "polygon.h"

namespace dgpc::detail {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
// A direction whose tangential part is below this fraction of its length is
// treated as parallel to the normal. Relative, so scale does not matter.
constexpr double kParallelTolerance = 1e-9;
// How far a face point may sit off its face's plane, relative to the face's size
// (beyond the polygon's own non-planarity) before it is refused.
constexpr double kOffFaceTolerance = 1e-4;

using glm::dvec3;

dvec3 safe_normalize(const dvec3& v) {
  const double len = glm::length(v);
  return len > 0.0 ? v / len : dvec3(0.0);
}

// Any unit vector perpendicular to unit vector `a`.
dvec3 any_perpendicular(const dvec3& a) {
  const dvec3 helper = std::abs(a.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  return glm::normalize(glm::cross(a, helper));
}

// Signed angle from a to b about unit normal n, in (-pi, pi]; atan2, never acos.
double signed_angle(const dvec3& a, const dvec3& b, const dvec3& n) {
  return std::atan2(glm::dot(glm::cross(a, b), n), glm::dot(a, b));
}

// Tangential part of `d` about unit normal `n`, normalised.
// \throws InvalidInput if `d` is (nearly) parallel to `n`.
dvec3 tangent_direction(const dvec3& d_in, const dvec3& n) {
  // Scaled by its largest component first, so that no length overflows (or underflows).
  const dvec3 d = d_in / std::max({std::abs(d_in.x), std::abs(d_in.y), std::abs(d_in.z)});
  const dvec3 t = d - glm::dot(d, n) * n;
  const double len = glm::length(t);
  if (!(len > kParallelTolerance * glm::length(d)))
    throw InvalidInput("direction is parallel to the surface normal at the source");
  return t / len;
}

Frame make_frame(const dvec3& e1, const dvec3& internal_normal, bool mirror) {
  Frame frame;
  frame.normal = mirror ? -internal_normal : internal_normal;
  frame.e1 = e1;
  frame.e2 = glm::cross(frame.normal, e1);
  return frame;
}

int oriented_next(const Mesh& mesh, int c) {
  return mesh.is_flipped(mesh.corner_face(c)) ? mesh.prev_corner(c) : mesh.next_corner(c);
}

int oriented_prev(const Mesh& mesh, int c) {
  return mesh.is_flipped(mesh.corner_face(c)) ? mesh.next_corner(c) : mesh.prev_corner(c);
}

// === Vertex source: the polar map of [WW94], angles scaled by 2*pi / sum.
// The node of vertex v on the side of `face_hint` (its fan holding that face), or
// node v, the fan of v's lowest-index face. They differ only at split vertices.
int vertex_node(const Mesh& mesh, int v, int face_hint) {
  if (face_hint >= 0 && face_hint < mesh.n_faces())
    for (int c = mesh.face_begin(face_hint); c < mesh.face_end(face_hint); ++c)
      if (mesh.corner_vertex(c) == v) return mesh.corner_node(c);
  return v;
}

// One sector of the source's fan: a face, the run of its corners at the source's
// position (one corner, unless an edge there has zero length), and the face's
// corners just after and just before the run in internal orientation.
struct Sector {
  int run;        // first corner of the run, in internal order
  int run_size;
  int first, last;
};

// The corner at c's vertex in the face across the edge between corners c and d
// (adjacent in their face), or -1 on a boundary or cut.
int across_edge(const Mesh& mesh, int c, int d) {
  const int t = mesh.edge_twin(mesh.next_corner(c) == d ? c : d);
  if (t < 0) return -1;
  return mesh.corner_vertex(t) == mesh.corner_vertex(c) ? t : mesh.next_corner(t);
}

// The sectors around node `node` at position s. Normally one per fan corner. A
// zero-length edge at the source joins its coincident neighbour's faces into the
// walk, as the one point they are: a run of coincident corners counts as one
// corner, and the walk crosses from face to face through the run's outer edges.
std::vector<Sector> source_sectors(const Mesh& mesh, int node, const dvec3& s, bool& closed) {
  const int* fan = mesh.node_corners_begin(node);
  const int m = mesh.node_degree(node);
  closed = !mesh.node_is_boundary(node);
  auto at_source = [&](int c) { return mesh.internal_position(mesh.corner_vertex(c)) == s; };
  std::vector<Sector> sectors;
  bool degenerate = false;
  for (int t = 0; t < m; ++t) {
    sectors.push_back({fan[t], 1, oriented_next(mesh, fan[t]), oriented_prev(mesh, fan[t])});
    degenerate = degenerate || at_source(sectors.back().first) || at_source(sectors.back().last);
  }
  if (!degenerate) return sectors;

  auto sector_of = [&](int c) {
    Sector q{c, 1, c, c};
    const int size = mesh.face_size(mesh.corner_face(c));
    while (q.run_size < size && at_source(oriented_prev(mesh, q.run))) q.run = oriented_prev(mesh, q.run), ++q.run_size;
    q.last = oriented_prev(mesh, q.run);
    int end = c;
    while (q.run_size < size && at_source(oriented_next(mesh, end))) end = oriented_next(mesh, end), ++q.run_size;
    q.first = oriented_next(mesh, end);
    return q;
  };
  auto run_end = [&](const Sector& q) {
    int e = q.run;
    for (int k = 1; k < q.run_size; ++k) e = oriented_next(mesh, e);
    return e;
  };
  const int limit = 4 * mesh.n_corners() + 4;  // only corrupt adjacency could loop longer
  // Rewind clockwise (across the edge from the run's end to `first`) to the start of an open walk.
  Sector start = sector_of(fan[0]);
  const int origin = start.run;
  closed = false;
  for (int steps = 0; steps < limit; ++steps) {
    const int c = across_edge(mesh, run_end(start), start.first);
    if (c < 0) break;
    const Sector q = sector_of(c);
    if (q.run == origin) {
      closed = true;
      break;
    }
    start = q;
  }
  sectors.assign(1, start);
  for (int steps = 0; steps < limit; ++steps) {
    const Sector& q = sectors.back();
    if (q.run_size >= mesh.face_size(mesh.corner_face(q.run))) break;
    const int c = across_edge(mesh, q.run, q.last);
    if (c < 0) break;
    const Sector next = sector_of(c);
    if (next.run == start.run) break;
    sectors.push_back(next);
  }
  // A face entirely at the source has no angle: drop it.
  sectors.erase(std::remove_if(sectors.begin(), sectors.end(),
                               [&](const Sector& q) { return q.run_size >= mesh.face_size(mesh.corner_face(q.run)); }),
                sectors.end());
  return sectors;
}

LocalMap vertex_map(const Mesh& mesh, int v, const GeodesicPolarOptions& options, int face_hint = -1) {
  LocalMap map;
  const int node = vertex_node(mesh, v, face_hint);
  map.resolved = Source::at_vertex(v, face_hint);
  map.frozen_source = node;
  map.seeds.push_back({node, 0.0, 0.0});
  const dvec3 s = mesh.internal_position(v);
  if (mesh.node_degree(node) == 0) return map;  // isolated vertex: only the source itself is reached
  bool closed = true;
  const std::vector<Sector> sectors = source_sectors(mesh, node, s, closed);
  const int m = static_cast<int>(sectors.size());
  if (m == 0) return map;  // every face at the source has zero size

  // Corner angles and normals of the fan's faces, in internal orientation.
  std::vector<double> corner_angle(m);
  std::vector<dvec3> face_unit_normal(m);
  double angle_sum = 0.0;
  dvec3 vertex_normal(0.0);
  for (int t = 0; t < m; ++t) {
    face_unit_normal[t] = safe_normalize(mesh.internal_face_normal(mesh.corner_face(sectors[t].run)));
    const dvec3 a = mesh.internal_position(mesh.corner_vertex(sectors[t].first)) - s;
    const dvec3 b = mesh.internal_position(mesh.corner_vertex(sectors[t].last)) - s;
    corner_angle[t] = wrap_angle(signed_angle(a, b, face_unit_normal[t]));
    angle_sum += corner_angle[t];
    vertex_normal += corner_angle[t] * face_unit_normal[t];
  }
  double scale = 1.0;
  if (angle_sum > 0.0 && (closed || angle_sum > kTwoPi)) scale = kTwoPi / angle_sum;

  // Polar angle where each sector starts; sector t spans scale * corner_angle[t].
  std::vector<double> sector_start(m + 1, 0.0);
  for (int t = 0; t < m; ++t) sector_start[t + 1] = sector_start[t] + scale * corner_angle[t];

  for (int t = 0; t < m; ++t) {
    const Sector& q = sectors[t];
    const dvec3 a = mesh.internal_position(mesh.corner_vertex(q.first)) - s;
    const int f = mesh.corner_face(q.run);
    const int count = mesh.face_size(f) - q.run_size;  // corners outside the run
    // A non-convex face: only the corners the source sees inside it (from any
    // corner of the run). The others are reached around its reflex corners by
    // the propagation.
    const FaceSplit* split = mesh.face_split(f);
    std::vector<char> seen;
    if (split) {
      int r = q.run;
      for (int k = 0; k < q.run_size; ++k, r = oriented_next(mesh, r)) {
        const std::vector<char> from = split_seen_from(*split, r - mesh.face_begin(f));
        if (seen.empty()) seen = from;
        else for (size_t i = 0; i < seen.size(); ++i) seen[i] = seen[i] || from[i];
      }
    }
    int w = q.first;
    for (int step = 1; step <= count; ++step, w = oriented_next(mesh, w)) {
      if (split && !seen[w - mesh.face_begin(f)]) continue;
      const dvec3 p = mesh.internal_position(mesh.corner_vertex(w)) - s;
      double fraction = 0.0;
      if (step == count) {
        fraction = 1.0;
      } else if (step > 1 && corner_angle[t] > 0.0) {
        // Inner polygon vertex: its share of the corner angle, in the face's plane.
        fraction = std::clamp(wrap_angle(signed_angle(a, p, face_unit_normal[t])) / corner_angle[t], 0.0, 1.0);
      }
      map.seeds.push_back({mesh.corner_node(w), glm::length(p),
                           sector_start[t] + scale * corner_angle[t] * fraction});
    }
    // Coincident corners of the run (zero-length edges) sit at the source itself.
    int r = q.run;
    for (int k = 0; k < q.run_size; ++k, r = oriented_next(mesh, r))
      if (mesh.corner_node(r) != node) map.seeds.push_back({mesh.corner_node(r), 0.0, sector_start[t]});
  }

  // Base direction. The default is the vertex after v in v's lowest-index face
  // (of this fan), in the caller's order; that face also fixes the caller's orientation.
  // With a zero-length edge there, the first face of that order whose sector
  // exists, its first vertex after v (and the run) in the caller's order.
  auto sector_with = [&](int c) {
    for (int t = 0; t < m; ++t) {
      int r = sectors[t].run;
      for (int k = 0; k < sectors[t].run_size; ++k, r = oriented_next(mesh, r))
        if (r == c) return t;
    }
    return -1;
  };
  int ref_corner = -1, ref_sector = -1;
  for (const int* it = mesh.vertex_corners_begin(v); it < mesh.vertex_corners_end(v) && ref_sector < 0; ++it)
    if (mesh.corner_node(*it) == node) {
      ref_corner = *it;
      ref_sector = sector_with(*it);
    }
  if (ref_sector < 0) {  // v's own faces all have zero size here: the walk's first sector
    ref_sector = 0;
    ref_corner = sectors[0].run;
  }
  const bool ref_flipped = mesh.is_flipped(mesh.corner_face(ref_corner));
  map.mirror = ref_flipped;
  const dvec3 normal = glm::length(vertex_normal) > 0.0 ? glm::normalize(vertex_normal) : dvec3(0, 0, 1);

  double theta0 = 0.0;
  dvec3 e1;
  if (!options.direction) {
    // In internal order the caller's "next" is the sector's end when the face is flipped.
    theta0 = ref_flipped ? sector_start[ref_sector + 1] : sector_start[ref_sector];
    const int ref_next = ref_flipped ? sectors[ref_sector].last : sectors[ref_sector].first;
    const dvec3 ref = mesh.internal_position(mesh.corner_vertex(ref_next)) - s;
    const dvec3 t = ref - glm::dot(ref, normal) * normal;
    e1 = glm::length(t) > 0.0 ? glm::normalize(t) : any_perpendicular(normal);
  } else {
    e1 = tangent_direction(*options.direction, normal);
    const dvec3 e2 = glm::cross(normal, e1);
    // Rays along the fan's edges with their polar angles; the direction's polar
    // angle interpolates within the sector (or boundary gap) that contains it.
    std::vector<double> ray_psi, ray_theta;
    for (int t = 0; t < m; ++t) {
      const dvec3 a = mesh.internal_position(mesh.corner_vertex(sectors[t].first)) - s;
      ray_psi.push_back(std::atan2(glm::dot(a, e2), glm::dot(a, e1)));
      ray_theta.push_back(sector_start[t]);
    }
    if (!closed) {
      const dvec3 a = mesh.internal_position(mesh.corner_vertex(sectors[m - 1].last)) - s;
      ray_psi.push_back(std::atan2(glm::dot(a, e2), glm::dot(a, e1)));
      ray_theta.push_back(sector_start[m]);
    }
    const int rays = static_cast<int>(ray_psi.size());
    bool found = false;
    double best_gap = kInfinity;
    for (int r = 0; r < rays && !found; ++r) {
      const int q = (r + 1) % rays;
      const double theta_a = ray_theta[r];
      const double theta_b = q == 0 ? kTwoPi : ray_theta[q];
      const double span = wrap_angle(ray_psi[q] - ray_psi[r]);
      const double offset = wrap_angle(-ray_psi[r]);
      if (offset <= span) {
        theta0 = theta_a + (span > 0.0 ? offset / span : 0.0) * (theta_b - theta_a);
        found = true;
      }
      const double gap = std::abs(std::remainder(ray_psi[r], kTwoPi));
      if (!found && gap < best_gap) {
        best_gap = gap;
        theta0 = theta_a;
      }
    }
  }
  for (Seed& seed : map.seeds)
    if (seed.node != node) seed.theta = wrap_angle(seed.theta - theta0);
  map.frame = make_frame(e1, normal, ref_flipped);
  return map;
}

// Corners holding the undirected edge {a, b}: the corner whose edge to its next corner is {a, b}.
std::vector<int> edge_corners(const Mesh& mesh, int a, int b) {
  std::vector<int> reps;
  for (const int* it = mesh.vertex_corners_begin(a); it < mesh.vertex_corners_end(a); ++it) {
    const int c = *it;
    if (mesh.corner_vertex(mesh.next_corner(c)) == b) reps.push_back(c);
    if (mesh.corner_vertex(mesh.prev_corner(c)) == b) reps.push_back(mesh.prev_corner(c));
  }
  std::sort(reps.begin(), reps.end());
  return reps;
}

// === Edge source: the isometric hinge map of the one or two faces on the edge.
LocalMap edge_map(const Mesh& mesh, int a, int b, double t, const GeodesicPolarOptions& options, int face_hint = -1) {
  const int n = mesh.n_vertices();
  if (a < 0 || a >= n || b < 0 || b >= n)
    throw InvalidInput("edge source (" + std::to_string(a) + ", " + std::to_string(b) +
                       ") names a vertex out of range for " + std::to_string(n) + " vertices");
  if (!(t >= 0.0 && t <= 1.0))
    throw InvalidInput("edge source parameter t = " + number_text(t) + " is outside [0, 1]");
  const std::vector<int> reps = edge_corners(mesh, a, b);
  if (a == b || reps.empty())
    throw InvalidInput("vertices " + std::to_string(a) + " and " + std::to_string(b) + " share no edge");
  if (t <= options.snap_tolerance) return vertex_map(mesh, a, options, face_hint);
  if (t >= 1.0 - options.snap_tolerance) return vertex_map(mesh, b, options, face_hint);

  const dvec3 pa = mesh.internal_position(a), pb = mesh.internal_position(b);
  const double length = glm::length(pb - pa);
  if (!(length > 0.0)) return vertex_map(mesh, a, options, face_hint);  // coincident endpoints: a vertex

  LocalMap map;
  map.resolved = Source::on_edge(a, b, t, face_hint);
  // The hinted face's side of the edge, else the lowest-index face on it.
  const auto hinted = std::find_if(reps.begin(), reps.end(), [&](int c) { return mesh.corner_face(c) == face_hint; });
  const int picked = hinted != reps.end() ? *hinted : reps.front();
  // A dropped duplicate face joins no edge: its kept copy's corner on the edge
  // holds the hinge (same internal orientation); the picked face's own
  // orientation still fixes the caller's.
  int ref = picked;
  if (const int kept = mesh.duplicate_of(mesh.corner_face(picked)); kept >= 0)
    for (const int c : reps)
      if (mesh.corner_face(c) == kept) ref = c;
  std::vector<int> hinge{ref};
  if (mesh.edge_twin(ref) >= 0) hinge.push_back(mesh.edge_twin(ref));

  const dvec3 e1 = (pb - pa) / length;
  dvec3 normal(0.0);
  dvec3 first_side(0.0);
  for (const int rep : hinge) {
    const int f = mesh.corner_face(rep);
    const dvec3 nf = safe_normalize(mesh.internal_face_normal(f));
    normal += nf;
    // With e2 = n x e1, the face that runs a->b internally lies at +y, its twin at -y.
    dvec3 e2 = safe_normalize(glm::cross(nf, e1));
    if (glm::length(e2) == 0.0) e2 = first_side == dvec3(0.0) ? any_perpendicular(e1) : -first_side;
    if (first_side == dvec3(0.0)) first_side = e2;
    // A non-convex face: only the corners the point sees inside it (the rest
    // are reached around its reflex corners).
    const FaceSplit* split = mesh.face_split(f);
    std::vector<glm::dvec2> flat;
    glm::dvec2 at(0.0);
    if (split) {
      const PolygonFrame plane = polygon_frame_ccw(mesh, f);
      flat = flat_corners(mesh, f, plane);
      at = plane.flat(pa + t * (pb - pa));
    }
    for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c) {
      const int k = c - mesh.face_begin(f);
      if (split && c != rep && c != mesh.next_corner(rep) && !polygon_sees(flat, at, -1, rep - mesh.face_begin(f), k))
        continue;
      const dvec3 d = mesh.internal_position(mesh.corner_vertex(c)) - pa;
      const double x = glm::dot(d, e1) - t * length, y = glm::dot(d, e2);
      // r in space, not in the face's plane: a non-planar face's vertices lie off
      // that plane, and no path to them is shorter than the straight line.
      map.seeds.push_back({mesh.corner_node(c), glm::length(d - t * (pb - pa)), wrap_angle(std::atan2(y, x))});
    }
  }
  normal = glm::length(normal) > 0.0 ? glm::normalize(normal) : any_perpendicular(e1);
  map.mirror = mesh.is_flipped(mesh.corner_face(picked));
  dvec3 frame_e1 = e1;
  if (options.direction) {
    frame_e1 = tangent_direction(*options.direction, normal);
    const double theta0 = std::atan2(glm::dot(frame_e1, glm::cross(normal, e1)), glm::dot(frame_e1, e1));
    for (Seed& seed : map.seeds) seed.theta = wrap_angle(seed.theta - theta0);
  }
  map.frame = make_frame(frame_e1, normal, map.mirror);
  return map;
}

// === Face source: the face mapped isometrically (best-fit plane for non-planar polygons).
LocalMap face_map(const Mesh& mesh, int f, const dvec3& point_in, const GeodesicPolarOptions& options) {
  if (f < 0 || f >= mesh.n_faces())
    throw InvalidInput("face source " + std::to_string(f) + " is out of range for " +
                       std::to_string(mesh.n_faces()) + " faces");
  if (!(std::isfinite(point_in.x) && std::isfinite(point_in.y) && std::isfinite(point_in.z)))
    throw InvalidInput("face source point is not finite");
  const dvec3 point = point_in * mesh.scale();  // internal units (exact: a power of two)
  const int begin = mesh.face_begin(f), size = mesh.face_size(f);
  auto pos = [&](int k) { return mesh.internal_position(mesh.corner_vertex(begin + k)); };
  const dvec3 o = pos(0);

  double diameter = 0.0;
  for (int k = 0; k < size; ++k) diameter = std::max(diameter, glm::length(pos(k) - o));
  const PolygonFrame plane = polygon_frame(mesh, f, true);
  if (plane.degenerate() || diameter == 0.0) {
    // Zero-area face: no plane to map into. The nearest vertex is the only sound base point.
    int best = 0;
    for (int k = 1; k < size; ++k)
      if (glm::length(pos(k) - point) < glm::length(pos(best) - point)) best = k;
    return vertex_map(mesh, mesh.corner_vertex(begin + best), options, f);
  }
  const dvec3 normal = plane.normal, e1 = plane.e1, e2 = plane.e2;
  double planarity = 0.0;
  for (int k = 0; k < size; ++k) planarity = std::max(planarity, std::abs(glm::dot(pos(k) - o, normal)));
  const double height = std::abs(glm::dot(point - o, normal));
  if (height > planarity + kOffFaceTolerance * diameter)
    throw InvalidInput("face source point is " + number_text(height / mesh.scale()) + " away from the plane of face " +
                       std::to_string(f));
  const glm::dvec2 p = plane.flat(point);

  // Snap to a vertex, then to an edge, within a tolerance relative to the local edge length.
  const Source snapped = snap_face_point(mesh, f, plane.lift(p) / mesh.scale(), options.snap_tolerance);
  if (snapped.kind == Source::Kind::Vertex) return vertex_map(mesh, snapped.vertex, options, f);
  if (snapped.kind == Source::Kind::Edge) return edge_map(mesh, snapped.edge_a, snapped.edge_b, snapped.t, options, f);
  if (!polygon_contains(size, [&](int k) { return plane.flat(pos(k)); }, p))
    throw InvalidInput("face source point lies outside face " + std::to_string(f));

  LocalMap map;
  map.resolved = Source::on_face(f, plane.lift(p) / mesh.scale());
  // A non-convex face: only the corners the point sees inside it (the rest are
  // reached around its reflex corners). In internal units, like `plane`.
  const FaceSplit* split = mesh.face_split(f);
  const PolygonFrame ccw = polygon_frame_ccw(mesh, f);
  const std::vector<glm::dvec2> flat = split ? flat_corners(mesh, f, ccw) : std::vector<glm::dvec2>{};
  const glm::dvec2 at = ccw.flat(plane.lift(p));
  for (int k = 0; k < size; ++k) {
    if (split && !polygon_sees(flat, at, -1, -1, k)) continue;
    const glm::dvec2 q = plane.flat(pos(k));
    const double x = q.x - p.x, y = q.y - p.y;
    // r in space (as for edge points), theta in the best-fit plane.
    map.seeds.push_back({mesh.corner_node(begin + k), glm::length(pos(k) - plane.lift(p)), wrap_angle(std::atan2(y, x))});
  }
  map.mirror = mesh.is_flipped(f);
  dvec3 frame_e1 = e1;
  if (options.direction) {
    frame_e1 = tangent_direction(*options.direction, normal);
    const double theta0 = std::atan2(glm::dot(frame_e1, e2), glm::dot(frame_e1, e1));
    for (Seed& seed : map.seeds) seed.theta = wrap_angle(seed.theta - theta0);
  }
  map.frame = make_frame(frame_e1, normal, map.mirror);
  return map;
}

}  // namespace

glm::dvec3 source_position(const Mesh& mesh, const Source& source) {
  switch (source.kind) {
    case Source::Kind::Vertex:
      return mesh.internal_position(source.vertex);
    case Source::Kind::Edge:
      return (1.0 - source.t) * mesh.internal_position(source.edge_a) + source.t * mesh.internal_position(source.edge_b);
    case Source::Kind::Face:
      break;
  }
  return source.point * mesh.scale();
}

double wrap_angle(double theta) {
  double w = std::fmod(theta, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  return w < kTwoPi ? w : 0.0;  // fmod + 2*pi can round up to exactly 2*pi
}

void validate_options(const GeodesicPolarOptions& options) {
  // eps is a relative improvement: beyond 1e-3 the propagation stops early
  // (1 + eps overflows at 1e308). The add-on's bound too.
  if (!(options.eps >= 0.0 && options.eps <= 1e-3))
    throw InvalidInput("eps must be finite and >= 0, at most 1e-3; got " + number_text(options.eps));
  if (!(options.max_distance > 0.0))
    throw InvalidInput("max_distance must be > 0, got " + number_text(options.max_distance));
  if (!(options.snap_tolerance >= 0.0 && options.snap_tolerance < 0.5))
    throw InvalidInput("snap_tolerance must be in [0, 0.5), got " + number_text(options.snap_tolerance));
  if (options.window) {
    const PolarWindow& w = *options.window;
    if (!(w.half_u > 0.0 && w.half_v > 0.0 && std::isfinite(w.half_u) && std::isfinite(w.half_v)))
      throw InvalidInput("window half extents must be finite and > 0, got " + number_text(w.half_u) + " and " +
                         number_text(w.half_v));
    if (!std::isfinite(w.rotation)) throw InvalidInput("window rotation must be finite");
  }
  if (options.direction) {
    const glm::dvec3& d = *options.direction;
    if (!(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z)) || (d.x == 0.0 && d.y == 0.0 && d.z == 0.0))
      throw InvalidInput("direction must be a finite, non-zero vector");
  }
}

LocalMap build_local_map(const Mesh& mesh, const Source& source, const GeodesicPolarOptions& options) {
  switch (source.kind) {
    case Source::Kind::Vertex:
      if (source.vertex < 0 || source.vertex >= mesh.n_vertices())
        throw InvalidInput("source vertex " + std::to_string(source.vertex) + " is out of range for " +
                           std::to_string(mesh.n_vertices()) + " vertices");
      return vertex_map(mesh, source.vertex, options, source.face);
    case Source::Kind::Edge:
      return edge_map(mesh, source.edge_a, source.edge_b, source.t, options, source.face);
    case Source::Kind::Face:
      return face_map(mesh, source.face, source.point, options);
  }
  throw InvalidInput("unknown source kind");
}

}  // namespace dgpc::detail
