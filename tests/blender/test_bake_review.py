"""The bake as a new user meets it: the command line in a fresh Blender, baking twice, and
what the baked material carries into a glTF (Blender 3.4, 4.5, 5.2)."""

import json
import os
import subprocess
import sys

import bpy  # first: the bpy module puts addon_utils on sys.path
import numpy as np
import pytest

from conftest import grid_object
from test_bake import CENTRE_UV, AWAY_UV, bake, base_material, channel_decal, planar_uv, principled, texel, write_png

SCRIPTS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                       "blender_scripts")


def test_a_bake_job_runs_from_a_fresh_blender(scene, tmp_path):
    """As a pipeline runs it: its own process (the add-on is on sys.path, not registered),
    a decal with a normal map and a roughness, baked and exported."""
    obj = grid_object(n=4, h=0.5, name="Asset")
    planar_uv(obj)
    base_material(obj)
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "asset.blend"))
    write_png(str(tmp_path / "red.png"), (1, 0, 0, 1))
    write_png(str(tmp_path / "flat.png"), (0.5, 0.5, 1, 1), data=True)
    job = {"file": "asset.blend", "object": "Asset", "point": [1, 1, 0], "size": 1.0, "image": "red.png",
           "normal": "flat.png", "roughness": 0.2, "metallic": 1.0, "bake": True, "bake_size": 16, "export": "asset.glb"}
    (tmp_path / "jobs.json").write_text(json.dumps({"jobs": [job]}))
    script = os.path.join(SCRIPTS, "stamp_decal.py")
    if os.path.basename(bpy.app.binary_path or "").startswith("blender"):
        command = [bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1", "--python", script, "--"]
    else:  # the bpy module
        command = [sys.executable, script]
    done = subprocess.run([*command, "--batch", "jobs.json"], capture_output=True, text=True, cwd=tmp_path,
                          timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert "dgpc bake: normal 16x16" in done.stdout and "reloading" not in done.stdout
    assert os.path.isfile(tmp_path / "asset.glb") and os.path.isfile(tmp_path / "baked" / "Asset_normal.png")
    gltf = glb_json(tmp_path / "asset.glb")
    # The asset's own UV map only (the decals' layers are baked away), and no black emissive texture.
    assert [sorted(p["attributes"]) for m in gltf["meshes"] for p in m["primitives"]] == [
        ["NORMAL", "POSITION", "TEXCOORD_0"]]
    (material,) = gltf["materials"]
    assert "emissiveTexture" not in material and "normalTexture" in material
    assert {"baseColorTexture", "metallicRoughnessTexture"} <= set(material["pbrMetallicRoughness"])
    # One packed texture: G roughness, B metallic (the decal's 0.2 and 1.0 at its centre, the asset's 0.8 and 0).
    packed = glb_image(tmp_path / "asset.glb", gltf, material["pbrMetallicRoughness"]["metallicRoughnessTexture"])
    np.testing.assert_allclose(texel(packed, *CENTRE_UV)[1:3], (0.2, 1.0), atol=2 / 255)
    np.testing.assert_allclose(texel(packed, *AWAY_UV)[1:3], (0.8, 0.0), atol=2 / 255)


def glb_image(path, gltf, ref):
    """The image of a glTF texture reference, from the .glb's binary chunk, as a Blender image."""
    import struct

    data = open(path, "rb").read()
    json_length, = struct.unpack_from("<I", data, 12)
    binary = 20 + json_length + 8  # past the JSON chunk and the binary chunk's header
    view = gltf["bufferViews"][gltf["images"][gltf["textures"][ref["index"]]["source"]]["bufferView"]]
    start = binary + view.get("byteOffset", 0)
    out = os.path.join(os.path.dirname(str(path)), "packed.png")
    with open(out, "wb") as f:
        f.write(data[start:start + view["byteLength"]])
    image = bpy.data.images.load(out)
    image.colorspace_settings.name = "Non-Color"
    return image


def glb_json(path):
    """The JSON chunk of a .glb (12-byte header, then chunk length and type)."""
    import struct

    data = open(path, "rb").read()
    magic, _, _ = struct.unpack_from("<III", data, 0)
    length, kind = struct.unpack_from("<II", data, 12)
    assert magic == 0x46546C67 and kind == 0x4E4F534A
    return json.loads(data[20:20 + length])


def test_baking_again_bakes_the_live_stack_and_replaces_the_earlier_bake(scene, tmp_path):
    obj, mat = channel_decal(scene)
    assert bake(tmp_path, channels={"COLOR", "ROUGHNESS"}) == {"FINISHED"}
    first = obj.material_slots[0].material
    files = sorted(os.listdir(tmp_path))
    assert first.name == "Asset Baked"
    # The user edits the stack (the object now shows the baked copy), then bakes again.
    decal = obj.dgpc.decals[0]
    decal.use_roughness, decal.roughness = True, 0.1
    assert bake(tmp_path, channels={"COLOR", "ROUGHNESS"}) == {"FINISHED"}
    again = obj.material_slots[0].material
    assert again.name == "Asset Baked"  # the earlier copy is replaced, not baked into "Asset Baked Baked"
    assert [m.name for m in bpy.data.materials] == ["Asset", "Asset Baked"]
    assert sorted(i.name for i in bpy.data.images if i.name.startswith("Asset baked")) == [
        "Asset baked color", "Asset baked roughness"]
    assert sorted(os.listdir(tmp_path)) == files  # its own files written over, no new ones
    nodes = again.node_tree.nodes
    assert texel(nodes["Baked roughness"].image, *CENTRE_UV)[1] == pytest.approx(0.1, abs=2 / 255)  # the edit
    assert texel(nodes["Baked roughness"].image, *AWAY_UV)[1] == pytest.approx(0.8, abs=2 / 255)
    np.testing.assert_allclose(texel(nodes["Baked color"].image, *CENTRE_UV)[:3], (1, 0, 0), atol=2 / 255)
    assert not mat.node_tree.nodes.get("Baked color")  # the live material is not touched
    # One undo gives back the first bake.
    bpy.ops.ed.undo_push(message="before the third bake")
    assert bpy.ops.dgpc.bake_decals("EXEC_DEFAULT", True, size=32, margin=2, folder=str(tmp_path),
                                    channels={"COLOR"}) == {"FINISHED"}
    bpy.ops.ed.undo()
    obj = bpy.data.objects["Asset"]
    assert obj.material_slots[0].material.name == "Asset Baked"
    assert "Baked roughness" in obj.material_slots[0].material.node_tree.nodes


def test_a_decal_stamped_after_a_bake_goes_into_the_live_stack_and_the_next_bake(scene, tmp_path):
    from test_bake import solid_image, stamp

    obj, mat = channel_decal(scene)
    assert bake(tmp_path, channels={"COLOR"}) == {"FINISHED"}
    baked = obj.material_slots[0].material
    baked_nodes = sorted(n.name for n in baked.node_tree.nodes)
    solid_image("Blue", (0, 0, 1, 1))
    scene.cursor.location = (0.4, 0.4, 0.0)  # asset UVs (0.2, 0.2), outside the red decal
    assert stamp(size=0.4, image="Blue") == {"FINISHED"}
    # The object shows the live stack again, with the new decal; the baked copy was not touched.
    assert obj.material_slots[0].material == mat
    assert sum(n.name.startswith("DGPC Decal ") for n in mat.node_tree.nodes) == 2
    assert sorted(n.name for n in baked.node_tree.nodes) == baked_nodes
    assert bake(tmp_path, channels={"COLOR"}) == {"FINISHED"}
    again = obj.material_slots[0].material
    assert again.name == "Asset Baked" and [m.name for m in bpy.data.materials] == ["Asset", "Asset Baked"]
    image = again.node_tree.nodes["Baked color"].image
    assert image.name == "Asset baked color"
    np.testing.assert_allclose(texel(image, 0.2, 0.2)[:3], (0, 0, 1), atol=2 / 255)
    np.testing.assert_allclose(texel(image, *CENTRE_UV)[:3], (1, 0, 0), atol=2 / 255)


def test_a_bake_that_dropped_the_decal_layers_is_baked_again_from_its_textures(scene, tmp_path):
    obj, mat = channel_decal(scene)
    assert bake(tmp_path, channels={"COLOR"}, keep_decal_layers=False) == {"FINISHED"}
    assert bake(tmp_path, channels={"COLOR"}) == {"FINISHED"}  # no stack left: the baked colour is the source
    image = obj.material_slots[0].material.node_tree.nodes["Baked color"].image
    np.testing.assert_allclose(texel(image, *CENTRE_UV)[:3], (1, 0, 0), atol=2 / 255)


def test_a_stack_that_does_not_emit_leaves_the_baked_emission_unwired(scene, tmp_path):
    """A black emission texture would make Cycles sample the asset as a light (noise) and
    the glTF carry an emissive texture: the image is saved, the material does not read it."""
    obj, mat = channel_decal(scene)
    assert bake(tmp_path) == {"FINISHED"}
    baked = obj.material_slots[0].material
    assert os.path.isfile(tmp_path / "Asset_emission.png")
    assert "Baked emission" not in baked.node_tree.nodes
    from dgpc_decal import bl_compat

    assert not principled(baked).inputs[bl_compat.PRINCIPLED_EMISSION].is_linked
    # A decal that emits is wired.
    obj.dgpc.decals[0].use_emission = True
    assert bake(tmp_path) == {"FINISHED"}
    baked = obj.material_slots[0].material
    assert principled(baked).inputs[bl_compat.PRINCIPLED_EMISSION].links[0].from_node.name == "Baked emission"
    # The first bake's unwired emission image went with the rest of it.
    assert sorted(i.name for i in bpy.data.images if i.name.startswith("Asset baked")) == [
        f"Asset baked {c}" for c in ("color", "emission", "metallic", "normal", "roughness")]


def test_a_concave_n_gon_beside_its_notch_is_not_taken_for_stacked_uvs(scene, tmp_path):
    """An L-shaped n-gon and the quad in its notch, a decal over both: the check takes the
    faces as Blender triangulates them (a fan from the n-gon's first corner would cover the notch)."""
    from conftest import add_object
    from test_bake import solid_image, stamp

    obj = add_object("Asset", [(2, 0, 0), (2, 1, 0), (1, 1, 0), (1, 2, 0), (0, 2, 0), (0, 0, 0), (2, 2, 0)],
                     [(0, 1, 2, 3, 4, 5), (2, 1, 6, 3)])
    planar_uv(obj)
    base_material(obj)
    solid_image("Red", (1, 0, 0, 1))
    scene.cursor.location = (1.2, 1.2, 0.0)
    assert stamp(size=1.2, image="Red") == {"FINISHED"}
    assert bake(tmp_path, channels={"COLOR"}) == {"FINISHED"}
    image = obj.material_slots[0].material.node_tree.nodes["Baked color"].image
    np.testing.assert_allclose(texel(image, 0.6, 0.6)[:3], (1, 0, 0), atol=2 / 255)  # in the notch


def test_dropping_the_decal_layers_gives_the_kept_material_its_own_links_back(scene, tmp_path):
    """The original material is kept to go back to; without the stack it is the user's own
    again, not a Principled fed by node groups that are gone."""
    obj, mat = channel_decal(scene)
    assert principled(mat).inputs["Base Color"].is_linked  # the decal's group, while it is stacked
    assert bake(tmp_path, channels={"COLOR"}, keep_decal_layers=False) == {"FINISHED"}
    assert obj.material_slots[0].material.name == "Asset Baked"
    assert not [n.name for n in mat.node_tree.nodes if n.name.startswith("DGPC")]
    bsdf = principled(mat)
    assert not bsdf.inputs["Base Color"].is_linked
    assert tuple(bsdf.inputs["Base Color"].default_value) == pytest.approx((0, 1, 0, 1))
    assert bsdf.outputs[0].links[0].to_node.bl_idname == "ShaderNodeOutputMaterial"
