"""The experiments of the paper's Section 5, each returning plain data for the report.

    efficiency()      Table 1: whole-mesh queries on growing meshes, timed alternately
    exact_cases()     Table 2: plane, cone and hemisphere against their known answers
    convergence()     Figure 10: the hemisphere under dyadic refinement
    local_disks()     Tables 3-4: every (or an even subsample of) vertex as base point
    local_timing()    radius-limited queries on growing grids, DGPC against Lagrange
    distortion()      Figures 11-18: sigma per face for one decal per mesh
"""

from __future__ import annotations

import math
import statistics
import time
from dataclasses import dataclass, field

import numpy as np

from . import measures, meshes
from .methods import ALL, REQUIRES, Polar, missing_reason, on

TWO_PI = 2.0 * math.pi


class Solvers:
    """One solver per (mesh, method), built on first use and kept for the run, so a
    heat method's factorisation is paid once per mesh."""

    def __init__(self):
        self._solvers = {}

    def get(self, mesh: meshes.TriMesh, method: str):
        key = (mesh.name, mesh.n_vertices, method)
        if key not in self._solvers:
            self._solvers[key] = ALL[method](mesh)
        return self._solvers[key]

    def drop(self, mesh: meshes.TriMesh):
        for key in [k for k in self._solvers if k[:2] == (mesh.name, mesh.n_vertices)]:
            del self._solvers[key]


def usable(methods):
    """The methods whose module imports, and why the others are left out."""
    ok, skipped = [], {}
    for m in methods:
        reason = missing_reason(REQUIRES[m])
        if reason is None:
            ok.append(m)
        else:
            skipped[m] = reason
    return ok, skipped


def _ms(f):
    t = time.perf_counter()
    out = f()
    return 1e3 * (time.perf_counter() - t), out


# === Table 1

@dataclass
class EfficiencyRow:
    mesh: str
    n: int
    ms: dict = field(default_factory=dict)          # method -> median ms per whole-mesh query
    runs: dict = field(default_factory=dict)        # method -> number of timed runs
    step_ratio: dict = field(default_factory=dict)  # method -> popped / reached
    precompute_ms: dict = field(default_factory=dict)  # heat methods: construction + factorisation
    skipped: dict = field(default_factory=dict)     # method -> why it was not run


def efficiency(mesh_list, methods, solvers: Solvers, repeats=9, exact_max_vertices=13000, exact_repeats=2,
               heat_max_vertices=60000, log=print):
    """Whole-mesh queries from vertex 0, every method in turn within each repeat (after
    one untimed warm-up query each), medians over the repeats. A heat method's
    precompute is its construction plus the factorisation its first query triggers:
    construct + first query - median query."""
    rows = []
    for mesh in mesh_list:
        row = EfficiencyRow(mesh.name, mesh.n_vertices)
        active = []
        for m in methods:
            if m == "exact" and mesh.n_vertices > exact_max_vertices:
                row.skipped[m] = f"n > {exact_max_vertices:,}: whole-mesh exact runs are kept small"
                continue
            if m.startswith("VHM") and mesh.n_vertices > heat_max_vertices:
                row.skipped[m] = f"n > {heat_max_vertices:,}: factorisation beyond the run's time budget"
                continue
            try:
                t_build, solver = _ms(lambda: solvers.get(mesh, m))
                t_first, _ = _ms(lambda: solver.query(0))
            except (ValueError, RuntimeError) as err:
                row.skipped[m] = f"failed: {err}"
                continue
            active.append((m, solver, t_build + t_first))
        times = {m: [] for m, _, _ in active}
        results = {}
        for rep in range(repeats):
            # Alternate, and rotate the order so that no method always runs first.
            for m, solver, _ in active[rep % len(active):] + active[:rep % len(active)]:
                if m == "exact" and rep >= exact_repeats:
                    continue
                t, results[m] = _ms(lambda: solver.query(0))
                times[m].append(t)
        for m, _, first in active:
            row.ms[m] = statistics.median(times[m])
            row.runs[m] = len(times[m])
            if m.startswith("VHM"):
                row.precompute_ms[m] = max(first - row.ms[m], 0.0)
            q: Polar = results[m]
            if q.popped:
                row.step_ratio[m] = q.popped / len(q.vertices)
        log(f"  table 1: {mesh.name} ({mesh.n_vertices:,}) " +
            ", ".join(f"{m} {row.ms[m]:.3g} ms" for m in row.ms))
        rows.append(row)
    return rows


# === Table 2 and Figure 10: known answers

