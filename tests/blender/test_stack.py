"""The decal stack in background Blender (3.4, 4.5, 5.2): stamps with images, records,
reorder, delete, edit, re-apply after a subdivision, many overlapping decals, a render."""

import math

import bpy  # first: the bpy module puts addon_utils on sys.path
import numpy as np
import pytest
from mathutils import Vector

from conftest import corner_uvs, grid_object


def stamp(**kwargs):
    kwargs.setdefault("uv_layer", "")  # the GUI's default: the stack chooses
    kwargs.setdefault("base", "CURSOR")
    kwargs.setdefault("show_result", False)
    return bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", **kwargs)


def solid_image(name, rgba, width=8, height=8):
    image = bpy.data.images.new(name, width, height, alpha=True)
    image.pixels.foreach_set(np.tile(np.asarray(rgba, dtype=np.float32), width * height))
    return image


def mesh_bytes(mesh):
    """Everything a decal could write: positions, corners, every attribute's values."""
    out = {}
    for attr in mesh.attributes:
        n = len(attr.data)
        width = {"FLOAT": 1, "INT": 1, "BOOLEAN": 1, "FLOAT2": 2, "FLOAT_VECTOR": 3, "FLOAT_COLOR": 4,
                 "BYTE_COLOR": 4, "INT8": 1, "INT32_2D": 2, "QUATERNION": 4}.get(attr.data_type)
        key = {"FLOAT": "value", "INT": "value", "BOOLEAN": "value", "INT8": "value", "FLOAT2": "vector",
               "INT32_2D": "value", "FLOAT_VECTOR": "vector", "FLOAT_COLOR": "color", "BYTE_COLOR": "color",
               "QUATERNION": "value"}.get(attr.data_type)
        if width is None:
            continue
        dtype = np.int32 if attr.data_type in ("INT", "INT32_2D", "INT8") else (
            bool if attr.data_type == "BOOLEAN" else np.float32)
        values = np.empty(n * width, dtype=dtype)
        attr.data.foreach_get(key, values)
        out[attr.name] = values.tobytes()
    out["uv layers"] = tuple(l.name for l in mesh.uv_layers)
    for layer in mesh.uv_layers:  # UV maps and positions are not generic attributes in 3.4
        uv = np.empty(len(layer.data) * 2, dtype=np.float32)
        layer.data.foreach_get("uv", uv)
        out["uv " + layer.name] = uv.tobytes()
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    out["vertex positions"] = co.tobytes()
    return out


def decal_names(obj):
    return [d.name for d in obj.dgpc.decals]


# === Image and material


def test_stamp_with_an_image_records_the_decal_and_its_material(scene):
    obj = grid_object(n=8, h=0.25)
    image = solid_image("Logo", (1, 0, 0, 1), 16, 8)  # 2:1
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image="Logo") == {"FINISHED"}
    decals = obj.dgpc.decals
    assert len(decals) == 1 and obj.dgpc.active_index == 0
    decal = decals[0]
    assert decal.image == image and decal.kind == "LAYER" and decal.uv_layer == "DGPC Decals 1"
    assert decal.aspect == pytest.approx(2.0) and decal.size == pytest.approx(1.0)
    assert decal.anchor_face >= 0 and np.allclose(decal.anchor_point, (1.0, 1.0, 0.0))
    # The user's UV maps stay theirs: none here, and the decal layer is not made active for rendering.
    assert "DGPC Decals 1" in obj.data.uv_layers
    # The image is 1 x 0.5 on the surface: u over x in [0.5, 1.5], v over y in [0.75, 1.25].
    uv = corner_uvs(obj.data, "DGPC Decals 1")
    co = np.array([tuple(obj.data.vertices[l.vertex_index].co) for l in obj.data.loops])
    covered = ~np.all(uv == -1.0, axis=1)
    np.testing.assert_allclose(uv[covered, 0] - decal.tile, 0.5 + (co[covered, 0] - 1.0) / 1.0, atol=1e-6)
    np.testing.assert_allclose(uv[covered, 1], 0.5 + (co[covered, 1] - 1.0) / 0.5, atol=1e-6)
    # One node group per decal, chained over the object's material.
    group = bpy.data.node_groups["DGPC Decal " + decal.uid]
    assert group.nodes["Image"].image == image and group.nodes["Image"].extension == "CLIP"
    assert group.nodes["UV"].uv_map == "DGPC Decals 1"
    tree = obj.material_slots[0].material.node_tree
    output = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert top_decal_node(obj.material_slots[0].material).node_tree == group


