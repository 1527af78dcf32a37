"""Decal channels (normal, roughness, metallic, emission) and the bake of the decal
stack into the asset's own UV map, in background Blender (3.4, 4.5, 5.2)."""

import os

import bpy  # first: the bpy module puts addon_utils on sys.path
import numpy as np
import pytest

from conftest import grid_object


def stamp(**kwargs):
    kwargs.setdefault("uv_layer", "")
    kwargs.setdefault("base", "CURSOR")
    kwargs.setdefault("show_result", False)
    return bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", **kwargs)


def solid_image(name, rgba, width=8, height=8, data=False):
    image = bpy.data.images.new(name, width, height, alpha=True)
    if data:  # before the pixels: a generated image reloads when its colour space changes
        image.colorspace_settings.name = "Non-Color"
    image.pixels.foreach_set(np.tile(np.asarray(rgba, dtype=np.float32), width * height))
    return image


def planar_uv(obj, name="UVMap", scale=0.5, offset=(0.0, 0.0)):
    """The asset's own UV map: u = x * scale, v = y * scale (+ offset); the render UV map."""
    mesh = obj.data
    layer = mesh.uv_layers.new(name=name)
    for loop in mesh.loops:
        co = mesh.vertices[loop.vertex_index].co
        layer.data[loop.index].uv = (co.x * scale + offset[0], co.y * scale + offset[1])
    layer.active_render = True
    mesh.uv_layers.active = layer
    return layer


def base_material(obj, colour=(0.0, 1.0, 0.0, 1.0), roughness=0.8, metallic=0.0):
    mat = bpy.data.materials.new("Asset")
    from dgpc_decal import bl_compat

    bl_compat.ensure_node_tree(mat)
    bsdf = next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    bsdf.inputs["Base Color"].default_value = colour
    bsdf.inputs["Roughness"].default_value = roughness
    bsdf.inputs["Metallic"].default_value = metallic
    obj.data.materials.append(mat)
    return mat


def texel(image, u, v):
    w, h = image.size
    px = np.empty(w * h * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    px = px.reshape(h, w, 4)
    return px[min(int(v * h), h - 1), min(int(u * w), w - 1)]


def principled(mat):
    return next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")


# A 2 x 2 plane; the decal is 1 x 1 around (1, 1): [0.5, 1.5]^2, on the asset's UVs [0.25, 0.75]^2.
CENTRE_UV, AWAY_UV = (0.5, 0.5), (0.08, 0.08)
TILTED = (0.3, 0.0, 0.954)  # a tangent-space normal tilted towards +u


def channel_decal(scene, **channels):
    obj = grid_object(n=8, h=0.25, name="Asset")
    planar_uv(obj)
    mat = base_material(obj)
    solid_image("Red", (1, 0, 0, 1))
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image="Red", **channels) == {"FINISHED"}
    return obj, mat


def encoded(n):
    return tuple(0.5 * c + 0.5 for c in n) + (1.0,)


# === Channels


def test_channels_mix_into_the_principled_inputs_inside_the_decal_group(scene):
    solid_image("Flat", encoded((0, 0, 1)), data=True)
    obj, mat = channel_decal(scene, normal_image="Flat", use_roughness=True, roughness=0.2, use_metallic=True,
                             metallic=1.0, use_emission=True, emission_color=(0, 0, 1), emission_strength=2.0)
    decal = obj.dgpc.decals[0]
    assert decal.normal_image.name == "Flat" and decal.roughness == pytest.approx(0.2) and decal.use_metallic
    from dgpc_decal import bl_compat, channels

    assert channels.active_channels(decal) == ["COLOR", "NORMAL", "ROUGHNESS", "METALLIC", "EMISSION"]
    group_node = mat.node_tree.nodes["DGPC Decal " + decal.uid]
    bsdf = principled(mat)
    for name in ("Base Color", "Roughness", "Metallic", "Normal"):
        assert bsdf.inputs[name].links[0].from_node == group_node, name
    assert bsdf.inputs[bl_compat.PRINCIPLED_EMISSION].links[0].from_node == group_node
    output = next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert output.inputs["Surface"].links[0].from_node == bsdf  # the BSDF feeds the surface itself
    # The decal's normal map node reads the decal's own UVs.
    nm = group_node.node_tree.nodes["DGPC Ch Normal Map"]
    assert nm.uv_map == decal.uv_layer and nm.space == "TANGENT"
    assert channels.material_warnings(obj) == []


def diffuse_material(obj):
    """A material "Plain Diffuse" whose surface is a Diffuse BSDF (no Principled), given to obj."""
    from dgpc_decal import bl_compat

    mat = bpy.data.materials.new("Plain Diffuse")
    bl_compat.ensure_node_tree(mat)
    tree = mat.node_tree
    for node in list(tree.nodes):
        if node.bl_idname == "ShaderNodeBsdfPrincipled":
            tree.nodes.remove(node)
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    output = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    tree.links.new(diffuse.outputs[0], output.inputs["Surface"])
    obj.data.materials.append(mat)
    return mat


def test_other_materials_take_the_decal_as_a_shader_and_the_report_names_the_channels(scene):
    obj = grid_object(n=4, h=0.5, name="Diffuse")
    mat = diffuse_material(obj)
    output = next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    from dgpc_decal import channels

    solid_image("Red", (1, 0, 0, 1))
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image="Red", use_roughness=True, roughness=0.1) == {"FINISHED"}
    mix = output.inputs["Surface"].links[0].from_node
    assert mix.name.startswith("DGPC Decal ")  # the Mix Shader chain, as for colour
    warnings = channels.material_warnings(obj)
    assert len(warnings) == 1 and "'Plain Diffuse'" in warnings[0] and "roughness" in warnings[0]
    # Colour only: nothing to report.
    obj.dgpc.decals[0].use_roughness = False
    assert channels.material_warnings(obj) == []


def test_removing_the_last_decal_gives_the_bsdf_its_own_links_back(scene):
    obj = grid_object(n=4, h=0.5, name="Linked")
    mat = base_material(obj)
    value = mat.node_tree.nodes.new("ShaderNodeValue")
    value.outputs[0].default_value = 0.7
    bsdf = principled(mat)
    mat.node_tree.links.new(value.outputs[0], bsdf.inputs["Roughness"])
    solid_image("Red", (1, 0, 0, 1))
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image="Red", use_roughness=True, roughness=0.1) == {"FINISHED"}
    assert stamp(size=0.5, image="Red") == {"FINISHED"}
    assert bsdf.inputs["Roughness"].links[0].from_node.name.startswith("DGPC Decal ")
    assert bpy.ops.dgpc.remove_decal(index=0) == {"FINISHED"}
    # A colour decal left: it passes the BSDF's own roughness source through its group.
    top = bsdf.inputs["Roughness"].links[0].from_node
    assert top.name.startswith("DGPC Decal ") and top.inputs["Roughness"].links[0].from_node.name == "DGPC Base Roughness"
    output = next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert output.inputs["Surface"].links[0].from_node == bsdf
    assert bpy.ops.dgpc.remove_decal(index=0) == {"FINISHED"}
    assert bsdf.inputs["Roughness"].links[0].from_node == value
    assert not bsdf.inputs["Base Color"].is_linked and not bsdf.inputs["Normal"].is_linked
    assert not any(n.name.startswith("DGPC") for n in mat.node_tree.nodes)