def plane_reference(mesh: meshes.TriMesh):
    """plane_triangle(): source = vertex 0 at the origin, a boundary vertex with angle
    sum 2 atan(1/2) < 2 pi, so theta is the unscaled angle from the edge to (0.5, 1)."""
    p = mesh.positions
    return np.hypot(p[:, 0], p[:, 1]), np.mod(np.arctan2(p[:, 1], p[:, 0]) - math.atan2(1.0, 0.5), TWO_PI)


def cone_reference(mesh: meshes.TriMesh):
    """cone(): source = the apex. Geodesics are straight lines on the faces (the cone is
    star-shaped from its apex): r = |v - apex|; theta = 2 pi / (6 alpha) times the
    angle from the edge to (1, 0, 0) unrolled over the faces, alpha = acos(3/4) the
    apex angle of one face."""
    q = mesh.positions - np.array([0.0, 0.0, 1.0])
    r = np.linalg.norm(q, axis=1)
    azimuth = np.mod(np.arctan2(mesh.positions[:, 1], mesh.positions[:, 0]), TWO_PI)
    sector = np.minimum(np.floor(azimuth / (math.pi / 3)).astype(int), 5)
    edge = np.stack([np.cos(sector * math.pi / 3), np.sin(sector * math.pi / 3), -np.ones(len(r))], axis=1)
    within = np.arctan2(np.linalg.norm(np.cross(edge, q), axis=1), np.einsum("ij,ij->i", edge, q))
    alpha = math.acos(0.75)
    return r, np.mod((sector * alpha + within) * TWO_PI / (6 * alpha), TWO_PI)


def sphere_reference(mesh: meshes.TriMesh):
    """hemisphere(): source = the apex (0, 0, 1) on the unit sphere: the great-circle
    distance acos(z) and direction atan2(y, x) (theta = 0 toward (1, 0, 0))."""
    p = mesh.positions
    return np.arccos(np.clip(p[:, 2], -1.0, 1.0)), np.mod(np.arctan2(p[:, 1], p[:, 0]), TWO_PI)


def cube_corner_reference(mesh: meshes.TriMesh):
    """cube_corner(): source = the corner, an interior vertex with angle sum 3 pi / 2 whose
    faces are flat and star-shaped from it: r = |v|; theta = (4/3) (phi - phi_ref), phi the
    angle unrolled counter-clockwise (normals into the octant) over z = 0 (+x to +y),
    x = 0 (+y to +z) and y = 0 (+z to +x), phi_ref that of DGPC's theta = 0 vertex."""
    p = mesh.positions
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    phi = np.where(z == 0, np.arctan2(y, x),
                   np.where(y == 0, math.pi + np.arctan2(x, z), 0.5 * math.pi + np.arctan2(z, y)))
    f = int(np.min(np.nonzero(np.any(mesh.faces == 0, axis=1))[0]))
    ref = int(mesh.faces[f][(list(mesh.faces[f]).index(0) + 1) % 3])
    return np.linalg.norm(p, axis=1), np.mod((phi - phi[ref]) * (4.0 / 3.0), TWO_PI)


def whole_errors(mesh, method, solvers: Solvers, reference) -> measures.PointErrors:
    r_ref, t_ref = reference(mesh)
    q = solvers.get(mesh, method).query(0)
    r, t = on(q, np.arange(mesh.n_vertices))
    if np.isnan(r).any():
        raise RuntimeError(f"{method} did not reach every vertex of {mesh.name}")
    return measures.point_errors(r_ref, t_ref, r, t)


@dataclass
class CaseResult:
    mesh: str
    n: int
    errors: dict = field(default_factory=dict)   # method -> PointErrors
    skipped: dict = field(default_factory=dict)


def exact_cases(cases, methods, solvers: Solvers, limits: dict, log=print):
    """cases: [(mesh, reference)]; limits: method -> max vertices to run it on."""
    out = []
    for mesh, reference in cases:
        res = CaseResult(mesh.name, mesh.n_vertices)
        for m in methods:
            if mesh.n_vertices > limits.get(m, math.inf):
                res.skipped[m] = f"n > {limits[m]:,}"
                continue
            try:
                res.errors[m] = whole_errors(mesh, m, solvers, reference)
            except (ValueError, RuntimeError) as err:
                res.skipped[m] = f"failed: {err}"
        log(f"  exact cases: {mesh.name} " + ", ".join(f"{m} d {e.d_max:.2g} a {e.a_max:.2g}"
                                                    for m, e in res.errors.items()))
        out.append(res)
    return out