def test_image_from_a_file_and_errors(scene, tmp_path):
    obj = grid_object(n=4, h=0.5)
    image = solid_image("Saved", (0, 1, 0, 1))
    path = str(tmp_path / "green.png")
    image.filepath_raw = path
    image.file_format = "PNG"
    image.save()
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=0.8, filepath=path) == {"FINISHED"}
    assert obj.dgpc.decals[0].image.filepath == path
    with pytest.raises(RuntimeError, match="there is no image named 'Nope'"):
        stamp(size=0.8, image="Nope")
    with pytest.raises(RuntimeError, match="does not exist"):
        stamp(size=0.8, filepath=str(tmp_path / "missing.png"))
    assert len(obj.dgpc.decals) == 1  # refused stamps leave no record


def test_named_layer_keeps_the_script_contract_and_is_recorded(scene):
    obj = grid_object(n=8, h=0.25)
    scene.cursor.location = (1.0, 1.0, 0.0)
    for _ in range(2):  # stamping the same named layer again replaces its decal
        assert stamp(size=1.0, uv_layer="Sticker", write_colors=True) == {"FINISHED"}
    assert len(obj.dgpc.decals) == 1
    decal = obj.dgpc.decals[0]
    assert decal.user_layer and decal.uv_layer == "Sticker" and decal.tile == 0
    uv = corner_uvs(obj.data, "Sticker")
    inside = ~np.all(uv == -1.0, axis=1)
    assert inside.any() and (uv[inside] >= -0.25 - 1e-6).all() and (uv[inside] <= 1.25 + 1e-6).all()  # one face ring
    for name in ("Sticker_distortion", "Sticker_distance", "Sticker_angle"):
        assert name in obj.data.attributes
    # Turning the colours off removes this decal's stale colours.
    assert stamp(size=1.0, uv_layer="Sticker", write_colors=False) == {"FINISHED"}
    assert "Sticker_distortion" not in obj.data.attributes


def test_stack_decal_colours_off_removes_them(scene):
    obj = grid_object(n=4, h=0.5)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=0.8, write_colors=True) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    name = f"DGPC {decal.uid}_distortion"
    assert name in obj.data.attributes
    bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=0, location=(1.1, 1.0, 0.0))
    assert name in obj.data.attributes  # an edit keeps the decal's choice
    obj.dgpc.decals[0].write_colors = False
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    assert name not in obj.data.attributes


# === The stack


def three_decals(scene, obj):
    images = [solid_image(n, c) for n, c in (("Red", (1, 0, 0, 1)), ("Green", (0, 1, 0, 1)), ("Blue", (0, 0, 1, 1)))]
    for k, image in enumerate(images):
        scene.cursor.location = (0.8 + 0.2 * k, 1.0, 0.0)
        assert stamp(size=0.6, image=image.name, name=image.name) == {"FINISHED"}
    return images


def _top_link(tree):
    """The link into the top of the decal chain, and the group socket the chain runs through:
    a Principled surface takes the decals into its Base Color, another one through Shader."""
    output = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    link = output.inputs["Surface"].links[0]
    if link.from_node.bl_idname == "ShaderNodeBsdfPrincipled":
        links = link.from_node.inputs["Base Color"].links
        return (links[0] if links else None), "Base Color"
    return link, 0


def top_decal_node(mat):
    return _top_link(mat.node_tree)[0].from_node


def chain(obj):
    """Group nodes from the bottom of the material's chain to its top, by decal name."""
    if not obj.material_slots or obj.material_slots[0].material is None:
        return []  # no decal left in a layer: the material the add-on made is gone
    link, socket = _top_link(obj.material_slots[0].material.node_tree)
    names = []
    while link is not None and link.from_node.bl_idname == "ShaderNodeGroup":
        names.append(link.from_node.label)
        link = link.from_node.inputs[socket].links[0] if link.from_node.inputs[socket].is_linked else None
        if link is None:
            break
    return names[::-1]