def test_colour_decals_on_a_principled_material_mix_into_its_base_color(scene):
    obj = grid_object(n=8, h=0.25, name="Asset")
    planar_uv(obj)
    mat = base_material(obj)
    bsdf = principled(mat)
    from dgpc_decal import bl_compat

    emission = bsdf.inputs[bl_compat.PRINCIPLED_EMISSION]
    emission.default_value = (0.2, 0.4, 0.6, 1.0)
    bsdf.inputs["Emission Strength"].default_value = 0.0
    solid_image("Red", (1, 0, 0, 1))
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image="Red") == {"FINISHED"}  # colour only
    # The material's own values stay as they were (no decal emits).
    assert tuple(emission.default_value) == pytest.approx((0.2, 0.4, 0.6, 1.0))
    assert bsdf.inputs["Emission Strength"].default_value == 0.0
    decal = obj.dgpc.decals[0]
    group_node = mat.node_tree.nodes["DGPC Decal " + decal.uid]
    bsdf = principled(mat)
    assert bsdf.inputs["Base Color"].links[0].from_node == group_node
    assert not group_node.inputs[0].is_linked  # no Mix Shader over the material's shader
    output = next(n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert output.inputs["Surface"].links[0].from_node == bsdf
    mix = group_node.node_tree.nodes["DGPC Ch Color Mix"]
    assert mix.inputs[0].links[0].from_node.name == "Opacity"  # by the decal's alpha x opacity
    assert channels_warnings(obj) == []


def channels_warnings(obj):
    from dgpc_decal import channels

    return channels.material_warnings(obj)


# === Bake

def bake(tmp_path, **kwargs):
    kwargs.setdefault("size", 32)
    kwargs.setdefault("margin", 2)
    kwargs.setdefault("folder", str(tmp_path))
    return bpy.ops.dgpc.bake_decals("EXEC_DEFAULT", **kwargs)


def test_bake_puts_each_channel_on_the_assets_uvs(scene, tmp_path):
    solid_image("Tilted", encoded(TILTED), data=True)
    obj, mat = channel_decal(scene, normal_image="Tilted", use_roughness=True, roughness=0.2, use_metallic=True,
                             metallic=1.0, use_emission=True, emission_color=(0, 0, 1))
    assert bake(tmp_path, samples=1) == {"FINISHED"}
    baked = obj.material_slots[0].material
    assert baked != mat and baked.name == "Asset Baked" and mat.use_fake_user  # the original is kept
    nodes = baked.node_tree.nodes
    images = {c: nodes[f"Baked {c}"].image for c in ("color", "normal", "roughness", "metallic", "emission")}
    for c, image in images.items():
        assert os.path.isfile(bpy.path.abspath(image.filepath)), c
        assert os.path.basename(image.filepath) == f"Asset_{c}.png"
    # Under the decal's centre: the decal's channels; away from it: the asset's.
    np.testing.assert_allclose(texel(images["color"], *CENTRE_UV)[:3], (1, 0, 0), atol=2 / 255)
    np.testing.assert_allclose(texel(images["color"], *AWAY_UV)[:3], (0, 1, 0), atol=2 / 255)
    assert texel(images["roughness"], *CENTRE_UV)[0] == pytest.approx(0.2, abs=2 / 255)
    assert texel(images["roughness"], *AWAY_UV)[0] == pytest.approx(0.8, abs=2 / 255)
    assert texel(images["metallic"], *CENTRE_UV)[0] == pytest.approx(1.0, abs=2 / 255)
    assert texel(images["metallic"], *AWAY_UV)[0] == pytest.approx(0.0, abs=2 / 255)
    np.testing.assert_allclose(texel(images["emission"], *CENTRE_UV)[:3], (0, 0, 1), atol=2 / 255)
    np.testing.assert_allclose(texel(images["emission"], *AWAY_UV)[:3], (0, 0, 0), atol=2 / 255)
    # The decal's frame and the asset's UVs are aligned (u along x): the tangent-space normal is the decal's.
    np.testing.assert_allclose(texel(images["normal"], *CENTRE_UV)[:3], encoded(TILTED)[:3], atol=4 / 255)
    np.testing.assert_allclose(texel(images["normal"], *AWAY_UV)[:3], (0.5, 0.5, 1.0), atol=4 / 255)
    # glTF wiring: roughness from G, metallic from B of their images, through the asset's UV map.
    bsdf = principled(baked)
    assert bsdf.inputs["Roughness"].links[0].from_socket.name == "Green"
    assert bsdf.inputs["Metallic"].links[0].from_socket.name == "Blue"
    uv_nodes = [n for n in nodes if n.bl_idname == "ShaderNodeUVMap"]
    assert [n.uv_map for n in uv_nodes] == ["UVMap"]
    # Decal layers kept (the default), the render UV map is still the user's.
    assert "DGPC Decals 1" in obj.data.uv_layers and len(obj.dgpc.decals) == 1
    assert obj.data.uv_layers["UVMap"].active_render


def _bake_pixels(obj, tmp_path, name, **kwargs):
    from dgpc_decal import bake as bake_module

    for slot, mat in zip(obj.material_slots, kwargs.pop("materials")):
        slot.material = mat
    result = bake_module.bake_decals(obj, uv_map="UVMap", size=33, margin=0, folder=str(tmp_path / name),
                                     channels={"COLOR"}, **kwargs)
    image = result["material"].node_tree.nodes["Baked color"].image
    px = np.empty(33 * 33 * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    return px.reshape(33, 33, 4)[:, :, :3]


def test_bake_samples_one_takes_texel_centres_and_more_average_over_the_texel(scene, tmp_path):
    obj, mat = channel_decal(scene)  # the decal's edge at u = 0.25: texel 8.25 of 33, inside texel 8
    scene.cycles.samples = 77
    one = _bake_pixels(obj, tmp_path, "a", samples=1, materials=[mat])
    assert scene.cycles.samples == 77  # the scene's own setting comes back
    scene.cycles.seed = 5
    again = _bake_pixels(obj, tmp_path, "b", samples=1, materials=[mat])
    np.testing.assert_array_equal(one, again)  # no jitter: the same texels whatever the seed
    many = _bake_pixels(obj, tmp_path, "c", samples=64, materials=[mat])
    differ = np.abs(many - one).max(axis=-1) > 4 / 255
    assert differ.any()  # the edge texels average over the texel
    assert not differ[12:21, 12:21].any() and not differ[:4, :4].any()  # inside and outside the decal: exact
    with pytest.raises(ValueError, match="samples must be >= 1"):
        _bake_pixels(obj, tmp_path, "d", samples=0, materials=[mat])


def test_bake_takes_mesh_decal_objects_over_the_layer_decals(scene, tmp_path):
    obj, mat = channel_decal(scene)  # red, a layer decal over [0.5, 1.5]^2
    solid_image("Blue", (0, 0, 1, 1))
    solid_image("Flat", encoded((0, 0, 1)), data=True)
    scene.cursor.location = (1.25, 1.25, 0.0)  # over [1, 1.5]^2: UVs [0.5, 0.75]^2
    assert stamp(size=0.5, image="Blue", use_roughness=True, roughness=0.3) == {"FINISHED"}
    scene.cursor.location = (0.5, 1.5, 0.0)  # a tilted normal over [0.25, 0.75] x [1.25, 1.75]
    assert stamp(size=0.5, image="Blue", normal_image="Flat") == {"FINISHED"}
    tilted = solid_image("Tilted", encoded(TILTED), data=True)
    obj.dgpc.decals[2].normal_image = tilted
    for index in (1, 2):
        assert bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=index) == {"FINISHED"}
    assert [d.kind for d in obj.dgpc.decals] == ["LAYER", "OBJECT", "OBJECT"]
    result_ok = bake(tmp_path, channels={"COLOR", "NORMAL", "ROUGHNESS"})
    assert result_ok == {"FINISHED"}
    nodes = obj.material_slots[0].material.node_tree.nodes
    colour, normal, rough = (nodes[f"Baked {c}"].image for c in ("color", "normal", "roughness"))
    np.testing.assert_allclose(texel(colour, 0.625, 0.625)[:3], (0, 0, 1), atol=2 / 255)  # the object's centre
    np.testing.assert_allclose(texel(colour, 0.375, 0.375)[:3], (1, 0, 0), atol=2 / 255)  # the layer decal
    np.testing.assert_allclose(texel(colour, *AWAY_UV)[:3], (0, 1, 0), atol=2 / 255)
    assert texel(rough, 0.625, 0.625)[0] == pytest.approx(0.3, abs=2 / 255)
    assert texel(rough, 0.375, 0.375)[0] == pytest.approx(0.8, abs=2 / 255)
    np.testing.assert_allclose(texel(normal, 0.25, 0.75)[:3], encoded(TILTED)[:3], atol=4 / 255)
    np.testing.assert_allclose(texel(normal, 0.625, 0.625)[:3], (0.5, 0.5, 1.0), atol=4 / 255)
    # The decal objects and their materials are as they were.
    for d in obj.dgpc.decals[1:]:
        assert d.decal_object.data.materials[0].name.startswith("DGPC ")
    assert not any(i.name.startswith("DGPC bake") for i in bpy.data.images)


def test_a_mesh_decal_object_at_an_islands_edge_reaches_into_the_margin(scene, tmp_path):
    obj = grid_object(n=8, h=0.25, name="Asset")
    planar_uv(obj, scale=0.375)  # the plane on [0, 0.75]^2: beyond that, the margin
    base_material(obj)
    solid_image("Blue", (0, 0, 1, 1))
    scene.cursor.location = (1.75, 1.0, 0.0)  # over the plane's edge x = 2 (u = 0.75)
    assert stamp(size=1.0, image="Blue") == {"FINISHED"}
    assert bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    assert bake(tmp_path, channels={"COLOR"}, margin=4) == {"FINISHED"}
    colour = obj.material_slots[0].material.node_tree.nodes["Baked color"].image
    v = 1.0 * 0.375  # the decal's middle row
    np.testing.assert_allclose(texel(colour, 0.74, v)[:3], (0, 0, 1), atol=2 / 255)  # on the island
    np.testing.assert_allclose(texel(colour, 0.78, v)[:3], (0, 0, 1), atol=2 / 255)  # in the margin beside it
    np.testing.assert_allclose(texel(colour, 0.78, 0.1)[:3], (0, 1, 0), atol=2 / 255)  # the margin elsewhere
    assert texel(colour, 0.95, v)[3] == pytest.approx(1.0) and np.allclose(texel(colour, 0.95, v)[:3], 0.0)


def test_bake_never_overwrites_the_users_files_and_can_drop_the_decal_layers(scene, tmp_path):
    obj, mat = channel_decal(scene)
    mine = tmp_path / "Asset_color.png"
    mine.write_bytes(b"not mine to touch")
    assert bake(tmp_path, channels={"COLOR"}, keep_decal_layers=False) == {"FINISHED"}
    assert mine.read_bytes() == b"not mine to touch"
    image = obj.material_slots[0].material.node_tree.nodes["Baked color"].image
    assert os.path.basename(image.filepath) == "Asset_color_2.png"
    assert not any(l.name.startswith("DGPC") for l in obj.data.uv_layers) and len(obj.dgpc.decals) == 0
    assert [l.name for l in obj.data.uv_layers] == ["UVMap"]
    # A second bake replaces its own earlier file, not the user's.
    assert bake(tmp_path, channels={"COLOR"}) == {"FINISHED"}
    assert mine.read_bytes() == b"not mine to touch"
    assert sorted(os.listdir(tmp_path)) == ["Asset_color.png", "Asset_color_2.png"]


def test_bake_refuses_a_uv_map_that_stacks_faces_under_a_decal(scene, tmp_path):
    from dgpc_decal import bake as bake_module

    obj, mat = channel_decal(scene)
    layer = obj.data.uv_layers.new(name="Stacked")  # every face on the whole of [0, 1]^2
    corners = [(0, 0), (1, 0), (1, 1), (0, 1)]
    for poly in obj.data.polygons:
        for k, li in enumerate(poly.loop_indices):
            layer.data[li].uv = corners[k]
    with pytest.raises(ValueError, match="maps faces under a decal onto texels of other faces"):
        bake_module.bake_decals(obj, uv_map="Stacked", size=16, folder=str(tmp_path), channels={"COLOR"})
    with pytest.raises(RuntimeError, match="maps faces under a decal"):  # the operator's error report
        bake(tmp_path, uv_map="Stacked", size=16)
    assert obj.material_slots[0].material == mat and os.listdir(tmp_path) == []
    # Past [0, 1] under the decal: refused, naming faces.
    with pytest.raises(ValueError, match=r"leaves \[0, 1\] under a decal on faces \d+"):
        obj.data.uv_layers.remove(obj.data.uv_layers["Stacked"])
        planar_uv(obj, "Big", scale=1.0)
        bake_module.bake_decals(obj, uv_map="Big", size=16, folder=str(tmp_path), channels={"COLOR"})
    # A decal layer is not a target.
    with pytest.raises(ValueError, match="holds decals"):
        bake_module.bake_decals(obj, uv_map="DGPC Decals 1", size=16, folder=str(tmp_path))


def test_bake_refuses_a_uv_map_that_stacks_faces_under_a_mesh_decal_object(scene, tmp_path):
    from dgpc_decal import bake as bake_module

    obj, mat = channel_decal(scene)
    assert bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    layer = obj.data.uv_layers["UVMap"]
    # Stack the faces of the last column (x > 1.75, y < 0.75), far from the decal, on the decal's middle.
    for poly in obj.data.polygons:
        if poly.center.x > 1.75 and poly.center.y < 0.75:
            for li in poly.loop_indices:
                co = obj.data.vertices[obj.data.loops[li].vertex_index].co
                layer.data[li].uv = ((co.x - 1.75) * 0.5 + 0.45, co.y * 0.5 + 0.45)
    with pytest.raises(ValueError, match="maps faces under a decal onto texels of other faces"):
        bake_module.bake_decals(obj, uv_map="UVMap", size=16, folder=str(tmp_path), channels={"COLOR"})


def test_bake_warns_about_stacked_faces_away_from_the_decals(scene, tmp_path):
    from dgpc_decal import bake as bake_module

    obj, mat = channel_decal(scene)
    layer = obj.data.uv_layers["UVMap"]
    # Stack the faces of the last column (x > 1.75, y < 0.75), far from the decal, on those of the first.
    for poly in obj.data.polygons:
        if poly.center.x > 1.75 and poly.center.y < 0.75:
            for li in poly.loop_indices:
                co = obj.data.vertices[obj.data.loops[li].vertex_index].co
                layer.data[li].uv = ((co.x - 1.75) * 0.5, co.y * 0.5)
    result = bake_module.bake_decals(obj, uv_map="UVMap", size=16, folder=str(tmp_path), channels={"COLOR"})
    assert any("6 faces away from the decals" in w for w in result["warnings"]), result["warnings"]


def normal_only_plane(scene):
    obj = grid_object(n=8, h=0.25, name="Asset")
    planar_uv(obj)
    mat = base_material(obj)
    solid_image("Tilted", encoded(TILTED), data=True)
    scene.cursor.location = (1.0, 1.0, 0.0)
    return obj, mat


def assert_normal_only_bake(obj, mat):
    baked = obj.material_slots[0].material
    assert baked != mat
    nodes = baked.node_tree.nodes
    colour, normal = nodes["Baked color"].image, nodes["Baked normal"].image
    for uv in (CENTRE_UV, AWAY_UV):  # the colour is untouched under the decal
        np.testing.assert_allclose(texel(colour, *uv)[:3], (0, 1, 0), atol=2 / 255)
    np.testing.assert_allclose(texel(normal, *CENTRE_UV)[:3], encoded(TILTED)[:3], atol=4 / 255)
    np.testing.assert_allclose(texel(normal, *AWAY_UV)[:3], (0.5, 0.5, 1.0), atol=4 / 255)


def test_a_normal_only_decal_from_the_operator_keeps_the_colour_and_bakes_the_normal(scene, tmp_path):
    obj, mat = normal_only_plane(scene)
    assert stamp(size=1.0, normal_image="Tilted") == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert decal.image is None and decal.normal_image.name == "Tilted"
    group_node = mat.node_tree.nodes["DGPC Decal " + decal.uid]
    bsdf = principled(mat)
    assert bsdf.inputs["Normal"].links[0].from_node == group_node
    inner = group_node.node_tree.nodes
    # Its mask is the normal map's alpha; the colour passes through.
    assert inner["Opacity"].inputs[0].links[0].from_node == inner["DGPC Ch Normal"]
    assert "DGPC Ch Color Mix" not in inner
    assert bake(tmp_path, channels={"COLOR", "NORMAL"}) == {"FINISHED"}
    assert_normal_only_bake(obj, mat)


def test_a_normal_only_decal_from_the_operator_takes_its_maps_shape(scene):
    obj, _ = normal_only_plane(scene)
    solid_image("Wide normal", encoded(TILTED), width=8, height=4, data=True)
    assert stamp(size=1.0, normal_image="Wide normal") == {"FINISHED"}
    assert obj.dgpc.decals[0].aspect == pytest.approx(2.0)  # the long side is the size, as for a colour image


def test_a_normal_map_given_in_the_panel_to_an_image_less_decal_makes_it_normal_only(scene, tmp_path):
    obj, mat = normal_only_plane(scene)
    assert stamp(size=1.0) == {"FINISHED"}  # no image: UVs only, nothing in the material
    assert not any(n.name.startswith("DGPC Decal ") for n in mat.node_tree.nodes)
    obj.dgpc.decals[0].normal_image = bpy.data.images["Tilted"]  # as the Channels panel's Normal Map field does
    assert principled(mat).inputs["Normal"].links[0].from_node.name.startswith("DGPC Decal ")
    assert bake(tmp_path, channels={"COLOR", "NORMAL"}) == {"FINISHED"}
    assert_normal_only_bake(obj, mat)


# === Channel-only decals: a roughness, metallic or emission without a colour image

INSIDE_EDGE, OUTSIDE_EDGE = (0.27, 0.5), (0.23, 0.5)  # texel centres 0.266 and 0.234; the decal's edge at 0.25


def baked_images(obj):
    nodes = obj.material_slots[0].material.node_tree.nodes
    return {c: nodes[f"Baked {c}"].image for c in ("color", "normal", "roughness", "metallic", "emission")
            if f"Baked {c}" in nodes}


def test_a_constant_roughness_metallic_emission_decal_bakes_its_rectangle_and_keeps_the_colour(scene, tmp_path):
    obj, mat = normal_only_plane(scene)
    assert stamp(size=1.0, use_roughness=True, roughness=0.1, use_metallic=True, metallic=1.0, use_emission=True,
                 emission_color=(0, 0, 1)) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert decal.image is None and decal.aspect == 1.0  # no image: square
    group_node = mat.node_tree.nodes["DGPC Decal " + decal.uid]
    bsdf = principled(mat)
    for name in ("Roughness", "Metallic"):
        assert bsdf.inputs[name].links[0].from_node == group_node, name
    assert "DGPC Ch Color Mix" not in group_node.node_tree.nodes  # the colour passes through
    assert channels_warnings(obj) == []
    assert bake(tmp_path) == {"FINISHED"}
    images = baked_images(obj)
    for uv in (CENTRE_UV, INSIDE_EDGE):  # the decal's values over its whole square
        assert texel(images["roughness"], *uv)[0] == pytest.approx(0.1, abs=2 / 255), uv
        assert texel(images["metallic"], *uv)[0] == pytest.approx(1.0, abs=2 / 255), uv
        np.testing.assert_allclose(texel(images["emission"], *uv)[:3], (0, 0, 1), atol=2 / 255)
    for uv in (AWAY_UV, OUTSIDE_EDGE):  # the asset's outside it
        assert texel(images["roughness"], *uv)[0] == pytest.approx(0.8, abs=2 / 255), uv
        assert texel(images["metallic"], *uv)[0] == pytest.approx(0.0, abs=2 / 255), uv
        np.testing.assert_allclose(texel(images["emission"], *uv)[:3], (0, 0, 0), atol=2 / 255)
    for uv in (CENTRE_UV, AWAY_UV):  # colour and normal untouched, under the decal too
        np.testing.assert_allclose(texel(images["color"], *uv)[:3], (0, 1, 0), atol=2 / 255)
        np.testing.assert_allclose(texel(images["normal"], *uv)[:3], (0.5, 0.5, 1.0), atol=4 / 255)


def test_a_constant_roughness_decal_is_scaled_by_its_opacity(scene, tmp_path):
    obj, mat = normal_only_plane(scene)
    assert stamp(size=1.0, use_roughness=True, roughness=0.1, opacity=0.5) == {"FINISHED"}
    assert bake(tmp_path, channels={"ROUGHNESS"}) == {"FINISHED"}
    image = baked_images(obj)["roughness"]
    assert texel(image, *CENTRE_UV)[0] == pytest.approx(0.8 + 0.5 * (0.1 - 0.8), abs=2 / 255)
    assert texel(image, *OUTSIDE_EDGE)[0] == pytest.approx(0.8, abs=2 / 255)


def test_a_roughness_image_without_a_colour_image_is_the_mask_by_its_alpha(scene, tmp_path):
    obj, mat = normal_only_plane(scene)
    wet = bpy.data.images.new("Wet", 8, 8, alpha=True)
    wet.colorspace_settings.name = "Non-Color"
    px = np.tile(np.array([0.1, 0.1, 0.1, 1.0], dtype=np.float32), (8, 8, 1))
    px[:, 4:, 3] = 0.0  # the right half transparent: outside the mask
    wet.pixels.foreach_set(px.ravel())
    assert stamp(size=1.0, roughness_image="Wet") == {"FINISHED"}
    inner = mat.node_tree.nodes["DGPC Decal " + obj.dgpc.decals[0].uid].node_tree.nodes
    assert inner["Opacity"].inputs[0].links[0].from_node == inner["DGPC Ch Roughness"]
    assert bake(tmp_path, channels={"COLOR", "ROUGHNESS"}) == {"FINISHED"}
    images = baked_images(obj)
    # Decal u = 0.25 (opaque) and 0.75 (transparent): asset u = 0.375 and 0.625.
    assert texel(images["roughness"], 0.375, 0.5)[0] == pytest.approx(0.1, abs=2 / 255)
    assert texel(images["roughness"], 0.625, 0.5)[0] == pytest.approx(0.8, abs=2 / 255)
    np.testing.assert_allclose(texel(images["color"], 0.375, 0.5)[:3], (0, 1, 0), atol=2 / 255)


def test_a_channel_only_decal_takes_the_shape_of_the_image_whose_alpha_is_its_mask(scene):
    from dgpc_decal import channels

    obj, _ = normal_only_plane(scene)
    solid_image("Wide metal", (1, 1, 1, 1), width=8, height=4, data=True)
    solid_image("Tall glow", (1, 1, 0, 1), width=4, height=8)
    assert stamp(size=1.0, metallic_image="Wide metal", emission_image="Tall glow") == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert channels.mask_image(decal).name == "Wide metal"  # the first of roughness, metallic, emission
    assert decal.aspect == pytest.approx(2.0)  # the long side is the size
    assert stamp(size=1.0, emission_image="Tall glow") == {"FINISHED"}
    assert obj.dgpc.decals[1].aspect == pytest.approx(0.5)


def test_a_roughness_given_in_the_panel_to_an_image_less_decal_shows_it(scene, tmp_path):
    obj, mat = normal_only_plane(scene)
    assert stamp(size=1.0) == {"FINISHED"}  # no image: UVs only, nothing in the material
    assert not any(n.name.startswith("DGPC Decal ") for n in mat.node_tree.nodes)
    decal = obj.dgpc.decals[0]
    decal.use_roughness = True  # as the Channels panel's fields do
    decal.roughness = 0.1
    assert principled(mat).inputs["Roughness"].links[0].from_node.name.startswith("DGPC Decal ")
    assert bake(tmp_path, channels={"COLOR", "ROUGHNESS"}) == {"FINISHED"}
    images = baked_images(obj)
    assert texel(images["roughness"], *CENTRE_UV)[0] == pytest.approx(0.1, abs=2 / 255)
    assert texel(images["roughness"], *AWAY_UV)[0] == pytest.approx(0.8, abs=2 / 255)
    np.testing.assert_allclose(texel(images["color"], *CENTRE_UV)[:3], (0, 1, 0), atol=2 / 255)


def test_a_roughness_only_mesh_decal_object_bakes_its_roughness_and_nothing_else(scene, tmp_path):
    obj, mat = normal_only_plane(scene)
    assert stamp(size=1.0, use_roughness=True, roughness=0.1) == {"FINISHED"}
    assert bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert decal.kind == "OBJECT"
    inner = decal.decal_object.data.materials[0].node_tree.nodes
    assert inner["Opacity"].inputs[0].links[0].from_node.name == "DGPC Ch Rect Inside"  # its square, not the image's
    assert bake(tmp_path, channels={"COLOR", "ROUGHNESS", "METALLIC"}) == {"FINISHED"}
    images = baked_images(obj)
    assert texel(images["roughness"], *CENTRE_UV)[0] == pytest.approx(0.1, abs=2 / 255)
    assert texel(images["roughness"], *OUTSIDE_EDGE)[0] == pytest.approx(0.8, abs=2 / 255)
    for uv in (CENTRE_UV, AWAY_UV):  # the channels it does not carry are the asset's
        np.testing.assert_allclose(texel(images["color"], *uv)[:3], (0, 1, 0), atol=2 / 255)
        assert texel(images["metallic"], *uv)[0] == pytest.approx(0.0, abs=2 / 255)


def test_a_roughness_only_decal_on_another_material_is_reported(scene):
    obj = grid_object(n=4, h=0.5, name="Diffuse")
    diffuse_material(obj)
    scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, use_roughness=True, roughness=0.1) == {"FINISHED"}
    warnings = channels_warnings(obj)
    assert len(warnings) == 1 and "'Plain Diffuse'" in warnings[0] and "roughness" in warnings[0]
    assert "do not show on it: Decal 1" in warnings[0]


