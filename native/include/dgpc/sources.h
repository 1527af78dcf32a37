#pragma once

#include <glm/vec3.hpp>

namespace dgpc {

/// A base point on the mesh (paper Fig. 4): a vertex, a point inside an edge,
/// or a 3D point on a face.
struct Source {
  enum class Kind { Vertex, Edge, Face };

  Kind kind = Kind::Vertex;
  int vertex = -1;           // Kind::Vertex
  int edge_a = -1;           // Kind::Edge: the point (1 - t) * a + t * b
  int edge_b = -1;
  double t = 0.0;
  int face = -1;             // Kind::Face: `point` lies on face `face`. Kind::Vertex and Kind::Edge:
                             // optional hint, the face the point was picked on; at a bow-tie
                             // vertex or a non-manifold edge it chooses that face's side
  glm::dvec3 point{0.0};

  static Source at_vertex(int v, int face_hint = -1) {
    Source s;
    s.kind = Kind::Vertex;
    s.vertex = v;
    s.face = face_hint;
    return s;
  }
  static Source on_edge(int a, int b, double t, int face_hint = -1) {
    Source s;
    s.kind = Kind::Edge;
    s.edge_a = a;
    s.edge_b = b;
    s.t = t;
    s.face = face_hint;
    return s;
  }
  static Source on_face(int f, const glm::dvec3& p) {
    Source s;
    s.kind = Kind::Face;
    s.face = f;
    s.point = p;
    return s;
  }
};

}  // namespace dgpc

namespace dgpc {

class Mesh;

/// The base point for a 3D point on face `face`: a vertex source when the point
/// is within `tolerance` times the vertex's shorter face edge of it, an edge
/// source when within `tolerance` times an edge's length of that edge, and a
/// face source otherwise. Distances are measured in 3D.
/// \throws InvalidInput if `face` is out of range.
Source snap_face_point(const Mesh& mesh, int face, const glm::dvec3& point, double tolerance);

}  // namespace dgpc
