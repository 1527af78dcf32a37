"""The decal stack as a demanding artist checks it (3.4, 4.5, 5.2): what shows on top
where decals overlap, and what a removed stack leaves behind."""

import bpy  # first: the bpy module puts addon_utils on sys.path
import numpy as np

from conftest import grid_object
from test_stack import solid_image, stamp


def one_layer_of_room(obj):
    """Six UV maps of the user's: the add-on may make 8 - 6 - 1 = 1 layer."""
    for k in range(6):
        obj.data.uv_layers.new(name=f"UV{k}")


def lift(decal):
    z = np.array([v.co.z for v in decal.decal_object.data.vertices])
    assert np.allclose(z, z[0]), "a plane's decal is lifted evenly"
    return float(z[0])


def test_overlapping_mesh_decal_objects_are_lifted_in_stacking_order(scene):
    obj = grid_object(n=10, h=0.2)  # 2 x 2 at z = 0
    one_layer_of_room(obj)
    solid_image("Red", (1, 0, 0, 1))
    for x in (0.9, 1.0, 1.1):  # the first in the layer, the next two objects over it
        scene.cursor.location = (x, 1.0, 0.0)
        assert stamp(size=0.6, image="Red") == {"FINISHED"}
    a, b, c = obj.dgpc.decals
    assert (a.kind, b.kind, c.kind) == ("LAYER", "OBJECT", "OBJECT")
    # Coplanar objects flicker in the viewport and go black in Cycles: the upper one is higher.
    assert 0.0 < lift(b) < lift(c)
    top = c.name
    assert bpy.ops.dgpc.move_decal("EXEC_DEFAULT", index=2, direction="DOWN") == {"FINISHED"}
    low, high = obj.dgpc.decals[1], obj.dgpc.decals[2]
    assert low.name == top and 0.0 < lift(low) < lift(high)


def test_a_decal_over_a_mesh_decal_object_is_an_object_above_it(scene):
    obj = grid_object(n=10, h=0.2)
    one_layer_of_room(obj)
    solid_image("Red", (1, 0, 0, 1))
    for x in (0.5, 0.9, 1.3):  # A in the layer, B over A, C over B but not over A
        scene.cursor.location = (x, 1.0, 0.0)
        assert stamp(size=0.5, image="Red") == {"FINISHED"}
    a, b, c = obj.dgpc.decals
    assert a.kind == "LAYER" and b.kind == "OBJECT"
    # In the layer, C would show under B, which lies above the surface; C is on top.
    assert c.kind == "OBJECT" and lift(c) > lift(b)
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    assert [d.kind for d in obj.dgpc.decals] == ["LAYER", "OBJECT", "OBJECT"]
    assert lift(obj.dgpc.decals[2]) > lift(obj.dgpc.decals[1]) > 0.0


def test_reapply_names_the_decal_of_each_warning_and_of_the_worst_stretch(scene, capsys):
    obj = grid_object(n=8, h=0.25)
    for x in (0.5, 1.5):
        scene.cursor.location = (x, 1.0, 0.0)
        assert stamp(size=0.6) == {"FINISHED"}
    obj.dgpc.decals[1].name = "Logo"
    near = [v.index for v in obj.data.vertices if abs(v.co.x - 1.5) < 0.3 and abs(v.co.y - 1.0) < 0.3]
    for k in near:  # mirror the faces under "Logo": they stretch
        obj.data.vertices[k].co.x = 3.0 - obj.data.vertices[k].co.x
    obj.data.update()
    capsys.readouterr()
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    out = capsys.readouterr().out
    assert "re-applied 2 decals; stretch" in out and "(in 'Logo')" in out, out
    for k in near:  # squash them to a point: a fold under "Logo", and a defect of the mesh
        obj.data.vertices[k].co.xy = (1.5, 1.0)
    obj.data.update()
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    out = capsys.readouterr().out
    warnings = [line for line in out.splitlines() if line.startswith("Warning")]
    folds = [line for line in warnings if "fold" in line]
    assert folds and all("Logo: " in line for line in folds), out
    assert len([line for line in warnings if "coincident" in line]) == 1, warnings  # the mesh's: said once


# === What a removed stack leaves behind


def principled_material(name, colour):
    mat = bpy.data.materials.new(name)
    bl_nodes(mat)
    mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = colour
    return mat


def bl_nodes(mat):
    from dgpc_decal import bl_compat

    bl_compat.ensure_node_tree(mat)


def stamp_three_and_remove_them(scene, obj):
    solid_image("Red", (1, 0, 0, 1))
    for x in (0.8, 1.0, 1.2):
        scene.cursor.location = (x, 1.0, 0.0)
        assert stamp(size=0.8, image="Red") == {"FINISHED"}
    assert chain_length(obj) == 3
    while obj.dgpc.decals:
        assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}


def chain_length(obj):
    return sum(n.bl_idname == "ShaderNodeGroup" for s in obj.material_slots for n in s.material.node_tree.nodes)


