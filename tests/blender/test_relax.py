"""Relax on Surface in background Blender (3.4, bpy 4.x, bpy 5.x): the Edit Mode operator
and the brush (replayed through its stroke property). Only vertex positions change:
UVs, attributes and topology are kept; vertices stay on the surface."""

import bpy  # first: the bpy module puts addon_utils on sys.path
import numpy as np
import pytest
from mathutils import Matrix

from conftest import add_object


def jittered_grid(n=10, h=0.2, amount=0.3, quads=False, seed=1, name="Jittered"):
    rng = np.random.default_rng(seed)
    w = n + 1
    vertices = []
    for j in range(w):
        for i in range(w):
            x, y = i * h, j * h
            if 0 < i < n and 0 < j < n:
                x, y = x + amount * h * rng.uniform(-1, 1), y + amount * h * rng.uniform(-1, 1)
            vertices.append((x, y, 0.0))
    faces = []
    for j in range(n):
        for i in range(n):
            a = j * w + i
            faces += [[a, a + 1, a + w + 1, a + w]] if quads else [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]]
    return add_object(name, vertices, faces)


def positions(mesh):
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def min_angles(mesh):
    co = positions(mesh)
    out = []
    for p in mesh.polygons:
        idx = list(p.vertices)
        k = len(idx)
        angles = []
        for c in range(k):
            a, b, d = co[idx[c]], co[idx[c - 1]], co[idx[(c + 1) % k]]
            u, v = b - a, d - a
            angles.append(np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v)), np.dot(u, v))))
        out.append(min(angles))
    return np.array(out)


def add_user_data(mesh):
    """A UV map and a float attribute of the user's, to be kept as they are."""
    uv = mesh.uv_layers.new(name="UserUV")
    rng = np.random.default_rng(5)
    values = rng.uniform(0, 1, 2 * len(mesh.loops)).astype(np.float32)
    uv.data.foreach_set("uv", values)
    attr = mesh.attributes.new(name="user_weight", type="FLOAT", domain="POINT")
    weights = rng.uniform(0, 1, len(mesh.vertices)).astype(np.float32)
    attr.data.foreach_set("value", weights)
    return values, weights


def check_user_data(mesh, values, weights):
    uv = np.empty(2 * len(mesh.loops), dtype=np.float32)
    mesh.uv_layers["UserUV"].data.foreach_get("uv", uv)
    np.testing.assert_array_equal(uv, values)
    w = np.empty(len(mesh.vertices), dtype=np.float32)
    mesh.attributes["user_weight"].data.foreach_get("value", w)
    np.testing.assert_array_equal(w, weights)


def select_in_edit_mode(obj, selected):
    """Enter Edit Mode with exactly the vertices `selected` (bool per vertex) selected."""
    import bmesh

    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_mode(type="VERT")
    bm = bmesh.from_edit_mesh(obj.data)
    for e in list(bm.faces) + list(bm.edges) + list(bm.verts):
        e.select = False
    bm.verts.ensure_lookup_table()
    for v in np.flatnonzero(selected):
        bm.verts[int(v)].select = True
    bm.select_flush(True)
    bmesh.update_edit_mesh(obj.data)


def topology(mesh):
    return [tuple(p.vertices) for p in mesh.polygons]


def test_registered(scene):
    assert hasattr(bpy.ops.dgpc, "relax_selected") and hasattr(bpy.ops.dgpc, "relax_brush")
    assert "DGPC_PT_relax" in dir(bpy.types)
    props = bpy.ops.dgpc.relax_selected.get_rna_type().properties.keys()
    for key in ("radius", "strength", "iterations", "passes", "reproject"):
        assert key in props


