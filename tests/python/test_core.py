"""The add-on's pure logic (dgpc_decal.core), without Blender."""

import math
import re
import sys

import numpy as np
import pytest

from conftest import grid
from dgpc_decal import core


def arrays(mesh):
    positions, offsets, corners = mesh
    return core.MeshArrays(positions.astype(np.float32), offsets, corners)


def test_planar_stamp_is_analytic(tri_grid):
    a = arrays(tri_grid)
    cache = core.MeshCache()
    p = (1.05, 0.95, 0.0)
    settings = core.StampSettings(size=0.8, up=(0.0, 1.0, 0.0))
    r = core.stamp(cache, a, core.BasePoint(point=p), settings)
    covered = np.any(r.corner_uv != np.float32(core.OUTSIDE_UV[0]), axis=1)
    assert covered.sum() > 0
    xy = a.positions[a.corner_vertices[covered], :2].astype(float)
    np.testing.assert_allclose(r.corner_uv[covered], 0.5 + (xy - p[:2]) / 0.8, atol=1e-6)
    # Every face that reaches into the decal square has all its corners.
    for f in range(len(a.face_offsets) - 1):
        c = slice(a.face_offsets[f], a.face_offsets[f + 1])
        corner_xy = a.positions[a.corner_vertices[c], :2]
        if np.any(np.all(np.abs(corner_xy - p[:2]) < 0.4, axis=1)):
            assert covered[c].all(), f
    # Flat: no distortion, so every face inside the decal is white.
    inside = r.corner_color[:, 0] != np.float32(core.NEUTRAL[0])
    np.testing.assert_allclose(r.corner_color[inside], 1.0)
    assert r.max_abs_sigma < 1e-6 and r.folded_faces == 0


def test_rotation_and_default_up(quad_grid):
    a = arrays(quad_grid)
    cache = core.MeshCache()
    base = core.BasePoint(vertex=24)
    plain = core.stamp(cache, a, base, core.StampSettings(size=1.0))  # normal +Z: up defaults to +Y
    plain_uv, plain_distance = plain.corner_uv.copy(), plain.vertex_distance.copy()  # buffers are reused
    turned = core.stamp(cache, a, base, core.StampSettings(size=1.0, rotation=math.pi / 2))
    covered = plain_uv[:, 0] != np.float32(-1.0)
    d = plain_uv[covered] - 0.5
    np.testing.assert_allclose(turned.corner_uv[covered] - 0.5, np.stack([d[:, 1], -d[:, 0]], axis=1), atol=1e-6)
    np.testing.assert_array_equal(plain_distance[24], 0.0)
    assert plain.source == {"kind": "vertex", "vertex": 24}


def test_default_up():
    np.testing.assert_array_equal(core.default_up([0, 0, 1]), [0, 1, 0])
    np.testing.assert_array_equal(core.default_up([1, 0, 0]), [0, 0, 1])


def test_distortion_colors():
    sigma = np.array([0.0, 0.5, -1.0, 0.2, 3.0])
    folded = np.array([False, False, False, True, False])
    inside = np.array([True, True, True, True, False])
    c = core.distortion_colors(sigma, folded, inside)
    np.testing.assert_allclose(c[0], [1, 1, 1, 1])          # white at zero
    np.testing.assert_allclose(c[1], [0.5, 0.5, 1, 1])      # stretch: blue, scaled by max |sigma| = 1
    np.testing.assert_allclose(c[2], [1, 0, 0, 1])          # compression: red, full
    np.testing.assert_allclose(c[3], core.FOLDED)           # folded: black
    np.testing.assert_allclose(c[4], core.NEUTRAL)          # outside the decal: neutral


def test_cache_reuses_the_mesh(tri_grid):
    a = arrays(tri_grid)
    cache = core.MeshCache()
    m1 = cache.get(a).mesh
    m2 = cache.get(core.MeshArrays(a.positions.copy(), a.face_offsets.copy(), a.corner_vertices.copy())).mesh
    assert m1 is m2
    moved = a.positions.copy()
    moved[3, 2] += 1
    m3 = cache.get(core.MeshArrays(moved, a.face_offsets, a.corner_vertices)).mesh
    assert m3 is not m1


def with_edges(positions, faces):
    """MeshArrays with corner edges and edge vertices, numbered as they first appear."""
    edges, corner_edges = {}, []
    for f in faces:
        for a, b in zip(f, f[1:] + f[:1]):
            corner_edges.append(edges.setdefault((min(a, b), max(a, b)), len(edges)))
    offsets = np.cumsum([0] + [len(f) for f in faces]).astype(np.int32)
    return core.MeshArrays(positions, offsets, np.array(sum(faces, []), dtype=np.int32),
                           np.array(corner_edges, dtype=np.int32), np.array(list(edges), dtype=np.int32).ravel())


