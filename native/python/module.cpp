// pybind11 binding: numpy arrays <-> core types, nothing else. Compute runs
// without the GIL; InvalidInput becomes ValueError with the core's message.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "dgpc/errors.h"
#include "dgpc/exp_map.h"
#include "dgpc/geodesic_polar.h"
#include "dgpc/graph_distance.h"
#include "dgpc/mesh.h"
#include "dgpc/nearest.h"
#include "dgpc/resample.h"
#include "dgpc/uv.h"
#include "numpy_input.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using dgpc::python::array_of;
using dgpc::python::to_index;
using dgpc::python::to_indices;
using dgpc::python::to_real;
using dgpc::python::to_vec3;

py::array_t<double> vec3_array(const glm::dvec3& v) {
  py::array_t<double> out(3);
  for (int k = 0; k < 3; ++k) out.mutable_data()[k] = v[k];
  return out;
}

// The arrays as the add-on reads them from Blender (C-contiguous int32 indices,
// float32 or float64 (n, 3) positions): their buffers, copied into the mesh with
// the GIL released, so that the thread that builds a mesh does not hold up the
// others for the conversion. Anything else takes the checked conversions.
struct RawMeshInput {
  py::array positions, offsets, corners;  // held: the pointers below stay valid
  // Read from the arrays while the GIL is held (pybind11's accessors may make new
  // references, e.g. itemsize() through dtype()); build() reads only these.
  const void* xyz_data = nullptr;
  bool xyz_float = false;
  size_t n_xyz = 0, n_offsets = 0, n_corners = 0;
  const std::int32_t* offsets_data = nullptr;
  const std::int32_t* corners_data = nullptr;

  static bool plain(const py::array& a) {  // C-contiguous and aligned (dtype().is() means native byte order)
    constexpr int kAligned = py::detail::npy_api::NPY_ARRAY_ALIGNED_;
    return (a.flags() & py::array::c_style) && (a.flags() & kAligned);
  }
  static bool plain_int32(const py::array& a) {
    return a.ndim() == 1 && a.dtype().is(py::dtype::of<std::int32_t>()) && plain(a);
  }

  static std::optional<RawMeshInput> from(const py::object& p, const py::object& o, const py::object& c) {
    if (!py::isinstance<py::array>(p) || !py::isinstance<py::array>(o) || !py::isinstance<py::array>(c))
      return std::nullopt;
    RawMeshInput in{py::reinterpret_borrow<py::array>(p), py::reinterpret_borrow<py::array>(o),
                    py::reinterpret_borrow<py::array>(c)};
    const py::array& xyz = in.positions;
    const bool floats = xyz.dtype().is(py::dtype::of<float>()) || xyz.dtype().is(py::dtype::of<double>());
    if (!floats || xyz.ndim() != 2 || xyz.shape(1) != 3 || !plain(xyz)) return std::nullopt;
    if (!plain_int32(in.offsets) || !plain_int32(in.corners)) return std::nullopt;
    in.xyz_data = xyz.data();
    in.xyz_float = xyz.itemsize() == sizeof(float);
    in.n_xyz = static_cast<size_t>(xyz.shape(0));
    in.offsets_data = static_cast<const std::int32_t*>(in.offsets.data());
    in.n_offsets = static_cast<size_t>(in.offsets.shape(0));
    in.corners_data = static_cast<const std::int32_t*>(in.corners.data());
    in.n_corners = static_cast<size_t>(in.corners.shape(0));
    return in;
  }

  // Call with the GIL released.
  dgpc::Mesh build(bool strict) const {
    const size_t n = n_xyz;
    std::vector<glm::dvec3> xyz(n);
    if (xyz_float) {
      const float* d = static_cast<const float*>(xyz_data);
      for (size_t v = 0; v < n; ++v) xyz[v] = {d[3 * v], d[3 * v + 1], d[3 * v + 2]};
    } else {
      const double* d = static_cast<const double*>(xyz_data);
      for (size_t v = 0; v < n; ++v) xyz[v] = {d[3 * v], d[3 * v + 1], d[3 * v + 2]};
    }
    std::vector<int> face_offsets(offsets_data, offsets_data + n_offsets);
    std::vector<int> face_vertices(corners_data, corners_data + n_corners);
    return dgpc::Mesh(std::move(xyz), std::move(face_offsets), std::move(face_vertices), dgpc::MeshOptions{strict});
  }
};