def test_overlapping_decals_reorder_and_delete(scene):
    obj = grid_object(n=10, h=0.2)
    three_decals(scene, obj)
    assert decal_names(obj) == ["Red", "Green", "Blue"]
    # They overlap: each on its own layer.
    assert [d.uv_layer for d in obj.dgpc.decals] == ["DGPC Decals 1", "DGPC Decals 2", "DGPC Decals 3"]
    assert chain(obj) == ["Red", "Green", "Blue"]  # the last one on top
    assert bpy.ops.dgpc.move_decal("EXEC_DEFAULT", index=0, direction="UP") == {"FINISHED"}
    assert decal_names(obj) == ["Green", "Red", "Blue"] and chain(obj) == ["Green", "Red", "Blue"]
    assert bpy.ops.dgpc.move_decal("EXEC_DEFAULT", index=2, direction="DOWN") == {"FINISHED"}
    assert decal_names(obj) == ["Green", "Blue", "Red"] and chain(obj) == ["Green", "Blue", "Red"]
    # At the top or the bottom nothing moves, and the operator says so (no empty undo step).
    assert bpy.ops.dgpc.move_decal("EXEC_DEFAULT", index=2, direction="UP") == {"CANCELLED"}
    assert bpy.ops.dgpc.move_decal("EXEC_DEFAULT", index=0, direction="DOWN") == {"CANCELLED"}
    assert decal_names(obj) == ["Green", "Blue", "Red"]
    uid = obj.dgpc.decals[1].uid
    layer = obj.dgpc.decals[1].uv_layer
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=1) == {"FINISHED"}
    assert decal_names(obj) == ["Green", "Red"] and chain(obj) == ["Green", "Red"]
    assert ("DGPC Decal " + uid) not in bpy.data.node_groups
    assert layer not in obj.data.uv_layers  # its layer held nothing else
    with pytest.raises(RuntimeError, match="no decal 5"):
        bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=5)


def test_separate_decals_share_a_layer_in_their_own_tiles(scene):
    obj = grid_object(n=20, h=0.2)  # 4 x 4
    for x in (0.5, 2.0, 3.5):
        scene.cursor.location = (x, 2.0, 0.0)
        assert stamp(size=0.6) == {"FINISHED"}
    decals = obj.dgpc.decals
    assert {d.uv_layer for d in decals} == {"DGPC Decals 1"}
    assert len({d.tile for d in decals}) == 3
    uv = corner_uvs(obj.data, "DGPC Decals 1")
    co = np.array([tuple(obj.data.vertices[l.vertex_index].co) for l in obj.data.loops])
    for decal, x in zip(decals, (0.5, 2.0, 3.5)):
        mine = np.abs(uv[:, 0] - (decal.tile + 0.5)) < 1.0
        mine &= ~np.all(uv == -1.0, axis=1)
        np.testing.assert_allclose(uv[mine, 0] - decal.tile, 0.5 + (co[mine, 0] - x) / 0.6, atol=1e-5)
    # Removing the middle one clears only its faces.
    before = uv.copy()
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=1) == {"FINISHED"}
    after = corner_uvs(obj.data, "DGPC Decals 1")
    changed = np.any(after != before, axis=1)
    assert changed.any() and np.all(after[changed] == -1.0)
    assert np.all(np.abs(co[changed, 0] - 2.0) < 0.6)


def test_edit_moves_one_decal(scene):
    obj = grid_object(n=10, h=0.2)
    three_decals(scene, obj)
    green = obj.dgpc.decals[1]
    others = [(tuple(d.anchor_point), d.uv_layer) for d in (obj.dgpc.decals[0], obj.dgpc.decals[2])]
    assert bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=1, location=(1.5, 0.5, 0.0), size=0.4) == {"FINISHED"}
    green = obj.dgpc.decals[1]
    assert np.allclose(green.anchor_point, (1.5, 0.5, 0.0)) and green.size == pytest.approx(0.4)
    assert decal_names(obj) == ["Red", "Green", "Blue"]
    assert [(tuple(d.anchor_point), d.uv_layer) for d in (obj.dgpc.decals[0], obj.dgpc.decals[2])] == others
    uv = corner_uvs(obj.data, green.uv_layer)
    co = np.array([tuple(obj.data.vertices[l.vertex_index].co) for l in obj.data.loops])
    mine = ~np.all(uv == -1.0, axis=1) & (np.abs(uv[:, 0] - green.tile - 0.5) < 1.0)
    assert mine.any()
    np.testing.assert_allclose(uv[mine, 0] - green.tile, 0.5 + (co[mine, 0] - 1.5) / 0.4, atol=1e-5)


