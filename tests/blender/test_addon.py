"""The add-on end to end in background Blender (Debian's 3.4 and PyPI's bpy 4.x)."""

import math

import bpy  # first: the bpy module puts addon_utils on sys.path
import addon_utils  # noqa: E402
import numpy as np
import pytest
from mathutils import Vector

from conftest import add_object, corner_positions, corner_uvs, grid_object, point_values


def stamp(**kwargs):
    return bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", **kwargs)


def test_enable_disable_round_trip():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("dgpc_decal", default_set=False)
    assert hasattr(bpy.types.Scene, "dgpc")
    assert hasattr(bpy.ops.dgpc, "stamp_decal")
    assert "DGPC_PT_main" in dir(bpy.types)
    # The redo panel and the scene settings carry the same stamp properties.
    from dgpc_decal.props import STAMP_KEYS

    op_props = bpy.ops.dgpc.stamp_decal.get_rna_type().properties.keys()
    scene_props = bpy.context.scene.dgpc.bl_rna.properties.keys()
    for key in STAMP_KEYS:
        assert key in op_props and key in scene_props, key
    assert "make_active" in op_props
    addon_utils.disable("dgpc_decal", default_set=False)
    assert not hasattr(bpy.types.Scene, "dgpc")
    assert "DGPC_PT_main" not in dir(bpy.types)
    addon_utils.enable("dgpc_decal", default_set=False)  # and back again
    assert hasattr(bpy.types.Scene, "dgpc")
    addon_utils.disable("dgpc_decal", default_set=False)


def test_planar_grid_gives_analytic_uvs(scene):
    obj = grid_object(n=8, h=0.25)
    scene.cursor.location = (1.05, 0.95, 0.3)  # above the plane: the nearest surface point is (1.05, 0.95, 0)
    assert stamp(size=1.0, base="CURSOR") == {"FINISHED"}
    uv = corner_uvs(obj.data, "Decal")
    xyz, _ = corner_positions(obj.data)
    covered = uv[:, 0] != -1.0
    assert covered.sum() >= 4 * 16
    np.testing.assert_allclose(uv[covered], 0.5 + (xyz[covered, :2] - [1.05, 0.95]) / 1.0, atol=1e-6)
    assert "Decal_distortion" in obj.data.color_attributes
    assert obj.data.color_attributes.active_color.name == "Decal_distortion"


def test_default_cube_corner_is_exact(scene):
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    obj = bpy.context.active_object
    mesh = obj.data
    corner = next(v.index for v in mesh.vertices if tuple(v.co) == (1.0, 1.0, 1.0))
    for v in mesh.vertices:
        v.select = v.index == corner
    assert stamp(size=1.5, base="VERTEX") == {"FINISHED"}
    r = point_values(mesh, "Decal_distance")
    co = np.array([tuple(v.co) for v in mesh.vertices])
    reached = r >= 0
    # On the three faces at the corner, geodesics are straight: r = |v - corner|.
    near = np.sum(co == 1.0, axis=1) >= 1
    np.testing.assert_allclose(r[near], np.linalg.norm(co[near] - co[corner], axis=1), atol=1e-6)
    assert reached[near].all()
    # Its three edge neighbours lie 120 degrees apart in the decal (3 right angles scaled by 4/3).
    uv = corner_uvs(mesh, "Decal")
    xyz, vi = corner_positions(mesh)
    neighbours = [k for k in range(len(mesh.vertices)) if np.sum(co[k] == 1.0) == 2]
    at_corner = [p for p in mesh.polygons if corner in p.vertices]  # the three faces meeting there
    loop_of = {vi[l]: l for p in at_corner for l in p.loop_indices}
    angles = sorted(math.atan2(*(uv[loop_of[k]] - 0.5)[::-1]) % (2 * math.pi) for k in neighbours)
    gaps = np.diff(angles + [angles[0] + 2 * math.pi])
    np.testing.assert_allclose(gaps, 2 * math.pi / 3, atol=1e-5)