def test_removing_every_decal_gives_back_a_shared_material(scene):
    obj = grid_object(n=8, h=0.25)
    other = grid_object(n=2, h=0.25, name="Other")
    mat = principled_material("Paint", (0.2, 0.7, 0.2, 1.0))
    obj.data.materials.append(mat)
    other.data.materials.append(mat)
    bpy.context.view_layer.objects.active = obj
    stamp_three_and_remove_them(scene, obj)
    assert obj.material_slots[0].material == mat  # not the copy the decals needed
    assert [m.name for m in bpy.data.materials] == ["Paint"]
    assert not bpy.data.node_groups


def test_a_shared_material_copy_the_user_changed_is_kept(scene):
    obj = grid_object(n=8, h=0.25)
    other = grid_object(n=2, h=0.25, name="Other")
    mat = principled_material("Paint", (0.2, 0.7, 0.2, 1.0))
    obj.data.materials.append(mat)
    other.data.materials.append(mat)
    bpy.context.view_layer.objects.active = obj
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=0.8, image=solid_image("Red", (1, 0, 0, 1)).name) == {"FINISHED"}
    copy = obj.material_slots[0].material
    assert copy != mat
    copy.node_tree.nodes["Principled BSDF"].inputs["Roughness"].default_value = 0.123  # the user's edit
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    assert obj.material_slots[0].material == copy and mat.users == 1


def test_removing_every_decal_removes_the_material_it_made(scene):
    obj = grid_object(n=8, h=0.25)  # no material
    stamp_three_and_remove_them(scene, obj)
    assert len(obj.data.materials) == 0 and len(obj.material_slots) == 0 and not bpy.data.materials


def test_removing_every_decal_turns_off_the_nodes_it_turned_on(scene):
    if bpy.app.version >= (5, 0, 0):
        return  # a material always has nodes
    obj = grid_object(n=8, h=0.25)
    mat = bpy.data.materials.new("Flat")
    mat.diffuse_color = (0.3, 0.3, 0.9, 1.0)
    obj.data.materials.append(mat)
    stamp_three_and_remove_them(scene, obj)
    assert obj.material_slots[0].material == mat and not mat.use_nodes


def test_a_material_with_its_nodes_turned_off_shows_the_decal(scene):
    if bpy.app.version >= (5, 0, 0):
        return
    obj = grid_object(n=8, h=0.25)
    mat = principled_material("Off", (0.2, 0.2, 0.2, 1.0))
    mat.use_nodes = False  # a tree the user turned off
    obj.data.materials.append(mat)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=0.8, image=solid_image("Red", (1, 0, 0, 1)).name) == {"FINISHED"}
    assert mat.use_nodes and chain_length(obj) == 1
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    assert not mat.use_nodes


def test_a_layer_decal_moved_above_a_mesh_decal_object_becomes_an_object_above_it(scene):
    obj = grid_object(n=10, h=0.2)
    one_layer_of_room(obj)
    solid_image("Red", (1, 0, 0, 1))
    for x in (0.8, 1.1):
        scene.cursor.location = (x, 1.0, 0.0)
        assert stamp(size=0.6, image="Red") == {"FINISHED"}
    assert [d.kind for d in obj.dgpc.decals] == ["LAYER", "OBJECT"]
    first = obj.dgpc.decals[0].name
    assert bpy.ops.dgpc.move_decal("EXEC_DEFAULT", index=0, direction="UP") == {"FINISHED"}
    below, above = obj.dgpc.decals
    assert above.name == first and above.kind == "OBJECT", "in its layer it would show under the object"
    assert below.kind == "LAYER" and below.decal_object is None  # room in the layer again: back in it
    assert bpy.ops.dgpc.move_decal("EXEC_DEFAULT", index=1, direction="DOWN") == {"FINISHED"}
    assert obj.dgpc.decals[0].name == first


def test_an_edit_that_makes_an_object_under_a_layer_decal_keeps_the_order(scene):
    obj = grid_object(n=10, h=0.2)
    one_layer_of_room(obj)
    solid_image("Red", (1, 0, 0, 1))
    for x in (0.3, 1.7, 1.0):  # A and B in the layer; C between them, over neither
        scene.cursor.location = (x, 1.0, 0.0)
        assert stamp(size=0.4, image="Red") == {"FINISHED"}
    assert [d.kind for d in obj.dgpc.decals] == ["LAYER", "LAYER", "LAYER"]
    # A moves over B: an object (B is in the layer), below B, which overlaps it.
    assert bpy.ops.dgpc.edit_decal("EXEC_DEFAULT", index=0, location=(1.6, 1.0, 0.0)) == {"FINISHED"}
    a, b, c = obj.dgpc.decals
    assert not (a.kind == "OBJECT" and b.kind == "LAYER"), "B would show under A, which is below it"
    assert (a.kind, b.kind, c.kind) == ("LAYER", "OBJECT", "LAYER")  # placed again in stacking order
