#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "dgpc/detail/fan_cache.h"
#include "dgpc/detail/indexed_heap.h"
#include "dgpc/mesh.h"
#include "dgpc/sources.h"

namespace dgpc {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A rectangle in the polar map's plane, centred on the source: the points
/// (r cos(theta - rotation), r sin(theta - rotation)) with |x| <= half_u and
/// |y| <= half_v (theta in the caller's orientation, relative to `direction`).
struct PolarWindow {
  double half_u = 1.0;
  double half_v = 1.0;
  double rotation = 0.0;
};

struct GeodesicPolarOptions {
  double max_distance = kInfinity;  // report the vertices with r <= max_distance, each with the value the
                                    // whole-mesh query gives it (README, "Guarantees")
  double eps = 1e-12;               // accept an update only if it improves r by more than this, relatively
  std::optional<glm::dvec3> direction;  // theta = 0 along this 3D direction; default per source kind
  double snap_tolerance = 1e-6;     // a face point this close to a vertex or edge, relative to the
                                    // local edge length, is treated as that vertex or edge point
  bool cover_faces = false;         // also report every vertex within max_distance + 2 h, h the largest
                                    // half perimeter of the faces met, so that every face reaching
                                    // into the radius is whole, with whole-mesh values at all its
                                    // corners (decals on coarse meshes)
  std::optional<PolarWindow> window;  // expand only nodes whose polar point lies within the window grown
                                      // by 2 h (h the largest half perimeter of the node's faces), and
                                      // report those within h of it: every face meeting the window whole,
                                      // with the disk query's values; a decal's rectangle then costs its
                                      // area, not its circumscribed disk's (README, "Guarantees")
};

/// Tangent basis at the source. theta = 0 along e1, theta = pi/2 along e2;
/// normal is the surface normal in the caller's orientation of the source's
/// faces, so theta runs counter-clockwise about it.
struct Frame {
  glm::dvec3 e1{1.0, 0.0, 0.0};
  glm::dvec3 e2{0.0, 1.0, 0.0};
  glm::dvec3 normal{0.0, 0.0, 1.0};
};

struct PropagationStats {
  std::int64_t popped = 0;   // heap pops that expanded a node (steps of Algorithm 1's loop)
  std::int64_t reached = 0;  // entries in the result
  double step_ratio = 0.0;   // popped / reached
};

/// Sparse result: one entry per reached vertex, sorted by vertex index.
struct PolarCoordinates {
  std::vector<int> vertices;     // reached vertex indices
  std::vector<double> distance;  // r, one per entry of `vertices`
  std::vector<double> angle;     // theta in [0, 2*pi), one per entry
  Frame frame;                   // tangent basis at the source; theta = 0 along e1
  Source resolved_source;        // the source after snapping (a face point may become a vertex or edge)
  bool mirrored = false;         // theta runs clockwise in the mesh's internal orientation (see Mesh::is_flipped)
  PropagationStats stats;
};

/// Discrete geodesic polar coordinates [Melvaer & Reimers 2012] that reuses its
/// scratch memory: a query costs what it touches, not O(n). Not thread-safe;
/// use one solver per thread. The mesh must outlive the solver.
class GeodesicPolarSolver {
 public:
  explicit GeodesicPolarSolver(const Mesh& mesh);

  /// Geodesic polar coordinates around `source` on general polygon meshes.
  /// theta grows counter-clockwise with respect to the caller's orientation of
  /// the faces around the source. Default theta = 0: toward the vertex after
  /// the source in its lowest-index face (vertex source), along a->b (edge
  /// source), along the face's first edge v0->v1 (face source).
  /// \throws InvalidInput if `source` is not on the mesh (vertex, edge or face
  ///   index out of range, no edge between a and b, t outside [0,1], point
  ///   off the face), if options are out of range (eps < 0, max_distance <= 0,
  ///   non-finite values), or if `direction` is zero or parallel to the normal.
  PolarCoordinates compute(const Source& source, const GeodesicPolarOptions& options = {});

  const Mesh& mesh() const { return mesh_; }

 private:
  // Everything the inner loop reads about a node, in one 32-byte record.
  struct NodeState {
    double distance = kInfinity;
    double angle = 0.0;
    int parent_a = -1;          // node(s) the current value came from; parent_b = -1 for Dijkstra
    int parent_b = -1;
    std::int32_t state = 0;     // 0 untouched, 1 reached, 2 seeded (frozen); not a char: those alias all
    std::int32_t expansions = 0;  // times popped; bounds its re-expansions (see accept)
  };
  struct Geometry;              // one edge update's lengths and scaled coordinates

  void reset();
  void seed(int node, double r, double theta);
  template <bool kLimited>
  void propagate(double eps, int frozen_source);
  double partners_max(int node, const detail::FanCache::Span& fan) const;
  double half_perimeter(int node, const detail::FanCache::Span& fan) const;
  double face_perimeter(int f) const;
  void grow_radius(double radius, double slack);
  void relax(int i, int j, const NodeState& nj, int k, int sigma, const Geometry& g, double eps, int frozen_source);
  void relax_split(int j, const NodeState& nj, const int* record, double eps, int frozen_source);
  void accept(int i, double r, double theta, int pa, int pb);

  const Mesh& mesh_;
  std::vector<NodeState> nodes_;
  std::vector<int> touched_;
  std::vector<char> mark_;
  detail::IndexedHeap heap_;
  detail::FanCache fans_;
  std::int64_t popped_ = 0;
  double max_distance_ = kInfinity;
  bool cover_faces_ = false;
  double radius_ = kInfinity;   // a limited query's guaranteed radius: max_distance, more with cover_faces
  double stop_ = kInfinity;     // a limited query pops while the least key is <= this
  struct Window {               // options.window in internal orientation
    bool active = false;
    double half_u = 0.0, half_v = 0.0, inscribed = 0.0, cos_rotation = 1.0, sin_rotation = 0.0;
  };
  Window window_;
  bool in_window(int node, const NodeState& n, double grow);
  std::vector<int> reported_;   // a limited query's nodes within radius_
  struct Deferred {             // cover_faces: a pop beyond radius_, which may grow past it
    double distance, partners_max, half_perimeter;
  };
  std::vector<Deferred> deferred_;
};

/// One-shot wrapper around GeodesicPolarSolver.
PolarCoordinates geodesic_polar(const Mesh& mesh, const Source& source,
                                const GeodesicPolarOptions& options = {});

}  // namespace dgpc
