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
    near = [v for v in obj.data.vertices if abs(v.co.x - 1.5) < 0.3 and abs(v.co.y - 1.0) < 0.3]
    for v in near:  # mirror the faces under "Logo": they stretch
        v.co.x = 3.0 - v.co.x
    obj.data.update()
    capsys.readouterr()
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    out = capsys.readouterr().out
    assert "re-applied 2 decals; stretch" in out and "(in 'Logo')" in out, out
    for v in near:  # squash them to a point: a fold under "Logo", and a defect of the mesh
        v.co.xy = (1.5, 1.0)
    obj.data.update()
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    warnings = [line for line in capsys.readouterr().out.splitlines() if line.startswith("Warning")]
    folds = [line for line in warnings if "fold" in line]
    assert folds and all("Logo: " in line for line in folds), warnings
    assert len([line for line in warnings if "coincident" in line]) == 1, warnings  # the mesh's: said once
