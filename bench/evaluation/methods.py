"""The compared methods behind one interface: a solver per mesh, queries from a vertex.

    DGPC      _dgpc.Solver (ours)
    ExpMap    _dgpc.ExpMapSolver (ours; Schmidt, Grimm & Wyvill 2006)
    VHM       potpourri3d's log map, default strategy 'AffineLocal' (Affine Heat
              Method, Soliman & Sharp 2025: what potpourri3d 1.4 gives a user)
    VHM-2019  the same solver with strategy 'VectorHeat' (the log map of the
              Vector Heat Method paper, Sharp, Soliman & Crane 2019)
    Lagrange  Adobe Lagrange's DGPC (PyPI adobe-lagrange, lagrange.geodesic.GeodesicEngineDGPC):
              triangle meshes only, the source given as a face and barycentric
              coordinates, theta in (-pi, pi] from a `ref_dir`
    exact     _dgpc_exact.ExactSolver (CGAL's exact geodesics; the paper's TraceGPC)
    Dijkstra  _dgpc.GraphDistanceSolver (edge-graph distances: the speed floor)

Every query returns a `Polar`: reached vertices (sorted), r and theta in DGPC's
vertex-source convention (theta = 0 along the edge to the vertex after the
source in its lowest-index face, counter-clockwise, scaled by 2 pi / angle sum
at interior vertices). The heat methods always solve on the whole mesh.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass

import numpy as np

from .vector_heat import VectorHeatLogMap

TWO_PI = 2.0 * math.pi


@dataclass
class Polar:
    vertices: np.ndarray
    distance: np.ndarray
    angle: np.ndarray
    popped: int = 0


def missing_reason(module: str) -> str | None:
    try:
        importlib.import_module(module)
        return None
    except ImportError as e:
        return f"{module} not importable ({e})"


class _Native:
    cls = ""

    def __init__(self, mesh):
        import _dgpc

        self.mesh = _dgpc.Mesh(*mesh.csr())
        self.solver = getattr(_dgpc, self.cls)(self.mesh)

    def query(self, vertex: int, max_distance: float = np.inf) -> Polar:
        r = self.solver.compute(vertex=int(vertex), max_distance=max_distance)
        return Polar(r.vertices, r.distance, r.angle, r.popped)

    def raw(self, vertex: int, max_distance: float = np.inf):
        """The module's own result object (PolarCoordinates), for _dgpc.decal_uv."""
        return self.solver.compute(vertex=int(vertex), max_distance=max_distance)


class DGPC(_Native):
    name, cls = "DGPC", "Solver"


class ExpMap(_Native):
    name, cls = "ExpMap", "ExpMapSolver"


class Dijkstra:
    name = "Dijkstra"

    def __init__(self, mesh):
        import _dgpc

        self.mesh = _dgpc.Mesh(*mesh.csr())
        self.solver = _dgpc.GraphDistanceSolver(self.mesh)

    def query(self, vertex: int, max_distance: float = np.inf) -> Polar:
        g = self.solver.compute(int(vertex), max_distance)
        return Polar(g.vertices, g.distance, np.zeros(len(g.vertices)), g.popped)


class VHM:
    name, strategy = "VHM", "AffineLocal"

    def __init__(self, mesh):
        self.log_map = VectorHeatLogMap(mesh, self.strategy)
        self.n = mesh.n_vertices

    def query(self, vertex: int, max_distance: float = np.inf) -> Polar:
        distance, angle = self.log_map.compute(vertex)
        keep = np.nonzero(distance <= max_distance)[0] if np.isfinite(max_distance) else np.arange(self.n)
        return Polar(keep, distance[keep], angle[keep])


class VHM2019(VHM):
    name, strategy = "VHM-2019", "VectorHeat"