def test_faces_are_known_from_corner_edges():
    p = np.zeros((7, 3), dtype=np.float32)
    quad_then_tri = with_edges(p, [[0, 1, 2, 3], [4, 5, 6]])
    assert quad_then_tri.same_faces_as(with_edges(p, [[0, 1, 2, 3], [4, 5, 6]]), 2)
    # The same corner vertices split into faces differently: some corner's edge differs.
    tri_then_quad = with_edges(p, [[0, 1, 2], [3, 4, 5, 6]])
    np.testing.assert_array_equal(tri_then_quad.corner_vertices, quad_then_tri.corner_vertices)
    assert not tri_then_quad.same_faces_as(quad_then_tri, 2)
    assert not quad_then_tri.same_faces_as(None, 2)
    no_edges = core.MeshArrays(p, quad_then_tri.face_offsets, quad_then_tri.corner_vertices)
    assert not no_edges.same_faces_as(quad_then_tri, 2) and not quad_then_tri.same_faces_as(no_edges, 2)
    # Two faces merged into one (invalid: it repeats vertices) keep every corner
    # edge; only the face count tells them apart.
    two = with_edges(np.zeros((4, 3), np.float32), [[0, 1, 2], [0, 2, 3]])
    merged = core.MeshArrays(two.positions, None, two.corner_vertices, two.corner_edges, two.edge_vertices)
    assert merged.same_faces_as(two, 2) and not merged.same_faces_as(two, 1)


def test_cache_knows_the_arrays_of_each_mesh(tri_grid):
    a = arrays(tri_grid)
    cache = core.MeshCache()
    assert cache.known_arrays("mesh") is None
    cache.get(a, strict=True, key="mesh")
    assert cache.known_arrays("mesh").same_as(a)
    assert cache.known_arrays("other") is None


def test_repeated_stamps_reset_the_previous_one(tri_grid):
    a = arrays(tri_grid)
    cache = core.MeshCache()
    first = core.stamp(cache, a, core.BasePoint(vertex=10), core.StampSettings(size=0.5)).corner_uv.copy()
    second = core.stamp(cache, a, core.BasePoint(vertex=70), core.StampSettings(size=0.5))
    fresh = core.stamp(core.MeshCache(), a, core.BasePoint(vertex=70), core.StampSettings(size=0.5))
    np.testing.assert_array_equal(second.corner_uv, fresh.corner_uv)
    np.testing.assert_array_equal(second.corner_color, fresh.corner_color)
    np.testing.assert_array_equal(second.vertex_distance, fresh.vertex_distance)
    assert not np.array_equal(first, second.corner_uv)


def test_blender_layout():  # noqa: D103
    a = core.MeshArrays.from_blender_layout(np.zeros((4, 3)), [0, 3], [3, 3], [0, 1, 2, 0, 2, 3])
    np.testing.assert_array_equal(a.face_offsets, [0, 3, 6])
    with pytest.raises(ValueError, match="not stored contiguously"):
        core.MeshArrays.from_blender_layout(np.zeros((4, 3)), [3, 0], [3, 3], [0, 1, 2, 0, 2, 3])


def test_errors(tri_grid):
    a = arrays(tri_grid)
    cache = core.MeshCache()
    with pytest.raises(ValueError, match="decal size must be a positive number"):
        core.stamp(cache, a, core.BasePoint(vertex=0), core.StampSettings(size=0.0))
    with pytest.raises(ValueError, match="no base point"):
        core.stamp(cache, a, core.BasePoint(), core.StampSettings(size=1.0))
    with pytest.raises(ValueError, match="vertex 81 is out of range"):
        core.stamp(cache, a, core.BasePoint(vertex=81), core.StampSettings(size=1.0))
    empty = core.MeshArrays(np.zeros((0, 3), np.float32), np.zeros(1, np.int32), np.zeros(0, np.int32))
    with pytest.raises(ValueError, match="the mesh has no faces"):
        core.stamp(cache, empty, core.BasePoint(vertex=0), core.StampSettings(size=1.0))
    with pytest.raises(ValueError, match="up direction is zero or parallel"):
        core.stamp(cache, a, core.BasePoint(vertex=40), core.StampSettings(size=1.0, up=(0, 0, 1)))
    bad = core.MeshArrays(a.positions, a.face_offsets, np.where(a.corner_vertices == 5, 500, a.corner_vertices))
    with pytest.raises(ValueError, match="uses vertex 500, out of range"):
        core.stamp(cache, bad, core.BasePoint(vertex=0), core.StampSettings(size=1.0))


def test_defect_description():
    assert core.describe_defects({"nonmanifold_edges": 0, "split_vertices": 0}) is None
    text = core.describe_defects({"nonmanifold_edges": 2, "flipped_faces": 1, "split_vertices": 0})
    assert "2 non-manifold edges" in text and "1 flipped faces" in text


def cube():
    p = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], dtype=np.float32)
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    return core.MeshArrays(p, np.arange(0, 25, 4, dtype=np.int32), np.array(faces, dtype=np.int32).ravel())


