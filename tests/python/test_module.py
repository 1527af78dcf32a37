"""The pybind11 module: same results as the C++ core, numpy in and out, and a
ValueError for every kind of bad input."""

import math
import os
import subprocess
import threading

import numpy as np
import pytest

import _dgpc
from conftest import grid


def write_obj(path, positions, offsets, corners):
    with open(path, "w") as f:
        for p in positions:
            f.write("v %.17g %.17g %.17g\n" % tuple(p))
        for a, b in zip(offsets[:-1], offsets[1:]):
            f.write("f " + " ".join(str(v + 1) for v in corners[a:b]) + "\n")


def test_results_equal_the_cpp_core(tmp_path, tri_grid):
    positions, offsets, corners = tri_grid
    positions = positions + np.random.default_rng(3).uniform(-0.05, 0.05, positions.shape) * [1, 1, 1]
    obj = tmp_path / "mesh.obj"
    write_obj(obj, positions, offsets, corners)
    cli = os.environ["DGPC_CLI"]
    out = subprocess.run([cli, "polar", str(obj), "--vertex", "40", "--radius", "1.5"],
                         check=True, capture_output=True, text=True).stdout
    rows = np.array([[float(x) for x in line.split("\t")] for line in out.splitlines()])
    mesh = _dgpc.Mesh(positions, offsets, corners)
    result = _dgpc.Solver(mesh).compute(vertex=40, max_distance=1.5)
    np.testing.assert_array_equal(result.vertices, rows[:, 0].astype(int))
    np.testing.assert_array_equal(result.distance, rows[:, 1])  # 17 digits round-trip exactly
    np.testing.assert_array_equal(result.angle, rows[:, 2])


def test_planar_grid_is_euclidean(quad_grid):
    positions, offsets, corners = quad_grid
    mesh = _dgpc.Mesh(positions, offsets, corners)
    result = _dgpc.Solver(mesh).compute(vertex=24, direction=(1.0, 0.0, 0.0))
    d = positions[result.vertices] - positions[24]
    np.testing.assert_allclose(result.distance, np.hypot(d[:, 0], d[:, 1]), atol=1e-12)
    expected = np.mod(np.arctan2(d[:, 1], d[:, 0]), 2 * math.pi)
    err = np.abs(np.remainder(result.angle - expected + math.pi, 2 * math.pi) - math.pi)
    assert np.all(err[result.distance > 0] < 1e-12)
    np.testing.assert_allclose(result.frame, np.eye(3), atol=1e-15)
    assert result.source == {"kind": "vertex", "vertex": 24}


def test_float32_positions_and_int64_indices():
    p64, offsets, corners = grid(5, 5, 0.3)
    p32 = p64.astype(np.float32)
    a = _dgpc.Solver(_dgpc.Mesh(p32, offsets, corners)).compute(vertex=14)
    b = _dgpc.Solver(_dgpc.Mesh(p32.astype(np.float64), offsets.astype(np.int64), corners.astype(np.int64))).compute(vertex=14)
    np.testing.assert_array_equal(a.distance, b.distance)
    np.testing.assert_array_equal(a.angle, b.angle)


def test_edge_and_face_sources_and_nearest_point(tri_grid):
    positions, offsets, corners = tri_grid
    mesh = _dgpc.Mesh(positions, offsets, corners)
    solver = _dgpc.Solver(mesh)
    on_edge = solver.compute(edge=(40, 41, 0.5))
    assert on_edge.source["kind"] == "edge"
    hit = _dgpc.nearest_surface_point(mesh, np.array([1.1, 0.9, 2.0]))
    assert hit["kind"] == "face" and hit["distance"] == pytest.approx(2.0)
    np.testing.assert_allclose(hit["point"], [1.1, 0.9, 0.0], atol=1e-15)
    on_face = solver.compute(face=hit["face"], point=hit["point"])
    d = positions[on_face.vertices] - hit["point"]
    np.testing.assert_allclose(on_face.distance, np.hypot(d[:, 0], d[:, 1]), atol=1e-12)
    snapped = _dgpc.nearest_surface_point(mesh, np.array([0.5, 0.5, 1.0]))
    assert snapped["kind"] == "vertex" and snapped["vertex"] == 2 * 9 + 2
    locator = _dgpc.SurfaceLocator(mesh)
    for q in ([1.1, 0.9, 2.0], [0.5, 0.5, 1.0], [-3.0, 7.0, 0.5]):
        a, b = _dgpc.nearest_surface_point(mesh, np.array(q)), locator.nearest(np.array(q))
        assert a["face"] == b["face"] and a["distance"] == b["distance"] and a["kind"] == b["kind"]