# === The batch script: stamp, bake, export, read back


def uv_at(obj, uv_name, origin, direction):
    """(world point, UV on `uv_name`) where a ray first meets `obj` (object = world here)."""
    from mathutils import Vector
    from mathutils.geometry import barycentric_transform

    hit, location, normal, face = obj.ray_cast(Vector(origin), Vector(direction))
    assert hit, (origin, direction)
    mesh = obj.data
    poly = mesh.polygons[face]
    loops = list(poly.loop_indices)
    uv = mesh.uv_layers[uv_name].data
    for k in range(1, len(loops) - 1):  # the fan triangle that holds the point
        tri = [loops[0], loops[k], loops[k + 1]]
        p = [mesh.vertices[mesh.loops[li].vertex_index].co for li in tri]
        q = [Vector((*uv[li].uv, 0.0)) for li in tri]
        b = barycentric_transform(location, *p, Vector((1, 0, 0)), Vector((0, 1, 0)), Vector((0, 0, 1)))
        if min(b) >= -1e-5:
            w = b / sum(b)
            return location, tuple((q[0] * w[0] + q[1] * w[1] + q[2] * w[2])[:2])
    raise AssertionError("the hit point is in none of the face's triangles")


def import_glb(path):
    """Blender's bundled glTF importer. Debian's Blender 3.4.1 ships an importer that still
    uses `np.bool`, which Debian's NumPy (1.24+) no longer has: give it the builtin back."""
    if "bool" not in vars(np):
        np.bool = bool
    assert bpy.ops.import_scene.gltf(filepath=str(path)) == {"FINISHED"}