def test_reapply_after_a_subdivision(scene):
    obj = grid_object(n=4, h=0.5)  # 2 x 2, quads
    obj.data.vertices[12].co.z = 0.0
    three_decals(scene, obj)
    faces_before = [d.anchor_face for d in obj.dgpc.decals]
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.mesh.subdivide(number_cuts=2)
    bpy.ops.object.mode_set(mode="OBJECT")
    assert len(obj.data.polygons) == 16 * 9
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    co = np.array([tuple(obj.data.vertices[l.vertex_index].co) for l in obj.data.loops])
    for k, decal in enumerate(obj.dgpc.decals):
        x = 0.8 + 0.2 * k
        assert np.allclose(decal.anchor_point, (x, 1.0, 0.0), atol=1e-6)  # the same place
        uv = corner_uvs(obj.data, decal.uv_layer)
        mine = ~np.all(uv == -1.0, axis=1)
        assert len(uv) == len(obj.data.loops) and mine.any()
        np.testing.assert_allclose(uv[mine, 0] - decal.tile, 0.5 + (co[mine, 0] - x) / 0.6, atol=1e-5)
        np.testing.assert_allclose(uv[mine, 1], 0.5 + (co[mine, 1] - 1.0) / 0.6, atol=1e-5)
    # The old face indices name other faces now: the anchors moved to the faces holding the points.
    assert [d.anchor_face for d in obj.dgpc.decals] != faces_before


def test_32_overlapping_decals(scene):
    obj = grid_object(n=12, h=0.25)  # 3 x 3
    obj.data.uv_layers.new(name="UVMap")  # the user's own map, untouched
    original = corner_uvs(obj.data, "UVMap").copy()
    rng = np.random.default_rng(7)
    for k in range(32):
        scene.cursor.location = (1.5 + 0.4 * rng.standard_normal(), 1.5 + 0.4 * rng.standard_normal(), 0.0)
        assert stamp(size=0.7, rotation=0.3 * k) == {"FINISHED"}
    decals = obj.dgpc.decals
    assert len(decals) == 32
    layers = {d.uv_layer for d in decals if d.kind == "LAYER"}
    # 8 maps minus the user's one minus one kept free: six add-on layers at most.
    assert len(obj.data.uv_layers) <= 7 and len(layers) == 6
    objects = [d for d in decals if d.kind == "OBJECT"]
    assert objects, "the overlapping rest become mesh-decal objects"
    np.testing.assert_array_equal(corner_uvs(obj.data, "UVMap"), original)
    assert obj.data.uv_layers.active.name == "UVMap"
    # On each layer, decals never share a face.
    offsets = np.array([p.loop_start for p in obj.data.polygons])
    for name in layers:
        uv = corner_uvs(obj.data, name)[offsets]
        on = [d for d in decals if d.uv_layer == name]
        owners = np.zeros(len(offsets), dtype=int)
        for d in on:
            owners += (~np.all(uv == -1.0, axis=1)) & (uv[:, 0] >= d.tile - 5) & (uv[:, 0] <= d.tile + 6) & \
                (np.abs(uv[:, 0] - d.tile - 0.5) <= max(0.5 - d.extent[0], d.extent[1] - 0.5) + 1e-6)
        assert owners.max() <= 1
    # A mesh-decal object: the covered faces, lifted off the surface, parented, with UVs and material.
    d = objects[0]
    part = d.decal_object
    assert part.parent == obj and part.data.uv_layers and part.data.materials[0].node_tree.nodes["Image"]
    z = np.array([v.co.z for v in part.data.vertices])
    assert np.all(z > 0) and np.allclose(z, z[0])  # the plane's faces, offset along +z
    uv = corner_uvs(part.data, "UVMap")
    assert uv.min() < 0.5 < uv.max()
    # Re-apply keeps the count, and removing an object decal deletes its object.
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    assert len(obj.dgpc.decals) == 32
    index = next(k for k, x in enumerate(obj.dgpc.decals) if x.kind == "OBJECT")
    name = obj.dgpc.decals[index].decal_object.name
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=index) == {"FINISHED"}
    assert name not in bpy.data.objects


def room_for_one_layer(obj):
    """Six UV maps of the user's: the add-on may make 8 - 6 - 1 = 1 layer."""
    for k in range(6):
        obj.data.uv_layers.new(name=f"UV{k}")


def decal_objects(obj):
    return sorted(o.name for o in bpy.data.objects if o.get("dgpc_decal_of") == obj.name)