dgpc::Mesh make_mesh(const py::object& positions_in, const py::object& face_offsets_in,
                     const py::object& face_vertices_in, bool strict) {
  if (const std::optional<RawMeshInput> raw = RawMeshInput::from(positions_in, face_offsets_in, face_vertices_in)) {
    py::gil_scoped_release release;
    return raw->build(strict);
  }
  std::vector<glm::dvec3> xyz = dgpc::python::to_positions(positions_in);
  std::vector<int> offsets = to_indices(face_offsets_in, "face_offsets");
  std::vector<int> corners = to_indices(face_vertices_in, "face_vertices");
  py::gil_scoped_release release;
  return dgpc::Mesh(std::move(xyz), std::move(offsets), std::move(corners), dgpc::MeshOptions{strict});
}

dgpc::Source make_source(const py::object& vertex_in, const py::object& edge_in, const py::object& face_in,
                         const py::object& point) {
  std::optional<int> vertex, face;
  if (!vertex_in.is_none()) vertex = to_index(vertex_in, "vertex");
  if (!face_in.is_none()) face = to_index(face_in, "face");
  std::optional<std::tuple<int, int, double>> edge;
  if (!edge_in.is_none()) {
    if (!py::isinstance<py::sequence>(edge_in) || py::isinstance<py::str>(edge_in) ||
        py::len(py::reinterpret_borrow<py::sequence>(edge_in)) != 3)
      throw dgpc::InvalidInput("edge must be (a, b, t)");
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(edge_in);
    edge = std::make_tuple(to_index(seq[0], "edge a"), to_index(seq[1], "edge b"), to_real(seq[2], "edge t"));
  }
  // face= alongside vertex= or edge= is the optional hint of the face the point was picked on.
  if (vertex.has_value() + edge.has_value() != 1 && !(face && !vertex && !edge))
    throw dgpc::InvalidInput("give exactly one of vertex=, edge=(a, b, t), face= (with point=)");
  const int hint = face.value_or(-1);
  if (vertex) return dgpc::Source::at_vertex(*vertex, hint);
  if (edge) return dgpc::Source::on_edge(std::get<0>(*edge), std::get<1>(*edge), std::get<2>(*edge), hint);
  if (point.is_none()) throw dgpc::InvalidInput("a face source needs point=(x, y, z)");
  return dgpc::Source::on_face(*face, to_vec3(point, "point"));
}

py::dict source_dict(const dgpc::Source& s) {
  switch (s.kind) {
    case dgpc::Source::Kind::Vertex:
      return s.face >= 0 ? py::dict("kind"_a = "vertex", "vertex"_a = s.vertex, "face"_a = s.face)
                         : py::dict("kind"_a = "vertex", "vertex"_a = s.vertex);
    case dgpc::Source::Kind::Edge:
      return s.face >= 0 ? py::dict("kind"_a = "edge", "edge"_a = py::make_tuple(s.edge_a, s.edge_b, s.t), "face"_a = s.face)
                         : py::dict("kind"_a = "edge", "edge"_a = py::make_tuple(s.edge_a, s.edge_b, s.t));
    case dgpc::Source::Kind::Face:
      break;
  }
  return py::dict("kind"_a = "face", "face"_a = s.face, "point"_a = vec3_array(s.point));
}