@pytest.mark.parametrize("quads", [False, True])
def test_relax_selected_moves_only_the_selection_in_the_plane(scene, quads):
    obj = jittered_grid(quads=quads)
    mesh = obj.data
    values, weights = add_user_data(mesh)
    before = positions(mesh)
    faces = topology(mesh)
    centre = np.array([1.0, 1.0])
    selected = np.linalg.norm(before[:, :2] - centre, axis=1) < 0.65
    angles_before = min_angles(mesh)
    select_in_edit_mode(obj, selected)
    assert bpy.ops.dgpc.relax_selected() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    after = positions(mesh)
    moved = np.any(after != before, axis=1)
    assert moved.sum() >= 0.5 * selected.sum()
    assert not np.any(moved & ~selected), "an unselected vertex moved"
    assert np.all(after[:, 2] == 0.0)  # in the plane
    # Inside the grid's square.
    assert after[:, :2].min() >= 0.0 and after[:, :2].max() <= 2.0
    assert topology(mesh) == faces
    check_user_data(mesh, values, weights)
    touched = [i for i, p in enumerate(mesh.polygons) if any(selected[v] for v in p.vertices)]
    assert min_angles(mesh)[touched].mean() > angles_before[touched].mean()


def test_relax_selected_on_a_sphere_stays_on_the_surface(scene):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=1.0)
    obj = bpy.context.active_object
    mesh = obj.data
    before = positions(mesh)
    near_mask = (before[:, 2] > 0.2) & (before[:, 2] < 0.8) & (before[:, 0] > 0.3)
    near = np.flatnonzero(near_mask)
    select_in_edit_mode(obj, near_mask)
    assert bpy.ops.dgpc.relax_selected(iterations=20, strength=0.8) == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    after = positions(mesh)
    moved = np.flatnonzero(np.any(after != before, axis=1))
    assert len(moved) > 5
    assert set(moved.tolist()) <= set(near.tolist())
    # On the original faces: the native nearest-point query on the input mesh, to float32 precision.
    from dgpc_decal import native

    dgpc = native.load()
    offsets = np.array([p.loop_start for p in mesh.polygons] + [len(mesh.loops)], dtype=np.int32)
    corners = np.array([l.vertex_index for l in mesh.loops], dtype=np.int32)
    original = dgpc.Mesh(before, offsets, corners)
    for v in moved:
        assert dgpc.nearest_surface_point(original, after[v])["distance"] < 1e-6


def test_redo_panel_radius(scene):
    obj = jittered_grid(seed=3)
    mesh = obj.data
    before = positions(mesh)
    select_in_edit_mode(obj, np.ones(len(mesh.vertices), dtype=bool))
    assert bpy.ops.dgpc.relax_selected(radius=0.45) == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    moved = np.any(positions(mesh) != before, axis=1)
    # Everything is selected: the disk of radius 0.45 around the centre bounds what moves.
    assert 0 < moved.sum()
    assert np.linalg.norm(before[moved, :2] - [1.0, 1.0], axis=1).max() < 0.45 + 0.2 * 0.3 * 1.5


def test_relax_selected_with_nothing_selected_reports(scene):
    obj = jittered_grid()
    select_in_edit_mode(obj, np.zeros(len(obj.data.vertices), dtype=bool))
    with pytest.raises(RuntimeError, match="no vertex is selected"):
        bpy.ops.dgpc.relax_selected()
    bpy.ops.object.mode_set(mode="OBJECT")


