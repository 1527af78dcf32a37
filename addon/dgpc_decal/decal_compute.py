"""One decal's patch on a cached native mesh (no bpy): the faces it covers, their
corners' UVs in the decal's own [0, 1] square, and what the live preview draws.

Shared by the stack (which writes patches into UV layers or mesh-decal objects)
and by live placement, which calls `Placer.update` on every mouse move: the
native mesh, its locator and its solver are built once and reused, and a move
costs what the decal touches.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from . import core, decal_logic, native


@dataclass(frozen=True)
class DecalShape:
    size: float                 # world size of the long side
    aspect: float = 1.0         # width / height of the image
    rotation: float = 0.0       # radians, counter-clockwise
    up: tuple | None = None     # world up, None: +Z (or +Y along +Z normals)
    margin: float = 0.05
    eps: float = 1e-12
    mirror: bool = False        # the object's transform mirrors (negative determinant)


@dataclass
class Patch:
    faces: np.ndarray           # (m,) faces inside the decal's rectangle, sorted
    face_sizes: np.ndarray      # (m,) their corner counts
    corners: np.ndarray         # (c,) their corners, face by face
    uv: np.ndarray              # (c, 2) float32, the rectangle is [0, 1]^2
    sigma: np.ndarray | None    # (m,) area distortion, None when not asked for
    folded: np.ndarray          # (m,) bool
    source: dict                # the resolved base point (core's dict)
    normal: np.ndarray          # (3,) surface normal at the base point (world)
    polar_vertices: np.ndarray  # reached vertices
    polar_distance: np.ndarray
    polar_angle: np.ndarray
    timings: dict = field(default_factory=dict)

    @property
    def max_abs_sigma(self) -> float:
        """The stretch an artist is told: 98 % of the unfolded faces stay within it."""
        if self.sigma is None:
            return 0.0
        return decal_logic.typical_stretch(self.sigma, self.folded)

    @property
    def extent(self) -> tuple:
        """The u range of the patch's corners (the decal's square is [0, 1])."""
        if len(self.uv) == 0:
            return (0.0, 1.0)
        return (float(self.uv[:, 0].min()), float(self.uv[:, 0].max()))


def resolve_source(entry, point=None, vertex=None, face=None) -> dict:
    """A solver source: a vertex, a face with its point (an anchor that still
    holds), or the nearest surface point to `point`."""
    if vertex is not None:
        if not 0 <= vertex < entry.mesh.n_vertices:
            raise ValueError(f"vertex {vertex} is out of range for {entry.mesh.n_vertices} vertices")
        return {"vertex": int(vertex)}
    if point is None:
        raise ValueError("no base point: give a vertex or a point")
    if face is not None:
        return {"face": int(face), "point": np.asarray(point, dtype=float)}
    hit = entry.nearest(np.asarray(point, dtype=float))
    if hit["kind"] == "vertex":
        return {"vertex": hit["vertex"], "face": hit["face"]}
    if hit["kind"] == "edge":
        return {"edge": hit["edge"], "face": hit["face"]}
    return {"face": hit["face"], "point": hit["point"]}


def decal_polar(entry, source: dict, shape: DecalShape, window: bool = False):
    """Geodesic polar coordinates over the decal's reach, theta = 0 along its right;
    and the surface normal at the source.

    window=True (the live preview) limits the query to the decal's rectangle (with
    the margin) instead of its circumscribed disk: the faces meeting it come whole
    with the disk query's values (README, "Guarantees"), for about 60 % of the work."""
    dgpc = native.load()
    decal_logic.decal_extent(shape.size, shape.aspect)  # refuses a bad size or aspect
    solver = entry.solver
    probe = solver.compute(**source, max_distance=1e-300)
    normal = probe.frame[2]
    up = np.asarray(shape.up, dtype=float) if shape.up is not None else core.default_up(normal)
    if np.linalg.norm(np.cross(up, normal)) <= 1e-6 * np.linalg.norm(up) * np.linalg.norm(normal):
        up = core.default_up(normal)  # the view looks straight along the normal
    right = dgpc.decal_right(up, normal)
    radius = decal_logic.reach_radius(shape.size, shape.aspect, shape.margin)
    limit = None
    if window:
        width, height = decal_logic.decal_extent(shape.size, shape.aspect)
        # decal_preview's rectangle: rotation as it is given there, grown by the margin
        # within which it keeps folded faces.
        limit = (0.5 * width * (1.0 + shape.margin), 0.5 * height * (1.0 + shape.margin),
                 -shape.rotation if shape.mirror else shape.rotation)
    polar = solver.compute(**source, direction=right, max_distance=radius, eps=shape.eps, cover_faces=True,
                           window=limit)
    return polar, np.asarray(normal, dtype=float)


