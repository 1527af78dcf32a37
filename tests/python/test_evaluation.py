"""The evaluation suite (bench/evaluation): its error measures, its shapes, its known
answers, the exact reference's wiring and the Vector Heat angle mapping. Invariants,
not recorded numbers.

potpourri3d lives in the project's .venv (scripts/setup.sh), while ctest runs pytest
with /usr/bin/python3.11: the tests that need it run themselves again under
.venv/bin/python (same CPython 3.11, so the same _dgpc) when this interpreter lacks
it, and skip only if neither has it.
"""

import functools
import importlib.util
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import _dgpc
from conftest import grid

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))  # the evaluation is a script package, not installed
from evaluation import experiments, measures, meshes, methods  # noqa: E402
from evaluation.methods import on  # noqa: E402

VENV_PYTHON = ROOT / ".venv" / "bin" / "python"
CHILD = "DGPC_EVALUATION_CHILD"
TWO_PI = 2 * math.pi


@functools.lru_cache(maxsize=None)
def venv_has_potpourri3d() -> bool:
    if not VENV_PYTHON.exists():
        return False
    return subprocess.run([str(VENV_PYTHON), "-c", "import potpourri3d"], capture_output=True).returncode == 0


def needs_potpourri3d(test):
    """Run `test` here if potpourri3d imports, else in .venv/bin/python, else skip."""

    @functools.wraps(test)
    def run(*args, **kwargs):
        if importlib.util.find_spec("potpourri3d") is not None:
            return test(*args, **kwargs)
        if os.environ.get(CHILD) != "1" and venv_has_potpourri3d():
            child = subprocess.run(
                [str(VENV_PYTHON), "-m", "pytest", "-q", "-p", "no:cacheprovider", f"{__file__}::{test.__name__}"],
                env={**os.environ, CHILD: "1"}, capture_output=True, text=True)
            assert child.returncode == 0, child.stdout + child.stderr
            return None
        why = "potpourri3d is neither importable here nor in .venv (scripts/setup.sh installs it)"
        if os.environ.get("DGPC_REQUIRE_FIXTURES") == "1":  # scripts/test.sh made .venv: it must be there
            pytest.fail(why)
        pytest.skip(why)

    return run


def needs_exact():
    return pytest.mark.skipif(importlib.util.find_spec("_dgpc_exact") is None,
                              reason="_dgpc_exact is not built (bench/exact, CGAL)")


def polar_everywhere(method, mesh, vertex):
    q = methods.ALL[method](mesh).query(vertex)
    return on(q, np.arange(mesh.n_vertices))


def plane_polar(positions, source, reference):
    d = positions - positions[source]
    e = positions[reference] - positions[source]
    return np.hypot(d[:, 0], d[:, 1]), np.mod(np.arctan2(d[:, 1], d[:, 0]) - math.atan2(e[1], e[0]), TWO_PI)


def default_reference(mesh, vertex):
    """DGPC's theta = 0 vertex: the one after `vertex` in its lowest-index face."""
    f = int(np.min(np.nonzero(np.any(mesh.faces == vertex, axis=1))[0]))
    return int(mesh.faces[f][(list(mesh.faces[f]).index(vertex) + 1) % 3])


# === Error measures

def test_angle_difference_is_taken_on_the_circle():
    np.testing.assert_allclose(measures.angle_difference([0.1, math.pi, 3.0, 6.0], [TWO_PI - 0.1, 0.0, 3.5, 0.2]),
                               [0.2, math.pi, 0.5, TWO_PI - 5.8], atol=1e-15)


def test_error_measures_are_zero_on_exact_input():
    r, t = np.array([0.0, 1.0, 2.5]), np.array([0.0, 0.3, 6.1])
    e = measures.point_errors(r, t, r.copy(), t.copy())
    assert (e.d_max, e.d_avg, e.a_max, e.a_avg) == (0, 0, 0, 0)
    # A real exact input: DGPC on the paper's plane (Table 2's first rows).
    plane = meshes.plane_triangle(4)
    e = measures.point_errors(*experiments.plane_reference(plane), *polar_everywhere("DGPC", plane, 0))
    assert e.count == plane.n_vertices and max(e.d_max, e.a_max) < 1e-13