def write_png(path, rgba, data=False):  # noqa: D103
    image = solid_image(os.path.basename(path), rgba, data=data)
    image.filepath_raw = path
    image.file_format = "PNG"
    image.save()
    return path


FOREHEAD = ((0.0, -3.0, 0.45), (0.0, 1.0, 0.0))
CHEEK = ((0.45, -3.0, -0.1), (0.0, 1.0, 0.0))
BACK = ((0.0, 3.0, 0.2), (0.0, -1.0, 0.0))


def test_a_job_stamps_two_decals_on_suzanne_bakes_and_exports_a_glb_that_shows_them(scene, tmp_path):
    import json
    import sys

    scripts = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                           "blender_scripts")
    sys.path.insert(0, scripts)
    import stamp_decal

    bpy.ops.mesh.primitive_monkey_add()
    obj = bpy.context.active_object
    obj.name = "Suzanne"
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.mesh.subdivide(number_cuts=1)
    bpy.ops.uv.smart_project(island_margin=0.02)  # the asset's own UV map, islands apart
    bpy.ops.object.mode_set(mode="OBJECT")
    obj.data.uv_layers[0].name = "Asset UV"
    base_material(obj, colour=(0.0, 1.0, 0.0, 1.0))
    blend = str(tmp_path / "suzanne.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    forehead, forehead_uv = uv_at(obj, "Asset UV", *FOREHEAD)
    cheek, cheek_uv = uv_at(obj, "Asset UV", *CHEEK)
    job = {"file": blend, "object": "Suzanne", "bake": True, "bake_size": 128, "bake_dir": str(tmp_path / "baked"),
           "export": str(tmp_path / "suzanne.glb"),
           "decals": [{"point": list(forehead), "size": 0.3, "image": write_png(str(tmp_path / "red.png"),
                                                                                (1, 0, 0, 1))},
                      {"point": list(cheek), "size": 0.25, "image": write_png(str(tmp_path / "blue.png"), (0, 0, 1, 1)),
                       "roughness": 0.3, "normal": write_png(str(tmp_path / "flat.png"), encoded((0, 0, 1)), True)}]}
    (tmp_path / "jobs.json").write_text(json.dumps({"jobs": [job]}))
    stamp_decal.main(["--batch", str(tmp_path / "jobs.json"), "--report", str(tmp_path / "report.json")])
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["failed"] == 0, report
    assert sorted(os.listdir(tmp_path / "baked")) == sorted(
        f"Suzanne_{c}.png" for c in ("color", "normal", "roughness", "metallic", "emission"))

    # Read the .glb back with Blender's importer, in an empty scene.
    bpy.ops.wm.read_factory_settings(use_empty=True)
    import_glb(tmp_path / "suzanne.glb")
    imported = next(o for o in bpy.context.scene.objects if o.type == "MESH")
    mat = imported.material_slots[0].material
    bsdf = principled(mat)
    tex = bsdf.inputs["Base Color"].links[0].from_node
    assert tex.bl_idname == "ShaderNodeTexImage"
    uv_name = (tex.inputs["Vector"].links[0].from_node.uv_map if tex.inputs["Vector"].is_linked
               else imported.data.uv_layers.active.name)
    for ray, colour in ((FOREHEAD, (1, 0, 0)), (CHEEK, (0, 0, 1)), (BACK, (0, 1, 0))):
        _, uv = uv_at(imported, uv_name, *ray)
        np.testing.assert_allclose(texel(tex.image, *uv)[:3], colour, atol=3 / 255, err_msg=str(ray))
    # Roughness and metallic come back as one glTF texture (G roughness, B metallic): the decal's 0.3 at the cheek.
    rough = bsdf.inputs["Roughness"].links[0].from_node
    while rough.bl_idname != "ShaderNodeTexImage":
        rough = rough.inputs[0].links[0].from_node
    _, uv = uv_at(imported, uv_name, *CHEEK)
    assert texel(rough.image, *uv)[1] == pytest.approx(0.3, abs=3 / 255)
    _, uv = uv_at(imported, uv_name, *BACK)
    assert texel(rough.image, *uv)[1] == pytest.approx(0.8, abs=3 / 255)


def _stamp_decal_module():
    import sys

    scripts = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                           "blender_scripts")
    sys.path.insert(0, scripts)
    import stamp_decal

    return stamp_decal


