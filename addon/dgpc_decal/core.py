"""Decal stamping logic on plain numpy arrays: no bpy, testable under pytest.

A stamp maps a decal square of world size S, centred at a base point, onto the
surface with geodesic polar coordinates (r, theta), theta = 0 along the decal's
right = up x normal:

    uv = 0.5 + (r cos(theta - phi), r sin(theta - phi)) / S

Every face the decal's disk reaches into gets exact UVs; all other corners get
OUTSIDE_UV, so a clipped image never shows there.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from . import native

OUTSIDE_UV = (-1.0, -1.0)
NEUTRAL = (0.5, 0.5, 0.5, 1.0)  # faces outside the decal
FOLDED = (0.0, 0.0, 0.0, 1.0)   # faces that fold over in the parameter domain
UNREACHED_DISTANCE = -1.0       # per-vertex distance attribute where the query did not reach
SIGMA_FLOOR = 1e-3              # |sigma| below this (0.1 % area change) is noise: colours stay white


@dataclass(frozen=True)
class StampSettings:
    size: float                     # world size S of the decal square
    rotation: float = 0.0           # phi, radians, counter-clockwise
    up: tuple | None = None         # world up; None: +Z, or +Y where +Z is along the normal
    eps: float = 1e-12              # DGPC acceptance threshold
    margin: float = 0.05            # extra radius beyond the square's half-diagonal, relative
    strict: bool = False            # refuse tolerated mesh defects
    up_is_hint: bool = False        # up parallel to the normal: fall back to default_up instead of failing
    mirror: bool = False            # the surface is seen mirrored (negative-determinant transform)


@dataclass(frozen=True)
class BasePoint:
    vertex: int | None = None       # a vertex index, or
    point: tuple | None = None      # a 3D point (object space), taken to the nearest surface point


@dataclass
class MeshArrays:
    positions: np.ndarray           # (n,3) float32 or float64
    face_offsets: np.ndarray        # (F+1,) int: Blender's loop_start plus the total
    corner_vertices: np.ndarray     # (C,) int: loops' vertex_index
    # Corner edges and edge vertices, where the reader has them cheaply (Blender
    # 4.x): with the corner vertices they fix the faces (see same_faces_as).
    corner_edges: np.ndarray | None = None
    edge_vertices: np.ndarray | None = None
    # The arrays whose faces these were found equal to (same_faces_as), which spares
    # same_as comparing the corners again.
    faces_verified_against: "MeshArrays | None" = field(default=None, repr=False, compare=False)
    # Whether the caller gives up these arrays (never changes them again): a cache
    # may then keep them instead of copies.
    handed_over: bool = field(default=False, repr=False, compare=False)

    def same_faces_as(self, other: "MeshArrays | None", n_faces: int) -> bool:
        """Whether `other`'s (validated) face offsets hold for these corners in
        `n_faces` faces, known without reading offsets: the same face count,
        corner vertices, corner edges and edge vertices. Each corner's edge joins
        it to the next corner of its face. At the first corner where the faces
        would differ, the new one must end where the old one went on (the old
        faces repeated no vertex), so faces could only merge; the same count
        rules that out. (Without the count, (0,1,2)(0,2,3) and (0,1,2,0,2,3) agree.)"""
        if other is None or other.corner_edges is None or other.edge_vertices is None:
            return False
        if len(other.face_offsets) != n_faces + 1:
            return False
        return all(a is not None and a.shape == b.shape and np.array_equal(a, b) for a, b in (
            (self.corner_vertices, other.corner_vertices), (self.corner_edges, other.corner_edges),
            (self.edge_vertices, other.edge_vertices)))

    @staticmethod
    def from_blender_layout(positions, loop_start, loop_total, corner_vertices):
        offsets = np.empty(len(loop_start) + 1, dtype=np.int32)
        offsets[:-1] = loop_start
        offsets[-1] = len(corner_vertices)
        # Blender stores each face's loops contiguously, in face order.
        if not np.array_equal(np.diff(offsets), np.asarray(loop_total)):
            raise ValueError("faces' corners are not stored contiguously in face order")
        return MeshArrays(np.asarray(positions), offsets, np.asarray(corner_vertices))

    def same_as(self, other: "MeshArrays") -> bool:
        pairs = [(self.positions, other.positions)]
        if self.faces_verified_against is not other and other.faces_verified_against is not self:
            pairs += [(self.face_offsets, other.face_offsets), (self.corner_vertices, other.corner_vertices)]
        return all(a is b or (a.shape == b.shape and np.array_equal(a, b)) for a, b in pairs)


@dataclass
class StampResult:
    corner_uv: np.ndarray           # (C,2) float32
    corner_color: np.ndarray | None  # (C,4) float32, distortion colours
    vertex_distance: np.ndarray     # (n,) float32, UNREACHED_DISTANCE where not reached
    vertex_angle: np.ndarray        # (n,) float32
    covered_faces: int
    max_abs_sigma: float
    folded_faces: int
    defects: dict = field(default_factory=dict)
    source: dict = field(default_factory=dict)


def row_words(rows: np.ndarray) -> np.ndarray:
    """A C-contiguous (n, 2) or (n, 4) float32 array seen as n words of 8 or 16
    bytes, one per row (a view: writes go through)."""
    if rows.dtype != np.float32 or rows.ndim != 2 or rows.shape[1] not in (2, 4) or not rows.flags.c_contiguous:
        raise ValueError(f"row_words needs C-contiguous (n, 2) or (n, 4) float32 rows, got {rows.dtype} {rows.shape}")
    return rows.view(np.uint64 if rows.shape[1] == 2 else np.complex128).reshape(len(rows))


def filled_rows(n: int, row) -> np.ndarray:
    """(n, len(row)) float32, every row equal to `row`. Filled as one value per row
    (the row's bytes), several times faster than broadcasting at millions of rows."""
    row = np.asarray(row, dtype=np.float32)
    out = np.empty((n, len(row)), dtype=np.float32)
    row_words(out)[:] = row_words(row.reshape(1, -1))[0]
    return out


class _Entry:
    """A cached native mesh with its solver and the output buffers of its last stamp.
    Buffers are updated sparsely: only the previous stamp's corners and vertices are
    reset, so a stamp costs what the decal touches, not the whole mesh."""

    def __init__(self, arrays: MeshArrays, strict: bool, with_colors: bool = False):
        dgpc = native.load()
        # The native mesh builds with the GIL released, on a second thread, while
        # this one copies the arrays and fills the output buffers (a third of a
        # first stamp at 1M vertices). The mesh's ValueError comes out of result().
        with ThreadPoolExecutor(max_workers=1) as pool:
            building = pool.submit(dgpc.Mesh, arrays.positions, arrays.face_offsets, arrays.corner_vertices,
                                   strict=strict)
            # The cache compares later reads with these: it keeps copies, unless the
            # reader handed the arrays over (read fresh for this stamp, held by no one).
            copy = (lambda a: a) if arrays.handed_over else (lambda a: None if a is None else a.copy())
            self.arrays = MeshArrays(copy(arrays.positions), copy(arrays.face_offsets), copy(arrays.corner_vertices),
                                     copy(arrays.corner_edges), copy(arrays.edge_vertices))
            n_corners, n = len(arrays.corner_vertices), len(arrays.positions)
            self.corner_uv = filled_rows(n_corners, OUTSIDE_UV)
            self.corner_color = filled_rows(n_corners, NEUTRAL) if with_colors else None
            self.vertex_distance = np.full(n, UNREACHED_DISTANCE, dtype=np.float32)
            self.vertex_angle = np.zeros(n, dtype=np.float32)
            self.mesh = building.result()
        self.strict = strict
        self.checked = None  # the handed-over arrays last found equal to these
        self.solver = dgpc.Solver(self.mesh)
        self.last_corners = np.zeros(0, dtype=np.int64)
        self.last_vertices = np.zeros(0, dtype=np.int64)
        self.last_color_corners = self.last_corners

    def nearest(self, point):
        """Nearest surface point. The first query scans the faces; from the second
        on, a grid built once answers it (a mesh stamped once never pays for it)."""
        dgpc = native.load()
        self._queries = getattr(self, "_queries", 0) + 1
        if self._queries == 1:
            return dgpc.nearest_surface_point(self.mesh, point)
        if getattr(self, "_locator", None) is None:
            self._locator = dgpc.SurfaceLocator(self.mesh)
        return self._locator.nearest(point)

    def colors(self):
        if self.corner_color is None:
            self.corner_color = filled_rows(len(self.corner_uv), NEUTRAL)
            self.last_color_corners = np.zeros(0, dtype=np.int64)  # a fresh buffer holds no decal
        return self.corner_color

    # Full-size layers holding one decal, made from the buffers by resetting the last
    # decal's rows and writing this one's: what a fresh OUTSIDE/NEUTRAL/UNREACHED
    # array with the decal written into it holds, byte for byte, at the decal's cost
    # (a fresh 64 MB array costs its page faults on every stamp). Each returns the
    # buffer, valid until the next call; a caller writes it to Blender at once.

    def uv_layer(self, corners, uv) -> np.ndarray:
        """(C, 2) float32: OUTSIDE_UV, and `uv` at `corners`."""
        words = row_words(self.corner_uv)
        words[self.last_corners] = row_words(np.array([OUTSIDE_UV], np.float32))[0]
        words[corners] = row_words(np.ascontiguousarray(uv, dtype=np.float32))
        self.last_corners = np.array(corners, dtype=np.int64)  # a copy: the caller may reuse its array
        return self.corner_uv

    def color_layer(self, corners, colors) -> np.ndarray:
        """(C, 4) float32: NEUTRAL, and `colors` (one row per corner) at `corners`."""
        words = row_words(self.colors())
        words[self.last_color_corners] = row_words(np.array([NEUTRAL], np.float32))[0]
        words[corners] = row_words(np.ascontiguousarray(colors, dtype=np.float32))
        self.last_color_corners = np.array(corners, dtype=np.int64)
        return self.corner_color

    def point_layers(self, vertices, distance, angle) -> tuple:
        """(n,) float32 twice: UNREACHED_DISTANCE and 0, and `distance`, `angle` at `vertices`."""
        self.vertex_distance[self.last_vertices] = UNREACHED_DISTANCE
        self.vertex_angle[self.last_vertices] = 0.0
        self.vertex_distance[vertices] = distance
        self.vertex_angle[vertices] = angle
        self.last_vertices = np.array(vertices, dtype=np.int64)
        return self.vertex_distance, self.vertex_angle


class MeshCache:
    """Native meshes reused across stamps while the mesh data stays the same
    (compared exactly, array by array), keyed by the caller's mesh identity."""

    def __init__(self, capacity: int = 4):
        self.capacity = capacity
        self._entries: dict = {}

    def clear(self):
        self._entries.clear()

    def known_arrays(self, key) -> MeshArrays | None:
        """The arrays last cached for the caller's mesh `key` (either strictness)."""
        for (k, _), entry in reversed(self._entries.items()):
            if k == key:
                return entry.arrays
        return None

    def get(self, arrays: MeshArrays, strict: bool = False, key=None, with_colors: bool = False) -> _Entry:
        """The cached entry for these arrays, built if needed (`with_colors`: with
        its colour buffer too)."""
        key = (key, strict)
        entry = self._entries.pop(key, None)
        # Arrays handed over and found equal once are not compared again (one stamp
        # asks for its entry several times).
        if entry is None or not (entry.checked is arrays or entry.arrays.same_as(arrays)):
            entry = _Entry(arrays, strict, with_colors)
        entry.checked = arrays if arrays.handed_over else None
        self._entries[key] = entry  # most recently used last
        while len(self._entries) > self.capacity:
            self._entries.pop(next(iter(self._entries)))
        return entry


def default_up(normal) -> np.ndarray:
    """+Z, or +Y where +Z is (nearly) along the normal."""
    n = np.asarray(normal, dtype=float)
    return np.array([0.0, 1.0, 0.0]) if abs(n[2]) > 0.999 * np.linalg.norm(n) else np.array([0.0, 0.0, 1.0])


def distortion_colors(sigma, folded, inside) -> np.ndarray:
    """Per-face RGBA: white for sigma = 0, blue for stretch, red for compression,
    scaled by the largest |sigma| inside the decal (at least SIGMA_FLOOR, so that
    float32 noise on a flat surface stays white); black where folded; neutral outside."""
    sigma = np.asarray(sigma, dtype=float)
    folded, inside = np.asarray(folded, dtype=bool), np.asarray(inside, dtype=bool)
    live = inside & ~folded
    scale = max(float(np.max(np.abs(sigma[live]))) if np.any(live) else 0.0, SIGMA_FLOOR)
    # Stretch fades red and green (towards blue), compression green and blue (towards
    # red), both by t = |sigma| / scale; at sigma = 0, t = 0 and both are white.
    fade = (1.0 - np.minimum(np.abs(sigma) / scale, 1.0)).astype(np.float32)
    colors = filled_rows(len(sigma), NEUTRAL)
    colors[:, 0] = np.where(live, np.where(sigma > 0, fade, np.float32(1)), colors[:, 0])
    colors[:, 1] = np.where(live, fade, colors[:, 1])
    colors[:, 2] = np.where(live, np.where(sigma < 0, fade, np.float32(1)), colors[:, 2])
    colors[:, 3] = np.where(live, np.float32(1), colors[:, 3])
    row_words(colors)[inside & folded] = row_words(np.array([FOLDED], np.float32))[0]
    return colors


def _uniform_size(face_sizes) -> int:
    """The faces' common size, or 0 when sizes differ (or there are no faces)."""
    if len(face_sizes) == 0 or face_sizes.min() != face_sizes.max():
        return 0
    return int(face_sizes[0])


def repeat_per_corner(values, face_sizes):
    """values (per face, first axis) repeated for each of the face's corners."""
    k = _uniform_size(face_sizes)
    return np.repeat(values, k, axis=0) if k else np.repeat(values, face_sizes, axis=0)


def face_flags(uv, face_sizes, near_reach: float):
    """Per face (corners consecutive, face by face): whether its UV box meets the
    unit square, and whether some corner lies within `near_reach` of the centre
    (0.5, 0.5) in the max norm. From one byte per corner: a face misses the square
    exactly when all its corners lie beyond one of its four sides, so the bitwise
    AND over its corners of their side bits (and of a 'far' bit) tells both.
    Faces of one size (all quads, all triangles) combine along a reshaped axis."""
    u, v = uv[:, 0], uv[:, 1]
    codes = (u < 0.0).view(np.uint8)
    codes |= (u > 1.0).view(np.uint8) << 1
    codes |= (v < 0.0).view(np.uint8) << 2
    codes |= (v > 1.0).view(np.uint8) << 3
    codes |= ((np.abs(u - 0.5) > near_reach) | (np.abs(v - 0.5) > near_reach)).view(np.uint8) << 4
    k = _uniform_size(face_sizes)
    if k:
        per_face = codes.reshape(-1, k)
        common = per_face[:, 0].copy()
        for c in range(1, k):
            common &= per_face[:, c]
    elif len(face_sizes) == 0:
        common = np.zeros(0, dtype=np.uint8)
    else:
        starts = np.concatenate(([0], np.cumsum(face_sizes)[:-1])).astype(np.int64)
        common = np.bitwise_and.reduceat(codes, starts)
    return (common & 0x0F) == 0, (common & 0x10) == 0


def stamp(cache: MeshCache, arrays: MeshArrays, base: BasePoint, settings: StampSettings,
          with_colors: bool = True, key=None) -> StampResult:
    """Compute the decal UVs (and distortion colours) for one stamp. Raises ValueError.
    The result's arrays belong to the cache entry and stay valid until its next stamp."""
    if not (settings.size > 0 and math.isfinite(settings.size)):
        raise ValueError(f"decal size must be a positive number, got {settings.size}")
    if len(arrays.face_offsets) < 2:
        raise ValueError("the mesh has no faces")
    dgpc = native.load()
    entry = cache.get(arrays, settings.strict, key, with_colors=with_colors)
    mesh, solver = entry.mesh, entry.solver

    if base.vertex is not None:
        if not 0 <= base.vertex < mesh.n_vertices:
            raise ValueError(f"vertex {base.vertex} is out of range for {mesh.n_vertices} vertices")
        source = {"vertex": int(base.vertex)}
    elif base.point is not None:
        hit = entry.nearest(np.asarray(base.point, dtype=float))
        if hit["kind"] == "vertex":  # the face hint keeps the picked side of a bow-tie or fin
            source = {"vertex": hit["vertex"], "face": hit["face"]}
        elif hit["kind"] == "edge":
            source = {"edge": hit["edge"], "face": hit["face"]}
        else:
            source = {"face": hit["face"], "point": hit["point"]}
    else:
        raise ValueError("no base point: give a vertex or a point")

    # The normal at the source fixes right = up x normal; a one-ring query is enough.
    probe = solver.compute(**source, max_distance=1e-300)
    normal = probe.frame[2]
    up = np.asarray(settings.up, dtype=float) if settings.up is not None else default_up(normal)
    if settings.up_is_hint and np.linalg.norm(np.cross(up, normal)) <= 1e-6 * np.linalg.norm(up) * np.linalg.norm(normal):
        up = default_up(normal)  # e.g. the view looks straight down on the surface
    right = dgpc.decal_right(up, normal)

    radius = settings.size * math.sqrt(0.5) * (1.0 + settings.margin)
    polar = solver.compute(**source, direction=right, max_distance=radius, eps=settings.eps, cover_faces=True)
    # Seen mirrored, the computed right points left and angles run clockwise:
    # mirror u and the rotation so that the image reads as it should.
    decal = dgpc.decal_uv(mesh, polar, settings.size, -settings.rotation if settings.mirror else settings.rotation)
    if settings.mirror:
        decal["uv"][:, 0] = 1.0 - decal["uv"][:, 0]
    corners = decal["corners"]

    # Faces inside the decal: their UV box meets the unit square. A folded face
    # counts only near the square: far away (beyond a cut locus, e.g. the far side
    # of a cube) its reversed UV polygon can wrap around the square, and it would
    # show a mirrored copy of the image. Those faces get OUTSIDE_UV instead.
    faces = decal["faces"]
    face_sizes = arrays.face_offsets[faces + 1] - arrays.face_offsets[faces]
    uv = decal["uv"]
    overlaps, near = face_flags(uv, face_sizes, 0.5 * (1.0 + settings.margin))
    folded = decal["folded"]
    inside = overlaps & (~folded | near)
    kept_faces = ~(overlaps & folded & ~near)
    every = bool(kept_faces.all())  # the common case: no far folded face to drop
    keep = None if every else repeat_per_corner(kept_faces, face_sizes)
    kept = (lambda a: a) if every else (lambda a: a[keep])
    corners = kept(corners)

    # Sparse update of the full-size buffers: reset the last stamp, write this one.
    # Rows are moved as single 8- or 16-byte words (row_words): fancy indexing
    # costs per element, and a row is one element that way.
    entry.uv_layer(corners, kept(uv))
    corner_color = None
    if with_colors:
        face_colors = repeat_per_corner(distortion_colors(decal["sigma"], folded, inside), face_sizes)
        corner_color = entry.color_layer(corners, kept(face_colors))
    entry.point_layers(polar.vertices, polar.distance, polar.angle)

    sigma_inside = decal["sigma"][inside & ~folded]
    return StampResult(
        corner_uv=entry.corner_uv,
        corner_color=corner_color,
        vertex_distance=entry.vertex_distance,
        vertex_angle=entry.vertex_angle,
        covered_faces=int(np.count_nonzero(inside)),
        max_abs_sigma=float(np.max(np.abs(sigma_inside))) if len(sigma_inside) else 0.0,
        folded_faces=int(np.count_nonzero(inside & folded)),
        defects=mesh.defects,
        source=polar.source,
    )


def describe_defects(defects: dict) -> str | None:
    """A one-line warning for tolerated defects, or None."""
    names = {
        "nonmanifold_edges": "non-manifold edges",
        "split_vertices": "bow-tie vertices",
        "flipped_faces": "flipped faces",
        "orientation_cuts": "non-orientable cuts",
        "coincident_vertices": "coincident vertices",
        "zero_length_edges": "zero-length edges",
        "duplicate_faces": "duplicate faces",
    }
    parts = [f"{count} {names.get(key, key)}" for key, count in defects.items() if count]
    return ("mesh has " + ", ".join(parts) + " (handled; the stamp is valid away from them)") if parts else None