// The solvers keep per-query scratch memory; the GIL is released while they run,
// so concurrent Python threads on one solver are serialised here.
template <class Solver>
struct Locked {
  explicit Locked(const dgpc::Mesh& mesh) : solver(mesh) {}
  Solver solver;
  std::mutex mutex;
};
using LockedSolver = Locked<dgpc::GeodesicPolarSolver>;
using LockedExpMap = Locked<dgpc::ExpMapSolver>;
using LockedGraph = Locked<dgpc::GraphDistanceSolver>;

// One compute() for DGPC and ExpMap: same sources, options and result type.
template <class Solver>
dgpc::PolarCoordinates compute_polar(Locked<Solver>& locked, const py::object& vertex, const py::object& edge,
                                     const py::object& face, const py::object& point, const py::object& direction,
                                     const py::object& max_distance, const py::object& eps, bool cover_faces,
                                     const py::object& window) {
  dgpc::GeodesicPolarOptions options;
  options.max_distance = to_real(max_distance, "max_distance");
  options.eps = to_real(eps, "eps");
  options.cover_faces = cover_faces;
  if (!window.is_none()) {
    if constexpr (!std::is_same_v<Solver, dgpc::GeodesicPolarSolver>)
      throw dgpc::InvalidInput("window is an option of the DGPC solver only");
    if (!py::isinstance<py::sequence>(window) || py::isinstance<py::str>(window) ||
        py::len(py::reinterpret_borrow<py::sequence>(window)) != 3)
      throw dgpc::InvalidInput("window must be (half_u, half_v, rotation)");
    const py::sequence w = py::reinterpret_borrow<py::sequence>(window);
    options.window = dgpc::PolarWindow{to_real(w[0], "window half_u"), to_real(w[1], "window half_v"),
                                       to_real(w[2], "window rotation")};
  }
  if (!direction.is_none()) options.direction = to_vec3(direction, "direction");
  const dgpc::Source source = make_source(vertex, edge, face, point);
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(locked.mutex);  // the solver's scratch is not shareable
  return locked.solver.compute(source, options);
}

// compute() with compute_polar's keyword arguments and defaults, for Solver
// and ExpMapSolver alike.
template <class Solver>
void def_polar_compute(py::class_<Locked<Solver>>& cls, const char* doc) {
  const dgpc::GeodesicPolarOptions defaults;
  cls.def("compute", &compute_polar<Solver>, "vertex"_a = py::none(), "edge"_a = py::none(), "face"_a = py::none(),
          "point"_a = py::none(), "direction"_a = py::none(), "max_distance"_a = defaults.max_distance,
          "eps"_a = defaults.eps, "cover_faces"_a = defaults.cover_faces, "window"_a = py::none(), doc);
}

py::dict surface_point_dict(const dgpc::SurfacePoint& s) {
  py::dict out = source_dict(s.source);
  out["face"] = s.face;
  out["point"] = vec3_array(s.point);
  out["distance"] = s.distance;
  return out;
}

// === Local resampling (issue 11): relax() and RelaxSolver, Mesh.update_positions.
using LockedRelax = Locked<dgpc::RelaxSolver>;

py::array_t<double> vec3_rows(const std::vector<glm::dvec3>& v) {
  py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  static_assert(sizeof(glm::dvec3) == 3 * sizeof(double), "dvec3 is three packed doubles");
  if (!v.empty()) std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(glm::dvec3));
  return out;
}

py::dict quality_dict(const dgpc::FaceQuality& q) {
  return py::dict("faces"_a = q.faces, "triangles"_a = q.triangles, "min_angle"_a = q.min_angle,
                  "mean_min_angle"_a = q.mean_min_angle, "min_radius_ratio"_a = q.min_radius_ratio,
                  "mean_radius_ratio"_a = q.mean_radius_ratio, "max_angle_deviation"_a = q.max_angle_deviation);
}

