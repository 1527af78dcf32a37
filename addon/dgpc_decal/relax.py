"""Relax on the surface (paper Section 5.4, the "Magic Wand") on plain numpy arrays:
no bpy, testable under pytest. relax_ops.py reads and writes Blender's data.

A session holds one native mesh of an object in world space (geodesic radii are
world lengths, whatever the object's scale) and applies each dab to it with
Mesh.update_positions, so a dab costs what it touches. Moved vertices come back in
object space, ready to be written as positions and nothing else.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from . import native


@dataclass(frozen=True)
class RelaxSettings:
    beta: float = 0.5               # eq. 16's weight, (0, 1]: the brush's strength
    iterations: int = 10            # smoothing steps per pass
    passes: int = 1
    reproject: str = "original"     # 'original' or 'previous'


@dataclass
class DabResult:
    vertices: np.ndarray            # (m,) int32, moved vertices
    positions: np.ndarray           # (m,3) float64, object space
    stats: dict                     # _dgpc.relax's statistics (moved, kept, min_angle_before/after, ...)
    core_ms: float                  # DGPC + smoothing + reprojection + update_positions


def source_keywords(hit: dict) -> dict:
    """A nearest_surface_point / SurfaceLocator.nearest result as relax()'s source keywords."""
    if hit["kind"] == "vertex":
        return {"vertex": int(hit["vertex"])}
    if hit["kind"] == "edge":
        a, b, t = hit["edge"]
        return {"edge": (int(a), int(b), float(t))}
    return {"face": int(hit["face"]), "point": np.asarray(hit["point"], dtype=np.float64)}


class RelaxSession:
    """One object's mesh for a series of dabs (a brush stroke, an operator run).

    positions: (n,3) object-space positions; face_offsets, corner_vertices: Blender's
    layout; matrix: the object's 4x4 world matrix (None: identity)."""

    def __init__(self, positions, face_offsets, corner_vertices, matrix=None):
        dgpc = native.load()
        self._dgpc = dgpc
        local = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
        if len(face_offsets) < 2:
            raise ValueError("the mesh has no faces")
        self.matrix = np.eye(4) if matrix is None else np.asarray(matrix, dtype=np.float64).reshape(4, 4)
        if abs(np.linalg.det(self.matrix[:3, :3])) < 1e-300:
            raise ValueError("the object's transform is singular (a zero scale): nothing to relax")
        self._inverse = np.linalg.inv(self.matrix)
        world = self.to_world(local)
        self.mesh = dgpc.Mesh(world, np.asarray(face_offsets, dtype=np.int32),
                              np.asarray(corner_vertices, dtype=np.int32))
        self.solver = dgpc.RelaxSolver(self.mesh)
        self._locator = None
        self.n_vertices = len(local)
        self.mean_edge = self._mean_edge(world, np.asarray(face_offsets), np.asarray(corner_vertices))

    # === Transforms
    def to_world(self, local):
        local = np.asarray(local, dtype=np.float64).reshape(-1, 3)
        return local @ self.matrix[:3, :3].T + self.matrix[:3, 3]

    def to_local(self, world):
        world = np.asarray(world, dtype=np.float64).reshape(-1, 3)
        return world @ self._inverse[:3, :3].T + self._inverse[:3, 3]

    @staticmethod
    def _mean_edge(world, offsets, corners):
        nxt = np.arange(1, len(corners) + 1)
        nxt[offsets[1:] - 1] = offsets[:-1]  # each face's last corner wraps to its first
        lengths = np.linalg.norm(world[corners[nxt]] - world[corners], axis=1)
        return float(lengths.mean()) if len(lengths) else 0.0

    @property
    def locator(self):
        if self._locator is None:
            self._locator = self._dgpc.SurfaceLocator(self.mesh)
        return self._locator

    def nearest(self, world_point) -> dict:
        return self.locator.nearest(np.asarray(world_point, dtype=np.float64))

    # === Dabs
    def dab(self, source: dict, radius: float, settings: RelaxSettings = RelaxSettings(),
            movable=None, quality: bool = True) -> DabResult:
        """Relax the disk of world `radius` around `source` (relax()'s source keywords)
        and apply it to the session's mesh. `quality`: also measure the faces' quality
        before and after (stats min_angle_before/after)."""
        t0 = time.perf_counter()
        r = self.solver.compute(**source, max_distance=float(radius), beta=float(settings.beta),
                                iterations=int(settings.iterations), passes=int(settings.passes),
                                reproject=settings.reproject, movable=movable, quality=quality)
        self.mesh.update_positions(r["vertices"], r["positions"])
        core_ms = (time.perf_counter() - t0) * 1e3
        stats = {k: v for k, v in r.items() if k not in ("vertices", "positions")}
        return DabResult(r["vertices"], self.to_local(r["positions"]), stats, core_ms)

    def dab_at(self, world_point, radius: float, settings: RelaxSettings = RelaxSettings(),
               quality: bool = False) -> DabResult:
        """A brush dab at the surface point nearest to `world_point` (no quality measured by default)."""
        return self.dab(source_keywords(self.nearest(world_point)), radius, settings, quality=quality)

    def selection_disk(self, selected) -> tuple[dict, float]:
        """The source and radius of the disk around a selection: its centroid taken to
        the surface, and the selection's largest geodesic distance from there plus two
        mean edge lengths, so that every selected vertex lies inside the disk."""
        selected = np.asarray(selected, dtype=np.int64)
        if len(selected) == 0:
            raise ValueError("no vertex is selected")
        world = self.mesh.positions
        source = source_keywords(self.nearest(world[selected].mean(axis=0)))
        # Grow the query until it reaches every selected vertex (the selection may be
        # far from round); beyond the whole mesh it stops.
        extent = float(np.linalg.norm(world[selected] - world[selected].mean(axis=0), axis=1).max())
        limit = max(2.0 * extent, 4.0 * self.mean_edge, 1e-12)
        polar = self._dgpc.Solver(self.mesh)
        while True:
            p = polar.compute(**source, max_distance=limit)
            r = np.full(self.n_vertices, np.inf)
            r[p.vertices] = p.distance
            far = float(r[selected].max())
            if np.isfinite(far) or len(p.vertices) == self.n_vertices or limit > 1e30:
                break
            limit *= 2.0
        if not np.isfinite(far):
            far = float(r[np.isfinite(r)].max()) if np.isfinite(r).any() else extent
        return source, far + 2.0 * self.mean_edge


def stroke_spacing_reached(last, now, spacing_px: float) -> bool:
    """Whether the mouse moved far enough (pixels) since the last dab for a new one."""
    if last is None:
        return True
    return (now[0] - last[0]) ** 2 + (now[1] - last[1]) ** 2 >= spacing_px ** 2


def header_text(radius: float, strength: float) -> str:
    return (f"Relax on Surface brush: radius {radius:.4g}, strength {strength:.2f}   |   "
            "LMB drag: relax   Wheel: radius   Shift+Wheel: strength   Esc/RMB/Enter: finish")


def clamp_strength(value: float) -> float:
    """Strength is eq. 16's beta: within (0, 1]."""
    return float(min(1.0, max(0.05, value)))