def test_command_line_bake_options_are_checked(scene, capsys):
    stamp_decal = _stamp_decal_module()
    for args, message in ((["--bake-size", "64"], "--bake-size needs --bake"),
                          (["--roughness", "2"], "--roughness must be an image file or a number in [0, 1]"),
                          (["--export", "x.fbx"], "--export must name a .glb or .gltf file")):
        with pytest.raises(SystemExit) as done:
            stamp_decal.main(["--object", "Grid", "--point", "1", "1", "0", "--size", "1", "--image", "a.png", *args])
        assert done.value.code == 2
        assert message in capsys.readouterr().err


def test_command_line_stamps_with_channels_bakes_and_exports(scene, tmp_path):
    stamp_decal = _stamp_decal_module()
    obj = grid_object(n=8, h=0.25, name="Grid")
    planar_uv(obj)
    base_material(obj)
    red = write_png(str(tmp_path / "red.png"), (1, 0, 0, 1))
    glb = str(tmp_path / "grid.glb")
    stamp_decal.main(["--object", "Grid", "--point", "1", "1", "0", "--size", "1", "--image", red, "--roughness",
                      "0.3", "--metallic", "1", "--bake", "--bake-size", "32", "--export", glb])
    baked = obj.material_slots[0].material
    assert baked.name == "Asset Baked" and os.path.isfile(glb)
    folder = tmp_path / "baked"  # beside the export
    assert "Grid_color.png" in os.listdir(folder)
    image = baked.node_tree.nodes["Baked metallic"].image
    assert texel(image, *CENTRE_UV)[0] == pytest.approx(1.0, abs=2 / 255)
    assert texel(image, *AWAY_UV)[0] == pytest.approx(0.0, abs=2 / 255)


