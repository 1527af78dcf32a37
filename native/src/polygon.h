#pragma once
// Private: a polygon face mapped into its best-fit plane, as the face source
// (local_map.cpp) and the nearest-point query (nearest.cpp) both see it, and
// the convex split of non-convex faces (mesh.cpp) with its visibility test.

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "dgpc/mesh.h"

namespace dgpc::detail {

struct PolygonFrame {
  glm::dvec3 origin{0.0}, e1{0.0}, e2{0.0}, normal{0.0};  // normal is zero for a degenerate face

  bool degenerate() const { return glm::length(normal) == 0.0; }
  glm::dvec2 flat(const glm::dvec3& p) const { return {glm::dot(p - origin, e1), glm::dot(p - origin, e2)}; }
  glm::dvec3 lift(const glm::dvec2& p) const { return origin + p.x * e1 + p.y * e2; }
};

/// Face f in the plane through its first vertex with its Newell normal, e1 along
/// its first edge: the isometric map for planar faces, the best-fit plane otherwise.
/// With `internal`, in the mesh's internal units (Mesh::scale()).
inline PolygonFrame polygon_frame(const Mesh& mesh, int f, bool internal = false) {
  PolygonFrame frame;
  const int begin = mesh.face_begin(f);
  auto position = [&](int c) { return internal ? mesh.internal_position(mesh.corner_vertex(c)) : mesh.position(mesh.corner_vertex(c)); };
  frame.origin = position(begin);
  const glm::dvec3 n = internal ? mesh.internal_face_normal(f) : mesh.face_normal(f);
  const double len = glm::length(n);
  if (!(len > 0.0)) return frame;
  frame.normal = n / len;
  glm::dvec3 e1 = position(begin + 1) - frame.origin;
  e1 -= glm::dot(e1, frame.normal) * frame.normal;
  if (!(glm::length(e1) > 0.0)) {
    const glm::dvec3 helper = std::abs(frame.normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    e1 = glm::cross(frame.normal, helper);
  }
  frame.e1 = glm::normalize(e1);
  frame.e2 = glm::cross(frame.normal, frame.e1);
  return frame;
}

/// polygon_frame with e2 (and the normal) reversed for a flipped face, so that
/// the corners in the caller's order run counter-clockwise in the plane. Always
/// in the mesh's internal units (Mesh::scale()): the convex split and the
/// visibility tests multiply coordinates, which must neither underflow nor
/// overflow whatever the caller's units.
inline PolygonFrame polygon_frame_ccw(const Mesh& mesh, int f) {
  PolygonFrame frame = polygon_frame(mesh, f, true);
  if (mesh.is_flipped(f)) {
    frame.e2 = -frame.e2;
    frame.normal = -frame.normal;
  }
  return frame;
}

/// Splits the counter-clockwise polygon `corners` into convex pieces by
/// diagonals between its corners (ear clipping, then Hertel-Mehlhorn merging),
/// and lists the corner pairs that see each other across pieces. Returns false,
/// leaving `split` empty, when the polygon is convex (no corner turns right by
/// more than a relative 1e-12), is not simple (self-touching, folded back,
/// zero-length edges) or has more than 2048 corners: those keep the paper's
/// chords. Cost: O(n^2) corner pairs, each followed across the pieces between them.
bool split_polygon(const std::vector<glm::dvec2>& corners, FaceSplit& split);

/// Does the point `p` see corner `target` of the counter-clockwise polygon
/// `corners` along a segment inside the closed polygon? `p` is corner
/// `p_corner` (>= 0), or lies on the edge from corner `p_edge` to the next
/// (>= 0), or is inside (both -1). Conservative where the segment passes
/// exactly through another corner: such paths are the same length through it.
bool polygon_sees(const std::vector<glm::dvec2>& corners, const glm::dvec2& p, int p_corner, int p_edge,
                  int target);

/// The corners that corner k of a split face sees inside it (its neighbours,
/// its pieces' corners, its sight lines), as a mask over the face's corners.
inline std::vector<char> split_seen_from(const FaceSplit& split, int k) {
  const int size = static_cast<int>(split.sight_offsets.size()) - 1;
  std::vector<char> seen(size, 0);
  seen[(k + 1) % size] = seen[(k + size - 1) % size] = 1;
  for (int t = split.corner_piece_offsets[k]; t < split.corner_piece_offsets[k + 1]; ++t) {
    const int p = split.corner_pieces[t];
    for (int c = split.piece_offsets[p]; c < split.piece_offsets[p + 1]; ++c) seen[split.piece_corners[c]] = 1;
  }
  for (int s = split.sight_offsets[k]; s < split.sight_offsets[k + 1]; ++s) seen[split.sight_corners[s]] = 1;
  return seen;
}

/// Face f's corners in the plane of polygon_frame_ccw(mesh, f), in internal units.
inline std::vector<glm::dvec2> flat_corners(const Mesh& mesh, int f, const PolygonFrame& frame) {
  std::vector<glm::dvec2> flat;
  for (int c = mesh.face_begin(f); c < mesh.face_end(f); ++c)
    flat.push_back(frame.flat(mesh.internal_position(mesh.corner_vertex(c))));
  return flat;
}

/// Winding number test: is `p` inside the (possibly non-convex) polygon whose
/// k-th corner is corner(k), k < n?
template <class Corner>
bool polygon_contains(int n, const Corner& corner, const glm::dvec2& p) {
  int winding = 0;
  for (int k = 0; k < n; ++k) {
    const glm::dvec2 a = corner(k), b = corner(k + 1 < n ? k + 1 : 0);
    const double side = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    if (a.y <= p.y) {
      if (b.y > p.y && side > 0) ++winding;
    } else if (b.y <= p.y && side < 0) {
      --winding;
    }
  }
  return winding != 0;
}

}  // namespace dgpc::detail
