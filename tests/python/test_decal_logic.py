"""The decal stack's pure rules (decal_logic) and one decal's patch (decal_compute)."""

import math

import numpy as np
import pytest

from conftest import grid
from dgpc_decal import core, decal_compute, decal_logic as logic


# === Aspect


def test_long_side_is_the_size():
    assert logic.decal_extent(2.0, 2.0) == (2.0, 1.0)
    assert logic.decal_extent(2.0, 0.5) == (1.0, 2.0)
    assert logic.decal_extent(2.0, 1.0) == (2.0, 2.0)
    assert logic.image_aspect(640, 320) == 2.0 and logic.image_aspect(0, 0) == 1.0
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="aspect"):
            logic.decal_extent(1.0, bad)
        with pytest.raises(ValueError, match="size"):
            logic.decal_extent(bad, 1.0)


def test_square_to_rect_maps_the_rectangle_onto_the_unit_square():
    # UVs of a square of side 2 around (0.5, 0.5): corners of a 2 x 1 rectangle at
    # (+-1, +-0.5) world units sit at 0.5 +- (0.5, 0.25); rescaled they are the unit square.
    uv = np.array([[0.0, 0.25], [1.0, 0.25], [1.0, 0.75], [0.0, 0.75], [0.5, 0.5]])
    logic.square_to_rect(uv, 2.0, 2.0)
    np.testing.assert_allclose(uv, [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]])
    tall = np.array([[0.25, 0.0], [0.75, 1.0]])
    np.testing.assert_allclose(logic.square_to_rect(tall, 2.0, 0.5), [[0, 0], [1, 1]])
    assert logic.reach_radius(2.0, 2.0, 0.0) == pytest.approx(0.5 * math.sqrt(5.0))


# === Words


def test_stretch_words():
    assert logic.stretch_words(0.0) == "no visible stretch"
    assert logic.stretch_words(math.log(1.12)) == "stretch up to 12 %"
    assert logic.stretch_words(-math.log(1.12)) == "stretch up to 12 %"
    assert logic.stretch_words(math.log(1.031)) == "stretch up to 3.1 %"
    assert logic.stretch_words(math.nan) == "stretch unknown"
    assert logic.stretch_words(12.0) == "stretch over 1000 %"
    # A few sliver faces (2 of 200) do not decide the figure; folded faces do not count.
    sigma = np.full(200, math.log(1.05))
    sigma[:2] = 9.0
    folded = np.zeros(200, dtype=bool)
    assert logic.typical_stretch(sigma, folded) == pytest.approx(math.log(1.05))
    sigma[2:10], folded[2:10] = 5.0, True
    assert logic.typical_stretch(sigma, folded) == pytest.approx(math.log(1.05))
    assert logic.typical_stretch(np.zeros(0), np.zeros(0, dtype=bool)) == 0.0


# === Anchors


def test_folded_text_counts_in_words():
    assert logic.folded_text(1) == "1 face folds over inside the decal (shown black)"
    assert logic.folded_text(3) == "3 faces fold over inside the decal (shown black)"


def test_anchor_face_holds_only_on_its_face():
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    assert logic.anchor_face_holds(square, (0.5, 0.5, 0.0), 1.0)
    assert logic.anchor_face_holds(square, (1.0, 0.3, 0.0), 1.0)       # on its edge
    assert logic.anchor_face_holds(square, (0.5, 0.5, 5e-7), 1.0)      # within 1e-6 of the size
    assert not logic.anchor_face_holds(square, (0.5, 0.5, 2e-6), 1.0)
    assert not logic.anchor_face_holds(square, (1.0 + 2e-6, 0.5, 0.0), 1.0)
    assert logic.anchor_face_holds(square, (1.0 + 2e-6, 0.5, 0.0), 10.0)  # relative to the size


def test_anchor_face_on_a_non_convex_ngon():
    # An L-shaped hexagon: its notch is outside, though inside the bounding box and the fan (0, i, i+1).
    ell = np.array([[0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0]], dtype=float)
    assert logic.anchor_face_holds(ell, (0.5, 1.5, 0.0), 1.0)
    assert not logic.anchor_face_holds(ell, (1.5, 1.5, 0.0), 1.0)
    assert logic.distance_to_polygon(ell, (1.5, 1.5, 0.0)) == pytest.approx(0.5)
    assert logic.distance_to_polygon(ell, (0.5, 0.5, 3.0)) == pytest.approx(3.0)