def test_far_side_of_a_cube_shows_no_image():
    # A decal at the top face's centre reaches every face (cover_faces), and the
    # bottom face's reversed UV polygon wraps around the square: it must not show it.
    a = cube()
    r = core.stamp(core.MeshCache(), a, core.BasePoint(point=(0.1, 0.2, 1.5)), core.StampSettings(size=0.5))
    assert r.folded_faces == 0 and r.covered_faces == 1
    bottom = slice(0, 4)  # face 0 is z = -1
    np.testing.assert_array_equal(r.corner_uv[bottom], np.float32(core.OUTSIDE_UV[0]))
    top = slice(4, 8)
    xy = a.positions[a.corner_vertices[top], :2]
    np.testing.assert_allclose(r.corner_uv[top], 0.5 + (xy - [0.1, 0.2]) / 0.5, atol=1e-6)


def test_native_module_errors_say_how_to_build(monkeypatch):
    from dgpc_decal import native

    def broken(name):
        raise ImportError("undefined symbol: _Py_Dealloc" if name.endswith("_dgpc") else "No module named x")

    monkeypatch.setattr(native.importlib, "import_module", broken)
    with pytest.raises(ImportError, match=r"does not load in this Python .*bash scripts/build.sh"):
        native.load()

    def missing(name):
        raise ImportError(f"No module named '{name}'")

    monkeypatch.setattr(native.importlib, "import_module", missing)
    # Modules for other Pythons sit in the folder but Python looks for its own tag:
    # the error names the running Python and the ones the package has.
    monkeypatch.setattr(native.glob, "glob", lambda pattern: ["/x/_dgpc.cpython-314-x86_64-linux-gnu.so",
                                                              "/x/_dgpc.cpython-39-x86_64-linux-gnu.so"])
    running = sys.version.split()[0]
    with pytest.raises(ImportError, match=rf"runs Python {re.escape(running)}, but the add-on's native module "
                                          r"is built only for Python 3\.9, 3\.14; build it with"):
        native.load()
    monkeypatch.setattr(native.glob, "glob", lambda pattern: [])
    with pytest.raises(ImportError, match="native module is missing from the add-on; build it with"):
        native.load()


def test_isolated_vertex_source_reaches_nothing():
    a = arrays(grid(2, 2))
    positions = np.vstack([a.positions, [[5, 5, 5]]]).astype(np.float32)
    b = core.MeshArrays(positions, a.face_offsets, a.corner_vertices)
    r = core.stamp(core.MeshCache(), b, core.BasePoint(vertex=9), core.StampSettings(size=1.0))
    assert r.covered_faces == 0
    assert (r.corner_uv == np.float32(core.OUTSIDE_UV[0])).all()
    assert r.vertex_distance[9] == 0 and (r.vertex_distance[:9] == core.UNREACHED_DISTANCE).all()


def test_per_face_bounds_agree_for_uniform_and_mixed_sizes():
    rng = np.random.default_rng(3)
    for sizes in ([4] * 5, [3, 4, 6, 3], [3] * 7):
        sizes = np.array(sizes)
        uv = rng.uniform(-1.0, 2.0, size=(sizes.sum(), 2))
        lo, hi, reach = core.per_face_bounds(uv, sizes)
        starts = np.concatenate(([0], np.cumsum(sizes)[:-1]))
        for f, (s, n) in enumerate(zip(starts, sizes)):
            corners = uv[s:s + n]
            np.testing.assert_array_equal(lo[f], corners.min(axis=0))
            np.testing.assert_array_equal(hi[f], corners.max(axis=0))
            assert reach[f] == np.abs(corners - 0.5).max(axis=1).min()
        repeated = core.repeat_per_corner(np.arange(len(sizes)), sizes)
        np.testing.assert_array_equal(repeated, np.repeat(np.arange(len(sizes)), sizes))
    lo, hi, reach = core.per_face_bounds(np.zeros((0, 2)), np.zeros(0, dtype=int))
    assert lo.shape == (0, 2) and reach.shape == (0,)


def test_row_words_move_whole_rows():
    rows = core.filled_rows(5, core.NEUTRAL)
    np.testing.assert_array_equal(rows, np.tile(np.float32(core.NEUTRAL), (5, 1)))
    core.row_words(rows)[[1, 3]] = core.row_words(np.array([[1, 2, 3, 4], [5, 6, 7, 8]], np.float32))
    np.testing.assert_array_equal(rows[1], [1, 2, 3, 4])
    np.testing.assert_array_equal(rows[3], [5, 6, 7, 8])
    np.testing.assert_array_equal(rows[[0, 2, 4]], np.tile(np.float32(core.NEUTRAL), (3, 1)))
    uv = core.filled_rows(3, core.OUTSIDE_UV)
    core.row_words(uv)[2] = core.row_words(np.array([[0.25, 0.75]], np.float32))[0]
    np.testing.assert_array_equal(uv, [[-1, -1], [-1, -1], [0.25, 0.75]])
    with pytest.raises(ValueError, match="C-contiguous"):
        core.row_words(np.zeros((4, 4), np.float32)[:, :2])  # a strided view: writes would be lost
    with pytest.raises(ValueError, match="float32"):
        core.row_words(np.zeros((4, 2)))