def test_decal_uv_matches_the_formula(quad_grid):
    positions, offsets, corners = quad_grid
    mesh = _dgpc.Mesh(positions, offsets, corners)
    right = _dgpc.decal_right([0, 1, 0], [0, 0, 1])
    np.testing.assert_allclose(right, [1, 0, 0])
    p = np.array([1.3, 1.7, 0.0])
    hit = _dgpc.nearest_surface_point(mesh, p)
    polar = _dgpc.Solver(mesh).compute(face=hit["face"], point=hit["point"], direction=right, max_distance=5.0)
    decal = _dgpc.decal_uv(mesh, polar, 2.0, 0.0)
    d = positions[corners[decal["corners"]]] - p
    np.testing.assert_allclose(decal["uv"], 0.5 + d[:, :2] / 2.0, atol=1e-12)
    np.testing.assert_allclose(decal["sigma"], 0.0, atol=1e-12)
    assert decal["folded"].dtype == bool and not decal["folded"].any()


def in_threads(work, n=4):
    """Run work() in n threads at once; return their results."""
    results = [None] * n

    def run(k):
        results[k] = work()

    threads = [threading.Thread(target=run, args=(k,)) for k in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def test_threads_share_a_solver():
    positions, offsets, corners = grid(60, 60, 0.1)
    solver = _dgpc.Solver(_dgpc.Mesh(positions, offsets, corners))
    expected = solver.compute(vertex=1830).distance
    for r in in_threads(lambda: solver.compute(vertex=1830).distance):
        np.testing.assert_array_equal(r, expected)


def test_threads_share_a_mesh():
    positions, offsets, corners = grid(60, 60, 0.1)
    mesh = _dgpc.Mesh(positions, offsets, corners)
    expected = _dgpc.Solver(mesh).compute(vertex=1830).distance
    for r in in_threads(lambda: _dgpc.Solver(mesh).compute(vertex=1830).distance):
        np.testing.assert_array_equal(r, expected)


# === Every ValueError, with the core's message.

def test_positions_must_be_float(tri_grid):
    positions, offsets, corners = tri_grid
    with pytest.raises(ValueError, match="positions must be float32 or float64"):
        _dgpc.Mesh(positions.astype(np.int32), offsets, corners)


def test_positions_shape(tri_grid):
    positions, offsets, corners = tri_grid
    with pytest.raises(ValueError, match=r"positions must have shape \(n, 3\)"):
        _dgpc.Mesh(positions[:, :2].copy(), offsets, corners)


def test_float_indices_are_refused(tri_grid):
    positions, offsets, corners = tri_grid
    with pytest.raises(ValueError, match="face_vertices must be an int32 or int64 array, got dtype float64"):
        _dgpc.Mesh(positions, offsets, corners.astype(np.float64))
    with pytest.raises(ValueError, match="face_offsets must be an int32 or int64 array"):
        _dgpc.Mesh(positions, offsets.astype(np.float32), corners)


def test_indices_beyond_32_bits(tri_grid):
    positions, offsets, corners = tri_grid
    big = corners.astype(np.int64)
    big[5] = 2**40
    with pytest.raises(ValueError, match=r"face_vertices\[5\] = 1099511627776 does not fit in 32 bits"):
        _dgpc.Mesh(positions, offsets, big)


def test_mesh_validation_message(tri_grid):
    positions, offsets, corners = tri_grid
    bad = corners.copy()
    bad[7] = len(positions)
    with pytest.raises(ValueError, match="face 2 uses vertex 81, out of range for 81 vertices"):
        _dgpc.Mesh(positions, offsets, bad)


def test_strict_mode_refuses_defects(tri_grid):
    positions, offsets, corners = tri_grid
    flipped = corners.copy()
    flipped[[30, 31]] = flipped[[31, 30]]
    assert _dgpc.Mesh(positions, offsets, flipped).defects["flipped_faces"] == 1
    with pytest.raises(ValueError, match="is oriented against face"):
        _dgpc.Mesh(positions, offsets, flipped, strict=True)


def test_source_must_be_given_once(tri_grid):
    solver = _dgpc.Solver(_dgpc.Mesh(*tri_grid))
    with pytest.raises(ValueError, match="give exactly one of"):
        solver.compute()
    with pytest.raises(ValueError, match="give exactly one of"):
        solver.compute(vertex=1, edge=(1, 2, 0.5))
    with pytest.raises(ValueError, match=r"a face source needs point="):
        solver.compute(face=0)


def test_source_errors_from_the_core(tri_grid):
    solver = _dgpc.Solver(_dgpc.Mesh(*tri_grid))
    with pytest.raises(ValueError, match="source vertex 81 is out of range"):
        solver.compute(vertex=81)
    with pytest.raises(ValueError, match="share no edge"):
        solver.compute(edge=(0, 80, 0.5))
    with pytest.raises(ValueError, match="outside face 0"):
        solver.compute(face=0, point=(0.0001, 0.2, 0.0))
    with pytest.raises(ValueError, match="point must have 3 components"):
        solver.compute(face=0, point=(0.2, 0.1))


def test_option_errors(tri_grid):
    solver = _dgpc.Solver(_dgpc.Mesh(*tri_grid))
    with pytest.raises(ValueError, match="max_distance must be > 0"):
        solver.compute(vertex=0, max_distance=0.0)
    with pytest.raises(ValueError, match="eps must be finite and >= 0"):
        solver.compute(vertex=0, eps=-1.0)
    with pytest.raises(ValueError, match="parallel to the surface normal"):
        solver.compute(vertex=40, direction=(0, 0, 1))


def test_window_limits_the_query_to_a_rectangle():
    # On the plane: the rotated rectangle's vertices exactly, and only a border of
    # h beyond it (the grid reaches 2.5 from the source).
    positions, offsets, corners = grid(20, 20, 0.25, quads=True)
    mesh = _dgpc.Mesh(positions, offsets, corners)
    solver = _dgpc.Solver(mesh)
    window = (1.2, 0.6, 0.5)
    source = 10 * 21 + 10
    result = solver.compute(vertex=source, direction=(1.0, 0.0, 0.0), window=window)
    d = positions[result.vertices] - positions[source]
    np.testing.assert_allclose(result.distance, np.hypot(d[:, 0], d[:, 1]), atol=1e-12)
    u = result.distance * np.cos(result.angle - window[2])
    v = result.distance * np.sin(result.angle - window[2])
    h = 0.5 * 4 * np.linalg.norm(positions[1] - positions[0])  # a quad's half perimeter
    assert np.all(np.abs(u) <= window[0] + h + 1e-12) and np.all(np.abs(v) <= window[1] + h + 1e-12)
    dd = positions - positions[source]
    c, s = math.cos(window[2]), math.sin(window[2])
    inside = np.flatnonzero((np.abs(dd[:, 0] * c + dd[:, 1] * s) <= window[0]) &
                            (np.abs(-dd[:, 0] * s + dd[:, 1] * c) <= window[1]))
    assert set(inside) <= set(result.vertices)
    assert len(result.vertices) < 0.5 * len(positions)
    with pytest.raises(ValueError, match="window must be"):
        solver.compute(vertex=source, window=(1.0, 1.0))
    with pytest.raises(ValueError, match="window half extents must be finite and > 0"):
        solver.compute(vertex=source, window=(1.0, -1.0, 0.0))
    with pytest.raises(ValueError, match="window is an option of the DGPC solver only"):
        _dgpc.ExpMapSolver(mesh).compute(vertex=source, window=(1.0, 1.0, 0.0))


def test_decal_errors(tri_grid):
    mesh = _dgpc.Mesh(*tri_grid)
    polar = _dgpc.Solver(mesh).compute(vertex=40)
    with pytest.raises(ValueError, match="decal size must be finite and > 0"):
        _dgpc.decal_uv(mesh, polar, 0.0)
    with pytest.raises(ValueError, match="up direction is zero or parallel"):
        _dgpc.decal_right([0, 0, 1], [0, 0, 1])
    empty = _dgpc.Mesh(np.zeros((3, 3)), np.zeros(1, np.int32), np.zeros(0, np.int32))
    with pytest.raises(ValueError, match="the mesh has no faces"):
        _dgpc.nearest_surface_point(empty, np.zeros(3))
    with pytest.raises(ValueError, match="query point is not finite"):
        _dgpc.nearest_surface_point(mesh, np.array([np.nan, 0, 0]))
    with pytest.raises(ValueError, match="the mesh has no faces"):
        _dgpc.SurfaceLocator(empty)


def test_docstrings_at_every_def():
    for obj in (_dgpc.Mesh, _dgpc.Mesh.__init__, _dgpc.Solver.compute, _dgpc.nearest_surface_point,
                _dgpc.SurfaceLocator, _dgpc.SurfaceLocator.nearest,
                _dgpc.decal_uv, _dgpc.decal_right, _dgpc.PolarCoordinates.distance):
        assert obj.__doc__ and len(obj.__doc__) > 20


def test_more_input_errors(tri_grid):
    positions, offsets, corners = tri_grid
    with pytest.raises(ValueError, match="face_vertices must be 1-dimensional"):
        _dgpc.Mesh(positions, offsets, corners.reshape(-1, 3))
    mesh = _dgpc.Mesh(positions, offsets, corners)
    solver = _dgpc.Solver(mesh)
    with pytest.raises(ValueError, match="direction must be a finite, non-zero vector"):
        solver.compute(vertex=40, direction=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=r"edge source parameter t = 1.5.* is outside \[0, 1\]"):
        solver.compute(edge=(40, 41, 1.5))
    with pytest.raises(ValueError, match="face source point is not finite"):
        solver.compute(face=3, point=(np.nan, 0.0, 0.0))
    with pytest.raises(ValueError, match="away from the plane of face 3"):
        solver.compute(face=3, point=(0.3, 0.1, 1.0))
    with pytest.raises(ValueError, match="face source 999 is out of range"):
        solver.compute(face=999, point=(0.0, 0.0, 0.0))
    polar = solver.compute(vertex=40)
    with pytest.raises(ValueError, match="decal rotation must be finite"):
        _dgpc.decal_uv(mesh, polar, 1.0, float("inf"))
    other = _dgpc.Mesh(*grid(2, 2))
    with pytest.raises(ValueError, match="computed on another mesh"):
        _dgpc.decal_uv(other, polar, 1.0)
    with pytest.raises(ValueError, match=r"snap_tolerance must be in \[0, 0.5\)"):
        _dgpc.nearest_surface_point(mesh, np.zeros(3), 5.0)


def test_lists_are_accepted_and_bad_shapes_are_value_errors():
    positions, offsets, corners = grid(2, 2)
    mesh = _dgpc.Mesh(positions.tolist(), offsets.tolist(), corners.tolist())
    solver = _dgpc.Solver(mesh)
    assert len(solver.compute(vertex=4, point=None).vertices) == 9
    with pytest.raises(ValueError, match="face_vertices must be an int32 or int64 array"):
        _dgpc.Mesh(positions.tolist(), offsets.tolist(), [float(c) for c in corners])
    with pytest.raises(ValueError, match=r"edge must be \(a, b, t\)"):
        solver.compute(edge=(1, 2))
    with pytest.raises(ValueError, match="vertex = 1099511627776 is out of range"):
        solver.compute(vertex=2**40)