def compute_patch(entry, source: dict, shape: DecalShape, with_sigma: bool = True) -> Patch:
    """The decal's patch around `source` (see resolve_source). Raises ValueError."""
    dgpc = native.load()
    clock = time.perf_counter
    t0 = clock()
    mesh = entry.mesh
    polar, normal = decal_polar(entry, source, shape)
    t1 = clock()
    decal = dgpc.decal_uv(mesh, polar, shape.size, -shape.rotation if shape.mirror else shape.rotation)
    uv = decal["uv"]
    if shape.mirror:
        uv[:, 0] = 1.0 - uv[:, 0]
    decal_logic.square_to_rect(uv, shape.size, shape.aspect)
    offsets = entry.arrays.face_offsets
    face_sizes = offsets[decal["faces"] + 1] - offsets[decal["faces"]]  # the decal's faces only, not O(mesh)
    # As in core.stamp: a folded face counts only near the rectangle (beyond a cut
    # locus its reversed UV polygon could wrap around the image).
    overlaps, near = core.face_flags(uv, face_sizes, 0.5 * (1.0 + shape.margin))
    folded = decal["folded"]
    inside = overlaps & (~folded | near)
    keep = core.repeat_per_corner(inside, face_sizes)
    patch = Patch(faces=decal["faces"][inside], face_sizes=face_sizes[inside], corners=decal["corners"][keep],
                  uv=uv[keep].astype(np.float32), sigma=decal["sigma"][inside] if with_sigma else None,
                  folded=folded[inside], source=polar.source, normal=normal,
                  polar_vertices=polar.vertices, polar_distance=polar.distance, polar_angle=polar.angle)
    patch.timings = {"dgpc": t1 - t0, "uv": clock() - t1}
    return patch


def fan_triangles(face_sizes: np.ndarray) -> np.ndarray:
    """(t, 3) indices into a face-by-face corner list: each face of k corners as the
    fan (0, i, i + 1), i = 1 .. k - 2."""
    face_sizes = np.asarray(face_sizes, dtype=np.int64)
    if len(face_sizes) == 0:
        return np.zeros((0, 3), dtype=np.int32)
    starts = np.concatenate(([0], np.cumsum(face_sizes)[:-1]))
    k = int(face_sizes[0])
    if np.all(face_sizes == k):  # all quads or all triangles: no per-face loop
        i = np.arange(1, k - 1)
        first = np.repeat(starts, k - 2)
        second = (starts[:, None] + i[None, :]).ravel()
        return np.stack([first, second, second + 1], axis=1).astype(np.int32)
    counts = face_sizes - 2
    first = np.repeat(starts, counts)
    offset = np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts) + 1
    second = first + offset
    return np.stack([first, second, second + 1], axis=1).astype(np.int32)


@dataclass
class Preview:
    """What the GPU draws: triangles of the covered faces over their vertices (each
    once), lifted a little along the vertex normals on the base normal's side, with
    the decal's UVs (world space)."""
    positions: np.ndarray       # (v, 3) float32, one per entry of `vertices`
    uv: np.ndarray              # (v, 2) float32
    indices: np.ndarray         # (t, 3) int32 into `vertices`
    vertices: np.ndarray        # (v,) the mesh vertices drawn
    centre: np.ndarray          # (3,) the base point
    patch: Patch