def test_edit_mode_selected_vertex(scene):
    import bmesh

    obj = grid_object(n=6, h=0.5)
    bpy.ops.object.mode_set(mode="EDIT")
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    for v in bm.verts:
        v.select = False
    bm.verts[24].select = True
    bm.select_history.add(bm.verts[24])
    bmesh.update_edit_mesh(obj.data)
    assert stamp(size=2.0, base="AUTO") == {"FINISHED"}
    assert obj.mode == "EDIT"
    bpy.ops.object.mode_set(mode="OBJECT")
    r = point_values(obj.data, "Decal_distance")
    assert r[24] == 0.0
    co = np.array([tuple(v.co) for v in obj.data.vertices])
    reached = r >= 0
    np.testing.assert_allclose(r[reached], np.linalg.norm(co[reached] - co[24], axis=1), atol=1e-6)


def test_ngons_are_not_triangulated(scene):
    # A hexagon fan around a central n-gon.
    ring = [(math.cos(k * math.pi / 4), math.sin(k * math.pi / 4), 0.0) for k in range(8)]
    outer = [(2 * x, 2 * y, 0.0) for x, y, _ in ring]
    faces = [list(range(8))] + [[k, (k + 1) % 8, 8 + (k + 1) % 8, 8 + k] for k in range(8)]
    obj = add_object("Ngon", ring + outer, faces)
    scene.cursor.location = (0.1, -0.2, 0.0)
    assert stamp(size=3.0, base="CURSOR") == {"FINISHED"}
    assert len(obj.data.polygons) == 9 and obj.data.polygons[0].loop_total == 8
    uv = corner_uvs(obj.data, "Decal")
    xyz, _ = corner_positions(obj.data)
    covered = uv[:, 0] != -1.0
    assert covered.sum() == len(obj.data.loops)
    np.testing.assert_allclose(uv, 0.5 + (xyz[:, :2] - [0.1, -0.2]) / 3.0, atol=1e-6)


def test_uv_layer_survives_save_and_reload(scene, tmp_path):
    obj = grid_object(n=4, h=1.0)
    scene.cursor.location = (2.0, 2.0, 0.0)
    assert stamp(size=2.0, base="CURSOR", uv_layer="Sticker") == {"FINISHED"}
    before = corner_uvs(obj.data, "Sticker")
    path = str(tmp_path / "stamped.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    np.testing.assert_array_equal(corner_uvs(bpy.data.objects["Grid"].data, "Sticker"), before)


def test_existing_uv_layers_stay_untouched(scene):
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    mesh = bpy.context.active_object.data
    original = corner_uvs(mesh, "UVMap").copy()
    scene.cursor.location = (0.2, 0.1, 1.5)
    assert stamp(size=1.0, base="CURSOR") == {"FINISHED"}
    np.testing.assert_array_equal(corner_uvs(mesh, "UVMap"), original)
    assert mesh.uv_layers.active.name == "UVMap"
    assert [l.name for l in mesh.uv_layers if l.active_render] == ["UVMap"]
    assert set(l.name for l in mesh.uv_layers) == {"UVMap", "Decal"}


def test_decal_smaller_than_a_face_on_the_default_cube(scene):
    bpy.ops.mesh.primitive_cube_add(size=2.0)
    mesh = bpy.context.active_object.data
    scene.cursor.location = (0.3, -0.2, 1.0)  # on the top face
    assert stamp(size=0.5, base="CURSOR") == {"FINISHED"}
    uv = corner_uvs(mesh, "Decal")
    xyz, _ = corner_positions(mesh)
    top = next(p.index for p in mesh.polygons if p.normal.z > 0.5)
    loops = range(mesh.polygons[top].loop_start, mesh.polygons[top].loop_start + 4)
    for k in loops:  # the top face is whole and exact, although larger than the decal
        np.testing.assert_allclose(uv[k], 0.5 + (xyz[k, :2] - [0.3, -0.2]) / 0.5, atol=1e-6)


def test_repeated_stamps_follow_edits(scene):
    obj = grid_object(n=4, h=1.0)
    for v in obj.data.vertices:
        v.select = v.index == 12
    assert stamp(size=3.0, base="VERTEX") == {"FINISHED"}
    before = point_values(obj.data, "Decal_distance").copy()
    obj.data.vertices[14].co.z += 1.0  # an edit between stamps must not hit a stale cache
    assert stamp(size=3.0, base="VERTEX") == {"FINISHED"}
    after = point_values(obj.data, "Decal_distance")
    assert after[14] > before[14] + 0.1
    # A topology edit with the same vertex count: one face fewer.
    import bmesh

    bm = bmesh.new()
    bm.from_mesh(obj.data)
    bm.faces.ensure_lookup_table()
    bmesh.ops.delete(bm, geom=[bm.faces[0]], context="FACES_ONLY")
    bm.to_mesh(obj.data)
    bm.free()
    for v in obj.data.vertices:
        v.select = v.index == 12
    assert stamp(size=3.0, base="VERTEX") == {"FINISHED"}
    assert len(corner_uvs(obj.data, "Decal")) == len(obj.data.loops)
    # Vertex 0 lost its only face: a stamp there reaches nothing and says so in its UVs.
    for v in obj.data.vertices:
        v.select = v.index == 0
    assert stamp(size=3.0, base="VERTEX") == {"FINISHED"}
    assert (corner_uvs(obj.data, "Decal") == -1.0).all()


def test_face_offsets_are_read_again_when_the_faces_differ(scene):
    # Blender 4.x: offsets come from the last read when the corners show the same
    # faces. The same corner vertices split into other faces must be read again.
    from dgpc_decal import bl_mesh
    vertices = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (2, 0, 0), (3, 0, 0), (3, 1, 0)]
    first = add_object("A", vertices, [[0, 1, 2, 3], [4, 5, 6]]).data
    second = add_object("B", vertices, [[0, 1, 2], [3, 4, 5, 6]]).data
    known = bl_mesh.read_arrays(first)
    np.testing.assert_array_equal(known.face_offsets, [0, 4, 7])
    np.testing.assert_array_equal(bl_mesh.read_arrays(first, known=known).face_offsets, [0, 4, 7])
    again = bl_mesh.read_arrays(second, known=known)
    np.testing.assert_array_equal(again.corner_vertices, known.corner_vertices)
    np.testing.assert_array_equal(again.face_offsets, [0, 3, 7])