class Lagrange:
    """Adobe Lagrange's DGPC in DGPC's vertex-source convention.

    Lagrange's convention (GeodesicEngineDGPC::single_source_geodesic, adobe-lagrange
    6.49): the source is a facet and barycentric (u, v) (p = (1-u-v) p0 + u p1 + v p2);
    a point within 1e-12 of a corner is that vertex. For a vertex source theta is
    measured counter-clockwise about the seed facet's normal (the faces' orientation,
    as ours) from `ref_dir` projected onto the seed facet's plane: the facet's first
    other corner gets its angle in that plane, the rest of the one-ring follows by
    corner angles scaled by 2 pi / angle sum at interior vertices and unscaled at
    boundary vertices (as ours, up to boundary vertices whose angle sum exceeds
    2 pi, which we scale to 2 pi), wrapped into (-pi, pi]. Unreached vertices get
    distance -1. The results are written to two per-vertex attributes of the mesh.

    So Lagrange's theta is ours plus one constant per query. Mapping: the source is
    our vertex as a corner of its lowest-index face (the face that defines our
    theta = 0 edge), ref_dir is that edge, and theta = (Lagrange's theta - Lagrange's
    theta at our reference vertex) mod 2 pi, which removes the constant exactly,
    whatever Lagrange did with the projection."""

    name = "Lagrange"

    def __init__(self, mesh):
        import lagrange
        import lagrange.geodesic

        self.positions = np.asarray(mesh.positions, dtype=np.float64)
        self.faces = np.asarray(mesh.faces)
        self.surface = lagrange.SurfaceMesh()
        self.surface.add_vertices(self.positions)
        self.surface.add_triangles(self.faces.astype(np.uint32))
        self.engine = lagrange.geodesic.GeodesicEngineDGPC(self.surface)
        n, nf = len(self.positions), len(self.faces)
        first = np.full(n, nf, dtype=np.int64)
        np.minimum.at(first, self.faces.reshape(-1), np.repeat(np.arange(nf), 3))
        self.first_face = first

    def seed(self, vertex: int):
        """(facet, barycentric (u, v), our reference vertex) for a vertex source."""
        f = int(self.first_face[vertex])
        if f >= len(self.faces):
            raise ValueError(f"vertex {vertex} is in no face")
        corner = int(np.nonzero(self.faces[f] == vertex)[0][0])
        return f, ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))[corner], int(self.faces[f][(corner + 1) % 3])

    def run(self, vertex: int, max_distance: float = np.inf, ref_dir=None):
        """The bare library call (what a Python user of Lagrange times): fills the
        mesh's attributes; returns the seed's reference vertex. ref_dir: Lagrange's
        theta = 0 direction (default: our theta = 0 edge); the mapped theta is ours
        whatever it is."""
        f, bc, ref = self.seed(vertex)
        direction = self.positions[ref] - self.positions[vertex] if ref_dir is None else np.asarray(ref_dir, float)
        self.engine.single_source_geodesic(f, bc, ref_dir=direction.tolist(),
                                           radius=float(max_distance) if np.isfinite(max_distance) else -1.0)
        return ref

    def query(self, vertex: int, max_distance: float = np.inf, ref_dir=None) -> Polar:
        ref = self.run(vertex, max_distance, ref_dir)
        distance = self.surface.attribute("@geodesic_distance").data
        angle = self.surface.attribute("@polar_angle").data
        keep = np.nonzero(distance >= 0.0)[0]
        theta = np.mod(angle[keep] - angle[ref], TWO_PI)
        theta[keep == vertex] = 0.0
        return Polar(keep, distance[keep].copy(), theta)


class Exact:
    name = "exact"

    def __init__(self, mesh):
        import _dgpc_exact

        self.solver = _dgpc_exact.ExactSolver(*mesh.csr())

    def query(self, vertex: int, max_distance: float = np.inf) -> Polar:
        r = self.solver.compute(int(vertex), max_distance)
        return Polar(np.asarray(r.vertices), np.asarray(r.distance), np.asarray(r.angle))


ALL = {m.name: m for m in (DGPC, ExpMap, VHM, VHM2019, Lagrange, Exact, Dijkstra)}
REQUIRES = {"DGPC": "_dgpc", "ExpMap": "_dgpc", "Dijkstra": "_dgpc", "VHM": "potpourri3d",
            "VHM-2019": "potpourri3d", "Lagrange": "lagrange.geodesic", "exact": "_dgpc_exact"}


def on(query: Polar, vertices: np.ndarray):
    """(distance, angle) of `query` at `vertices`; NaN where the query did not reach."""
    vertices = np.asarray(vertices)
    r, t = np.full(len(vertices), np.nan), np.full(len(vertices), np.nan)
    if len(query.vertices):
        pos = np.searchsorted(query.vertices, vertices).clip(max=len(query.vertices) - 1)
        hit = query.vertices[pos] == vertices
        r[hit], t[hit] = query.distance[pos[hit]], query.angle[pos[hit]]
    return r, t
