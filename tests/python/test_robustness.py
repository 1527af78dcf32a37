"""Issue 9, item 3, through the module: defect counts, argument checks that raise
ValueError naming the argument, and inputs far out of scale."""

import numpy as np
import pytest

import _dgpc
from conftest import grid

DEFECT_KEYS = {"nonmanifold_edges", "split_vertices", "flipped_faces", "orientation_cuts",
               "coincident_vertices", "zero_length_edges", "duplicate_faces"}


def zero_length_grid():
    """A 5x5 quad grid with vertex 11 moved onto vertex 12."""
    positions, offsets, faces = grid(4, 4, quads=True)
    positions[11] = positions[12]
    return positions, offsets, faces


def test_defects_name_the_new_counts():
    mesh = _dgpc.Mesh(*zero_length_grid())
    assert set(mesh.defects) == DEFECT_KEYS
    assert mesh.defects["coincident_vertices"] == 1
    assert mesh.defects["zero_length_edges"] == 1
    assert mesh.defects["duplicate_faces"] == 0
    with pytest.raises(ValueError, match="vertices 11 and 12 coincide"):
        _dgpc.Mesh(*zero_length_grid(), strict=True)


def test_zero_length_edge_at_the_source_keeps_theta_euclidean():
    positions, offsets, faces = zero_length_grid()
    polar = _dgpc.Solver(_dgpc.Mesh(positions, offsets, faces)).compute(vertex=12)
    d = positions[polar.vertices] - positions[12]
    r = np.hypot(d[:, 0], d[:, 1])
    np.testing.assert_allclose(polar.distance, r, rtol=0, atol=1e-12)
    # One constant rotation: theta = 0 along 12 -> 6 (face 5 is 6, 7, 12, 11; 11 is degenerate).
    keep = r > 0
    expected = np.arctan2(d[keep, 1], d[keep, 0]) - np.arctan2(-1.0, -1.0)
    diff = np.remainder(polar.angle[keep] - expected + np.pi, 2 * np.pi) - np.pi
    assert np.abs(diff).max() < 1e-12


def test_duplicate_face_is_dropped_and_a_source_on_it_works():
    positions, offsets, faces = grid(4, 4, quads=True)
    faces = np.concatenate([faces, faces[20:24][::-1]])  # face 5, reversed
    offsets = np.append(offsets, offsets[-1] + 4).astype(np.int32)
    mesh = _dgpc.Mesh(positions, offsets, faces)
    assert mesh.defects["duplicate_faces"] == 1
    assert mesh.defects["nonmanifold_edges"] == 0
    point = [1.4, 1.3, 0.0]
    for f in (5, 16):
        polar = _dgpc.Solver(mesh).compute(face=f, point=point)
        assert len(polar.vertices) == 25
        np.testing.assert_allclose(polar.distance, np.linalg.norm(positions - point, axis=1), atol=1e-12)
    with pytest.raises(ValueError, match="face 16 duplicates face 5"):
        _dgpc.Mesh(positions, offsets, faces, strict=True)


@pytest.mark.parametrize("edge, needle", [((0.0, 1, 0.5), "edge a must be an integer"),
                                          ((0, 1.0, 0.5), "edge b must be an integer"),
                                          ((0, 1, "x"), "edge t must be a number"),
                                          ((0, 1, None), "edge t must be a number"),
                                          ("abc", "edge must be"),
                                          ((0, 1), "edge must be")])
def test_edge_arguments_raise_value_error(quad_grid, edge, needle):
    solver = _dgpc.Solver(_dgpc.Mesh(*quad_grid))
    with pytest.raises(ValueError, match=needle):
        solver.compute(edge=edge)


def test_edge_accepts_numpy_scalars(quad_grid):
    solver = _dgpc.Solver(_dgpc.Mesh(*quad_grid))
    a = solver.compute(edge=(np.int64(0), np.uint32(1), np.float32(0.5)))
    b = solver.compute(edge=(0, 1, 0.5))
    np.testing.assert_array_equal(a.distance, b.distance)


def test_uint64_indices_do_not_wrap(quad_grid):
    positions, offsets, faces = quad_grid
    mesh = _dgpc.Mesh(positions, offsets, faces)
    solver = _dgpc.Solver(mesh)
    big = np.uint64(2**64 - 1)
    for kwargs in (dict(vertex=big), dict(face=big, point=[0, 0, 0]), dict(vertex=0, face=big),
                   dict(edge=(big, 1, 0.5)), dict(vertex=2**64 - 1)):
        with pytest.raises(ValueError, match="out of range"):
            solver.compute(**kwargs)
    with pytest.raises(ValueError, match="out of range"):
        _dgpc.GraphDistanceSolver(mesh).compute(big)
    with pytest.raises(ValueError, match=r"face_vertices\[0\] = 18446744073709551615 does not fit in 32 bits"):
        bad = faces.astype(np.uint64)
        bad[0] = big
        _dgpc.Mesh(positions, offsets, bad)
    with pytest.raises(ValueError, match="vertex must be an integer"):
        solver.compute(vertex=1.0)