py::dict relax_dict(const dgpc::RelaxResult& r) {
  const dgpc::RelaxStats& st = r.stats;
  return py::dict("vertices"_a = array_of(r.vertices), "positions"_a = vec3_rows(r.positions), "moved"_a = st.moved,
                  "kept"_a = st.kept, "disk"_a = st.disk, "fixed"_a = st.fixed, "foldovers"_a = st.foldovers,
                  "outside"_a = st.outside, "min_angle_before"_a = st.before.min_angle,
                  "min_angle_after"_a = st.after.min_angle, "max_surface_distance"_a = st.max_surface_distance,
                  "mean_surface_distance"_a = st.mean_surface_distance, "before"_a = quality_dict(st.before),
                  "after"_a = quality_dict(st.after));
}

dgpc::RelaxOptions relax_options(double max_distance, double beta, int iterations, int passes,
                                 const std::string& reproject, const py::object& movable, bool quality) {
  dgpc::RelaxOptions o;
  o.measure_quality = quality;
  o.radius = max_distance;
  o.beta = beta;
  o.iterations = iterations;
  o.passes = passes;
  if (reproject == "original") o.reproject = dgpc::Reproject::Original;
  else if (reproject == "previous") o.reproject = dgpc::Reproject::Previous;
  else throw dgpc::InvalidInput("reproject must be 'original' or 'previous', got '" + reproject + "'");
  if (!movable.is_none()) o.movable = to_indices(movable, "movable");
  return o;
}

py::dict compute_relax(LockedRelax& locked, const py::object& vertex, const py::object& edge, const py::object& face,
                       const py::object& point, double max_distance, double beta, int iterations, int passes,
                       const std::string& reproject, const py::object& movable, bool quality) {
  const dgpc::RelaxOptions options = relax_options(max_distance, beta, iterations, passes, reproject, movable, quality);
  const dgpc::Source source = make_source(vertex, edge, face, point);
  dgpc::RelaxResult r;
  {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(locked.mutex);
    r = locked.solver.compute(source, options);
  }
  return relax_dict(r);
}

constexpr const char* kRelaxDoc = R"(Local resampling on the surface (paper Section 5.4, the "Magic Wand"): DGPC in the geodesic
disk of radius max_distance around the source (vertex=K, edge=(a, b, t) or face=F with point=, as
Solver.compute), eq. 16's Laplacian smoothing of the 2D positions (weight beta in (0, 1], `iterations`
steps, disk and mesh boundaries fixed) and eq. 17's inverse map back onto the faces. passes > 1
repeats it on the moved positions; reproject='original' keeps later passes on the input surface,
'previous' on the last pass's (the paper). movable=(k,) ints: only those vertices may move.
quality=False skips the before/after face quality (a brush's dabs); min_angle_* are then 180.
Does not change the mesh (apply with mesh.update_positions(r['vertices'], r['positions'])).
Returns dict: vertices (m,) int32 and positions (m,3) of the moved vertices only; moved, kept (disk
vertices that stayed: fixed, foldovers, outside, also given), disk; min_angle_before/after (degrees);
max_surface_distance, mean_surface_distance (mesh units); before/after quality dicts.
Raises ValueError on bad input.)";

