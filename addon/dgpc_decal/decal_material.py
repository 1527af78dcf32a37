"""One shader node group per decal of the stack, chained over each material of the
object in stacking order (the last decal on top).

Group "DGPC Decal <uid>": UV Map (the decal's layer) -> Mapping (minus its tile's
offset) -> Image Texture (CLIP: transparent outside [0, 1]) -> Principled, mixed
over the group's input shader by the image's alpha times the opacity. The same
nodes as material.py's script set-up, behind one group: easy to find and remove.
Mesh-decal objects get a material of their own (decal_object_material).
"""

import bpy

from . import bl_compat, material

GROUP_PREFIX = "DGPC Decal "
NODE_PREFIX = "DGPC Decal "


def group_name(uid: str) -> str:
    return GROUP_PREFIX + uid


def _new_socket(group, name, in_out):
    if hasattr(group, "interface"):  # Blender 4.0+
        group.interface.new_socket(name=name, in_out=in_out, socket_type="NodeSocketShader")
    elif in_out == "INPUT":
        group.inputs.new("NodeSocketShader", name)
    else:
        group.outputs.new("NodeSocketShader", name)


def ensure_group(decal):
    """The decal's node group, made or updated to its image, layer, tile and opacity."""
    name = group_name(decal.uid)
    group = bpy.data.node_groups.get(name)
    if group is None:
        group = bpy.data.node_groups.new(name, "ShaderNodeTree")
        _new_socket(group, "Shader", "INPUT")
        _new_socket(group, "Shader", "OUTPUT")
        nodes, links = group.nodes, group.links
        gin = nodes.new("NodeGroupInput")
        gout = nodes.new("NodeGroupOutput")
        uv = nodes.new("ShaderNodeUVMap")
        uv.name = "UV"
        mapping = nodes.new("ShaderNodeMapping")
        mapping.name = "Tile"
        mapping.vector_type = "POINT"
        tex = nodes.new("ShaderNodeTexImage")
        tex.name = "Image"
        tex.extension = "CLIP"
        shader = nodes.new("ShaderNodeBsdfPrincipled")
        shader.name = "Shader"
        opacity = nodes.new("ShaderNodeMath")
        opacity.name = "Opacity"
        opacity.operation = "MULTIPLY"
        mix = nodes.new("ShaderNodeMixShader")
        mix.name = "Mix"
        links.new(uv.outputs["UV"], mapping.inputs["Vector"])
        links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
        links.new(tex.outputs["Color"], shader.inputs["Base Color"])
        links.new(tex.outputs["Alpha"], opacity.inputs[0])
        links.new(opacity.outputs[0], mix.inputs[0])
        links.new(gin.outputs[0], mix.inputs[1])
        links.new(shader.outputs[0], mix.inputs[2])
        links.new(mix.outputs[0], gout.inputs[0])
        for k, node in enumerate((gin, uv, mapping, tex, shader, opacity, mix, gout)):
            node.location = (-1200 + 220 * k, 0 if k % 2 else -200)
    nodes = group.nodes
    nodes["UV"].uv_map = decal.uv_layer
    nodes["Tile"].inputs["Location"].default_value = (-float(decal.tile), 0.0, 0.0)
    nodes["Image"].image = decal.image
    update_opacity(decal)
    from . import channels  # normal, roughness, metallic, emission (issue 12)

    channels.build_group_channels(group, decal)
    return group


def show_live(obj) -> None:
    """The stack is edited after a bake: slots showing a baked copy get back the live material
    it was baked from (the stack lives there; a new bake replaces the stale copy)."""
    from . import bake

    if not isinstance(obj, bpy.types.Object):
        return
    for slot in obj.material_slots:
        live = bake.live_material(slot.material)
        if live is not slot.material:
            slot.material = live


def update_opacity(decal):
    show_live(decal.id_data)
    group = bpy.data.node_groups.get(group_name(decal.uid))
    if group is not None:
        group.nodes["Opacity"].inputs[1].default_value = 0.0 if decal.hide else decal.opacity


