"""Pure rules of the decal bake (no bpy): is a target UV map fit to take the decals,
and where do the baked images go.

A target UV map is checked at texel centres of the bake's own resolution: each
(fan-)triangle of each face claims the texel centres strictly inside it, and a texel
claimed by two faces is mapped twice. Two faces that share a texel where at least
one of them lies under a decal would carry that decal to another place of the
surface: refused. A face under a decal with a corner outside [0, 1] would lose part
of the decal: refused. Overlaps between faces away from the decals (mirrored or
stacked islands, common in game assets) are only reported.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

import numpy as np

CHANNELS = ("COLOR", "NORMAL", "ROUGHNESS", "METALLIC", "EMISSION")
SUFFIX = {"COLOR": "color", "NORMAL": "normal", "ROUGHNESS": "roughness", "METALLIC": "metallic",
          "EMISSION": "emission"}
DATA_CHANNELS = {"NORMAL", "ROUGHNESS", "METALLIC"}  # stored as Non-Color data
RANGE_TOLERANCE = 1e-6
CHECK_MAX_SIZE = 1024  # texel grid of the overlap check (the bake size, at most this)


@dataclass
class UVCheck:
    outside_faces: list = field(default_factory=list)       # under a decal, a corner outside [0, 1]
    overlapping_decal_faces: list = field(default_factory=list)  # (a, b): a under a decal shares texels with b
    overlapping_other_faces: int = 0                          # faces away from decals that share texels
    errors: list = field(default_factory=list)
    warnings: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.errors


def _faces_text(faces, limit=8) -> str:
    faces = [int(f) for f in faces]
    shown = ", ".join(str(f) for f in faces[:limit])
    return shown + (f" and {len(faces) - limit} more" if len(faces) > limit else "")


def fan_triangles(face_offsets: np.ndarray) -> tuple:
    """Corner indices (T, 3) of the fan triangles of every face, and each one's face."""
    face_offsets = np.asarray(face_offsets, dtype=np.int64)
    sizes = np.diff(face_offsets)
    if (sizes < 3).any():
        bad = np.flatnonzero(sizes < 3)
        raise ValueError(f"faces {_faces_text(bad)} have fewer than 3 corners")
    n_tri = sizes - 2
    face_of = np.repeat(np.arange(len(sizes)), n_tri)
    first = face_offsets[:-1][face_of]
    k = np.arange(int(n_tri.sum())) - np.repeat(np.cumsum(n_tri) - n_tri, n_tri)
    return np.stack([first, first + k + 1, first + k + 2], axis=1), face_of


def texel_claims(uv: np.ndarray, face_offsets: np.ndarray, size: int, triangles=None) -> tuple:
    """(texel index, face) of every texel centre strictly inside a triangle of a face, on a
    size x size grid over [0, 1]^2 (texels outside the grid are dropped). triangles: (corner
    indices T x 3, face of each), the faces' own tessellation (Blender's loop triangles, which
    the bake rasterises: a concave n-gon's fan would reach outside it); default their fans."""
    tris, face_of = fan_triangles(face_offsets) if triangles is None else (
        np.asarray(triangles[0], dtype=np.int64).reshape(-1, 3), np.asarray(triangles[1], dtype=np.int64))
    p = np.asarray(uv, dtype=np.float64)[tris] * size - 0.5  # texel-centre coordinates: centre k at k
    texels, faces = [], []
    lo = np.clip(np.ceil(p.min(axis=1)), 0, size - 1).astype(np.int64)
    hi = np.clip(np.floor(p.max(axis=1)), 0, size - 1).astype(np.int64)
    for t in np.flatnonzero((hi >= lo).all(axis=1)):
        (x0, y0), (x1, y1) = lo[t], hi[t]
        xs, ys = np.meshgrid(np.arange(x0, x1 + 1), np.arange(y0, y1 + 1))
        xs, ys = xs.ravel(), ys.ravel()
        a, b, c = p[t]
        area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        if area == 0:
            continue
        w0 = ((b[0] - xs) * (c[1] - ys) - (b[1] - ys) * (c[0] - xs)) / area
        w1 = ((c[0] - xs) * (a[1] - ys) - (c[1] - ys) * (a[0] - xs)) / area
        w2 = 1.0 - w0 - w1
        eps = 1e-9
        inside = (w0 > eps) & (w1 > eps) & (w2 > eps)
        texels.append(ys[inside] * size + xs[inside])
        faces.append(np.full(int(inside.sum()), face_of[t], dtype=np.int64))
    if not texels:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    return np.concatenate(texels), np.concatenate(faces)


def shared_texels(uv, face_offsets, size, triangles=None) -> np.ndarray:
    """Pairs (a, b), a < b, of faces that claim a common texel centre (unique rows)."""
    texels, faces = texel_claims(uv, face_offsets, size, triangles)
    pairs = set()
    if len(texels):
        order = np.lexsort((faces, texels))
        texels, faces = texels[order], faces[order]
        keep = np.ones(len(texels), dtype=bool)
        keep[1:] = (texels[1:] != texels[:-1]) | (faces[1:] != faces[:-1])  # one claim per (texel, face)
        texels, faces = texels[keep], faces[keep]
        same = np.flatnonzero(texels[1:] == texels[:-1])
        for k in same:  # consecutive claims of one texel by distinct faces (sorted by face)
            pairs.add((int(faces[k]), int(faces[k + 1])))
    return np.array(sorted(pairs), dtype=np.int64).reshape(-1, 2)