def test_anchor_after_subdivision_moves_to_the_nearest_point():
    positions, offsets, corners = grid(2, 2, 1.0, quads=True)
    arrays = core.MeshArrays(positions, offsets, corners)
    cache = core.MeshCache()
    entry = cache.get(arrays)
    point = np.array([1.5, 1.5, 0.0])  # in face 3 of the 2 x 2 grid
    assert decal_compute.anchor_source(entry, arrays, 3, point, 1.0) == {"face": 3, "point": pytest.approx(point)}
    # Face 0 no longer holds the point (as after a subdivision): the nearest point decides.
    source = decal_compute.anchor_source(entry, arrays, 0, point, 1.0)
    assert source["face"] == 3 and np.allclose(source["point"], point)
    source = decal_compute.anchor_source(entry, arrays, 99, np.array([1.0, 1.0, 0.3]), 1.0)
    assert source == {"vertex": 4, "face": source["face"]}


# === Tiles and layers


def test_tiles_never_reach_into_each_other():
    assert logic.allocate_tile([], (0.0, 1.0)) == 0
    assert logic.allocate_tile([(0, 0.0, 1.0)], (0.0, 1.0)) == 2  # tile 1 would touch at u = 1
    # A decal whose faces reach far beyond its square (a big face) pushes the next one along.
    taken = [(0, -3.0, 4.0)]
    t = logic.allocate_tile(taken, (-0.2, 1.2))
    assert t + -0.2 >= 4.0 + logic.TILE_GAP
    rng = np.random.default_rng(1)
    taken = []
    for _ in range(40):
        lo, hi = -rng.random() * 2, 1 + rng.random() * 2
        t = logic.allocate_tile(taken, (lo, hi))
        for u, a, b in taken:  # pairwise disjoint spans, each holding its own square
            assert t + min(lo, 0) >= u + max(b, 1) + logic.TILE_GAP or t + max(hi, 1) + logic.TILE_GAP <= u + min(a, 0)
        taken.append((t, lo, hi))
    # Gaps left between spans are reused.
    assert logic.allocate_tile([(0, 0, 1), (10, 0, 1)], (0, 1)) == 2
    with pytest.raises(ValueError):
        logic.allocate_tile([], (math.nan, 1.0))


def test_layer_budget_and_choice():
    assert logic.addon_layer_budget(0) == 7 and logic.addon_layer_budget(1) == 6 and logic.addon_layer_budget(8) == 0
    occupied = [np.array([True, True, False, False]), np.array([False, False, True, False])]
    assert logic.choose_layer(occupied, np.array([2, 3]), 3) == 0
    assert logic.choose_layer(occupied, np.array([0, 2]), 3) == 2       # meets both: a new layer
    assert logic.choose_layer(occupied, np.array([0, 2]), 2) is None    # no layer left: a mesh-decal object
    assert logic.choose_layer(occupied, np.array([3]), 2) == 0
    assert logic.is_addon_layer(logic.layer_name(0)) and logic.layer_name(2) == "DGPC Decals 3"
    assert not logic.is_addon_layer("UVMap") and not logic.is_addon_layer("DGPC Decals x")


# === Patches


def test_patch_of_a_wide_image_is_the_rectangle():
    positions, offsets, corners = grid(40, 40, 0.05, quads=True)  # 2 x 2 plane
    arrays = core.MeshArrays(positions, offsets, corners)
    entry = core.MeshCache().get(arrays)
    centre = np.array([1.0, 1.0, 0.0])
    shape = decal_compute.DecalShape(size=1.0, aspect=2.0, up=(0.0, 1.0, 0.0), margin=0.0)
    patch = decal_compute.compute_patch(entry, decal_compute.resolve_source(entry, point=centre), shape)
    xyz = positions[corners[patch.corners]]
    expected = np.stack([0.5 + (xyz[:, 0] - 1.0) / 1.0, 0.5 + (xyz[:, 1] - 1.0) / 0.5], axis=1)
    np.testing.assert_allclose(patch.uv, expected, atol=1e-6)
    inside = (np.abs(xyz[:, 0] - 1.0) < 0.45) & (np.abs(xyz[:, 1] - 1.0) < 0.2)
    assert inside.any()
    # Only faces meeting the rectangle are in the patch: it is 1 x 0.5 (plus a face ring).
    assert np.all(np.abs(xyz[:, 0] - 1.0) <= 0.5 + 0.05 + 1e-9) and np.all(np.abs(xyz[:, 1] - 1.0) <= 0.25 + 0.05 + 1e-9)
    assert patch.max_abs_sigma < 1e-9


