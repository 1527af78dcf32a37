#pragma once

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "dgpc/geodesic_polar.h"
#include "dgpc/mesh.h"

namespace dgpc {

/// How polar coordinates become decal texture coordinates.
struct DecalOptions {
  double size = 1.0;       // world size S of the decal square's side
  double rotation = 0.0;   // phi: counter-clockwise rotation of the image, radians
};

/// Decal UVs for the corners of the faces the decal covers.
struct DecalUV {
  std::vector<int> faces;         // faces whose vertices were all reached, sorted
  std::vector<int> corners;       // every corner of those faces, in face order
  std::vector<glm::dvec2> uv;     // one per entry of `corners`
};

/// uv = 0.5 + (r cos(theta - phi), r sin(theta - phi)) / S, per corner of each
/// face whose vertices all have coordinates. The polar coordinates must have
/// theta = 0 along the image's right direction (see `decal_right`).
/// \throws InvalidInput if size <= 0 or values are not finite.
DecalUV decal_uv(const Mesh& mesh, const PolarCoordinates& polar, const DecalOptions& options);

/// The decal's right direction at the source: up x normal, so that the
/// image's +v follows `up` projected onto the surface and +u points right.
/// \throws InvalidInput if `up` is zero or parallel to `normal`.
glm::dvec3 decal_right(const glm::dvec3& up, const glm::dvec3& normal);

/// Area distortion per covered face (paper Section 5.3).
struct FaceDistortion {
  std::vector<double> sigma;  // log(area 3D / area UV); 0 for folded or degenerate faces
  std::vector<char> folded;   // the face's UV polygon has non-positive signed area
};

/// sigma = log(area(3D) / area(UV)) for each face of `uv.faces`, where the UV
/// area is signed in the orientation that theta runs counter-clockwise in.
/// Areas in 3D are the polygons' vector areas; UV areas scale with size^2.
FaceDistortion face_distortion(const Mesh& mesh, const DecalUV& uv, const PolarCoordinates& polar,
                               const DecalOptions& options);

/// How a live preview shows a decal (see `decal_preview`).
struct PreviewOptions {
  double size = 1.0;       // world size of the decal's long side
  double rotation = 0.0;   // as DecalOptions::rotation (a mirrored caller negates it)
  double aspect = 1.0;     // width / height of the image
  bool mirror = false;     // flip u (the surface is seen mirrored)
  double margin = 0.05;    // relative: folded faces count only this near the rectangle
  double lift = 0.0;       // world offset of the drawn corners along their face's normal
};

/// What a live preview draws, in one pass over the decal's faces: each vertex
/// once, shared by its faces' triangles (a quarter of the corners on quad meshes).
struct DecalPreview {
  std::vector<int> faces;             // covered faces meeting the rectangle, sorted
  std::vector<int> vertices;          // the vertices of those faces, each once (in first use)
  std::vector<glm::vec2> uv;          // per entry of `vertices`; the rectangle is [0, 1]^2
  std::vector<glm::vec3> positions;   // per entry of `vertices`: lifted along its normal
  std::vector<int> triangles;         // 3 per triangle, indices into `vertices` (a fan per face)
};

/// The decal's rectangle (long side `size`, width / height `aspect`) on the faces
/// that `decal_uv` covers and whose UV box meets [0, 1]^2; a folded face only
/// within `margin` of it (beyond a cut locus it could wrap around the image).
/// Vertices are lifted by `lift` along their normal (the mean of their drawn
/// faces' unit normals), on the side of the normal at the source. The same faces
/// and UVs as the add-on's stamp, without σ.
/// \throws InvalidInput as decal_uv, or if aspect <= 0 or lift is not finite.
DecalPreview decal_preview(const Mesh& mesh, const PolarCoordinates& polar, const PreviewOptions& options);

}  // namespace dgpc