def convergence(levels, methods, solvers: Solvers, limits: dict, log=print):
    """The refined hemisphere against the sphere, per level: [(level, h, n, {method: PointErrors or
    the reason it has none})]."""
    out = []
    for k in levels:
        mesh = meshes.hemisphere(k)
        errs = {}
        for m in methods:
            if mesh.n_vertices > limits.get(m, math.inf):
                errs[m] = f"n > {limits[m]:,}"
                continue
            try:
                errs[m] = whole_errors(mesh, m, solvers, sphere_reference)
            except (ValueError, RuntimeError) as err:
                errs[m] = f"failed: {err}"
        out.append((k, mesh.mean_edge_length(), mesh.n_vertices, errs))
        errs_only = {m: x for m, x in errs.items() if isinstance(x, measures.PointErrors)}
        log(f"  convergence: hemisphere^{k} " + ", ".join(f"{m} d {e.d_max:.2g} a {e.a_max:.2g}"
                                                        for m, e in errs_only.items()))
    return out


# === Tables 3 and 4

@dataclass
class DiskResult:
    mesh: str
    n: int
    radius: float
    radius_in_edges: float
    base_points: int
    stride: int
    min_disk: int                     # fewest vertices (besides the base point) in an exact disk
    stats: dict = field(default_factory=dict)     # method -> DiskStatistics
    ms_per_disk: dict = field(default_factory=dict)
    missing: dict = field(default_factory=dict)   # method -> disk vertices it did not reach
    failures: dict = field(default_factory=dict)  # method -> base points whose query raised
    # method -> disks with a vertex whose direction is off by > pi/2 while its distance
    # agrees within 1 % of the radius: two equally short paths (a cut locus in the disk)
    cut_locus: dict = field(default_factory=dict)


def disk_radius(mesh, solvers: Solvers, base_points, count=10, margin=1.05):
    """The smallest radius whose DGPC disk around every base point holds `count`
    vertices besides the base point, times `margin`. The exact disks are then
    checked (DiskResult.min_disk)."""
    dgpc = solvers.get(mesh, "DGPC")
    guess = 3.0 * mesh.mean_edge_length()
    need = 0.0
    for v in base_points:
        radius = guess
        while True:
            q = dgpc.query(v, radius)
            d = np.sort(q.distance)
            if len(d) > count and d[count] <= radius:
                need = max(need, d[count])
                break
            if len(d) >= mesh.n_vertices:
                need = max(need, d[min(count, len(d) - 1)])
                break
            radius *= 2.0
    return margin * need


def local_disks(mesh, methods, solvers: Solvers, stride=1, log=print) -> DiskResult:
    """Every `stride`-th vertex as base point, the same for every method; errors against
    the exact reference on the vertices of the exact disk (r <= radius)."""
    base_points = np.arange(0, mesh.n_vertices, stride)
    radius = disk_radius(mesh, solvers, base_points)
    exact = solvers.get(mesh, "exact")
    result = DiskResult(mesh.name, mesh.n_vertices, radius, radius / mesh.mean_edge_length(), len(base_points),
                        stride, mesh.n_vertices)
    per_disk = {m: [] for m in methods}
    spent = {m: 0.0 for m in methods}
    for m in methods:
        result.missing[m] = result.failures[m] = result.cut_locus[m] = 0
    for v in base_points:
        ref = exact.query(v, radius)
        inside = ref.distance <= radius
        disk, r_ref, t_ref = ref.vertices[inside], ref.distance[inside], ref.angle[inside]
        result.min_disk = min(result.min_disk, len(disk) - 1)
        for m in methods:
            t = time.perf_counter()
            try:
                # ExpMap's radius bounds edge-path distance, which exceeds the geodesic one.
                q = solvers.get(mesh, m).query(v, 2.0 * radius)
            except (ValueError, RuntimeError):  # RuntimeError: Lagrange's assertions
                result.failures[m] += 1
                continue
            spent[m] += time.perf_counter() - t
            r, a = on(q, disk)
            miss = np.isnan(r)
            result.missing[m] += int(miss.sum())
            if miss.all():
                continue
            per_disk[m].append(measures.point_errors(r_ref[~miss], t_ref[~miss], r[~miss], a[~miss]))
            live = ~miss & (r_ref > 0)
            off = measures.angle_difference(a[live], t_ref[live]) > 0.5 * math.pi
            result.cut_locus[m] += bool(np.any(off & (np.abs(r[live] - r_ref[live]) < 0.01 * radius)))
    for m in methods:
        result.stats[m] = measures.disk_statistics(per_disk[m], radius)
        result.ms_per_disk[m] = 1e3 * spent[m] / len(base_points)
    log(f"  tables 3-4: {mesh.name} ({len(base_points)} base points, radius {radius:.3g}) " +
        ", ".join(f"{m} d {s.max_d_max:.2g} a {s.max_a_max:.2g}" for m, s in result.stats.items()))
    return result