def test_placer_reuses_the_solver_and_triangulates():
    positions, offsets, corners = grid(20, 20, 0.1, quads=False)
    arrays = core.MeshArrays(positions, offsets, corners)
    cache = core.MeshCache()
    placer = decal_compute.Placer(cache, arrays, key="grid")
    timings = {}
    shape = decal_compute.DecalShape(size=0.6)
    first = placer.update((1.0, 1.0, 0.5), shape, timings)
    assert set(timings) >= {"locate", "dgpc", "uv", "triangles", "total"}
    second = placer.update((0.5, 1.2, -0.3), shape)
    assert cache.get(arrays, False, "grid") is placer.entry  # one native mesh for every move
    for preview, c in ((first, (1.0, 1.0)), (second, (0.5, 1.2))):
        assert len(preview.indices) == len(preview.patch.faces)  # triangles: one per face
        np.testing.assert_allclose(preview.centre[:2], c, atol=1e-12)
        # Lifted off the plane by the same small amount, on one side.
        assert np.allclose(np.abs(preview.positions[:, 2]), 0.6e-3, atol=1e-7)


def test_fan_triangles_mixed_faces():
    tris = decal_compute.fan_triangles(np.array([3, 4, 5]))
    assert tris.tolist() == [[0, 1, 2], [3, 4, 5], [3, 5, 6], [7, 8, 9], [7, 9, 10], [7, 10, 11]]
    assert decal_compute.fan_triangles(np.array([4, 4])).tolist() == [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]


def test_preview_shows_what_the_stamp_writes():
    # A bumpy, non-square, rotated decal: the preview's faces and UVs are the stamp's.
    positions, offsets, corners = grid(30, 30, 0.1, quads=True)
    positions = positions.copy()
    positions[:, 2] = 0.2 * np.sin(2 * positions[:, 0]) * np.cos(3 * positions[:, 1])
    arrays = core.MeshArrays(positions, offsets, corners)
    cache = core.MeshCache()
    placer = decal_compute.Placer(cache, arrays, key="bumps")
    for mirror in (False, True):
        shape = decal_compute.DecalShape(size=1.2, aspect=0.6, rotation=0.7, up=(0.0, 1.0, 0.3), mirror=mirror)
        preview = placer.update((1.4, 1.6, 0.5), shape)
        source = decal_compute.resolve_source(placer.entry, point=(1.4, 1.6, 0.5))
        stamp = decal_compute.compute_patch(placer.entry, source, shape)
        np.testing.assert_array_equal(preview.patch.faces, stamp.faces)
        # The preview's query covers the rectangle, not the stamp's circumscribed disk.
        assert len(preview.patch.polar_vertices) < 0.8 * len(stamp.polar_vertices)
        # Each drawn vertex once, with the stamp's UV at every corner it has.
        assert len(set(preview.vertices.tolist())) == len(preview.vertices)
        where = {v: k for k, v in enumerate(preview.vertices.tolist())}
        at = np.array([where[v] for v in corners[stamp.corners]])
        np.testing.assert_allclose(preview.uv[at], stamp.uv, atol=1e-6)
        lifted = positions[preview.vertices]
        np.testing.assert_allclose(np.linalg.norm(preview.positions - lifted, axis=1), 1.2e-3, rtol=1e-3)
        # The triangles cover the stamp's faces: as many as their fans, over their vertices.
        assert len(preview.indices) == int(np.sum(stamp.face_sizes - 2))
        assert set(preview.vertices[preview.indices.ravel()].tolist()) == set(corners[stamp.corners].tolist())
