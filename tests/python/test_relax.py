"""_dgpc.relax, RelaxSolver and Mesh.update_positions (issue 11): the same results as
the CLI, truths on planar and curved meshes, and a ValueError for bad input."""

import os
import subprocess

import numpy as np
import pytest

import _dgpc
from conftest import grid


def jittered(n=12, amount=0.3, seed=1, quads=False):
    positions, offsets, corners = grid(n, n, quads=quads)
    rng = np.random.default_rng(seed)
    w = n + 1
    interior = [j * w + i for j in range(1, n) for i in range(1, n)]
    positions[interior, :2] += rng.uniform(-amount, amount, (len(interior), 2))
    return positions, offsets, corners


def centre(n=12):
    return (n // 2) * (n + 1) + n // 2


def write_obj(path, positions, offsets, corners):
    with open(path, "w") as f:
        for p in positions:
            f.write("v %.17g %.17g %.17g\n" % tuple(p))
        for a, b in zip(offsets[:-1], offsets[1:]):
            f.write("f " + " ".join(str(v + 1) for v in corners[a:b]) + "\n")


def test_result_layout_and_planar_truths():
    mesh = _dgpc.Mesh(*jittered())
    r = _dgpc.relax(mesh, vertex=centre(), max_distance=4.0)
    assert r["vertices"].dtype == np.int32 and r["vertices"].ndim == 1
    assert r["positions"].shape == (len(r["vertices"]), 3)
    assert r["moved"] == len(r["vertices"]) > 10
    assert np.all(np.diff(r["vertices"]) > 0)
    assert r["kept"] == r["disk"] - r["moved"] == r["fixed"] + r["foldovers"] + r["outside"]
    assert np.all(r["positions"][:, 2] == 0.0)  # in the plane z = 0, exactly
    assert r["min_angle_after"] > r["min_angle_before"]
    assert r["max_surface_distance"] < 1e-12
    assert r["after"]["mean_radius_ratio"] > r["before"]["mean_radius_ratio"]


def test_same_result_as_the_cli(tmp_path):
    positions, offsets, corners = jittered(seed=4)
    obj, out = tmp_path / "in.obj", tmp_path / "out.obj"
    write_obj(obj, positions, offsets, corners)
    proc = subprocess.run([os.environ["DGPC_CLI"], "relax", str(obj), "--edge", "84", "85", "0.25", "--radius", "3.5",
                           "--beta", "0.7", "--iterations", "6", "--output", str(out)],
                          check=True, capture_output=True, text=True)
    cli = np.array([[float(x) for x in line.split()[1:]] for line in open(out) if line.startswith("v ")])
    mesh = _dgpc.Mesh(positions, offsets, corners)
    r = _dgpc.relax(mesh, edge=(84, 85, 0.25), max_distance=3.5, beta=0.7, iterations=6)
    expected = positions.copy()
    expected[r["vertices"]] = r["positions"]
    np.testing.assert_array_equal(cli, expected)  # %.17g round-trips exactly
    assert "moved=%d kept=%d " % (r["moved"], r["kept"]) in proc.stderr.splitlines()[-1]


def test_uniform_grid_does_not_move():
    positions, offsets, corners = grid(12, 12)
    mesh = _dgpc.Mesh(positions, offsets, corners)
    r = _dgpc.relax(mesh, vertex=centre(), max_distance=5.0, beta=1.0, iterations=30)
    assert r["moved"] > 30
    assert np.abs(r["positions"] - positions[r["vertices"]]).max() <= 1e-12


def test_curved_mesh_stays_on_its_faces():
    # A bumpy height field: every moved vertex must lie on the original faces.
    positions, offsets, corners = jittered(16, 0.25, seed=7)
    positions[:, 2] = 0.6 * np.sin(0.7 * positions[:, 0]) * np.cos(0.5 * positions[:, 1])
    mesh = _dgpc.Mesh(positions, offsets, corners)
    locator = _dgpc.SurfaceLocator(mesh)
    for passes in (1, 3):
        r = _dgpc.relax(mesh, vertex=centre(16), max_distance=4.0, passes=passes)
        assert r["moved"] > 10
        for p in r["positions"]:
            assert locator.nearest(p)["distance"] <= 1e-12
        assert r["max_surface_distance"] <= 1e-12
    previous = _dgpc.relax(mesh, vertex=centre(16), max_distance=4.0, passes=3, reproject="previous")
    assert 0.0 < previous["max_surface_distance"] < 0.05


def test_face_source_and_polygons():
    positions, offsets, corners = jittered(10, 0.15, seed=2, quads=True)
    mesh = _dgpc.Mesh(positions, offsets, corners)
    hit = _dgpc.nearest_surface_point(mesh, [5.3, 4.6, 1.0], snap_tolerance=0.0)
    assert hit["kind"] == "face"
    r = _dgpc.relax(mesh, face=hit["face"], point=hit["point"], max_distance=3.0)
    assert r["moved"] > 5
    assert np.all(r["positions"][:, 2] == 0.0)


def test_movable_restricts_the_moved_vertices():
    mesh = _dgpc.Mesh(*jittered())
    allowed = np.array([centre() - 1, centre(), centre() + 1], dtype=np.int64)
    r = _dgpc.relax(mesh, vertex=centre(), max_distance=4.0, movable=allowed)
    assert set(r["vertices"].tolist()) <= set(allowed.tolist())
    assert r["moved"] == 3


def test_update_positions_gives_the_same_results_as_a_new_mesh():
    positions, offsets, corners = jittered(seed=9)
    mesh = _dgpc.Mesh(positions, offsets, corners)
    solver = _dgpc.Solver(mesh)
    relaxer = _dgpc.RelaxSolver(mesh)
    locator = _dgpc.SurfaceLocator(mesh)
    solver.compute(vertex=centre(), max_distance=5.0)  # warm the caches
    locator.nearest([1.0, 1.0, 1.0])
    for source in (centre(), centre() - 14):
        r = relaxer.compute(vertex=source, max_distance=3.5)
        mesh.update_positions(r["vertices"], r["positions"])
        positions[r["vertices"]] = r["positions"]
    np.testing.assert_array_equal(mesh.positions, positions)
    fresh = _dgpc.Mesh(positions, offsets, corners)
    a = solver.compute(vertex=centre(), max_distance=5.0)
    b = _dgpc.Solver(fresh).compute(vertex=centre(), max_distance=5.0)
    np.testing.assert_array_equal(a.distance, b.distance)
    np.testing.assert_array_equal(a.angle, b.angle)
    ra = relaxer.compute(vertex=centre(), max_distance=3.5)
    rb = _dgpc.relax(fresh, vertex=centre(), max_distance=3.5)
    np.testing.assert_array_equal(ra["positions"], rb["positions"])
    for q in np.random.default_rng(0).uniform(-1, 13, (50, 3)):
        assert locator.nearest(q)["distance"] == _dgpc.nearest_surface_point(fresh, q)["distance"]


@pytest.mark.parametrize("kwargs, message", [
    (dict(vertex=84, max_distance=2.0, beta=0.0), "beta must be in (0, 1]"),
    (dict(vertex=84, max_distance=2.0, beta=1.01), "beta must be in (0, 1]"),
    (dict(vertex=84, max_distance=-1.0), "radius must be a finite number > 0"),
    (dict(vertex=84, max_distance=2.0, iterations=0), "iterations must be >= 1"),
    (dict(vertex=84, max_distance=2.0, passes=0), "passes must be >= 1"),
    (dict(vertex=84, max_distance=2.0, reproject="nearest"), "reproject must be 'original' or 'previous'"),
    (dict(vertex=84, max_distance=2.0, movable=[1000]), "movable vertex 1000 is out of range"),
    (dict(vertex=84, max_distance=2.0, movable=[1.5]), "movable must be an int32 or int64 array"),
    (dict(max_distance=2.0), "give exactly one of vertex="),
    (dict(vertex=500, max_distance=2.0), "source vertex 500 is out of range"),
])
def test_bad_arguments(kwargs, message):
    mesh = _dgpc.Mesh(*jittered())
    with pytest.raises(ValueError, match=None) as info:
        _dgpc.relax(mesh, **kwargs)
    assert message in str(info.value)


def test_update_positions_bad_input_moves_nothing():
    positions, offsets, corners = grid(3, 3)
    mesh = _dgpc.Mesh(positions, offsets, corners)
    with pytest.raises(ValueError, match="vertex 16 is out of range"):
        mesh.update_positions([5, 16], [[0.0, 0.0, 1.0], [0.0, 0.0, 2.0]])
    with pytest.raises(ValueError, match="1 indices but 2 positions"):
        mesh.update_positions([5], [[0.0, 0.0, 1.0], [0.0, 0.0, 2.0]])
    with pytest.raises(ValueError, match="non-finite"):
        mesh.update_positions([5], [[0.0, np.nan, 1.0]])
    np.testing.assert_array_equal(mesh.positions, positions)


def test_face_quality():
    positions = np.array([[0, 0, 0], [1, 0, 0], [0.5, 3 ** 0.5 / 2, 0], [1.5, 3 ** 0.5 / 2, 0]], float)
    mesh = _dgpc.Mesh(positions, np.array([0, 3, 6], np.int32), np.array([0, 1, 2, 1, 3, 2], np.int32))
    q = _dgpc.face_quality(mesh, [0, 1])
    assert q["faces"] == 2 and q["triangles"] == 2
    assert q["min_angle"] == pytest.approx(60.0, abs=1e-12)
    assert q["min_radius_ratio"] == pytest.approx(1.0, abs=1e-12)


# === The add-on's pure logic (dgpc_decal.relax, no bpy)

def test_addon_session_world_space_and_selection_disk():
    from dgpc_decal import relax

    positions, offsets, corners = jittered(seed=12)
    # An object scaled by 2 and moved: dabs are in world units, results in object space.
    matrix = np.diag([2.0, 2.0, 2.0, 1.0])
    matrix[:3, 3] = [10.0, -5.0, 1.0]
    session = relax.RelaxSession(positions.astype(np.float32), offsets, corners, matrix=matrix)
    assert session.mean_edge == pytest.approx(2.0 * 1.2, rel=0.15)
    world_centre = matrix[:3, :3] @ positions[centre()] + matrix[:3, 3]
    dab = session.dab_at(world_centre + [0.0, 0.0, 3.0], radius=8.0)
    assert len(dab.vertices) > 10 and dab.core_ms >= 0.0
    assert np.all(np.abs(dab.positions[:, 2]) < 1e-12)  # object space: the plane z = 0
    # Object space: within the (object-space) radius 4 of the centre vertex.
    assert np.linalg.norm(dab.positions[:, :2] - positions[centre(), :2], axis=1).max() < 4.0 + 1.0
    # The session's mesh moved with the dab.
    np.testing.assert_allclose(session.to_local(session.mesh.positions[dab.vertices]), dab.positions, atol=1e-12)
    selected = np.array([centre(), centre() + 1, centre() + 13])
    source, radius = session.selection_disk(selected)
    assert radius > 2.0 * session.mean_edge
    with pytest.raises(ValueError, match="no vertex is selected"):
        session.selection_disk([])


def test_addon_helpers():
    from dgpc_decal import relax

    assert relax.source_keywords({"kind": "vertex", "vertex": 3}) == {"vertex": 3}
    assert relax.source_keywords({"kind": "edge", "edge": (1, 2, 0.5)}) == {"edge": (1, 2, 0.5)}
    assert relax.source_keywords({"kind": "face", "face": 4, "point": [0, 0, 0]})["face"] == 4
    assert relax.stroke_spacing_reached(None, (0, 0), 4)
    assert not relax.stroke_spacing_reached((0, 0), (2, 2), 4)
    assert relax.stroke_spacing_reached((0, 0), (3, 3), 4)
    assert relax.clamp_strength(1.3) == 1.0 and relax.clamp_strength(-1.0) == 0.05
    assert "radius 0.25" in relax.header_text(0.25, 0.5)
    with pytest.raises(ValueError, match="singular"):
        relax.RelaxSession(*jittered(), matrix=np.zeros((4, 4)))


def test_quality_off_moves_the_same():
    mesh = _dgpc.Mesh(*jittered(seed=8))
    a = _dgpc.relax(mesh, vertex=centre(), max_distance=4.0)
    b = _dgpc.relax(mesh, vertex=centre(), max_distance=4.0, quality=False)
    np.testing.assert_array_equal(a["positions"], b["positions"])
    assert b["before"]["faces"] == 0 and a["before"]["faces"] > 0