class Placer:
    """Live placement on one mesh (world-space arrays): `update` gives the preview for
    a surface point under the mouse. Reuses the cache entry's mesh, locator and solver."""

    def __init__(self, cache: core.MeshCache, arrays: core.MeshArrays, key=None, lift: float = 1e-3):
        self.arrays = arrays
        self.entry = cache.get(arrays, False, key)
        self.entry.nearest(np.zeros(3))  # the first query scans; from the second on, the grid answers
        self.entry.nearest(np.zeros(3))
        # The solver builds each vertex's fan records on first use. Building them all
        # up front (one whole-mesh query) was tried and dropped: the records then lie in
        # that sweep's order, and a local query over them took twice as long
        # (1M-vertex grid, 21k reached: 23-34 ms against 11-13 ms).
        self.lift = lift                # relative to the decal size
        self.last = None

    def update(self, point, shape: DecalShape, timings: dict | None = None) -> Preview:
        """The preview at the surface point nearest `point`: the faces and UVs the stamp
        would write there (no sigma), as lifted triangles over shared vertices, in one
        native pass."""
        dgpc = native.load()
        clock = time.perf_counter
        t0 = clock()
        source = resolve_source(self.entry, point=point)
        t1 = clock()
        polar, normal = decal_polar(self.entry, source, shape, window=True)
        t2 = clock()
        out = dgpc.decal_preview(self.entry.mesh, polar, shape.size,
                                 -shape.rotation if shape.mirror else shape.rotation, shape.aspect, shape.mirror,
                                 shape.margin, shape.size * self.lift)
        t3 = clock()
        faces = out["faces"]
        offsets = self.arrays.face_offsets
        # The patch's uv is per drawn vertex here (Preview.vertices), not per corner.
        patch = Patch(faces=faces, face_sizes=offsets[faces + 1] - offsets[faces], corners=np.zeros(0, np.int32),
                      uv=out["uv"], sigma=None, folded=np.zeros(len(faces), dtype=bool), source=polar.source,
                      normal=normal, polar_vertices=polar.vertices, polar_distance=polar.distance,
                      polar_angle=polar.angle)
        preview = Preview(positions=out["positions"], uv=out["uv"], indices=out["triangles"], vertices=out["vertices"],
                          centre=np.asarray(source.get("point", point), dtype=float), patch=patch)
        t4 = clock()
        if timings is not None:
            # 'uv' is the native pass that gives UVs, lifted corners and triangles at once.
            timings.update(locate=t1 - t0, dgpc=t2 - t1, uv=t3 - t2, triangles=t4 - t3, total=t4 - t0)
        self.last = preview
        return preview


def face_polygon(arrays: core.MeshArrays, face: int) -> np.ndarray | None:
    """The face's corner positions, or None when the index is out of range."""
    if not 0 <= face < len(arrays.face_offsets) - 1:
        return None
    a, b = arrays.face_offsets[face], arrays.face_offsets[face + 1]
    return np.asarray(arrays.positions, dtype=float)[arrays.corner_vertices[a:b]]


def anchor_source(entry, arrays: core.MeshArrays, face: int, point, size: float) -> dict:
    """The base point of a stored decal: its face while the point still lies on it,
    else the nearest surface point to the point."""
    polygon = face_polygon(arrays, face)
    if polygon is not None and decal_logic.anchor_face_holds(polygon, point, size):
        source = resolve_source(entry, point=point, face=face)
        try:  # the core's own test of the point (a point on the face's edge may fall just outside it)
            entry.solver.compute(**source, max_distance=1e-300)
            return source
        except ValueError:
            pass
    return resolve_source(entry, point=point)


def source_face_point(source: dict, arrays: core.MeshArrays) -> tuple:
    """A (face, point) anchor for a resolved source."""
    positions = arrays.positions  # rows taken as float, not the whole array (24 MB at 1M vertices)
    face = int(source.get("face", -1))
    if source.get("kind") == "vertex" or ("vertex" in source and "point" not in source):
        v = int(source["vertex"])
        point = np.asarray(positions[v], dtype=float)
        if face < 0:
            hits = np.flatnonzero(arrays.corner_vertices == v)
            face = int(np.searchsorted(arrays.face_offsets, hits[0], side="right") - 1) if len(hits) else -1
        return face, point
    if "edge" in source:
        a, b, t = source["edge"]
        return face, (1.0 - t) * np.asarray(positions[a], dtype=float) + t * np.asarray(positions[b], dtype=float)
    return face, np.asarray(source["point"], dtype=float)
