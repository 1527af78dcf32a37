"""The decal stack's rules on plain numbers and numpy arrays (no bpy), tested under pytest:
aspect maths, the artist's stretch wording, anchor faces, UV tiles and layer budgets.
"""

from __future__ import annotations

import math

import numpy as np

MAX_UV_MAPS = 8          # Blender's limit per mesh
FREE_UV_MAPS = 1         # kept free for the user
ANCHOR_TOLERANCE = 1e-6  # relative to the decal's size
TILE_GAP = 0.01          # UV units between two decals' extents on one layer
LAYER_PREFIX = "DGPC Decals"


# === Aspect


def decal_extent(size: float, aspect: float) -> tuple[float, float]:
    """World width and height of a decal whose long side is `size`, for an image of
    `aspect` = width / height (> 0)."""
    if not (size > 0 and math.isfinite(size)):
        raise ValueError(f"decal size must be a positive number, got {size}")
    if not (aspect > 0 and math.isfinite(aspect)):
        raise ValueError(f"decal aspect must be a positive number, got {aspect}")
    return (size, size / aspect) if aspect >= 1.0 else (size * aspect, size)


def image_aspect(width: int, height: int) -> float:
    """width / height of an image, 1 for an image without pixels (not loaded, generated)."""
    return float(width) / float(height) if width > 0 and height > 0 else 1.0


def square_to_rect(uv: np.ndarray, size: float, aspect: float) -> np.ndarray:
    """UVs computed for a square of side `size` (centre 0.5) rescaled, in place, to the
    decal's rectangle: its short side then spans [0, 1] too."""
    width, height = decal_extent(size, aspect)
    if width != size:
        uv[:, 0] = 0.5 + (uv[:, 0] - 0.5) * (size / width)
    if height != size:
        uv[:, 1] = 0.5 + (uv[:, 1] - 0.5) * (size / height)
    return uv


def reach_radius(size: float, aspect: float, margin: float) -> float:
    """Geodesic radius that covers the decal's rectangle: its half-diagonal plus the margin."""
    width, height = decal_extent(size, aspect)
    return 0.5 * math.hypot(width, height) * (1.0 + margin)


# === Words


def folded_text(faces: int) -> str:
    """The warning for faces whose image folds over (shown black)."""
    return f"{faces} face{'' if faces == 1 else 's'} fold{'s' if faces == 1 else ''} over inside the decal (shown black)"


def stretch_words(max_abs_sigma: float) -> str:
    """sigma = log(area on the surface / area in the image): an artist reads the largest
    area change as a percentage."""
    if not math.isfinite(max_abs_sigma):
        return "stretch unknown"
    percent = 100.0 * (math.exp(min(abs(max_abs_sigma), 50.0)) - 1.0)
    if percent < 0.5:
        return "no visible stretch"
    if percent >= 1000.0:
        return "stretch over 1000 %"
    return f"stretch up to {percent:.0f} %" if percent >= 9.5 else f"stretch up to {percent:.1f} %"


# === Anchors


def _newell_normal(points: np.ndarray) -> np.ndarray:
    nxt = np.roll(points, -1, axis=0)
    return np.array([np.sum((points[:, 1] - nxt[:, 1]) * (points[:, 2] + nxt[:, 2])),
                     np.sum((points[:, 2] - nxt[:, 2]) * (points[:, 0] + nxt[:, 0])),
                     np.sum((points[:, 0] - nxt[:, 0]) * (points[:, 1] + nxt[:, 1]))])