def test_undo_removes_the_stamp(scene):
    grid_object(n=4, h=1.0)
    scene.cursor.location = (2.0, 2.0, 0.0)
    bpy.ops.ed.undo_push(message="before stamp")  # background Blender starts without an undo stack
    # As the UI calls operators: with an undo step (the second positional argument).
    assert bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", True, size=2.0, base="CURSOR") == {"FINISHED"}
    assert "Decal" in bpy.data.objects["Grid"].data.uv_layers
    bpy.ops.ed.undo()
    mesh = bpy.data.objects["Grid"].data  # references do not survive undo
    assert "Decal" not in mesh.uv_layers
    assert "Decal_distortion" not in mesh.attributes


# === Every error report.

def test_no_active_mesh(scene):
    bpy.context.view_layer.objects.active = None
    with pytest.raises(RuntimeError, match="no active mesh object"):
        stamp(size=1.0)


def test_empty_mesh(scene):
    add_object("Empty", [], [])
    with pytest.raises(RuntimeError, match="is empty: it has no faces"):
        stamp(size=1.0)


def test_input_error_names_the_face(scene):
    obj = grid_object(n=2, h=1.0)
    obj.data.loops[5].vertex_index = obj.data.loops[4].vertex_index  # face 1 repeats a vertex
    with pytest.raises(RuntimeError, match="face 1 repeats vertex"):
        stamp(size=1.0, base="CURSOR")


def test_tolerated_defects_warn_and_stamp(scene):
    from dgpc_decal import core, stamping

    # A fin: a third face on an interior edge of the grid.
    w = 4
    vertices = [(i, j, 0.0) for j in range(w) for i in range(w)] + [(1.5, 1.0, 1.0)]
    faces = [[j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i] for j in range(3) for i in range(3)]
    faces.append([5, 6, 16])
    obj = add_object("Fin", vertices, faces)
    report = stamping.stamp_object(obj, stamping.StampRequest(core.StampSettings(size=1.0), base="POINT",
                                                             point=(0.5, 0.5, 0.0)))
    assert any("1 non-manifold edges" in w for w in report.warnings)
    assert "Decal" in obj.data.uv_layers