def test_error_measures_of_a_constructed_input():
    r_ref = np.array([0.0, 1.0, 2.0, 3.0])
    t_ref = np.array([0.0, 0.1, 3.0, 6.2])
    r = r_ref + np.array([0.0, 0.5, -0.25, 0.0])
    t = np.array([1.0, TWO_PI - 0.1, 3.4, 6.2 + 0.3 - TWO_PI])  # the source's angle does not count
    e = measures.point_errors(r_ref, t_ref, r, t)
    assert e.d_max == 0.5 and e.d_avg == pytest.approx(0.1875, abs=1e-15)
    assert e.a_max == pytest.approx(0.4, abs=1e-12) and e.a_avg == pytest.approx(0.3, abs=1e-12)
    stats = measures.disk_statistics([e, measures.PointErrors(0.1, 0.05, 1.0, 0.2, 3)], radius=2.0)
    assert (stats.max_d_max, stats.avg_d_max) == (0.25, pytest.approx(0.15))
    assert (stats.max_d_avg, stats.avg_d_avg) == (pytest.approx(0.1875 / 2), pytest.approx((0.1875 + 0.05) / 4))
    assert (stats.max_a_max, stats.avg_a_max) == (1.0, pytest.approx(0.7))
    assert (stats.max_a_avg, stats.avg_a_avg) == (pytest.approx(0.3), pytest.approx(0.25))
    assert stats.disks == 2


def test_sigma_of_constructed_triangles():
    positions = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    uv = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]])  # twice the size: sigma = log(1/4)
    sigma, folded = measures.face_sigma(positions, np.array([[0, 1, 2], [0, 2, 1]]), uv, size=1.0)
    assert sigma[0] == pytest.approx(math.log(0.25), abs=1e-15) and not folded[0]
    assert folded[1] and sigma[1] == 0.0
    sigma, _ = measures.face_sigma(positions, np.array([[0, 1, 2]]), uv / 4.0, size=2.0)  # size rescales uv
    assert sigma[0] == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("method, mesh", [("DGPC", meshes.hemisphere(3)), ("ExpMap", meshes.noisy_plane(12)),
                                          ("DGPC", meshes.cube_corner(4))])