def distance_to_polygon(polygon: np.ndarray, point) -> float:
    """Distance from `point` to a planar (or nearly planar) polygon (k, 3), convex or not,
    measured in its best-fit plane as the stamp maps faces: the height over the plane
    plus, outside the polygon, the in-plane distance to its boundary."""
    polygon = np.asarray(polygon, dtype=float)
    p = np.asarray(point, dtype=float)
    normal = _newell_normal(polygon)
    length = np.linalg.norm(normal)
    centre = polygon.mean(axis=0)
    if length == 0.0:  # degenerate face: the distance to its edges
        normal = np.zeros(3)
    else:
        normal = normal / length
    height = float(np.dot(p - centre, normal))
    q = p - height * normal
    # In-plane 2D frame.
    axis = np.eye(3)[int(np.argmin(np.abs(normal)))] if length else np.eye(3)[0]
    e1 = np.cross(normal, axis) if length else axis
    e1 = e1 / np.linalg.norm(e1)
    e2 = np.cross(normal, e1) if length else np.eye(3)[1]
    xy = np.stack([(polygon - centre) @ e1, (polygon - centre) @ e2], axis=1)
    qxy = np.array([(q - centre) @ e1, (q - centre) @ e2])
    a, b = xy, np.roll(xy, -1, axis=0)
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", qxy - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0.0, 1.0)
    edge_distance = float(np.min(np.linalg.norm(a + t[:, None] * ab - qxy, axis=1)))
    # Even-odd crossing test: inside means in-plane distance 0.
    crosses = ((a[:, 1] > qxy[1]) != (b[:, 1] > qxy[1]))
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = a[:, 0] + (qxy[1] - a[:, 1]) * ab[:, 0] / ab[:, 1]
    inside = length > 0 and bool(np.count_nonzero(crosses & (x_at > qxy[0])) % 2)
    planar = 0.0 if inside else edge_distance
    return math.hypot(height, planar)


def anchor_face_holds(polygon, point, size: float) -> bool:
    """Whether a stored anchor face still holds its stored point (within
    ANCHOR_TOLERANCE x size): after a subdivision the same index names another face."""
    return distance_to_polygon(polygon, point) <= ANCHOR_TOLERANCE * size


# === UV tiles on a shared layer


def typical_stretch(sigma, folded, share: float = 0.98) -> float:
    """The |sigma| that `share` of the decal's unfolded faces stay within: an artist's
    "stretch up to", which a few sliver faces near a fold or a cut do not decide."""
    sigma = np.abs(np.asarray(sigma, dtype=float)[~np.asarray(folded, dtype=bool)])
    sigma = sigma[np.isfinite(sigma)]
    return float(np.quantile(sigma, share)) if len(sigma) else 0.0


def allocate_tile(taken: list, extent: tuple) -> int:
    """The first tile t >= 0 for a decal whose local UVs (tile 0) span u in `extent`
    (lo, hi), such that [t + lo, t + hi] stays TILE_GAP away from every taken
    (tile, lo, hi): no face of one decal can then reach into another's image."""
    lo, hi = float(extent[0]), float(extent[1])
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi < lo:
        raise ValueError(f"bad UV extent {extent}")
    lo, hi = min(lo, 0.0), max(hi, 1.0)  # the image's own square [t, t + 1] always counts
    spans = [(t + min(a, 0.0), t + max(b, 1.0)) for t, a, b in taken]
    t = 0
    while True:  # t only grows, past one span each round: at most len(spans) rounds
        hits = [b for a, b in spans if not (t + hi + TILE_GAP <= a or t + lo - TILE_GAP >= b)]
        if not hits:
            break
        t = max(t + 1, math.ceil(max(hits) + TILE_GAP - lo))
    return int(t)


def addon_layer_budget(n_user_maps: int) -> int:
    """How many UV layers the add-on may make: Blender's 8, minus the user's maps, minus one kept free."""
    return max(0, MAX_UV_MAPS - n_user_maps - FREE_UV_MAPS)


def layer_name(k: int) -> str:
    return f"{LAYER_PREFIX} {k + 1}"


def is_addon_layer(name: str) -> bool:
    rest = name[len(LAYER_PREFIX) + 1:] if name.startswith(LAYER_PREFIX + " ") else ""
    return rest.isdigit()


def choose_layer(occupied: list, faces: np.ndarray, n_layers_possible: int):
    """Where a new decal covering `faces` lives: the index of the first existing
    add-on layer whose `occupied` faces (a bool array per layer) it does not meet,
    a new layer's index, or None when every layer the add-on may make is in use."""
    for k, taken in enumerate(occupied):
        if not np.any(taken[faces]):
            return k
    return len(occupied) if len(occupied) < n_layers_possible else None