def test_native_module_missing(scene, monkeypatch):
    from dgpc_decal import native

    def missing():
        raise ImportError("dgpc: the native module is missing from the add-on; build it with ...")

    monkeypatch.setattr(native, "load", missing)
    grid_object(n=2)
    with pytest.raises(RuntimeError, match="native module is missing"):
        stamp(size=1.0)


def test_attribute_of_another_kind_is_not_replaced(scene):
    obj = grid_object(n=2)
    obj.data.attributes.new(name="Decal_distance", type="INT", domain="POINT")
    with pytest.raises(RuntimeError, match="attribute 'Decal_distance' already exists as INT on POINT"):
        stamp(size=1.0, base="CURSOR")
    assert obj.data.attributes["Decal_distance"].data_type == "INT"
    # Refused before anything was written.
    assert "Decal" not in obj.data.uv_layers and "Decal_distortion" not in obj.data.attributes


def test_scaled_and_mirrored_objects_get_world_sized_upright_decals(scene):
    for scale in ((2.0, 2.0, 1.0), (-1.0, 1.0, 1.0), (1.0, 0.5, 3.0)):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        addon_utils.enable("dgpc_decal", default_set=False)
        obj = grid_object(n=8, h=0.25)
        obj.scale = scale
        bpy.context.view_layer.update()
        bpy.context.scene.cursor.location = obj.matrix_world @ Vector((1.0, 1.0, 0.0))
        assert stamp(size=1.0, base="CURSOR") == {"FINISHED"}
        uv = corner_uvs(obj.data, "Decal")
        xyz, _ = corner_positions(obj.data)
        world = np.array([tuple(obj.matrix_world @ Vector(tuple(p))) for p in xyz])
        covered = uv[:, 0] != -1.0
        c = np.array(bpy.context.scene.cursor.location)
        # Seen from the face's front (+Z, Blender flips normals of mirrored objects),
        # u follows world +x and v world +y, at world scale.
        np.testing.assert_allclose(uv[covered], 0.5 + (world[covered, :2] - c[:2]) / 1.0, atol=1e-5)
        r = point_values(obj.data, "Decal_distance")
        assert set(np.unique(r[r < 0])) <= {-1.0}
    addon_utils.disable("dgpc_decal", default_set=False)


def test_view_up_along_the_normal_falls_back(scene):
    from dgpc_decal import core, stamping

    obj = grid_object(n=4, h=0.5)
    request = stamping.StampRequest(core.StampSettings(size=1.0, up=(0.0, 0.0, 1.0), up_is_hint=True),
                                    base="POINT", point=(1.0, 1.0, 0.0))
    stamping.stamp_object(obj, request)  # looking straight down: up falls back to +Y
    # Up +Y on the +Z-facing grid: right = up x normal = +X, so u follows x and v follows y.
    uv = corner_uvs(obj.data, "Decal")
    xyz, _ = corner_positions(obj.data)
    covered = uv[:, 0] != -1.0
    assert covered.sum() >= 4 * 4
    np.testing.assert_allclose(uv[covered], 0.5 + (xyz[covered, :2] - [1.0, 1.0]) / 1.0, atol=1e-6)
    strict = stamping.StampRequest(core.StampSettings(size=1.0, up=(0.0, 0.0, 1.0)), base="POINT",
                                   point=(1.0, 1.0, 0.0))
    with pytest.raises(ValueError, match="parallel to the surface normal"):
        stamping.stamp_object(obj, strict)


def test_shared_materials_are_not_changed_for_other_objects(scene, tmp_path):
    from dgpc_decal import material

    a = grid_object(n=2, name="A")
    b = grid_object(n=2, name="B")
    shared = bpy.data.materials.new("Shared")
    a.data.materials.append(shared)
    b.data.materials.append(shared)
    image = bpy.data.images.new("img", 4, 4)
    material.add_decal_layer(a, image, "Decal")
    assert a.material_slots[0].material is not shared
    assert b.material_slots[0].material is shared
    # Untouched (Blender 5.0 gives new materials a node tree of their own).
    assert shared.node_tree is None or not any(n.name.startswith("DGPC") for n in shared.node_tree.nodes)
