#pragma once
// Procedural test meshes (pmp's shapes.h idea): small, exact, and known.

#include <functional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "dgpc/mesh.h"
#include "dgpc/mesh_io.h"

namespace dgpc::test {

using Arrays = MeshArrays;

Mesh make_mesh(const Arrays& a, const MeshOptions& options = {});

enum class Diagonals { Uniform, Alternating };

/// (nx+1) x (ny+1) vertices on [0, nx*h] x [0, ny*h] in z = 0, vertex (i, j) at index j*(nx+1)+i.
Arrays triangle_grid(int nx, int ny, double h = 1.0, Diagonals diagonals = Diagonals::Uniform);
Arrays quad_grid(int nx, int ny, double h = 1.0);
/// Uniform triangle grid with interior vertices moved by up to `amount` * h (seeded).
Arrays jittered_grid(int nx, int ny, double amount, unsigned seed, double h = 1.0);
/// Planar mesh of triangles, quads and hexagons (a hexagon tiling, its centres fanned
/// into triangles in some cells and cut into quads in others). Convex outline.
Arrays mixed_polygon_mesh(int rings);
/// A square planar quad grid with a square hole of `hole` x `hole` cells in the middle,
/// left open (fill_hole = false) or filled by one n-gon face (fill_hole = true).
Arrays grid_with_hole(int n, int hole, bool fill_hole);
/// The paper's six-faced cone: apex (0,0,1), base on the unit circle, refined dyadically.
Arrays cone(int refinements);
/// `cone(refinements)` projected onto the unit sphere: a hemisphere, apex at (0,0,1).
Arrays hemisphere(int refinements);
/// Three unit squares meeting at the origin (x=0, y=0, z=0 faces of the positive octant),
/// each an n x n quad grid split into triangles; normals point into the octant.
Arrays cube_corner(int n);
/// A grid folded along the line x = fold: the part x > fold rises at `angle` radians.
Arrays folded_grid(int nx, int ny, int fold, double angle);
/// An open fan of `kRuffleTriangles` triangles around the apex (0,0,0), whose rim
/// R_t = (cos phi_t, sin phi_t, kRuffleHeight * (-1)^t), phi_t = t * kRuffleStep,
/// zig-zags up and down: the apex is a boundary vertex whose corner angles sum to
/// more than 2*pi (a saddle-like vertex cut open), refined dyadically. Each face
/// is flat, so geodesics from the apex are straight within the faces.
constexpr int kRuffleTriangles = 8;
constexpr double kRuffleStep = 0.9 * 2.0 * 3.141592653589793238462643383279 / kRuffleTriangles;
constexpr double kRuffleHeight = 0.6;
Arrays ruffled_fan(int refinements);
glm::dvec3 ruffled_fan_rim(int t);
/// Subdivided icosahedron on the unit sphere.
Arrays icosphere(int refinements);
/// Grid with z = amplitude * (deterministic noise).
Arrays noisy_grid(int n, double amplitude, unsigned seed);

/// triangle_grid(6, 6) plus a fin face (24, 25, 49) on its interior edge (24, 25).
Arrays grid_with_fin();
/// Two triangle_grid(3, 3) touching at one vertex (15): a bow-tie.
Arrays bowtie();
/// A Moebius strip of n quads.
Arrays moebius(int n);
/// A flat Moebius strip: triangle_grid(nx, 1) in z = 0 whose ends are glued with a
/// half twist by two triangles (nx,0)-(0,1)-(0,0) and (nx,0)-(0,0)-(nx,1). The twist
/// triangles agree with the strip at x = nx and disagree at x = 0, so the one
/// orientation cut falls on the edge (0,0)-(0,1); the strip itself stays clean.
Arrays flat_moebius(int nx);
/// z = curvature * (x^2 - y^2) over triangle_grid(n, n) on [-1, 1]^2: negative
/// Gaussian curvature everywhere, vertex (n/2, n/2) at the saddle point.
Arrays saddle(int n, double curvature);

/// 1-to-4 midpoint subdivision of a triangle mesh; the corner sub-triangle of
/// each face's first vertex comes first, so the lowest face at a vertex keeps its role.
Arrays refine(const Arrays& a);

Arrays transformed(const Arrays& a, const std::function<glm::dvec3(const glm::dvec3&)>& map);

/// Named fixtures for sweeps.
struct NamedMesh {
  std::string name;
  Arrays arrays;
};
std::vector<NamedMesh> all_fixtures();

}  // namespace dgpc::test
