#pragma once
// Private: the local geodesic polar map around each kind of base point
// (paper Section 2 and Fig. 4), which seeds Algorithm 1.

#include <vector>

#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"
#include "dgpc/sources.h"

namespace dgpc::detail {

struct Seed {
  int node;
  double r;
  double theta;  // internal orientation, relative to the base direction
};

struct LocalMap {
  std::vector<Seed> seeds;
  Frame frame;              // caller's orientation
  bool mirror = false;      // the caller's orientation of the reference face is the internal one reversed
  int frozen_source = -1;   // node of a vertex source: distance 0, never an update's second vertex
  Source resolved;
};

/// Exact local polar coordinates of the vertices around `source`.
/// \throws InvalidInput as documented on GeodesicPolarSolver::compute.
LocalMap build_local_map(const Mesh& mesh, const Source& source, const GeodesicPolarOptions& options);

/// The 3D point of a (resolved) source, in the mesh's internal units.
glm::dvec3 source_position(const Mesh& mesh, const Source& source);

/// theta wrapped into [0, 2*pi).
double wrap_angle(double theta);

/// \throws InvalidInput naming the option out of range (eps, max_distance,
///   snap_tolerance, direction).
void validate_options(const GeodesicPolarOptions& options);

}  // namespace dgpc::detail
