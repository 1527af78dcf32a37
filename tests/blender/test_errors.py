"""Every error report of the add-on, in background Blender (3.4, bpy 4.5, bpy 5.x):
the message names what is wrong, and a refused stamp leaves the mesh as it was."""

import os
import sys

import bpy  # first: the bpy module puts addon_utils on sys.path
import numpy as np
import pytest

from conftest import grid_object

SCRIPTS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "blender_scripts")


def stamp(**kwargs):
    return bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", **kwargs)


def untouched(mesh, layer="Decal"):
    """Nothing of a stamp on `layer` was written."""
    return layer not in mesh.uv_layers and not any(
        name in mesh.attributes for name in (f"{layer}_distortion", f"{layer}_distance", f"{layer}_angle"))


# === The operator and stamping.stamp_object.

def test_empty_uv_layer_name(scene):
    from dgpc_decal import core, stamping

    obj = grid_object(n=2)
    # The scripts' path needs a name; the operator's empty uv_layer lets the decal stack
    # choose (issue 10: tests/blender/test_stack.py).
    with pytest.raises(ValueError, match="the UV layer name is empty"):
        stamping.stamp_object(obj, stamping.StampRequest(core.StampSettings(size=1.0), uv_layer="", base="CURSOR"))
    assert len(obj.data.uv_layers) == 0


def test_a_file_that_is_not_an_image_is_refused(scene, tmp_path):
    obj = grid_object(n=2)
    bad = tmp_path / "not_an_image.png"
    bad.write_text("x")
    before = set(bpy.data.images.keys())
    with pytest.raises(RuntimeError, match="cannot read image '.*not_an_image.png'"):
        stamp(size=1.0, filepath=str(bad))
    assert untouched(obj.data) and len(obj.dgpc.decals) == 0
    assert set(bpy.data.images.keys()) == before  # the failed load's 0 x 0 image is gone again


def test_a_channel_image_without_pixels_is_refused(scene, tmp_path):
    obj = grid_object(n=2)
    bad = tmp_path / "rough.png"
    bad.write_text("x")
    image = bpy.data.images.load(str(bad))  # Blender makes a 0 x 0 image of it
    image.use_fake_user = True
    with pytest.raises(RuntimeError, match="cannot read image 'rough.png'"):
        stamp(size=1.0, use_roughness=True, roughness_image=image.name)
    assert untouched(obj.data) and len(obj.dgpc.decals) == 0


def test_a_channel_decal_needs_a_layer_name_its_uv_map_node_can_read(scene):
    obj = grid_object(n=2)
    long_name = "L" * 64  # a UV Map node keeps 63 bytes
    with pytest.raises(RuntimeError, match="is 64 bytes long"):
        stamp(size=1.0, uv_layer=long_name, use_roughness=True, roughness=0.1)
    assert long_name not in obj.data.uv_layers and len(obj.dgpc.decals) == 0


def test_no_vertex_selected(scene):
    obj = grid_object(n=2)
    for v in obj.data.vertices:
        v.select = False
    with pytest.raises(RuntimeError, match="no vertex is selected"):
        stamp(size=1.0, base="VERTEX")
    assert untouched(obj.data)


def test_unknown_base_point_mode(scene):
    from dgpc_decal import core, stamping

    obj = grid_object(n=2)
    request = stamping.StampRequest(core.StampSettings(size=1.0), base="SOMEWHERE")
    with pytest.raises(ValueError, match="unknown base point mode 'SOMEWHERE'"):
        stamping.stamp_object(obj, request)
    assert untouched(obj.data)


def test_uv_name_taken_by_a_non_uv_attribute(scene):
    obj = grid_object(n=2)
    attr = obj.data.attributes.new(name="Sticker", type="FLOAT", domain="POINT")
    attr.data.foreach_set("value", np.arange(9, dtype=np.float32))
    with pytest.raises(RuntimeError, match="'Sticker' is already a non-UV attribute of the mesh"):
        stamp(size=1.0, base="CURSOR", uv_layer="Sticker")
    values = np.empty(9, dtype=np.float32)
    obj.data.attributes["Sticker"].data.foreach_get("value", values)
    np.testing.assert_array_equal(values, np.arange(9))  # the user's data is intact
    assert obj.data.attributes["Sticker"].data_type == "FLOAT"
    assert untouched(obj.data, "Sticker")