def test_vectors_must_have_shape_3(quad_grid):
    mesh = _dgpc.Mesh(*quad_grid)
    solver = _dgpc.Solver(mesh)
    with pytest.raises(ValueError, match=r"point must have 3 components \(shape \(3,\)\), got shape \(1, 3\)"):
        solver.compute(face=0, point=[[0.1, 0.1, 0.0]])
    with pytest.raises(ValueError, match="direction must have 3 components"):
        solver.compute(vertex=0, direction=[[1.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="point must have 3 components"):
        _dgpc.nearest_surface_point(mesh, [[0.1, 0.1, 0.0]])
    with pytest.raises(ValueError, match="up must have 3 components"):
        _dgpc.decal_right([[0, 1, 0]], [0, 0, 1])
    with pytest.raises(ValueError, match="point must have 3 components"):
        solver.compute(face=0, point=["a", "b", "c"])


def test_eps_is_bounded(quad_grid):
    solver = _dgpc.Solver(_dgpc.Mesh(*quad_grid))
    for eps in (1e308, 1e-2, float("inf"), float("nan"), -1.0):
        with pytest.raises(ValueError, match="eps must be"):
            solver.compute(vertex=0, eps=eps)
    with pytest.raises(ValueError, match="eps must be a number"):
        solver.compute(vertex=0, eps="small")
    assert len(solver.compute(vertex=0, eps=1e-3).vertices) == 49


def test_huge_and_tiny_directions(quad_grid):
    solver = _dgpc.Solver(_dgpc.Mesh(*quad_grid))
    unit = solver.compute(vertex=24, direction=[1.0, 0.0, 0.0])
    for d in ([1e200, 0, 0], [1e-300, 0, 0], [1e308, 1e307, 0]):
        other = solver.compute(vertex=24, direction=d)
        if d[1] == 0:
            np.testing.assert_array_equal(other.angle, unit.angle)
    np.testing.assert_array_equal(_dgpc.decal_right([0, 1e200, 1e200], [0, 0, 1]), [1, 0, 0])
    np.testing.assert_array_equal(_dgpc.decal_right([0, 1e-300, 0], [0, 0, 1e-300]), [1, 0, 0])


def test_decal_sigma_does_not_depend_on_size(quad_grid):
    mesh = _dgpc.Mesh(*quad_grid)
    polar = _dgpc.Solver(mesh).compute(vertex=24)
    ref = _dgpc.decal_uv(mesh, polar, size=1.0)
    for size in (1e-160, 1e-300):
        decal = _dgpc.decal_uv(mesh, polar, size=size)
        assert np.isfinite(decal["sigma"]).all()
        np.testing.assert_allclose(decal["sigma"], ref["sigma"], atol=1e-12)
    with pytest.raises(ValueError, match="too small"):
        _dgpc.decal_uv(mesh, polar, size=1e-320)


def test_nearest_far_away_is_refused(quad_grid):
    mesh = _dgpc.Mesh(*quad_grid)
    with pytest.raises(ValueError, match="beyond 1e60"):
        _dgpc.nearest_surface_point(mesh, [1e200, 0.0, 0.0])
    with pytest.raises(ValueError, match="beyond 1e60"):
        _dgpc.SurfaceLocator(mesh).nearest([0.0, 0.0, -1e200])


@pytest.mark.parametrize("scale", [1e-80, 1e-300, 1e60])
def test_scale_invariance(scale):
    positions, offsets, faces = grid(6, 6, 1.0 / 6.0)
    rng = np.random.default_rng(5)
    inner = (positions[:, :2] > 0.01).all(axis=1) & (positions[:, :2] < 0.99).all(axis=1)
    positions[inner, :2] += rng.uniform(-0.03, 0.03, (inner.sum(), 2))
    positions[:, 2] = 0.1 * np.sin(3 * positions[:, 0]) * np.cos(2 * positions[:, 1])
    unit = _dgpc.Solver(_dgpc.Mesh(positions, offsets, faces))
    scaled = _dgpc.Solver(_dgpc.Mesh(positions * scale, offsets, faces))
    point = positions[faces[30:33]].mean(axis=0)
    for kwargs, skw in ((dict(vertex=24), dict(vertex=24)),
                        (dict(edge=(24, 25, 0.3)), dict(edge=(24, 25, 0.3))),
                        (dict(face=10, point=point), dict(face=10, point=point * scale)),
                        (dict(vertex=24, max_distance=0.3), dict(vertex=24, max_distance=0.3 * scale))):
        a, b = unit.compute(**kwargs), scaled.compute(**skw)
        np.testing.assert_array_equal(a.vertices, b.vertices)
        np.testing.assert_allclose(b.distance / scale, a.distance, rtol=1e-12, atol=1e-15)
        diff = np.remainder(b.angle - a.angle + np.pi, 2 * np.pi) - np.pi
        assert np.abs(diff).max() < 1e-12