# === Local queries: the cost of a radius

@dataclass
class LocalTiming:
    mesh: str
    n: int
    radius: float
    source: int
    ms: dict = field(default_factory=dict)       # method -> median ms per query (the bare library call)
    reached: dict = field(default_factory=dict)  # method -> vertices with a value
    runs: int = 0


def local_timing(sizes, methods, radius_in_edges=5.0, repeats=5, log=print):
    """A fixed disk (radius = radius_in_edges grid spacings around the middle vertex) on
    unit-square grids of (k+1)^2 vertices: what a local query costs as the mesh grows.
    Each method's bare Python call (ours: Solver.compute(vertex=, max_distance=), which
    returns the sparse result; Lagrange: single_source_geodesic(..., radius=), which
    fills two per-vertex attributes), in turn, after one warm-up each, medians."""
    out = []
    for k in sizes:
        mesh = meshes.triangle_grid(k, k, 1.0 / k, name=f"grid {k + 1}²")
        v = (k // 2) * (k + 1) + k // 2
        radius = radius_in_edges / k
        row = LocalTiming(mesh.name, mesh.n_vertices, radius, v, runs=repeats)
        calls = {}
        for m in methods:
            solver = ALL[m](mesh)
            if m == "Lagrange":
                calls[m] = (lambda s=solver: s.run(v, radius), lambda s=solver: int((
                    s.surface.attribute("@geodesic_distance").data >= 0).sum()))
            else:
                calls[m] = (lambda s=solver: s.raw(v, radius), lambda s=solver: len(s.raw(v, radius).vertices))
        times = {m: [] for m in methods}
        for m in methods:
            calls[m][0]()
            row.reached[m] = calls[m][1]()
        for rep in range(repeats):
            order = methods[rep % len(methods):] + methods[:rep % len(methods)]
            for m in order:
                t, _ = _ms(calls[m][0])
                times[m].append(t)
        row.ms = {m: statistics.median(times[m]) for m in methods}
        log(f"  local timing: {mesh.name} ({mesh.n_vertices:,}) " + ", ".join(
            f"{m} {row.ms[m]:.3g} ms ({row.reached[m]} reached)" for m in methods))
        out.append(row)
        del calls
    return out


# === Figures 11-18

@dataclass
class DistortionCase:
    figure: str
    title: str
    mesh: meshes.TriMesh
    source: int
    radius: float
    view: tuple
    up: tuple = (0.0, 0.0, 1.0)
    faces: np.ndarray | None = None          # the decal's faces: every vertex within the radius
    polar: dict = field(default_factory=dict)   # method -> (distance (n,), theta (n,))
    sigma: dict = field(default_factory=dict)   # method -> (sigma, folded) over `faces`
    reference: str = ""
    display_rotation: float = 0.0   # turns the pictures of the domain so that world +x points right


def distortion(case: DistortionCase, methods, solvers: Solvers, log=print) -> DistortionCase:
    """Each method's (r, theta) around case.source; the decal's faces are those whose
    vertices are all within the radius by the reference (exact if available, else
    DGPC); sigma over those faces for every method, from the same face set."""
    n = case.mesh.n_vertices
    for m in methods:
        q = solvers.get(case.mesh, m).query(case.source, 2.0 * case.radius)
        case.polar[m] = on(q, np.arange(n))
    case.reference = "exact" if "exact" in case.polar else "DGPC"
    frame = solvers.get(case.mesh, "DGPC").raw(case.source, case.radius).frame  # rows e1, e2, normal
    axis = np.array([1.0, 0.0, 0.0]) if abs(frame[2, 0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    case.display_rotation = -math.atan2(axis @ frame[1], axis @ frame[0])
    r_ref = case.polar[case.reference][0]
    within = np.nan_to_num(r_ref, nan=np.inf) <= case.radius
    f = case.mesh.faces
    keep = within[f].all(axis=1)
    for m in methods:
        keep &= ~np.isnan(case.polar[m][0][f]).any(axis=1)
    case.faces = np.nonzero(keep)[0]
    size = 2.0 * case.radius
    for m in methods:
        uv = measures.polar_uv(*[np.nan_to_num(x) for x in case.polar[m]], size)
        case.sigma[m] = measures.face_sigma(case.mesh.positions, f[case.faces], uv, size)
    log(f"  {case.figure}: {case.title} " + ", ".join(
        f"{m} max|sigma| {np.abs(s[~fo]).max() if (~fo).any() else 0:.2f} folded {int(fo.sum())}"
        for m, (s, fo) in case.sigma.items()))
    return case