def test_decals_made_objects_for_want_of_room_go_back_into_a_layer_on_reapply(scene):
    obj = grid_object(n=10, h=0.2)  # 2 x 2
    room_for_one_layer(obj)
    three_decals(scene, obj)  # at x = 0.8, 1.0, 1.2: they overlap
    decals = obj.dgpc.decals
    assert [(d.kind, d.object_reason) for d in decals[1:]] == [("OBJECT", "NO_ROOM")] * 2
    assert decals[0].kind == "LAYER" and chain(obj) == ["Red"]
    green_object = decals[1].decal_object.name
    # Red moves away from Green: now Green has room in the layer, Blue (on Green) still not.
    assert bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=0, location=(0.3, 0.3, 0.0), size=0.4) == {"FINISHED"}
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    assert decal_names(obj) == ["Red", "Green", "Blue"]  # the stacking order stays
    assert [d.kind for d in decals] == ["LAYER", "LAYER", "OBJECT"]
    assert decals[1].uv_layer == "DGPC Decals 1" and decals[1].tile != decals[0].tile
    assert green_object not in bpy.data.objects and decals[1].decal_object is None
    assert decal_objects(obj) == [decals[2].decal_object.name]
    assert chain(obj) == ["Red", "Green"]  # in the material, in stacking order
    uv = corner_uvs(obj.data, "DGPC Decals 1")
    co = np.array([tuple(obj.data.vertices[l.vertex_index].co) for l in obj.data.loops])
    green = ~np.all(uv == -1.0, axis=1) & (np.abs(uv[:, 0] - decals[1].tile - 0.5) < 1.0)
    assert green.any()
    np.testing.assert_allclose(uv[green, 0] - decals[1].tile, 0.5 + (co[green, 0] - 1.0) / 0.6, atol=1e-5)
    np.testing.assert_allclose(uv[green, 1], 0.5 + (co[green, 1] - 1.0) / 0.6, atol=1e-5)
    # Removing Green makes room for Blue, and moving a decal with room (an edit) does too.
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=1) == {"FINISHED"}
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    assert [d.kind for d in decals] == ["LAYER", "LAYER"] and decal_objects(obj) == []
    assert decal_names(obj) == ["Red", "Blue"] and chain(obj) == ["Red", "Blue"]


def test_an_edit_that_makes_room_puts_the_decal_into_a_layer(scene):
    obj = grid_object(n=10, h=0.2)
    room_for_one_layer(obj)
    three_decals(scene, obj)
    assert obj.dgpc.decals[2].kind == "OBJECT"
    assert bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=2, location=(1.7, 1.7, 0.0), size=0.4) == {"FINISHED"}
    blue = obj.dgpc.decals[2]
    assert blue.kind == "LAYER" and blue.uv_layer == "DGPC Decals 1"
    assert len(decal_objects(obj)) == 1  # Green's
    assert chain(obj) == ["Red", "Blue"]


def test_a_decal_moved_where_it_becomes_an_object_keeps_no_colours(scene):
    obj = grid_object(n=10, h=0.2)
    room_for_one_layer(obj)
    for point in ((0.5, 0.5, 0.0), (1.5, 1.5, 0.0)):  # apart: one layer, two tiles
        scene.cursor.location = point
        assert stamp(size=0.4, write_colors=True) == {"FINISHED"}
    second = obj.dgpc.decals[1]
    name = f"DGPC {second.uid}_distortion"
    assert second.kind == "LAYER" and name in obj.data.attributes
    assert bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=1, location=(1.4, 1.5, 0.0)) == {"FINISHED"}
    assert obj.dgpc.decals[1].kind == "LAYER" and name in obj.data.attributes  # moved, still with room
    assert bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=1, location=(0.6, 0.5, 0.0)) == {"FINISHED"}
    assert obj.dgpc.decals[1].kind == "OBJECT" and name not in obj.data.attributes  # on the first: no room


def test_an_extracted_decal_stays_an_object_on_reapply(scene):
    obj = grid_object(n=8, h=0.25)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image=solid_image("Red", (1, 0, 0, 1)).name) == {"FINISHED"}
    assert bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert (decal.kind, decal.object_reason) == ("OBJECT", "EXTRACTED")
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}  # every layer has room: it stays
    decal = obj.dgpc.decals[0]
    assert decal.kind == "OBJECT" and decal.decal_object is not None and len(decal_objects(obj)) == 1
    assert not any(l.name.startswith("DGPC Decals") for l in obj.data.uv_layers) and chain(obj) == []
    assert bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=0, location=(0.6, 0.6, 0.0)) == {"FINISHED"}
    assert obj.dgpc.decals[0].kind == "OBJECT" and len(decal_objects(obj)) == 1  # an edit keeps it too


def test_extract_as_object(scene):
    obj = grid_object(n=8, h=0.25)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image=solid_image("Red", (1, 0, 0, 1)).name) == {"FINISHED"}
    assert bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert decal.kind == "OBJECT" and decal.decal_object.parent == obj
    assert "DGPC Decals 1" not in obj.data.uv_layers
    assert chain(obj) == []