def test_command_line_stamps_a_normal_only_decal_and_bakes_it(scene, tmp_path):
    stamp_decal = _stamp_decal_module()
    obj = grid_object(n=8, h=0.25, name="Grid")
    planar_uv(obj)
    mat = base_material(obj)
    tilted = write_png(str(tmp_path / "tilted.png"), encoded(TILTED), data=True)
    stamp_decal.main(["--object", "Grid", "--point", "1", "1", "0", "--size", "1", "--normal", tilted, "--bake",
                      "--bake-size", "32", "--bake-dir", str(tmp_path / "baked")])
    assert obj.dgpc.decals[0].image is None
    assert_normal_only_bake(obj, mat)


def test_command_line_stamps_a_roughness_only_decal_and_bakes_it(scene, tmp_path):
    stamp_decal = _stamp_decal_module()
    obj = grid_object(n=8, h=0.25, name="Grid")
    planar_uv(obj)
    base_material(obj)
    stamp_decal.main(["--object", "Grid", "--point", "1", "1", "0", "--size", "1", "--roughness", "0.1", "--bake",
                      "--bake-size", "32", "--bake-dir", str(tmp_path / "baked")])
    decal = obj.dgpc.decals[0]
    assert decal.image is None and decal.use_roughness and decal.roughness == pytest.approx(0.1)
    images = baked_images(obj)
    for uv in (CENTRE_UV, INSIDE_EDGE):
        assert texel(images["roughness"], *uv)[0] == pytest.approx(0.1, abs=2 / 255), uv
    for uv in (AWAY_UV, OUTSIDE_EDGE):
        assert texel(images["roughness"], *uv)[0] == pytest.approx(0.8, abs=2 / 255), uv
    np.testing.assert_allclose(texel(images["color"], *CENTRE_UV)[:3], (0, 1, 0), atol=2 / 255)