def _output_node(tree):
    outputs = [n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"]
    active = [n for n in outputs if n.is_active_output]
    return (active or outputs or [None])[0]


def _is_decal_node(node) -> bool:
    return node.bl_idname == "ShaderNodeGroup" and node.name.startswith(NODE_PREFIX)


def own_materials(obj) -> list:
    """The object's materials, made its own (material.own_materials); a shared material
    that already holds decal groups was made this object's for them, and is kept."""
    return material.own_materials(
        obj, already_own=lambda mat: any(_is_decal_node(n) for n in (mat.node_tree.nodes if mat.node_tree else ())))


def _base_socket(tree, output):
    """What the decal chain sits on: the surface input's source below every decal node."""
    link = output.inputs["Surface"].links[0] if output.inputs["Surface"].is_linked else None
    while link is not None and _is_decal_node(link.from_node):
        node = link.from_node
        link = node.inputs[0].links[0] if node.inputs[0].is_linked else None
    return link.from_socket if link is not None else None


def restack(obj, decals) -> None:
    """Chain the layer decals' groups over every material of `obj`, in list order, and
    drop group nodes of decals that are gone or live in mesh-decal objects."""
    from . import channels

    wanted = [d for d in decals if d.kind == "LAYER" and channels.shows(d)]  # no image nor normal: UVs only
    show_live(obj)
    if not wanted and not any(slot.material and slot.material.node_tree and
                              any(_is_decal_node(n) for n in slot.material.node_tree.nodes)
                              for slot in obj.material_slots):
        return
    for mat in own_materials(obj):
        tree = mat.node_tree
        output = _output_node(tree) or tree.nodes.new("ShaderNodeOutputMaterial")
        below = _base_socket(tree, output)
        keep = {NODE_PREFIX + d.uid for d in wanted}
        for node in [n for n in tree.nodes if _is_decal_node(n) and n.name not in keep]:
            tree.nodes.remove(node)
        x, y = output.location
        for k, decal in enumerate(wanted):
            node = tree.nodes.get(NODE_PREFIX + decal.uid)
            if node is None:
                node = tree.nodes.new("ShaderNodeGroup")
                node.name = NODE_PREFIX + decal.uid
            node.node_tree = ensure_group(decal)
            node.label = decal.name
            node.location = (x - 200 * (len(wanted) - k), y - 250)
            for link in list(node.inputs[0].links):
                tree.links.remove(link)
            if below is not None:
                tree.links.new(below, node.inputs[0])
            below = node.outputs[0]
        if below is not None:
            tree.links.new(below, output.inputs["Surface"])
    channels.after_restack(obj, wanted)  # Principled materials take the channels into their inputs
    if not wanted:
        restore_user_materials(obj)


def _uses_nodes(mat) -> bool:
    return bpy.app.version >= (5, 0, 0) or mat.use_nodes  # 5.x: always (reading use_nodes is deprecated)


def _material_state(mat):
    """What a user sees of a material: its settings, nodes, their inputs and links."""
    def value(socket):
        v = getattr(socket, "default_value", None)
        try:
            return tuple(round(float(x), 6) for x in v)
        except TypeError:
            return round(float(v), 6) if isinstance(v, (int, float)) else None
    state = [tuple(round(c, 6) for c in mat.diffuse_color), round(mat.roughness, 6), round(mat.metallic, 6),
             getattr(mat, "blend_method", None), _uses_nodes(mat)]
    tree = mat.node_tree
    if tree is not None and _uses_nodes(mat):
        state.append(sorted((n.name, n.bl_idname, getattr(n, "image", None) and n.image.name,
                             tuple(value(i) for i in n.inputs)) for n in tree.nodes))
        state.append(sorted((l.from_node.name, l.from_socket.identifier, l.to_node.name, l.to_socket.identifier)
                            for l in tree.links))
    return state


def restore_user_materials(obj) -> None:
    """No decal of `obj` shows in its materials any more: undo what own_materials did
    for them, where the user has not changed it since: the user's shared material back
    in place of its copy, a material the add-on made (and its slot) removed, nodes the
    add-on turned on turned off (5.x has no such switch; the tree stays there, unused
    where 3.x/4.x turn it off)."""
    if any(_is_decal_node(n) for slot in obj.material_slots if slot.material and slot.material.node_tree
           for n in slot.material.node_tree.nodes):
        return
    mesh = obj.data
    for index in range(len(obj.material_slots) - 1, -1, -1):
        slot = obj.material_slots[index]
        mat = slot.material
        if mat is None:
            continue
        if mat.get(material.MADE_NODES) and bpy.app.version < (5, 0, 0):
            mat.use_nodes = False
        if material.MADE_NODES in mat:
            del mat[material.MADE_NODES]
        original = bpy.data.materials.get(mat.get(material.COPY_OF, "")) if material.COPY_OF in mat else None
        if original is not None:
            if _material_state(mat) == _material_state(original):
                slot.material = original
                if mat.users == 0:
                    bpy.data.materials.remove(mat)
            continue
        made = mat.get(material.MADE)
        if made in ("SLOT", "EMPTY_SLOT") and mat.users == 1:
            fresh = bpy.data.materials.new("DGPC compare")
            if bl_compat.ensure_node_tree(fresh):
                principled = next((n for n in fresh.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"),
                                  None)
                if principled is not None:
                    principled.inputs["Base Color"].default_value = tuple(fresh.diffuse_color)
            if bpy.app.version < (5, 0, 0):
                fresh.use_nodes = mat.use_nodes  # turned off above, as it was made
            unchanged = _material_state(mat) == _material_state(fresh)
            bpy.data.materials.remove(fresh)
            if unchanged:
                if made == "SLOT" and len(mesh.materials) == 1:
                    mesh.materials.clear()  # (pop() leaves the objects' slot count as it was)
                else:
                    slot.material = None
                bpy.data.materials.remove(mat)
            continue


def remove_group(uid: str) -> None:
    group = bpy.data.node_groups.get(group_name(uid))
    if group is not None:
        bpy.data.node_groups.remove(group)


def decal_object_material(decal, uv_layer: str):
    """The material of a mesh-decal object: the image through its own UVs, transparent
    where the image is (alpha x opacity), over nothing."""
    name = f"DGPC {decal.name}"
    mat = decal.decal_object.data.materials[0] if decal.decal_object and decal.decal_object.data.materials else None
    if mat is None:
        mat = bpy.data.materials.new(name)
        bl_compat.ensure_node_tree(mat)
    tree = mat.node_tree
    for node in list(tree.nodes):
        tree.nodes.remove(node)
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    uv = tree.nodes.new("ShaderNodeUVMap")
    uv.uv_map = uv_layer
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.name = "Image"
    tex.image = decal.image
    tex.extension = "CLIP"
    shader = tree.nodes.new("ShaderNodeBsdfPrincipled")
    clear = tree.nodes.new("ShaderNodeBsdfTransparent")
    opacity = tree.nodes.new("ShaderNodeMath")
    opacity.name = "Opacity"
    opacity.operation = "MULTIPLY"
    opacity.inputs[1].default_value = decal.opacity
    mix = tree.nodes.new("ShaderNodeMixShader")
    links = tree.links
    links.new(uv.outputs["UV"], tex.inputs["Vector"])
    links.new(tex.outputs["Color"], shader.inputs["Base Color"])
    links.new(tex.outputs["Alpha"], opacity.inputs[0])
    links.new(opacity.outputs[0], mix.inputs[0])
    links.new(clear.outputs[0], mix.inputs[1])
    links.new(shader.outputs[0], mix.inputs[2])
    links.new(mix.outputs[0], output.inputs["Surface"])
    for k, node in enumerate((uv, tex, opacity, shader, clear, mix, output)):
        node.location = (-1200 + 200 * k, 0 if k % 2 else -200)
    # EEVEE: see through where the image is transparent (Cycles needs nothing).
    if hasattr(mat, "surface_render_method"):  # Blender 4.2+
        mat.surface_render_method = "DITHERED"
    elif hasattr(mat, "blend_method"):
        mat.blend_method = "HASHED"
    if hasattr(mat, "shadow_method"):
        mat.shadow_method = "NONE"
    from . import channels  # normal, roughness, metallic, emission on the object's own UVs (issue 12)

    channels.object_material_channels(mat, decal, uv_layer)
    return mat