# === No surprises


def reports(capsys):
    """The reports of the operators run since the last call, as (level, message).
    After an operator called from Python, Blender writes its reports to sys.stdout as
    "Info: ...", "Warning: ...", "Error: ..." (3.4, 4.5 and 5.2 alike); an error
    report also becomes the RuntimeError that bpy.ops raises."""
    levels = {"Info": "INFO", "Warning": "WARNING", "Error": "ERROR"}
    out = []
    for line in capsys.readouterr().out.splitlines():
        level, _, message = line.partition(": ")
        if level in levels and message:
            out.append((levels[level], message))
    return out


class _Layout:
    """A stand-in for a panel's layout that records the operators it offers."""

    def __init__(self, offered):
        self.offered = offered

    def operator(self, idname, **kwargs):
        self.offered.append(idname)
        return type("Props", (), {})()

    def __getattr__(self, name):  # column(), row(), box(), prop(), label(), ...
        return lambda *args, **kwargs: self


def panel_offers(panel, obj):
    from types import SimpleNamespace

    offered = []
    panel.draw(SimpleNamespace(layout=_Layout(offered)), SimpleNamespace(scene=bpy.context.scene, active_object=obj))
    return offered


def test_shared_mesh_warns_and_offers_to_make_it_single_user(scene, capsys):
    from dgpc_decal import ui

    obj = grid_object(n=4, h=0.5)
    twin = bpy.data.objects.new("Twin", obj.data)
    scene.collection.objects.link(twin)
    assert "dgpc.make_single_user" in panel_offers(ui.DGPC_PT_main, obj)  # the panel's offer
    scene.cursor.location = (1.0, 1.0, 0.0)
    reports(capsys)
    assert stamp(size=0.8) == {"FINISHED"}
    assert ("WARNING", "mesh 'Grid' is shared by 2 objects: the decal shows on all of them "
                       "(turn on Make Single User to give this object its own)") in reports(capsys)
    assert stamp(size=0.8, single_user=True) == {"FINISHED"}  # the operator's offer, taken
    said = reports(capsys)
    assert ("WARNING", f"'Grid' now has its own mesh '{obj.data.name}'") in said
    assert not any("shared by" in message for _, message in said)
    assert obj.data is not twin.data and len(obj.dgpc.decals) == 2
    assert "dgpc.make_single_user" not in panel_offers(ui.DGPC_PT_main, obj)
    assert [l.name for l in twin.data.uv_layers] == ["DGPC Decals 1"]  # the first decal only: it was shared then
    assert len(obj.data.uv_layers) == 2


def test_modifiers_are_reported_and_the_decal_is_computed_on_the_cage(scene, capsys):
    obj = grid_object(n=4, h=0.5)  # 2 x 2 in z = 0
    obj.modifiers.new("Subdivision", "SUBSURF")
    displace = obj.modifiers.new("Displace", "DISPLACE")  # no texture: every vertex 0.25 along +z
    displace.strength, displace.mid_level = 0.5, 0.5
    scene.cursor.location = (1.0, 1.0, 0.25)  # on the surface the user sees
    reports(capsys)
    assert stamp(size=0.8) == {"FINISHED"}
    said = reports(capsys)
    assert ("WARNING", "the decal is computed on the mesh without its modifiers (Subdivision, Displace); "
                       "the stretch describes that cage, not the result you see") in said
    # Computed on the cage: its 16 faces and their corners, at the cage's point below the cursor.
    decal = obj.dgpc.decals[0]
    assert np.allclose(decal.anchor_point, (1.0, 1.0, 0.0), atol=1e-6)
    uv = corner_uvs(obj.data, decal.uv_layer)
    co = np.array([tuple(obj.data.vertices[l.vertex_index].co) for l in obj.data.loops])
    assert len(uv) == 64
    mine = ~np.all(uv == -1.0, axis=1)
    assert mine.any()
    np.testing.assert_allclose(uv[mine] - [decal.tile, 0.0], 0.5 + (co[mine, :2] - 1.0) / 0.8, atol=1e-6)
    # Without modifiers (or with them off in the viewport) nothing is said.
    for m in obj.modifiers:
        m.show_viewport = False
    assert stamp(size=0.8) == {"FINISHED"}
    assert not any("modifiers" in message for _, message in reports(capsys))