def test_a_ninth_uv_map_is_refused(scene):
    obj = grid_object(n=2)
    for k in range(8):
        obj.data.uv_layers.new(name=f"UV{k}")
    assert len(obj.data.uv_layers) == 8
    with pytest.raises(RuntimeError, match="cannot add UV layer 'Decal': the mesh already has the maximum of 8 UV maps"):
        stamp(size=1.0, base="CURSOR")
    assert untouched(obj.data)
    # One of the eight, named: it is the user's choice to stamp into it.
    assert stamp(size=1.0, base="CURSOR", uv_layer="UV3") == {"FINISHED"}
    assert len(obj.data.uv_layers) == 8


def test_a_decal_image_needs_a_layer_name_its_material_can_read(scene):
    # A material's UV Map node keeps 63 bytes of a name in every version; 5.x meshes keep
    # any length, 3.4 and 4.x refuse the layer itself. Either way nothing is written.
    obj = grid_object(n=2)
    bpy.data.images.new("Logo", 4, 4)
    name = "L" * 64
    with pytest.raises(RuntimeError, match=f"name '{name}' is 64 bytes long"):
        stamp(size=1.0, base="CURSOR", uv_layer=name, image="Logo")
    assert untouched(obj.data, name), list(obj.data.uv_layers.keys())
    assert not obj.dgpc.decals, [d.name for d in obj.dgpc.decals]
    assert not obj.material_slots
    from dgpc_decal import bl_compat

    if bl_compat.ATTRIBUTE_NAME_MAX_BYTES is None:  # 5.x: 63 bytes are fine (3.4 and 4.x: see the limits above)
        assert stamp(size=1.0, base="CURSOR", uv_layer=name[:63], image="Logo") == {"FINISHED"}


def test_unexpected_errors_are_reported_not_raised(scene, monkeypatch):
    from dgpc_decal import stack

    def broken(*args, **kwargs):
        raise KeyError("boom")

    monkeypatch.setattr(stack, "stamp", broken)  # what the operator calls (issue 10: the decal stack)
    grid_object(n=2)
    with pytest.raises(RuntimeError, match="dgpc: unexpected error: KeyError: 'boom'"):
        stamp(size=1.0, base="CURSOR")


# === bl_mesh's own guards (the writes refuse even when called directly).

def test_writes_refuse_names_of_other_kinds(scene):
    from dgpc_decal import bl_mesh

    mesh = grid_object(n=2).data
    mesh.attributes.new(name="Sticker", type="FLOAT", domain="POINT")
    with pytest.raises(ValueError, match="'Sticker' is already a non-UV attribute"):
        bl_mesh.write_uv(mesh, "Sticker", np.zeros((len(mesh.loops), 2)))
    mesh.attributes.new(name="Mask", type="INT", domain="POINT")
    with pytest.raises(ValueError, match="attribute 'Mask' already exists as INT on POINT"):
        bl_mesh.write_point_floats(mesh, "Mask", np.zeros(len(mesh.vertices)))
    with pytest.raises(ValueError, match="attribute 'Mask' already exists as INT on POINT"):
        bl_mesh.write_corner_colors(mesh, "Mask", np.zeros((len(mesh.loops), 4)))
    assert mesh.attributes["Mask"].data_type == "INT" and "Sticker" not in mesh.uv_layers


class _Elements:
    """A stand-in for a bpy collection: a length and foreach_get of fixed values."""

    def __init__(self, n, **values):
        self.n, self.values = n, values

    def __len__(self):
        return self.n

    def foreach_get(self, name, out):
        out[:] = self.values[name]


def test_corners_out_of_face_order_are_refused():
    from dgpc_decal import bl_mesh

    class Mesh:  # two triangles whose corners Blender would never store like this
        vertices = _Elements(4, co=np.zeros(12))
        loops = _Elements(6, vertex_index=[0, 1, 2, 0, 2, 3])
        polygons = _Elements(2, loop_start=[3, 0])
        edges = _Elements(5)
        attributes = {}

    with pytest.raises(ValueError, match="faces' corners are not stored contiguously in face order"):
        bl_mesh.read_arrays(Mesh())


# === The background scripts: their job, batch-file and usage errors are tested
# with the scripts (tests/python/test_jobs.py, tests/blender/test_scripts.py);
# here the one that comes before any of them, a checkout without a build.

def test_script_without_a_built_addon(monkeypatch, tmp_path):
    sys.path.insert(0, SCRIPTS)
    try:
        import _addon_path
    finally:
        sys.path.remove(SCRIPTS)
    monkeypatch.setattr(_addon_path, "ADDON_PATH", str(tmp_path))
    with pytest.raises(SystemExit, match=f"dgpc: no built add-on in {tmp_path}; run `bash scripts/build.sh` first"):
        _addon_path.install()