void def_relax(py::module_& m, py::class_<dgpc::Mesh>& mesh_class) {
  mesh_class.def(
      "update_positions",
      [](dgpc::Mesh& mesh, const py::object& indices, const py::object& positions) {
        const std::vector<int> idx = to_indices(indices, "indices");
        const std::vector<glm::dvec3> xyz = dgpc::python::to_positions(positions);
        mesh.update_positions(idx, xyz);
      },
      "indices"_a, "positions"_a,
      R"(Moves vertex indices[k] to positions[k] ((k,) ints, (k,3) floats). Only what depends on them is
refreshed (the solvers' fan records and locators' cells follow on their next query), so it costs
what it touches. Not while another thread's query on this mesh runs. Raises ValueError naming the
entry at fault; then nothing moves.)");
  mesh_class.def_property_readonly(
      "positions", [](const dgpc::Mesh& mesh) { return vec3_rows(mesh.positions()); }, "(n,3) float64: a copy.");

  const dgpc::RelaxOptions d;
  py::class_<LockedRelax> cls(m, "RelaxSolver", py::module_local(),
                              "Reusable local resampling over one mesh: a dab costs what it touches (the one-shot "
                              "relax() allocates per-mesh scratch each call). Shareable like Solver.");
  cls.def(py::init<const dgpc::Mesh&>(), "mesh"_a, py::keep_alive<1, 2>(), "RelaxSolver over `mesh` (kept alive).");
  cls.def("compute", &compute_relax, "vertex"_a = py::none(), "edge"_a = py::none(), "face"_a = py::none(),
          "point"_a = py::none(), "max_distance"_a, "beta"_a = d.beta, "iterations"_a = d.iterations,
          "passes"_a = d.passes, "reproject"_a = "original", "movable"_a = py::none(),
          "quality"_a = d.measure_quality, kRelaxDoc);
  m.def(
      "relax",
      [](const dgpc::Mesh& mesh, const py::object& vertex, const py::object& edge, const py::object& face,
         const py::object& point, double max_distance, double beta, int iterations, int passes,
         const std::string& reproject, const py::object& movable, bool quality) {
        LockedRelax locked(mesh);
        return compute_relax(locked, vertex, edge, face, point, max_distance, beta, iterations, passes, reproject,
                             movable, quality);
      },
      "mesh"_a, py::kw_only(), "vertex"_a = py::none(), "edge"_a = py::none(), "face"_a = py::none(),
      "point"_a = py::none(), "max_distance"_a, "beta"_a = d.beta, "iterations"_a = d.iterations,
      "passes"_a = d.passes, "reproject"_a = "original", "movable"_a = py::none(),
      "quality"_a = d.measure_quality, kRelaxDoc);
  m.def(
      "face_quality",
      [](const dgpc::Mesh& mesh, const py::object& faces) {
        return quality_dict(dgpc::face_quality(mesh, to_indices(faces, "faces")));
      },
      "mesh"_a, "faces"_a,
      R"(Quality of faces (k,) ints: dict of faces, triangles, min_angle and mean_min_angle (degrees, smallest
corner angle), min/mean_radius_ratio (2 r_in / r_out over the triangles, 1 when none),
max_angle_deviation (degrees from the regular polygon's corner angle).)");
}

}  // namespace