def check_target_uv(uv, face_offsets, decal_faces, size: int, uv_name: str = "UVMap", triangles=None) -> UVCheck:
    """Whether UV map `uv` (corners x 2) can take the decals of faces `decal_faces`
    (a bool mask or indices) at a bake of size x size texels. triangles: as texel_claims."""
    uv = np.asarray(uv, dtype=np.float64)
    face_offsets = np.asarray(face_offsets, dtype=np.int64)
    n_faces = len(face_offsets) - 1
    under = np.zeros(n_faces, dtype=bool)
    under[np.asarray(decal_faces)] = True
    if not np.isfinite(uv).all():
        bad = np.unique(np.searchsorted(face_offsets, np.flatnonzero(~np.isfinite(uv).all(axis=1)), side="right") - 1)
        raise ValueError(f"UV map '{uv_name}' has non-finite UVs on faces {_faces_text(bad)}")
    check = UVCheck()
    out_corner = ((uv < -RANGE_TOLERANCE) | (uv > 1 + RANGE_TOLERANCE)).any(axis=1)
    out_face = np.logical_or.reduceat(out_corner, face_offsets[:-1]) if n_faces else np.zeros(0, dtype=bool)
    check.outside_faces = [int(f) for f in np.flatnonzero(out_face & under)]
    if check.outside_faces:
        check.errors.append(f"UV map '{uv_name}' leaves [0, 1] under a decal on faces "
                            f"{_faces_text(check.outside_faces)}: the bake would lose that part of the decal")
    pairs = shared_texels(uv, face_offsets, max(8, min(int(size), CHECK_MAX_SIZE)), triangles)
    if len(pairs):
        hit = under[pairs[:, 0]] | under[pairs[:, 1]]
        decal_pairs = pairs[hit]
        # Name the face under the decal first.
        swap = ~under[decal_pairs[:, 0]]
        decal_pairs[swap] = decal_pairs[swap][:, ::-1]
        check.overlapping_decal_faces = [tuple(int(x) for x in p) for p in decal_pairs]
        others = np.unique(pairs[~hit])
        check.overlapping_other_faces = int(len(others))
        if len(decal_pairs):
            faces = np.unique(decal_pairs[:, 0])
            a, b = check.overlapping_decal_faces[0]
            check.errors.append(f"UV map '{uv_name}' maps faces under a decal onto texels of other faces "
                                f"(faces {_faces_text(faces)}; e.g. face {a} shares texels with face {b}): "
                                "the decal would show at both places; give those faces their own UV space")
        if len(others):
            check.warnings.append(f"UV map '{uv_name}' has {len(others)} faces away from the decals that share "
                                  f"texels with others (mirrored or stacked islands, e.g. faces "
                                  f"{_faces_text(others, 4)}): they get the same baked texels")
    return check


# === Margin


def dilate(data: np.ndarray, filled: np.ndarray, allowed: np.ndarray, steps: int) -> np.ndarray:
    """Grow `data` (H x W x C) from its `filled` texels into the `allowed` ones, one ring of
    texels per step (8-neighbours, each new texel the mean of its filled neighbours): the
    bake's margin, done by hand. Texels neither filled nor reached keep their data."""
    data = np.array(data, dtype=np.float64, copy=True)
    filled = np.array(filled, dtype=bool, copy=True)
    allowed = np.asarray(allowed, dtype=bool)
    if data.shape[:2] != filled.shape or filled.shape != allowed.shape:
        raise ValueError(f"dilate: data {data.shape}, filled {filled.shape} and allowed {allowed.shape} "
                         "must share height and width")
    h, w = filled.shape
    for _ in range(max(0, int(steps))):
        todo = allowed & ~filled
        if not todo.any():
            break
        total = np.zeros_like(data)
        count = np.zeros((h, w))
        padded = np.pad(filled, 1)
        values = np.pad(data * filled[..., None], ((1, 1), (1, 1), (0, 0)))
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                if dy == 0 and dx == 0:
                    continue
                window = (slice(1 + dy, 1 + dy + h), slice(1 + dx, 1 + dx + w))
                total += values[window]
                count += padded[window]
        grow = todo & (count > 0)
        if not grow.any():
            break
        data[grow] = total[grow] / count[grow][:, None]
        filled |= grow
    return data


# === Files


def safe_stem(name: str) -> str:
    """A file-name stem from a datablock name: letters, digits, '-', '_' and '.' kept."""
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._")
    return stem or "object"


def image_name(object_name: str, channel: str) -> str:
    return f"{object_name} baked {SUFFIX[channel]}"


def file_path(folder: str, object_name: str, channel: str, taken, ours=()) -> str:
    """A PNG path in `folder` for the channel: '<object>_<channel>.png', or with _2, _3, ...
    where that file exists (`taken`: a predicate or a set of paths) and is not one of
    `ours` (files an earlier bake of this object wrote, which a new bake replaces)."""
    exists = taken if callable(taken) else (lambda p, s=frozenset(os.path.normpath(x) for x in taken): p in s)
    ours = {os.path.normpath(p) for p in ours}
    stem = f"{safe_stem(object_name)}_{SUFFIX[channel]}"
    for k in range(1, 10000):
        path = os.path.normpath(os.path.join(folder, stem + (f"_{k}" if k > 1 else "") + ".png"))
        if path in ours or not exists(path):
            return path
    raise ValueError(f"no free file name for '{stem}' in '{folder}'")


def parse_channels(channels) -> list:
    """The channels in CHANNELS order; ValueError names an unknown one."""
    out = []
    for c in channels:
        name = str(c).upper()
        if name not in CHANNELS:
            raise ValueError(f"unknown bake channel '{c}' (known: {', '.join(CHANNELS)})")
        if name not in out:
            out.append(name)
    if not out:
        raise ValueError("no channel to bake: give at least one of " + ", ".join(CHANNELS))
    return sorted(out, key=CHANNELS.index)