def test_a_jobs_file_stamps_a_roughness_and_metallic_decal_without_an_image_and_exports_it(scene, tmp_path):
    import json

    stamp_decal = _stamp_decal_module()
    obj = grid_object(n=8, h=0.25, name="Grid")
    planar_uv(obj)
    base_material(obj)
    blend = str(tmp_path / "grid.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    job = {"file": blend, "object": "Grid", "bake": True, "bake_size": 32, "export": str(tmp_path / "grid.glb"),
           "decals": [{"point": [1, 1, 0], "size": 1, "roughness": 0.1, "metallic": 1}]}
    (tmp_path / "jobs.json").write_text(json.dumps({"jobs": [job]}))
    stamp_decal.main(["--batch", str(tmp_path / "jobs.json"), "--report", str(tmp_path / "report.json")])
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["failed"] == 0, report
    bpy.ops.wm.read_factory_settings(use_empty=True)
    import_glb(tmp_path / "grid.glb")
    imported = next(o for o in bpy.context.scene.objects if o.type == "MESH")
    bsdf = principled(imported.material_slots[0].material)
    colour = bsdf.inputs["Base Color"].links[0].from_node
    packed = bsdf.inputs["Roughness"].links[0].from_node
    while packed.bl_idname != "ShaderNodeTexImage":
        packed = packed.inputs[0].links[0].from_node
    # The glTF's metallic-roughness texture (G roughness, B metallic): the decal's values under its centre.
    np.testing.assert_allclose(texel(packed.image, *CENTRE_UV)[1:3], (0.1, 1.0), atol=3 / 255)
    np.testing.assert_allclose(texel(packed.image, *AWAY_UV)[1:3], (0.8, 0.0), atol=3 / 255)
    for uv in (CENTRE_UV, AWAY_UV):  # the colour is the asset's, under the decal too
        np.testing.assert_allclose(texel(colour.image, *uv)[:3], (0, 1, 0), atol=3 / 255)


def test_a_bake_job_refuses_a_decal_without_an_image_or_a_channel(scene, tmp_path, capsys):
    stamp_decal = _stamp_decal_module()
    obj = grid_object(n=8, h=0.25, name="Grid")
    planar_uv(obj)
    base_material(obj)
    with pytest.raises(SystemExit) as done:
        stamp_decal.main(["--object", "Grid", "--point", "1", "1", "0", "--size", "1", "--bake",
                          "--bake-dir", str(tmp_path / "baked")])
    assert done.value.code == 1
    assert "a decal without an image or a channel cannot be baked" in capsys.readouterr().err
    assert len(obj.dgpc.decals) == 0


def test_a_channel_edited_on_the_record_updates_the_material(scene):
    obj, mat = channel_decal(scene)  # colour only: its roughness passes the material's through
    bsdf = principled(mat)
    decal = obj.dgpc.decals[0]
    group_node = mat.node_tree.nodes["DGPC Decal " + decal.uid]
    assert "DGPC Ch Roughness Mix" not in group_node.node_tree.nodes
    assert group_node.inputs["Roughness"].default_value == pytest.approx(0.8)  # the material's own value
    decal.use_roughness = True  # as the panel's checkbox does
    assert bsdf.inputs["Roughness"].links[0].from_node == group_node
    assert "DGPC Ch Roughness Mix" in group_node.node_tree.nodes
    decal.use_roughness = False
    assert "DGPC Ch Roughness Mix" not in group_node.node_tree.nodes


# === A normal-map decal renders as the same image through a plain UV map