PYBIND11_MODULE(_dgpc, m) {
  m.doc() = "Discrete geodesic polar coordinates (Melvaer & Reimers 2012) on polygon meshes.";
  dgpc::python::translate_invalid_input();

  py::class_<dgpc::Mesh> mesh_class(m, "Mesh", py::module_local(),
                                    R"(A polygon mesh with its adjacency, validated once and reused across queries.)");
  mesh_class.def(py::init(&make_mesh), "positions"_a, "face_offsets"_a, "face_vertices"_a, "strict"_a = false,
           R"(positions (n,3) float32 or float64; face_offsets (F+1,) and face_vertices (corners,)
int32 or int64 in Blender's layout (loop_start + loop_total, loops.vertex_index).
strict=True refuses tolerated defects (non-manifold edges, bow-ties, flipped faces, coincident
vertices, duplicate faces).
Raises ValueError naming the face or vertex at fault.)")
      .def_property_readonly("n_vertices", &dgpc::Mesh::n_vertices, "Number of vertices.")
      .def_property_readonly("n_faces", &dgpc::Mesh::n_faces, "Number of faces.")
      .def_property_readonly(
          "defects",
          [](const dgpc::Mesh& mesh) {
            const dgpc::MeshDefects& d = mesh.defects();
            return py::dict("nonmanifold_edges"_a = d.nonmanifold_edges, "split_vertices"_a = d.split_vertices,
                            "flipped_faces"_a = d.flipped_faces, "orientation_cuts"_a = d.orientation_cuts,
                            "coincident_vertices"_a = d.coincident_vertices,
                            "zero_length_edges"_a = d.zero_length_edges, "duplicate_faces"_a = d.duplicate_faces);
          },
          "Counts of the defects found and handled: dict of nonmanifold_edges, split_vertices, flipped_faces, "
          "orientation_cuts, coincident_vertices, zero_length_edges, duplicate_faces.");

  py::class_<dgpc::PolarCoordinates>(m, "PolarCoordinates", py::module_local(), "Sparse result of one query.")
      .def_property_readonly("vertices", [](const dgpc::PolarCoordinates& p) { return array_of(p.vertices); },
                             "(k,) int32: reached vertices, sorted.")
      .def_property_readonly("distance", [](const dgpc::PolarCoordinates& p) { return array_of(p.distance); },
                             "(k,) float64: geodesic distance r per reached vertex.")
      .def_property_readonly("angle", [](const dgpc::PolarCoordinates& p) { return array_of(p.angle); },
                             "(k,) float64: polar angle theta in [0, 2*pi) per reached vertex.")
      .def_property_readonly(
          "frame",
          [](const dgpc::PolarCoordinates& p) {
            py::array_t<double> f({3, 3});
            for (int k = 0; k < 3; ++k) {
              f.mutable_at(0, k) = p.frame.e1[k];
              f.mutable_at(1, k) = p.frame.e2[k];
              f.mutable_at(2, k) = p.frame.normal[k];
            }
            return f;
          },
          "(3,3) float64: rows e1 (theta = 0), e2 (theta = pi/2), normal at the source.")
      .def_property_readonly("source", [](const dgpc::PolarCoordinates& p) { return source_dict(p.resolved_source); },
                             "The source after snapping, as a dict with 'kind'.")
      .def_property_readonly("popped", [](const dgpc::PolarCoordinates& p) { return p.stats.popped; },
                             "Heap pops that expanded a vertex.")
      .def_property_readonly("step_ratio", [](const dgpc::PolarCoordinates& p) { return p.stats.step_ratio; },
                             "popped / reached.");

  py::class_<LockedSolver> solver(m, "Solver", py::module_local(),
                                  "Reusable solver: a query costs what it touches. Threads may share one; "
                                  "their queries then run one at a time.");
  solver.def(py::init<const dgpc::Mesh&>(), "mesh"_a, py::keep_alive<1, 2>(), "Solver over `mesh` (kept alive).");
  def_polar_compute(solver, R"(Geodesic polar coordinates around one source: vertex=K, edge=(a, b, t) for (1-t)*a + t*b,
or face=F with point=(x, y, z) on it. With vertex= or edge=, face=F names the face the point was
picked on: at a bow-tie vertex or a non-manifold edge it picks that face's side. direction=(x, y, z) puts theta = 0 along it (projected).
Vertices beyond max_distance get values but are not expanded; cover_faces=True also completes
every face reaching into the radius. window=(half_u, half_v, rotation) expands only the nodes whose polar
point (r cos(theta - rotation), r sin(theta - rotation)) lies within that rectangle grown by 2 h (h the
largest half perimeter of their faces) and reports only those: a decal's rectangle costs its own area,
with the disk query's values at every vertex of every face meeting it. Returns PolarCoordinates.
Raises ValueError on bad input.)");

  py::class_<LockedExpMap> expmap(m, "ExpMapSolver", py::module_local(),
                                  "The discrete exponential map of Schmidt, Grimm & Wyvill 2006, the baseline DGPC "
                                  "is compared with: same sources, options, conventions and result type as Solver. "
                                  "Reusable and shareable between threads like Solver.");
  expmap.def(py::init<const dgpc::Mesh&>(), "mesh"_a, py::keep_alive<1, 2>(), "ExpMap solver over `mesh` (kept alive).");
  def_polar_compute(expmap, R"(Exponential-map coordinates around one source, with the arguments and result of Solver.compute.
Vertices are visited in Dijkstra order of edge-path distance, so max_distance bounds that distance.
eps and cover_faces are checked like Solver's but change nothing (no label correction, no face
completion). Exact on planar meshes only. Raises ValueError on bad input.)");

  py::class_<dgpc::GraphDistances>(m, "GraphDistances", py::module_local(), "Sparse result of one Dijkstra query.")
      .def_property_readonly("vertices", [](const dgpc::GraphDistances& g) { return array_of(g.vertices); },
                             "(k,) int32: reached vertices, sorted.")
      .def_property_readonly("distance", [](const dgpc::GraphDistances& g) { return array_of(g.distance); },
                             "(k,) float64: shortest edge-path distance per reached vertex.")
      .def_property_readonly("popped", [](const dgpc::GraphDistances& g) { return g.popped; },
                             "Heap pops that expanded a vertex.");

  py::class_<LockedGraph>(m, "GraphDistanceSolver", py::module_local(),
                          "Plain edge-graph Dijkstra along face edges: the upper bound of r and the speed floor. "
                          "Reusable and thread-safe like Solver.")
      .def(py::init<const dgpc::Mesh&>(), "mesh"_a, py::keep_alive<1, 2>(), "Dijkstra solver over `mesh` (kept alive).")
      .def(
          "compute",
          [](LockedGraph& locked, const py::object& vertex_in, const py::object& max_distance_in) {
            const int vertex = to_index(vertex_in, "vertex");
            const double max_distance = to_real(max_distance_in, "max_distance");
            py::gil_scoped_release release;
            const std::lock_guard<std::mutex> lock(locked.mutex);
            return locked.solver.compute(vertex, max_distance);
          },
          "vertex"_a, "max_distance"_a = dgpc::kInfinity,
          R"(Shortest edge-path distances from vertex=K. Vertices beyond max_distance get values but are
not expanded. Returns GraphDistances (vertices, distance, popped). Raises ValueError if the
vertex is out of range or max_distance <= 0.)");

  m.def(
      "nearest_surface_point",
      [](const dgpc::Mesh& mesh, const py::object& point, double snap_tolerance) {
        const glm::dvec3 q = to_vec3(point, "point");
        dgpc::SurfacePoint s;
        {
          py::gil_scoped_release release;
          s = dgpc::nearest_surface_point(mesh, q, snap_tolerance);
        }
        return surface_point_dict(s);
      },
      "mesh"_a, "point"_a, "snap_tolerance"_a = 1e-6,
      R"(Nearest point of the mesh surface to `point` (3,). Returns a dict: face, point (3,), distance,
and the base point there: kind 'vertex' (vertex), 'edge' (edge=(a, b, t)) or 'face'.)");

  py::class_<dgpc::SurfaceLocator>(m, "SurfaceLocator", py::module_local(),
                                   "Nearest-surface-point queries through a grid built once per mesh.")
      .def(py::init([](const dgpc::Mesh& mesh) {
             py::gil_scoped_release release;
             return new dgpc::SurfaceLocator(mesh);
           }),
           "mesh"_a, py::keep_alive<1, 2>(), "Builds the grid over `mesh` (kept alive). Raises ValueError if it has no faces.")
      .def(
          "nearest",
          [](const dgpc::SurfaceLocator& locator, const py::object& point, double snap_tolerance) {
            const glm::dvec3 q = to_vec3(point, "point");
            dgpc::SurfacePoint s;
            {
              py::gil_scoped_release release;
              s = locator.nearest(q, snap_tolerance);
            }
            return surface_point_dict(s);
          },
          "point"_a, "snap_tolerance"_a = 1e-6, "Same result as nearest_surface_point(mesh, point), faster.");

  m.def(
      "decal_right",
      [](const py::object& up, const py::object& normal) {
        return vec3_array(dgpc::decal_right(to_vec3(up, "up"), to_vec3(normal, "normal")));
      },
      "up"_a, "normal"_a, "The decal's right direction up x normal, normalised. Raises ValueError if parallel.");

  m.def(
      "decal_uv",
      [](const dgpc::Mesh& mesh, const dgpc::PolarCoordinates& polar, const py::object& size,
         const py::object& rotation) {
        dgpc::DecalUV uv;
        dgpc::FaceDistortion d;
        const dgpc::DecalOptions options{to_real(size, "size"), to_real(rotation, "rotation")};
        {
          py::gil_scoped_release release;
          uv = dgpc::decal_uv(mesh, polar, options);
          d = dgpc::face_distortion(mesh, uv, polar, options);
        }
        py::array_t<double> coords({static_cast<py::ssize_t>(uv.uv.size()), py::ssize_t{2}});
        static_assert(sizeof(glm::dvec2) == 2 * sizeof(double), "dvec2 is two packed doubles");
        if (!uv.uv.empty()) std::memcpy(coords.mutable_data(), uv.uv.data(), uv.uv.size() * sizeof(glm::dvec2));
        std::vector<std::uint8_t> folded(d.folded.begin(), d.folded.end());
        return py::dict("faces"_a = array_of(uv.faces), "corners"_a = array_of(uv.corners), "uv"_a = coords,
                        "sigma"_a = array_of(d.sigma), "folded"_a = array_of(folded).attr("astype")("bool"));
      },
      "mesh"_a, "polar"_a, "size"_a, "rotation"_a = 0.0,
      R"(Decal texture coordinates uv = 0.5 + (r cos(theta - rotation), r sin(theta - rotation)) / size for
every corner of each face whose vertices were all reached (theta = 0 must be the decal's right).
Returns dict: faces (m,), corners (c,), uv (c,2), sigma (m,) = log(area 3D / area UV), folded (m,) bool.)");
  m.def(
      "decal_preview",
      [](const dgpc::Mesh& mesh, const dgpc::PolarCoordinates& polar, double size, double rotation, double aspect,
         bool mirror, double margin, double lift) {
        dgpc::DecalPreview p;
        {
          py::gil_scoped_release release;
          p = dgpc::decal_preview(mesh, polar, dgpc::PreviewOptions{size, rotation, aspect, mirror, margin, lift});
        }
        static_assert(sizeof(glm::vec2) == 2 * sizeof(float) && sizeof(glm::vec3) == 3 * sizeof(float),
                      "glm vectors are packed floats");
        const auto rows = static_cast<py::ssize_t>(p.uv.size());
        py::array_t<float> uv({rows, py::ssize_t{2}});
        py::array_t<float> positions({rows, py::ssize_t{3}});
        py::array_t<int> triangles({static_cast<py::ssize_t>(p.triangles.size() / 3), py::ssize_t{3}});
        if (rows) {
          std::memcpy(uv.mutable_data(), p.uv.data(), p.uv.size() * sizeof(glm::vec2));
          std::memcpy(positions.mutable_data(), p.positions.data(), p.positions.size() * sizeof(glm::vec3));
        }
        if (!p.triangles.empty())
          std::memcpy(triangles.mutable_data(), p.triangles.data(), p.triangles.size() * sizeof(int));
        return py::dict("faces"_a = array_of(p.faces), "vertices"_a = array_of(p.vertices), "uv"_a = uv,
                        "positions"_a = positions, "triangles"_a = triangles);
      },
      "mesh"_a, "polar"_a, "size"_a, "rotation"_a = 0.0, "aspect"_a = 1.0, "mirror"_a = false, "margin"_a = 0.05,
      "lift"_a = 0.0,
      R"(What a live preview draws, in one pass: the faces decal_uv covers whose UVs meet the decal's
rectangle (long side size, width / height aspect; folded faces only within margin of it), their
vertices (v,) each once, the vertices' uv (v,2) float32 with the rectangle at [0, 1]^2 (u flipped
if mirror), positions (v,3) float32 lifted by lift along each vertex's normal (the mean of its
drawn faces'; on the source normal's side), and triangles (t,3) int32 into those vertices (a fan
per face). Returns dict faces, vertices, uv, positions, triangles.)");

  def_relax(m, mesh_class);
}
