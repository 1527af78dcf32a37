#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "dgpc/sources.h"

namespace dgpc {

// === Face quality

/// Smallest corner angle of triangle (a, b, c), in degrees; 0 when degenerate.
double triangle_min_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);
/// 2 r_in / r_out of triangle (a, b, c): 1 for an equilateral triangle, 0 when degenerate.
double triangle_radius_ratio(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);
/// Largest |corner angle - (k - 2) 180 / k| of face f (k corners), in degrees;
/// corner angles measured in 3D, between the corner's two edges.
double polygon_angle_deviation(const Mesh& mesh, int f);

/// Quality of a set of faces.
struct FaceQuality {
  int faces = 0;
  int triangles = 0;
  double min_angle = 180.0;          // smallest corner angle of any face, degrees
  double mean_min_angle = 0.0;       // mean over the faces of their smallest corner angle
  double min_radius_ratio = 1.0;     // smallest 2 r_in / r_out over the triangles (1 when there are none)
  double mean_radius_ratio = 1.0;    // mean over the triangles (1 when there are none)
  double max_angle_deviation = 0.0;  // largest polygon_angle_deviation, degrees
};

/// Quality of `faces` on the mesh, or with vertex moved[k] at moved_positions[k] instead.
/// \throws InvalidInput for a face or vertex out of range, or sizes that differ.
FaceQuality face_quality(const Mesh& mesh, const std::vector<int>& faces, const std::vector<int>& moved = {},
                         const std::vector<glm::dvec3>& moved_positions = {});

// === Local resampling on the surface (paper Section 5.4, the "Magic Wand")

enum class Reproject {
  Original,  // later passes land on the input surface (the brush's default)
  Previous,  // later passes land on the previous pass's surface, as in the paper
};

struct RelaxOptions {
  double radius = 0.0;            // geodesic radius of the disk; required, > 0
  double beta = 0.5;              // eq. 16's weight, in (0, 1]
  int iterations = 10;            // steps of eq. 16 per pass, >= 1
  int passes = 1;                 // DGPC, smoothing and the inverse map, repeated; >= 1
  Reproject reproject = Reproject::Original;
  std::vector<int> movable;       // when not empty, only these vertices may move
  bool measure_quality = true;    // fill stats.before/after; a brush's dabs may skip it
};

struct RelaxStats {
  int disk = 0;             // vertices within the radius (first pass)
  int moved = 0;            // vertices given a new position (the result's entries)
  int kept = 0;             // disk - moved: the fixed, folded and outside ones below
  int fixed = 0;            // disk boundary, mesh boundary or cut, split vertex, not movable
  int foldovers = 0;        // on a folded face of the 2D image, or mapped into folded ones only
  int outside = 0;          // smoothed 2D point in no face's image
  FaceQuality before;       // faces with a vertex in the disk that is not fixed, input positions
  FaceQuality after;        // the same faces, new positions (both left default without measure_quality)
  double max_surface_distance = 0.0;   // moved vertices to the input surface, mesh units
  double mean_surface_distance = 0.0;
};

/// Sparse result: only the moved vertices, sorted by index.
struct RelaxResult {
  std::vector<int> vertices;
  std::vector<glm::dvec3> positions;  // one per entry of `vertices`
  RelaxStats stats;
};

/// Resamples the mesh around `source` on its own surface [Melvaer & Reimers 2012,
/// Section 5.4]: DGPC in the geodesic disk of `radius`, each vertex at
/// (r cos theta, r sin theta); eq. 16's Laplacian smoothing of the interior 2D
/// positions (disk-boundary and mesh-boundary vertices fixed); eq. 17, the
/// piecewise-linear inverse map: each new 2D point is located in the faces' 2D
/// images (a polygon is split into triangles in 2D only) and interpolated
/// barycentrically from the face's 3D corners. A vertex on a folded face image, or
/// whose point falls into no unfolded face, stays where it is and is counted. Topology never
/// changes and the mesh is not modified; apply the result with Mesh::update_positions.
/// Passes after the first recompute DGPC on the moved positions (on a copy of the
/// region); `Reproject::Original` then puts each point on the nearest point of the
/// input surface.
/// Not thread-safe; the mesh must outlive the solver.
class RelaxSolver {
 public:
  explicit RelaxSolver(const Mesh& mesh);
  /// \throws InvalidInput if `source` is not on the mesh, or for radius <= 0 or not
  ///   finite, beta outside (0, 1], iterations < 1, passes < 1, a movable vertex out of range.
  RelaxResult compute(const Source& source, const RelaxOptions& options);

 private:
  const Mesh& mesh_;
  GeodesicPolarSolver polar_;
  std::vector<int> vertex_slot_;  // scratch, -1 outside a query
  std::vector<int> face_slot_;
  std::vector<char> movable_mark_;  // options.movable during a query
};

/// One-shot wrapper around RelaxSolver.
RelaxResult relax(const Mesh& mesh, const Source& source, const RelaxOptions& options);

}  // namespace dgpc