def test_sigma_equals_the_cores(method, mesh):
    """The evaluation's sigma (any method's (r, theta)) and the core's decal_uv sigma
    (DGPC's and ExpMap's results): one quantity computed two ways."""
    solver = methods.ALL[method](mesh)
    raw = solver.raw(5, 0.8)
    decal = _dgpc.decal_uv(solver.mesh, raw, 1.7)
    r, t = on(methods.Polar(raw.vertices, raw.distance, raw.angle), np.arange(mesh.n_vertices))
    uv = measures.polar_uv(np.nan_to_num(r), np.nan_to_num(t), 1.7)
    sigma, folded = measures.face_sigma(mesh.positions, mesh.faces[decal["faces"]], uv, 1.7)
    assert len(decal["faces"]) > 10
    np.testing.assert_allclose(sigma, decal["sigma"], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(folded, decal["folded"])


# === Shapes and known answers

def test_refine_numbers_vertices_as_the_cpp_shapes():
    """shapes.cpp's refine(): midpoints numbered in order of first use, face by face,
    edge by edge (xy, yz, zx); the corner triangle of each face's first vertex first."""
    base = meshes.cone(1)
    positions, index, faces = list(map(tuple, base.positions)), {}, []

    def mid(u, v):
        key = (min(u, v), max(u, v))
        if key not in index:
            index[key] = len(positions)
            positions.append(tuple(0.5 * (base.positions[u] + base.positions[v])))
        return index[key]

    for x, y, z in base.faces:
        xy, yz, zx = mid(x, y), mid(y, z), mid(z, x)
        faces += [(x, xy, zx), (xy, y, yz), (zx, yz, z), (xy, yz, zx)]
    r = meshes.refine(base)
    np.testing.assert_array_equal(r.faces, faces)
    np.testing.assert_array_equal(r.positions, positions)
    assert [meshes.hemisphere(4).n_vertices, meshes.cone(6).n_vertices, meshes.plane_triangle(6).n_vertices] == \
        [817, 12481, 2145]  # the paper's counts (Sections 5.2, 5.3)
    np.testing.assert_array_equal(meshes.hemisphere(3).positions[0], [0, 0, 1])
    assert np.allclose(np.linalg.norm(meshes.hemisphere(3).positions, axis=1), 1.0)


def test_shapes_are_what_they_claim():
    noisy = meshes.noisy_plane()
    assert noisy.n_vertices == 1089 and np.abs(noisy.positions[:, 2]).max() <= 0.01
    corner = meshes.cube_corner(4)
    assert np.array_equal(corner.positions[0], [0, 0, 0]) and corner.n_vertices == 3 * 25 - 3 * 5 + 1

    def angle_sum(mesh, v):
        total = 0.0
        for f in mesh.faces[np.any(mesh.faces == v, axis=1)]:
            k = list(f).index(v)
            a = mesh.positions[f[(k + 1) % 3]] - mesh.positions[v]
            b = mesh.positions[f[(k + 2) % 3]] - mesh.positions[v]
            total += math.atan2(np.linalg.norm(np.cross(a, b)), a @ b)
        return total

    assert angle_sum(corner, 0) == pytest.approx(1.5 * math.pi)
    ridge = meshes.ridge()
    top = meshes.nearest_vertex(ridge, (0, 0, 1))
    assert angle_sum(ridge, top) < TWO_PI - 1e-3  # curved: not a developable z = f(x)
    ill = meshes.ill_shaped()
    p, f = ill.positions, ill.faces
    lengths = np.linalg.norm(p[f] - p[np.roll(f, 1, axis=1)], axis=2)
    assert (lengths.max(axis=1) / lengths.min(axis=1)).max() > 20  # needles


def test_read_off(tmp_path):
    path = tmp_path / "quad.off"
    path.write_text("OFF\n# a comment\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n4 0 1 2 3\n3 1 4 2\n")
    m = meshes.read_off(str(path))
    assert m.name == "quad" and m.n_vertices == 5
    np.testing.assert_array_equal(m.faces, [[0, 1, 2], [0, 2, 3], [1, 4, 2]])


def test_known_answers_are_dgpcs_and_hemisphere_errors_decrease():
    """Table 2's references: DGPC is exact on the plane and the cone (computed two ways),
    and on the refined hemisphere its max errors against the sphere decrease."""
    for mesh, reference in ((meshes.plane_triangle(3), experiments.plane_reference),
                            (meshes.cone(3), experiments.cone_reference)):
        e = measures.point_errors(*reference(mesh), *polar_everywhere("DGPC", mesh, 0))
        assert max(e.d_max, e.a_max) < 1e-13, mesh.name
    errors = [measures.point_errors(*experiments.sphere_reference(m), *polar_everywhere("DGPC", m, 0))
              for m in map(meshes.hemisphere, range(1, 6))]
    assert all(b.d_max < a.d_max and b.a_max < a.a_max for a, b in zip(errors, errors[1:]))


def test_disk_radius_puts_ten_vertices_in_every_disk():
    m = meshes.triangle_grid(8, 8, 0.25)
    solvers = experiments.Solvers()
    radius = experiments.disk_radius(m, solvers, range(m.n_vertices), margin=1.0)
    dgpc = solvers.get(m, "DGPC")
    counts = [np.sum(dgpc.query(v).distance <= radius) - 1 for v in range(m.n_vertices)]
    assert min(counts) >= 10
    assert min(np.sum(dgpc.query(v).distance <= 0.999 * radius) - 1 for v in range(m.n_vertices)) < 10


# === The exact reference

@needs_exact()
def test_exact_reference_is_exact_on_planes_and_the_cone():
    positions, offsets, corners = grid(8, 8, 0.25)
    plane = meshes.TriMesh("grid", positions, corners.reshape(-1, 3).astype(np.int64))
    for v in (40, 0, 4):
        r, t = polar_everywhere("exact", plane, v)
        r0, t0 = plane_polar(positions, v, default_reference(plane, v))
        np.testing.assert_allclose(r, r0, rtol=0, atol=1e-12)
        assert measures.angle_difference(t[r0 > 0], t0[r0 > 0]).max() < 1e-12
    for mesh, reference in ((meshes.plane_triangle(3), experiments.plane_reference),
                            (meshes.cone(3), experiments.cone_reference)):
        e = measures.point_errors(*reference(mesh), *polar_everywhere("exact", mesh, 0))
        assert max(e.d_max, e.a_max) < 1e-12, mesh.name
    corner = meshes.cube_corner(4)  # DGPC is exact there too: the same answer two ways
    e = measures.point_errors(*polar_everywhere("DGPC", corner, 0), *polar_everywhere("exact", corner, 0))
    assert max(e.d_max, e.a_max) < 1e-12


@needs_exact()
def test_local_disks_of_planar_methods_on_a_jittered_plane_are_machine_precision():
    m = meshes.triangle_grid(10, 10, 0.1, name="jittered")
    rng = np.random.default_rng(2)
    inner = (m.positions[:, 0] > 0.05) & (m.positions[:, 0] < 0.95) & (m.positions[:, 1] > 0.05) & \
        (m.positions[:, 1] < 0.95)
    m.positions[inner, :2] += rng.uniform(-0.02, 0.02, (inner.sum(), 2))
    result = experiments.local_disks(m, ["DGPC", "ExpMap"], experiments.Solvers(), stride=3, log=lambda s: None)
    assert result.min_disk >= 10 and result.base_points == len(range(0, m.n_vertices, 3))
    for method in ("DGPC", "ExpMap"):
        s = result.stats[method]
        assert max(s.max_d_max, s.max_a_max) < 1e-11, method
        assert result.missing[method] == 0 and result.cut_locus[method] == 0


# === The Vector Heat log map in DGPC's convention

@needs_potpourri3d
def test_vector_heat_mapping_on_a_planar_grid():
    """Within r <= 0.3 of the source, the log map mapped onto DGPC's convention is the
    Euclidean polar map up to the heat method's own error, bounded in the mesh spacing h
    (geometry-central diffuses for t = h^2): below h^2, and at least 4x smaller at h/2
    (second order), at an interior vertex (2 pi / angle sum, x axis off DGPC's reference
    edge), one off-centre and a boundary vertex (pi / angle sum)."""
    from evaluation.vector_heat import VectorHeatLogMap

    errors = {}
    for n in (10, 20):
        h = 1.0 / n
        m = meshes.triangle_grid(n, n, h)
        vh = VectorHeatLogMap(m)
        centre = (n // 2) * (n + 1) + n // 2
        for name, v, boundary in (("centre", centre, False), ("off-centre", centre - n, False),
                                  ("boundary", n // 2, True)):
            frame = vh.frame(v)
            assert frame.boundary == boundary and frame.basis_error < 1e-12
            expected_scale = (math.pi if boundary else TWO_PI) / frame.angle_sum
            assert frame.gc_scale == pytest.approx(expected_scale, rel=1e-12)
            r, t = vh.compute(v)
            r0, t0 = plane_polar(m.positions, v, default_reference(m, v))
            near = (r0 > 0) & (r0 <= 0.3)
            errors[n, name] = max(measures.angle_difference(t[near], t0[near]).max(), np.abs(r - r0)[near].max())
            assert errors[n, name] < h * h, (n, name, errors[n, name])
        assert vh.frame(centre).ref_raw != 0  # the offset between the two x axes is exercised
    for name in ("centre", "off-centre", "boundary"):
        assert errors[20, name] <= errors[10, name] / 4, (name, errors[10, name], errors[20, name])


@needs_potpourri3d
def test_vector_heat_mapping_is_intrinsic():
    """A rigid motion changes geometry-central's extrinsic basis vectors but not the
    mapped angles; a wrong basis is refused rather than guessed."""
    from evaluation.vector_heat import VectorHeatLogMap, log_map_frame

    m = meshes.hemisphere(3)
    q, _ = np.linalg.qr(np.random.default_rng(8).normal(size=(3, 3)))
    q *= np.sign(np.linalg.det(q))
    moved = meshes.TriMesh("moved", m.positions @ q.T + [0.3, -2.0, 1.0], m.faces)
    a, b = VectorHeatLogMap(m), VectorHeatLogMap(moved)
    for v in (0, 40, 100):
        ra, ta = a.compute(v)
        rb, tb = b.compute(v)
        live = ra > 1e-9
        assert measures.angle_difference(ta[live], tb[live]).max() < 1e-8
        np.testing.assert_allclose(ra, rb, rtol=0, atol=1e-9)
    c, s = math.cos(0.1), math.sin(0.1)
    x, n = a.basis_x[40], a.normals[40]
    wrong = c * x + s * np.cross(n, x)
    with pytest.raises(RuntimeError, match="no candidate reproduces basisX"):
        log_map_frame(m.positions, m.faces, 40, wrong, n)


@needs_potpourri3d
def test_vector_heat_on_the_cone_apex():
    """Curved, interior source: the mapped angles are the cone's exact polar angles up
    to the heat method's error, bounded in the mesh spacing h (the longest edge): below
    h^2 and shrinking under refinement. (Its distances are not compared: near the apex
    the heat method's distance keeps an error of ~0.07 at every refinement.)"""
    previous = math.inf
    for k in (2, 3, 4):
        m = meshes.cone(k)
        h = math.sqrt(2) / 2 ** k  # the slant edges, the longest
        r_ref, t_ref = experiments.cone_reference(m)
        e = measures.point_errors(r_ref, t_ref, *polar_everywhere("VHM", m, 0))
        assert e.a_max < h * h and e.a_max < previous, (k, e.a_max)
        previous = e.a_max
    local = methods.VHM(m).query(0, max_distance=0.5)
    assert 0 < len(local.vertices) < m.n_vertices and local.distance.max() <= 0.5
