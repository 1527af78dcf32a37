#pragma once
// Planar test meshes with non-convex faces (z = 0), and an independent
// reference for them: shortest paths in the planar domain the faces cover, as
// Dijkstra on its visibility graph (geodesics bend only at reflex boundary
// corners, which are mesh vertices).

#include <functional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "shapes.h"

namespace dgpc::test {

/// Faces given by their corners' 2D positions (counter-clockwise); equal
/// positions become one vertex, numbered in order of first use.
Arrays planar_faces(const std::vector<std::vector<glm::dvec2>>& faces);

/// One L-shaped hexagon (0,0) (2,0) (2,1) (1,1) (1,2) (0,2); corner 3 is reflex.
Arrays l_face();
/// One U-shaped octagon (0,0) (3,0) (3,2) (2,2) (2,1) (1,1) (1,2) (0,2); corners 4, 5 reflex.
Arrays u_face();
/// One comb: base [0, 2n-1] x [0, 1], n teeth [2k, 2k+1] x [1, 3]; 4n corners, 2n-2 reflex.
Arrays comb_face(int teeth);
/// One arrow-head quad (0,0) (3,1) (0,2) (1,1); corner 3 is reflex.
Arrays dart_quad();
/// One star-shaped face of n corners about the origin at seeded random radii in
/// [0.25, 1] (and slightly jittered angles): non-convex, simple, in general position.
Arrays star_face(int n, unsigned seed);
/// A 4 x 4 square of unit cells on [-1,3]^2 whose cells [0,2]^2 minus [1,2]^2 are
/// one L face (an octagon with two straight corners), the notch a quad, the rest
/// quads and triangles. The domain is convex: every geodesic is straight.
Arrays l_in_square();
/// A U face (corners at (1,0), (2,0) too) standing on two rows of quads and
/// triangles below it, [0,3] x [-2,0]; the gap between the arms stays open.
Arrays u_on_strip();
/// A comb face of `teeth` teeth (base corners at every integer x) on a row of
/// quads and triangles below it; the gaps stay open.
Arrays comb_on_strip(int teeth);

/// Exact polar coordinates in a planar domain (the union of the mesh's faces,
/// in z = 0) about `source`: r is the shortest path's length, `first` the point
/// its first segment runs to (the source itself for r = 0). `theta_defined` is
/// false when shortest paths with different first directions tie (within 1e-10).
struct DomainPath {
  double r = 0.0;
  glm::dvec3 first{0.0};
  bool theta_defined = true;
};
std::vector<DomainPath> domain_paths(const Mesh& mesh, const glm::dvec3& source);

}  // namespace dgpc::test
