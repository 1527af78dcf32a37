"""Decal materials: an image read through the decal UV layer, clipped outside
[0, 1], mixed over the object's existing surface shader by the image's alpha.

Node types and sockets used here are the same in Blender 3.4, 4.x and 5.x
(UV Map, Image Texture with CLIP, Principled 'Base Color', Mix Shader); what
differs (use_nodes) is in bl_compat.
"""

import bpy

from . import bl_compat


def _output_node(tree):
    outputs = [n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"]
    active = [n for n in outputs if n.is_active_output]
    return (active or outputs or [None])[0]


TAG = "dgpc_decal"  # custom property of the decal's nodes: "<role>:<UV layer>"


def check_uv_layer(uv_layer: str) -> None:
    """Refuse a UV layer that a decal material cannot read (ValueError): the UV Map
    node keeps fewer bytes of a name than the mesh may. Call before stamping."""
    problem = bl_compat.shader_uv_map_problem(uv_layer)
    if problem:
        raise ValueError(problem)


def check_readable(image, shown: str) -> None:
    """ValueError unless `image` has pixels: Blender "loads" a file that is not an image
    (or a missing one) as a 0 x 0 image, and a decal with it would show nothing. A
    datablock made by that failed load and used by nothing is removed again."""
    if 0 not in tuple(image.size):
        return
    if image.users == 0:
        bpy.data.images.remove(image)
    raise ValueError(f"cannot read image '{shown}': not an image file Blender can open, or its file is missing")


def _decal_node(tree, uv_layer: str, role: str):
    """This layer's decal node of `role`: tagged, or (files from before the tag) named."""
    tag = f"{role}:{uv_layer}"
    return next((n for n in tree.nodes if n.get(TAG) == tag), None) or tree.nodes.get(f"DGPC {uv_layer} {role}")


# Custom properties of what own_materials did to a material, so that it can be undone
# once no decal needs it (decal_material.restore_user_materials).
MADE = "dgpc_made"            # made by the add-on: "SLOT" (with its slot) or "EMPTY_SLOT"
COPY_OF = "dgpc_copy_of"      # a copy of the user's shared material of this name
MADE_NODES = "dgpc_made_nodes"  # the user's material had no nodes; the add-on turned them on


def own_materials(obj, already_own=lambda mat: False) -> list:
    """The object's materials (each once, in slot order), made its own: a slot without
    one gets one; a material shared with other objects, which lack the decal's UV
    map, is copied rather than changed (unless `already_own(mat)`); a material
    without nodes gets them, keeping the look it had."""
    if not obj.material_slots:
        mat = bpy.data.materials.new(f"{obj.name} Base")
        mat[MADE] = "SLOT"  # the slot too: both go once no decal needs them (restore_user_materials)
        obj.data.materials.append(mat)
    materials = []
    for slot in obj.material_slots:
        mat = slot.material
        if mat is None:
            mat = slot.material = bpy.data.materials.new(f"{obj.name} Base")
            mat[MADE] = "EMPTY_SLOT"
        elif mat.users > 1 and not already_own(mat):
            original = mat
            mat = slot.material = mat.copy()
            mat[COPY_OF] = original.name
        colour = tuple(mat.diffuse_color)
        if bpy.app.version < (5, 0, 0) and not mat.use_nodes and mat.node_tree is not None:
            mat.use_nodes = True  # a tree the user turned off: the decal would go into a tree nothing reads
            mat[MADE_NODES] = True
        elif bl_compat.ensure_node_tree(mat):
            mat[MADE_NODES] = True
            principled = next((n for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"), None)
            if principled is not None:
                principled.inputs["Base Color"].default_value = colour
        if mat not in materials:
            materials.append(mat)
    return materials


def add_decal_layer(obj, image, uv_layer: str) -> list:
    """Mix `image` (a bpy.types.Image) over every material of `obj`, read through
    `uv_layer`. A material without nodes gets them; an object without material gets
    one. Re-stamping the same layer reuses its nodes. Returns the materials touched."""
    check_uv_layer(uv_layer)
    touched = []
    for mat in own_materials(obj):
        tree = mat.node_tree
        prefix = f"DGPC {uv_layer} "
        tex = _decal_node(tree, uv_layer, "Image")
        if tex is not None:  # this layer's decal already mixes here: swap the image
            tex.image = image
            touched.append(mat)
            continue
        output = _output_node(tree)
        if output is None:
            output = tree.nodes.new("ShaderNodeOutputMaterial")
        below = output.inputs["Surface"].links[0].from_socket if output.inputs["Surface"].is_linked else None

        uv = tree.nodes.new("ShaderNodeUVMap")
        uv.name = prefix + "UV"  # Blender keeps 63 bytes of a node name: the tag finds it
        uv[TAG] = "UV:" + uv_layer
        uv.uv_map = uv_layer
        tex = tree.nodes.new("ShaderNodeTexImage")
        tex.name = prefix + "Image"
        tex[TAG] = "Image:" + uv_layer
        tex.image = image
        tex.extension = "CLIP"  # transparent outside [0, 1]: the image does not repeat
        decal = tree.nodes.new("ShaderNodeBsdfPrincipled")
        decal.name = prefix + "Shader"
        decal[TAG] = "Shader:" + uv_layer
        mix = tree.nodes.new("ShaderNodeMixShader")
        mix.name = prefix + "Mix"
        mix[TAG] = "Mix:" + uv_layer
        tree.links.new(uv.outputs["UV"], tex.inputs["Vector"])
        tree.links.new(tex.outputs["Color"], decal.inputs["Base Color"])
        tree.links.new(tex.outputs["Alpha"], mix.inputs[0])
        if below is not None:
            tree.links.new(below, mix.inputs[1])
        tree.links.new(decal.outputs[0], mix.inputs[2])
        tree.links.new(mix.outputs[0], output.inputs["Surface"])
        x, y = output.location
        for k, node in enumerate((uv, tex, decal, mix)):
            node.location = (x - 900 + 220 * k, y - 300)
        touched.append(mat)
    return touched