def test_selected_vertex_needs_one_vertex(scene, capsys):
    import bmesh

    obj = grid_object(n=4, h=0.5)
    for v in obj.data.vertices:
        v.select = True  # a fresh primitive: every vertex selected
    reports(capsys)
    many = ("Base 'Selected Vertex': 25 vertices are selected and none is active; select one vertex in Edit Mode, "
            "or use the 3D Cursor")
    with pytest.raises(RuntimeError, match="25 vertices are selected and none is active"):
        stamp(size=0.8, base="VERTEX")
    assert ("ERROR", many) in reports(capsys)
    for v in obj.data.vertices:
        v.select = False
    with pytest.raises(RuntimeError, match="no vertex is selected"):
        stamp(size=0.8, base="VERTEX")
    assert ("ERROR", "Base 'Selected Vertex': no vertex is selected; select one in Edit Mode, or use the 3D Cursor") \
        in reports(capsys)
    # Edit Mode: two selected, none active.
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="DESELECT")
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    bm.select_history.clear()
    for k in (6, 18):
        bm.verts[k].select = True
    bmesh.update_edit_mesh(obj.data)
    with pytest.raises(RuntimeError, match="2 vertices are selected and none is active"):
        stamp(size=0.8, base="VERTEX")
    assert ("ERROR", many.replace("25", "2")) in reports(capsys)
    bpy.ops.object.mode_set(mode="OBJECT")
    assert not obj.dgpc.decals and not obj.data.uv_layers  # refused: nothing written
    for v in obj.data.vertices:
        v.select = v.index == 12
    assert stamp(size=0.8, base="VERTEX") == {"FINISHED"}
    assert np.allclose(obj.dgpc.decals[0].anchor_point, obj.data.vertices[12].co)


def test_report_speaks_of_stretch():
    from dgpc_decal import decal_logic

    assert decal_logic.stretch_words(math.log(1.12)) == "stretch up to 12 %"


def test_hide_and_opacity_drive_the_group(scene):
    obj = grid_object(n=4, h=0.5)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=0.8, image=solid_image("Red", (1, 0, 0, 1)).name, opacity=0.5) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    node = bpy.data.node_groups["DGPC Decal " + decal.uid].nodes["Opacity"]
    assert node.inputs[1].default_value == pytest.approx(0.5)
    decal.hide = True
    assert node.inputs[1].default_value == 0.0
    decal.hide = False
    assert node.inputs[1].default_value == pytest.approx(0.5)


# === Undo


def test_stack_stamp_is_one_undo_step(scene):
    grid_object(n=4, h=0.5)
    scene.cursor.location = (1.0, 1.0, 0.0)
    bpy.ops.ed.undo_push(message="before")
    before = mesh_bytes(bpy.data.objects["Grid"].data)
    assert bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", True, size=0.8, uv_layer="") == {"FINISHED"}
    assert len(bpy.data.objects["Grid"].dgpc.decals) == 1
    bpy.ops.ed.undo()
    obj = bpy.data.objects["Grid"]
    assert len(obj.dgpc.decals) == 0 and mesh_bytes(obj.data) == before


# === The image in a render


def test_cycles_render_shows_the_image_at_the_decal_centre(scene, tmp_path):
    from dgpc_decal import render

    obj = grid_object(n=8, h=0.25)  # 2 x 2 plane at z = 0
    base = bpy.data.materials.new("Grey")
    base.diffuse_color = (0.5, 0.5, 0.5, 1.0)
    obj.data.materials.append(base)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=0.8, image=solid_image("Red", (1, 0, 0, 1)).name) == {"FINISHED"}
    cam_data = bpy.data.cameras.new("Cam")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = 2.0
    cam = bpy.data.objects.new("Cam", cam_data)
    cam.location = (1.0, 1.0, 3.0)  # looking straight down at the decal's centre
    scene.collection.objects.link(cam)
    scene.camera = cam
    path = str(tmp_path / "render.png")
    render.render_png(obj, path, samples=4, resolution=(24, 24))
    image = bpy.data.images.load(path)
    px = np.array(image.pixels[:]).reshape(24, 24, 4)
    centre, corner = px[12, 12, :3], px[1, 1, :3]
    assert centre[0] > 0.05 and centre[0] > 2.5 * max(centre[1], centre[2]), centre  # the image's red (grey: 1)
    assert abs(corner[0] - corner[1]) < 0.1 * max(corner[0], 1e-3) and corner[0] > 0.05, corner  # grey outside