@pytest.mark.parametrize("mode", ["OBJECT", "EDIT"])
def test_brush_stroke_object_and_edit_mode(scene, mode):
    obj = jittered_grid(n=12, h=0.2, seed=4)
    # A transformed object: the brush works in world space, writes object space.
    obj.matrix_world = Matrix.Translation((1.0, -2.0, 0.5)) @ Matrix.Rotation(0.6, 4, "X") @ Matrix.Scale(1.5, 4)
    mesh = obj.data
    values, weights = add_user_data(mesh)
    before = positions(mesh)
    faces = topology(mesh)
    world = np.array(obj.matrix_world)
    path = [(1.0 + 0.1 * k, 1.2, 0.0) for k in range(6)]  # object space, on the plane
    stroke = [{"name": "", "location": tuple(world[:3, :3] @ np.array(p) + world[:3, 3])} for p in path]
    if mode == "EDIT":
        bpy.ops.object.mode_set(mode="EDIT")
    radius = 0.5 * 1.5  # world units
    assert bpy.ops.dgpc.relax_brush("EXEC_DEFAULT", stroke=stroke, radius=radius, strength=0.6) == {"FINISHED"}
    if mode == "EDIT":
        bpy.ops.object.mode_set(mode="OBJECT")
    after = positions(mesh)
    moved = np.any(after != before, axis=1)
    assert moved.sum() > 10
    np.testing.assert_allclose(after[:, 2], 0.0, atol=1e-6)  # the object's plane
    # Only within the brush's reach of the path (object space: radius / scale).
    reach = np.min(np.linalg.norm(before[:, None, :2] - np.array(path)[None, :, :2], axis=2), axis=1)
    assert reach[moved].max() < radius / 1.5 + 1e-6
    assert topology(mesh) == faces
    check_user_data(mesh, values, weights)
    assert min_angles(mesh).mean() > min_angles_of(before, mesh).mean()


def min_angles_of(co, mesh):
    saved = positions(mesh)
    mesh.vertices.foreach_set("co", co.astype(np.float32).ravel())
    out = min_angles(mesh)
    mesh.vertices.foreach_set("co", saved.astype(np.float32).ravel())
    return out


def test_brush_stroke_is_one_undo_step(scene):
    obj = jittered_grid(seed=6)
    mesh = obj.data
    before = positions(mesh)
    bpy.ops.ed.undo_push(message="before")
    stroke = [{"name": "", "location": (1.0, 1.0, 0.0)}, {"name": "", "location": (1.1, 1.0, 0.0)}]
    assert bpy.ops.dgpc.relax_brush("EXEC_DEFAULT", stroke=stroke, radius=0.5) == {"FINISHED"}
    assert np.any(positions(bpy.context.active_object.data) != before)
    if bpy.app.background and not bpy.ops.ed.undo.poll():
        pytest.skip("no undo stack in this background session")
    bpy.ops.ed.undo()
    np.testing.assert_array_equal(positions(bpy.context.active_object.data), before)


def test_ngons_work(scene):
    # A jittered quad grid whose four middle quads are one octagon (its centre vertex left loose).
    n, h = 8, 0.25
    w = n + 1
    rng = np.random.default_rng(2)
    vertices = [(i * h + (0.06 * rng.uniform(-1, 1) if 0 < i < n and 0 < j < n else 0.0),
                 j * h + (0.06 * rng.uniform(-1, 1) if 0 < i < n and 0 < j < n else 0.0), 0.0)
                for j in range(w) for i in range(w)]
    middle = {(3, 3), (4, 3), (3, 4), (4, 4)}
    faces = [[j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i]
             for j in range(n) for i in range(n) if (i, j) not in middle]
    ring = [(3, 3), (4, 3), (5, 3), (5, 4), (5, 5), (4, 5), (3, 5), (3, 4)]
    faces.append([j * w + i for i, j in ring])
    obj = add_object("Ngon", vertices, faces)
    mesh = obj.data
    assert max(len(p.vertices) for p in mesh.polygons) == 8
    values, weights = add_user_data(mesh)
    before = positions(mesh)
    select_in_edit_mode(obj, np.ones(len(mesh.vertices), dtype=bool))
    assert bpy.ops.dgpc.relax_selected(radius=0.9) == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    after = positions(mesh)
    moved = np.any(after != before, axis=1)
    assert moved.sum() > 5
    assert moved[[j * w + i for i, j in ring]].any()  # the octagon's corners move too
    assert np.all(after[:, 2] == 0.0)
    assert after[:, :2].min() >= 0.0 and after[:, :2].max() <= n * h
    check_user_data(mesh, values, weights)
    stroke = [{"name": "", "location": (1.0, 1.0, 0.0)}]
    assert bpy.ops.dgpc.relax_brush("EXEC_DEFAULT", stroke=stroke, radius=0.9) == {"FINISHED"}
    assert np.all(positions(mesh)[:, 2] == 0.0)