def _render(path, samples=16):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.seed = 7
    scene.cycles.use_denoising = False
    scene.view_settings.view_transform = "Standard"
    scene.render.resolution_x = scene.render.resolution_y = 32
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(path)
    px = np.empty(32 * 32 * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    bpy.data.images.remove(image)
    return px.reshape(32, 32, 4)[:, :, :3]


def _plane_scene():
    """The 2 x 2 plane seen from above (orthographic, pixel (i, j) over x = (i + 0.5) / 16),
    lit by a low sun so that normals show."""
    import math

    bpy.ops.wm.read_factory_settings(use_empty=True)
    import addon_utils

    addon_utils.enable("dgpc_decal", default_set=False)
    obj = grid_object(n=8, h=0.25, name="Plane")
    mat = base_material(obj, colour=(1.0, 1.0, 1.0, 1.0), roughness=0.5)
    cam_data = bpy.data.cameras.new("Camera")
    cam_data.type, cam_data.ortho_scale = "ORTHO", 2.0
    cam = bpy.data.objects.new("Camera", cam_data)
    cam.location = (1.0, 1.0, 5.0)
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.scene.camera = cam
    sun_data = bpy.data.lights.new("Sun", type="SUN")
    sun_data.energy = 3.0
    sun = bpy.data.objects.new("Sun", sun_data)
    sun.rotation_euler = (math.radians(60), 0.0, math.radians(30))
    bpy.context.scene.collection.objects.link(sun)
    return obj, mat


def _bumps(name):
    """A 16 x 16 tangent-space normal map: normals tilted by sines in u and v."""
    image = bpy.data.images.new(name, 16, 16, alpha=True)
    image.colorspace_settings.name = "Non-Color"
    x, y = np.meshgrid((np.arange(16) + 0.5) / 16, (np.arange(16) + 0.5) / 16)
    n = np.stack([0.5 * np.sin(2 * np.pi * x), 0.4 * np.cos(2 * np.pi * y), np.ones_like(x)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    rgba = np.concatenate([0.5 * n + 0.5, np.ones_like(x)[..., None]], axis=-1)
    image.pixels.foreach_set(rgba.astype(np.float32).ravel())
    return image


@pytest.mark.skipif(bpy.app.version < (3, 4, 0), reason="Blender 3.4+")
def test_a_normal_map_decal_renders_like_the_image_through_an_aligned_plain_uv_map(scene, tmp_path):
    # 1. The plain plane.
    obj, mat = _plane_scene()
    plain = _render(str(tmp_path / "plain.png"))
    # 2. The decal: a white colour image (the mask; the plane is white) and the normal map.
    obj, mat = _plane_scene()
    white = solid_image("White", (1, 1, 1, 1))
    _bumps("Bumps")
    bpy.context.scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image="White", normal_image="Bumps") == {"FINISHED"}
    decal = _render(str(tmp_path / "decal.png"))
    # 3. The same image on the same region through a plain UV map: u = x - 0.5, v = y - 0.5 there.
    obj, mat = _plane_scene()
    planar_uv(obj, "Ref", scale=1.0, offset=(-0.5, -0.5))
    bumps = _bumps("Bumps")
    tree, bsdf = mat.node_tree, principled(mat)
    uv = tree.nodes.new("ShaderNodeUVMap")
    uv.uv_map = "Ref"
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.image, tex.extension = bumps, "CLIP"
    nm = tree.nodes.new("ShaderNodeNormalMap")
    nm.uv_map = "Ref"
    tree.links.new(uv.outputs["UV"], tex.inputs["Vector"])
    tree.links.new(tex.outputs["Color"], nm.inputs["Color"])
    tree.links.new(nm.outputs["Normal"], bsdf.inputs["Normal"])
    reference = _render(str(tmp_path / "reference.png"))
    # Inside the decal (x, y in [0.5, 1.5]: pixels 8..23, one pixel in from its edge).
    inside = (slice(9, 23), slice(9, 23))
    assert np.abs(decal[inside] - plain[inside]).mean() > 10 / 255  # the normal map shows
    assert np.abs(decal[inside] - reference[inside]).mean() <= 2 / 255
    # Outside it (a pixel away from the edge): the plain plane's render.
    outside = np.ones((32, 32), dtype=bool)
    outside[7:25, 7:25] = False
    assert np.abs(decal[outside] - plain[outside]).max() <= 2 / 255


def test_a_colour_decal_renders_its_colour_inside_and_the_plain_material_outside(scene, tmp_path):
    obj, mat = _plane_scene()
    plain = _render(str(tmp_path / "plain.png"))
    obj, mat = _plane_scene()
    principled(mat).inputs["Base Color"].default_value = (1.0, 0.0, 0.0, 1.0)
    red_plane = _render(str(tmp_path / "red.png"))
    obj, mat = _plane_scene()
    solid_image("Red", (1, 0, 0, 1))
    bpy.context.scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image="Red") == {"FINISHED"}
    decal = _render(str(tmp_path / "decal.png"))
    inside = (slice(10, 21), slice(10, 21))  # clear of the decal's edge, which its image's filter softens
    assert np.abs(decal[inside] - red_plane[inside]).max() <= 2 / 255  # the image's colour, lit as the plane
    outside = np.ones((32, 32), dtype=bool)
    outside[6:26, 6:26] = False  # two pixels from the edge: the pixel filter spreads a red edge that far
    assert np.abs(decal[outside] - plain[outside]).max() <= 2 / 255


def test_a_mesh_decal_object_takes_the_channels_on_its_own_uvs(scene):
    solid_image("Flat", encoded((0, 0, 1)), data=True)
    obj, mat = channel_decal(scene, normal_image="Flat", use_roughness=True, roughness=0.2, use_metallic=True,
                             metallic=1.0)
    assert bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=0) == {"FINISHED"}
    decal = obj.dgpc.decals[0]
    assert decal.kind == "OBJECT"
    own = decal.decal_object.data.materials[0]
    bsdf = principled(own)
    assert bsdf.inputs["Roughness"].default_value == pytest.approx(0.2)
    assert bsdf.inputs["Metallic"].default_value == pytest.approx(1.0)
    nm = bsdf.inputs["Normal"].links[0].from_node
    assert nm.bl_idname == "ShaderNodeNormalMap" and nm.uv_map == "UVMap"
    assert nm.uv_map in decal.decal_object.data.uv_layers
    decal.use_metallic = False  # edited on the record: the object's material follows
    decal.roughness = 0.6
    assert bsdf.inputs["Roughness"].default_value == pytest.approx(0.6)


def test_the_reimported_glb_renders_like_the_live_stack(scene, tmp_path):
    obj, mat = _plane_scene()
    planar_uv(obj)
    solid_image("Red", (1, 0, 0, 1))
    _bumps("Bumps")
    bpy.context.scene.cursor.location = (1.0, 1.0, 0.0)
    assert stamp(size=1.0, image="Red", normal_image="Bumps", use_roughness=True, roughness=0.15) == {"FINISHED"}
    live = _render(str(tmp_path / "live.png"), samples=128)  # another object: another noise, kept small
    assert bake(tmp_path, size=128) == {"FINISHED"}
    glb = str(tmp_path / "plane.glb")
    from dgpc_decal import bake as bake_module

    bpy.ops.export_scene.gltf(filepath=glb, export_format="GLB", use_selection=True, **bake_module.gltf_options())
    _plane_scene()
    plane = bpy.data.objects["Plane"]
    bpy.data.objects.remove(plane)  # the stage only: the plane comes from the .glb
    import_glb(glb)
    again = _render(str(tmp_path / "again.png"), samples=128)
    assert np.abs(live - again).mean() <= 2 / 255
    assert np.abs(live[12:20, 12:20] - again[12:20, 12:20]).mean() <= 2 / 255  # the decal's middle