def test_a_decal_without_image_gets_its_group_when_it_gets_one(scene):
    obj = grid_object(n=4, h=0.5)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=0.8) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert ("DGPC Decal " + decal.uid) not in bpy.data.node_groups  # UVs only: nothing to show
    decal.image = solid_image("Late", (1, 1, 0, 1))
    assert chain(obj) == [decal.name]
    assert bpy.data.node_groups["DGPC Decal " + decal.uid].nodes["Image"].image.name == "Late"


def test_tools_are_in_the_object_menu_for_f3(scene):
    from dgpc_decal import ui

    assert hasattr(bpy.types, "DGPC_MT_decals")
    assert ui._object_menu in bpy.types.VIEW3D_MT_object._dyn_ui_initialize()  # the menu's draw functions
    for op in ("place_decal", "stamp_decal", "edit_decal", "remove_decal", "move_decal", "reapply_decals"):
        assert hasattr(bpy.ops.dgpc, op), op


def test_stack_decal_on_a_scaled_mirrored_object_in_edit_mode(scene):
    import bmesh

    obj = grid_object(n=8, h=0.25)
    obj.scale = (-2.0, 2.0, 1.0)
    bpy.context.view_layer.update()
    bpy.ops.object.mode_set(mode="EDIT")
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    for v in bm.verts:
        v.select = False
    bm.verts[40].select = True  # the centre (1, 1, 0) in object space
    bm.select_history.add(bm.verts[40])
    bmesh.update_edit_mesh(obj.data)
    assert stamp(size=1.0, base="AUTO") == {"FINISHED"}
    assert obj.mode == "EDIT"
    bpy.ops.object.mode_set(mode="OBJECT")
    decal = obj.dgpc.decals[0]
    assert np.allclose(decal.anchor_point, (1.0, 1.0, 0.0), atol=1e-6)
    uv = corner_uvs(obj.data, decal.uv_layer)
    co = np.array([tuple(obj.matrix_world @ obj.data.vertices[l.vertex_index].co) for l in obj.data.loops])
    mine = ~np.all(uv == -1.0, axis=1)
    centre = np.array(obj.matrix_world @ Vector((1.0, 1.0, 0.0)))
    # World-sized and upright, read from the front (+Z): u along world +x, v along world +y.
    np.testing.assert_allclose(uv[mine, 0] - decal.tile, 0.5 + (co[mine, 0] - centre[0]) / 1.0, atol=1e-5)
    np.testing.assert_allclose(uv[mine, 1], 0.5 + (co[mine, 1] - centre[1]) / 1.0, atol=1e-5)
    # Re-applied after the object moved: the decal stays on the same surface point.
    obj.location = (3.0, 0.0, 0.0)
    bpy.context.view_layer.update()
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    assert np.allclose(obj.dgpc.decals[0].anchor_point, (1.0, 1.0, 0.0), atol=1e-6)
    np.testing.assert_allclose(corner_uvs(obj.data, decal.uv_layer), uv, atol=1e-5)


def test_make_single_user_operator(scene):
    obj = grid_object(n=2, h=0.5)
    twin = bpy.data.objects.new("Twin", obj.data)
    scene.collection.objects.link(twin)
    assert bpy.ops.dgpc.make_single_user("EXEC_DEFAULT") == {"FINISHED"}
    assert obj.data is not twin.data and obj.data.users == 1
    assert bpy.ops.dgpc.make_single_user("EXEC_DEFAULT") == {"CANCELLED"}  # nothing left to do: says so


def test_mesh_decal_object_can_be_edited_hidden_and_removed(scene):
    obj = grid_object(n=8, h=0.25)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=0.6, image=solid_image("Red", (1, 0, 0, 1)).name) == {"FINISHED"}
    assert bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    first = decal.decal_object.name
    assert bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=0, location=(0.5, 1.5, 0.0)) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert decal.kind == "OBJECT" and np.allclose(decal.anchor_point, (0.5, 1.5, 0.0))
    xs = np.array([v.co.x for v in decal.decal_object.data.vertices])
    ys = np.array([v.co.y for v in decal.decal_object.data.vertices])
    assert abs(xs.mean() - 0.5) < 0.1 and abs(ys.mean() - 1.5) < 0.1  # moved with the edit
    assert len([o for o in bpy.data.objects if o.get("dgpc_decal_of") == obj.name]) == 1  # the old one is gone
    decal.hide = True
    assert decal.decal_object.hide_render and decal.decal_object.hide_viewport
    decal.opacity = 0.25
    assert decal.decal_object.data.materials[0].node_tree.nodes["Opacity"].inputs[1].default_value == pytest.approx(0.25)
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    assert first not in bpy.data.objects and not obj.dgpc.decals
