"""Material channels of a decal beyond colour and alpha: a tangent-space normal map,
roughness, metallic and emission (each optional: an image, or a constant).

The decal's node group (decal_material.ensure_group) gets one input and one output
per channel besides its Shader pair:

    Base Color, Roughness, Metallic, Emission (colours and factors): out = in + f (decal - in)
    Normal: out = normalize(in + f (decal - in)), the decal's normal from a Normal Map
            node on the decal's own UVs (MikkTSpace tangents from them)

with f = mask x opacity, 0 outside the decal, so every channel passes through there.
The mask (mask_image) is the alpha of the decal's colour image; a decal without one takes
the alpha of its normal map, else of its roughness, metallic or emission image (the
first of them given, in that order), else (constants only) its rectangle itself: 1 where
its UVs lie in [0, 1]^2, the clip of the colour path. Such decals leave the colour alone.

A material whose surface output is a Principled BSDF gets the groups chained into that
BSDF's inputs (after_restack), colour decals too; its shader input is then left alone.
For any other material the group's Shader path (a Mix Shader over the material's shader)
carries the decal, with its channels on the decal's own Principled BSDF, and
material_warnings() names the channels that material cannot take into its own inputs.
"""

import bpy
from bpy.props import BoolProperty, FloatProperty, FloatVectorProperty, PointerProperty

from . import bl_compat, material

CHANNELS = ("COLOR", "NORMAL", "ROUGHNESS", "METALLIC", "EMISSION")
# Group socket name, socket type, Principled input (None: per version, see principled_input).
SOCKETS = (("Base Color", "NodeSocketColor"), ("Roughness", "NodeSocketFloat"), ("Metallic", "NodeSocketFloat"),
           ("Emission", "NodeSocketColor"), ("Normal", "NodeSocketVector"))
CHANNEL_OF_SOCKET = {"Base Color": "COLOR", "Roughness": "ROUGHNESS", "Metallic": "METALLIC",
                     "Emission": "EMISSION", "Normal": "NORMAL"}
PREFIX = "DGPC Ch "          # channel nodes inside a decal group
BASE_PREFIX = "DGPC Base "   # reroutes in a material keeping a Principled input's own source


def principled_input(name: str) -> str:
    """The Principled BSDF input of a group channel socket in the running Blender."""
    if name == "Emission":
        return bl_compat.PRINCIPLED_EMISSION
    return name


def _changed(self, context):
    """A channel edited in the panel: rebuild the stack's groups and chains."""
    from . import decal_material

    obj = self.id_data
    if self.kind == "LAYER" and not self.uv_layer:
        return  # a record being made: the stamp chains it once it is placed
    if isinstance(obj, bpy.types.Object) and obj.type == "MESH" and self.kind == "LAYER":
        decal_material.restack(obj, obj.dgpc.decals)
    elif self.kind == "OBJECT" and self.decal_object is not None and self.decal_object.data.materials:
        object_material_channels(self.decal_object.data.materials[0], self, "UVMap")


class ChannelProperties:
    """The channel fields of a decal record (inherited by stack_props.DGPC_Decal)."""

    normal_image: PointerProperty(name="Normal Map", type=bpy.types.Image, update=_changed,
                                  description="Tangent-space normal map (OpenGL convention, +Y up)")
    normal_strength: FloatProperty(name="Normal Strength", default=1.0, update=_changed, min=0.0, soft_max=4.0)
    use_roughness: BoolProperty(name="Roughness", default=False, update=_changed, description="The decal sets the roughness")
    roughness: FloatProperty(name="Roughness Value", default=0.5, update=_changed, min=0.0, max=1.0, subtype="FACTOR")
    roughness_image: PointerProperty(name="Roughness Map", type=bpy.types.Image, update=_changed,
                                     description="Roughness image (its red channel); none: the constant")
    use_metallic: BoolProperty(name="Metallic", default=False, update=_changed, description="The decal sets the metallic")
    metallic: FloatProperty(name="Metallic Value", default=1.0, update=_changed, min=0.0, max=1.0, subtype="FACTOR")
    metallic_image: PointerProperty(name="Metallic Map", type=bpy.types.Image, update=_changed,
                                    description="Metallic image (its red channel); none: the constant")
    use_emission: BoolProperty(name="Emission", default=False, update=_changed, description="The decal emits light")
    emission_color: FloatVectorProperty(name="Emission Color", size=3, update=_changed, subtype="COLOR", default=(1.0, 1.0, 1.0),
                                        min=0.0, soft_max=1.0)
    emission_image: PointerProperty(name="Emission Map", type=bpy.types.Image, update=_changed,
                                    description="Emission image; none: the constant colour")
    emission_strength: FloatProperty(name="Emission Strength", default=1.0, update=_changed, min=0.0, soft_max=10.0)


CHANNEL_FIELDS = tuple(ChannelProperties.__annotations__)


def active_channels(decal) -> list:
    """The channels the decal carries, in CHANNELS order."""
    out = ["COLOR"] if decal.image is not None else []
    if decal.normal_image is not None:
        out.append("NORMAL")
    if decal.use_roughness or decal.roughness_image is not None:
        out.append("ROUGHNESS")
    if decal.use_metallic or decal.metallic_image is not None:
        out.append("METALLIC")
    if decal.use_emission or decal.emission_image is not None:
        out.append("EMISSION")
    return out


def shows(decal) -> bool:
    """Whether a layer decal shows in the material: it carries a channel (a colour image, a
    normal map, a roughness, metallic or emission). Others are UVs only."""
    return bool(active_channels(decal))


# The images whose alpha may be a decal's mask, in order: the first one given is.
MASK_FIELDS = ("image", "normal_image", "roughness_image", "metallic_image", "emission_image")


def mask_image(decal):
    """The image whose alpha (CLIP: 0 outside the decal) is the decal's mask, and whose shape
    (aspect) is the decal's: its colour image, else its normal map, else its roughness,
    metallic or emission image, the first given; None (a decal of constants): the mask is
    the decal's rectangle, square unless its aspect says otherwise. `decal`: a record, or
    a dict of its fields (the stamp's settings)."""
    get = decal.get if isinstance(decal, dict) else (lambda key: getattr(decal, key, None))
    return next((get(key) for key in MASK_FIELDS if get(key) is not None), None)


# === Sockets and nodes


def _sockets(group, in_out):
    if hasattr(group, "interface"):  # 4.0+
        return {item.name for item in group.interface.items_tree
                if getattr(item, "item_type", "") == "SOCKET" and item.in_out == in_out}
    return set((group.inputs if in_out == "INPUT" else group.outputs).keys())


def _ensure_sockets(group):
    for in_out in ("INPUT", "OUTPUT"):
        have = _sockets(group, in_out)
        for name, kind in SOCKETS:
            if name in have:
                continue
            if hasattr(group, "interface"):
                group.interface.new_socket(name=name, in_out=in_out, socket_type=kind)
            elif in_out == "INPUT":
                group.inputs.new(kind, name)
            else:
                group.outputs.new(kind, name)


def _by_id(sockets, identifier):
    return next(s for s in sockets if s.identifier == identifier)


def _mix(nodes, links, factor, a, b, colour: bool, label: str):
    """a + factor (b - a), for colours or floats (ShaderNodeMix, 3.4+)."""
    node = nodes.new("ShaderNodeMix")
    node.name = PREFIX + label
    node.data_type = "RGBA" if colour else "FLOAT"
    kind = "Color" if colour else "Float"
    links.new(factor, _by_id(node.inputs, "Factor_Float"))
    inputs = (_by_id(node.inputs, f"A_{kind}"), _by_id(node.inputs, f"B_{kind}"))
    for socket, value in zip(inputs, (a, b)):
        if hasattr(value, "is_linked") or hasattr(value, "links"):
            links.new(value, socket)
        else:
            socket.default_value = value
    return _by_id(node.outputs, f"Result_{kind}")


def _texture(nodes, links, uv, image, label, data: bool):
    tex = nodes.new("ShaderNodeTexImage")
    tex.name = PREFIX + label
    tex.image = image
    tex.extension = "CLIP"
    # Data images read as Non-Color; only a file-backed image is switched (switching a generated
    # or painted one would reload it and lose its pixels).
    if (data and image is not None and image.colorspace_settings.name != "Non-Color" and image.source == "FILE"
            and not image.is_dirty):
        try:
            image.colorspace_settings.name = "Non-Color"
        except TypeError:  # a colour management without it: keep the image's own
            pass
    links.new(uv, tex.inputs["Vector"])
    return tex


def _rectangle(nodes, links, uv):
    """1 where the decal's UVs lie in [0, 1]^2 (max(|u - 1/2|, |v - 1/2|) < 1/2), else 0: the
    mask of a decal of constants, the region where the colour path's CLIP shows an image."""
    centred = nodes.new("ShaderNodeVectorMath")
    centred.name, centred.operation = PREFIX + "Rect Centre", "SUBTRACT"
    links.new(uv, centred.inputs[0])
    centred.inputs[1].default_value = (0.5, 0.5, 0.0)
    absolute = nodes.new("ShaderNodeVectorMath")
    absolute.name, absolute.operation = PREFIX + "Rect Abs", "ABSOLUTE"
    links.new(centred.outputs["Vector"], absolute.inputs[0])
    xyz = nodes.new("ShaderNodeSeparateXYZ")
    xyz.name = PREFIX + "Rect XYZ"
    links.new(absolute.outputs["Vector"], xyz.inputs[0])
    longest = nodes.new("ShaderNodeMath")
    longest.name, longest.operation = PREFIX + "Rect Max", "MAXIMUM"
    links.new(xyz.outputs["X"], longest.inputs[0])
    links.new(xyz.outputs["Y"], longest.inputs[1])
    inside = nodes.new("ShaderNodeMath")
    inside.name, inside.operation = PREFIX + "Rect Inside", "LESS_THAN"
    links.new(longest.outputs[0], inside.inputs[0])
    inside.inputs[1].default_value = 0.5
    return inside.outputs[0]


def build_group_channels(group, decal) -> None:
    """(Re)build the channel nodes of a decal's group: called by ensure_group."""
    _ensure_sockets(group)
    nodes, links = group.nodes, group.links
    for node in [n for n in nodes if n.name.startswith(PREFIX)]:
        nodes.remove(node)
    gin = next(n for n in nodes if n.bl_idname == "NodeGroupInput")
    gout = next(n for n in nodes if n.bl_idname == "NodeGroupOutput")
    factor = nodes["Opacity"].outputs[0]            # alpha x opacity
    uv = nodes["Tile"].outputs["Vector"]            # the decal's UVs in [0, 1]
    shader = nodes["Shader"]                        # the decal's own Principled (Shader path)
    colour = nodes["Image"].outputs["Color"]
    normal_tex = _texture(nodes, links, uv, decal.normal_image, "Normal", True) if decal.normal_image else None
    textures = {"normal_image": normal_tex}  # field -> its texture node (the mask may be one's alpha)
    if decal.image is not None:
        links.new(_mix(nodes, links, factor, gin.outputs["Base Color"], colour, True, "Color Mix"),
                  gout.inputs["Base Color"])
        links.new(nodes["Image"].outputs["Alpha"], nodes["Opacity"].inputs[0])
        links.new(nodes["Mix"].outputs[0], gout.inputs[0])
    else:
        # No colour image (a normal, roughness, metallic or emission decal): the colour passes
        # through, the mask is set below (mask_image's alpha, or the rectangle), and the shader
        # path is the material's own shader (a non-Principled material cannot take the channels).
        links.new(gin.outputs["Base Color"], gout.inputs["Base Color"])
        links.new(gin.outputs[0], gout.inputs[0])
    for name, use, value, image in (("Roughness", decal.use_roughness, decal.roughness, decal.roughness_image),
                                    ("Metallic", decal.use_metallic, decal.metallic, decal.metallic_image)):
        if not use and image is None:
            links.new(gin.outputs[name], gout.inputs[name])
            continue
        if image is not None:
            textures[name.lower() + "_image"] = _texture(nodes, links, uv, image, name, True)
        source = textures[name.lower() + "_image"].outputs["Color"] if image is not None else value
        mixed = _mix(nodes, links, factor, gin.outputs[name], source, False, name + " Mix")
        links.new(mixed, gout.inputs[name])
        if image is not None:
            links.new(source, shader.inputs[name])
        else:
            shader.inputs[name].default_value = value
    if decal.use_emission or decal.emission_image is not None:
        strength = nodes.new("ShaderNodeMix")
        strength.name = PREFIX + "Emission Strength"
        strength.data_type = "RGBA"
        strength.blend_type = "MULTIPLY"
        _by_id(strength.inputs, "Factor_Float").default_value = 1.0
        a = _by_id(strength.inputs, "A_Color")
        if decal.emission_image is not None:
            textures["emission_image"] = _texture(nodes, links, uv, decal.emission_image, "Emission", False)
            links.new(textures["emission_image"].outputs["Color"], a)
        else:
            a.default_value = (*decal.emission_color, 1.0)
        s = decal.emission_strength
        _by_id(strength.inputs, "B_Color").default_value = (s, s, s, 1.0)
        emitted = _by_id(strength.outputs, "Result_Color")
        links.new(_mix(nodes, links, factor, gin.outputs["Emission"], emitted, True, "Emission Mix"),
                  gout.inputs["Emission"])
        links.new(emitted, shader.inputs[bl_compat.PRINCIPLED_EMISSION])
        shader.inputs["Emission Strength"].default_value = 1.0
    else:
        links.new(gin.outputs["Emission"], gout.inputs["Emission"])
    if normal_tex is not None:
        tex = normal_tex
        normal_map = nodes.new("ShaderNodeNormalMap")
        normal_map.name = PREFIX + "Normal Map"
        normal_map.space = "TANGENT"
        normal_map.uv_map = decal.uv_layer  # tangents from the decal's own UVs
        normal_map.inputs["Strength"].default_value = decal.normal_strength
        links.new(tex.outputs["Color"], normal_map.inputs["Color"])
        links.new(normal_map.outputs["Normal"], shader.inputs["Normal"])
        # Blend with the surface's normal by f, then normalise: outside the decal f = 0.
        diff = nodes.new("ShaderNodeVectorMath")
        diff.name, diff.operation = PREFIX + "Normal Diff", "SUBTRACT"
        scale = nodes.new("ShaderNodeVectorMath")
        scale.name, scale.operation = PREFIX + "Normal Scale", "SCALE"
        add = nodes.new("ShaderNodeVectorMath")
        add.name, add.operation = PREFIX + "Normal Add", "ADD"
        norm = nodes.new("ShaderNodeVectorMath")
        norm.name, norm.operation = PREFIX + "Normal Normalize", "NORMALIZE"
        links.new(normal_map.outputs["Normal"], diff.inputs[0])
        links.new(gin.outputs["Normal"], diff.inputs[1])
        links.new(diff.outputs["Vector"], scale.inputs[0])
        links.new(factor, scale.inputs["Scale"])
        links.new(gin.outputs["Normal"], add.inputs[0])
        links.new(scale.outputs["Vector"], add.inputs[1])
        links.new(add.outputs["Vector"], norm.inputs[0])
        links.new(norm.outputs["Vector"], gout.inputs["Normal"])
    else:
        links.new(gin.outputs["Normal"], gout.inputs["Normal"])
    if decal.image is None:
        field = next((key for key in MASK_FIELDS if getattr(decal, key, None) is not None), None)
        mask = textures[field].outputs["Alpha"] if field is not None else _rectangle(nodes, links, uv)
        links.new(mask, nodes["Opacity"].inputs[0])
    for k, node in enumerate(n for n in nodes if n.name.startswith(PREFIX)):
        node.location = (-600 + 200 * (k % 4), -500 - 220 * (k // 4))


def object_material_channels(mat, decal, uv_layer: str) -> None:
    """A mesh-decal object's material (decal_material.decal_object_material): the channels
    straight into its own Principled BSDF, through the object's own UVs (the mask is its
    Mix Shader over transparency: without a colour image, mask_image's alpha or the
    rectangle). Such an object cannot pass the surface's colour through: its colour shows
    its BSDF's own; the bake takes from it only the channels it carries."""
    tree = mat.node_tree
    nodes, links = tree.nodes, tree.links
    for node in [n for n in nodes if n.name.startswith(PREFIX)]:
        nodes.remove(node)
    uv_node = next((n for n in nodes if n.bl_idname == "ShaderNodeUVMap"), None)
    shader = next((n for n in nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"), None)
    if uv_node is None or shader is None:
        return
    uv = uv_node.outputs["UV"]
    opacity = nodes.get("Opacity")
    if decal.image is None and opacity is not None:
        # No colour image: the mask is the alpha of mask_image (an own texture node of it), else
        # the rectangle of the object's UVs in [0, 1]^2, as for a layer decal.
        image = mask_image(decal)
        mask = (_texture(nodes, links, uv, image, "Mask", image is not decal.emission_image).outputs["Alpha"]
                if image is not None else _rectangle(nodes, links, uv))
        links.new(mask, opacity.inputs[0])
    for name, use, value, image in (("Roughness", decal.use_roughness, decal.roughness, decal.roughness_image),
                                    ("Metallic", decal.use_metallic, decal.metallic, decal.metallic_image)):
        if image is not None:
            links.new(_texture(nodes, links, uv, image, name, True).outputs["Color"], shader.inputs[name])
        elif use:
            shader.inputs[name].default_value = value
    if decal.use_emission or decal.emission_image is not None:
        socket = shader.inputs[bl_compat.PRINCIPLED_EMISSION]
        if decal.emission_image is not None:
            links.new(_texture(nodes, links, uv, decal.emission_image, "Emission", False).outputs["Color"], socket)
        else:
            socket.default_value = (*decal.emission_color, 1.0)
        shader.inputs["Emission Strength"].default_value = decal.emission_strength
    if decal.normal_image is not None:
        tex = _texture(nodes, links, uv, decal.normal_image, "Normal", True)
        normal_map = nodes.new("ShaderNodeNormalMap")
        normal_map.name = PREFIX + "Normal Map"
        normal_map.uv_map = uv_layer  # the mesh-decal object's own UVs: its tangents
        normal_map.inputs["Strength"].default_value = decal.normal_strength
        links.new(tex.outputs["Color"], normal_map.inputs["Color"])
        links.new(normal_map.outputs["Normal"], shader.inputs["Normal"])


# === Materials


def _principled_below(tree, output):
    """The Principled BSDF that the material's surface output rests on, below the decal
    chain, or None (another shader, or nothing)."""
    from . import decal_material

    socket = decal_material._base_socket(tree, output)
    node = socket.node if socket is not None else None
    return node if node is not None and node.bl_idname == "ShaderNodeBsdfPrincipled" else None


def _base_source(tree, principled, name):
    """The socket that feeds Principled input `name` below every decal: a reroute
    'DGPC Base <name>' made the first time (it keeps the material's own link), or
    None where the input was not linked."""
    reroute = tree.nodes.get(BASE_PREFIX + name)
    if reroute is not None:
        return reroute.outputs[0]
    socket = principled.inputs[principled_input(name)]
    if not socket.is_linked:
        return None
    source = socket.links[0].from_socket
    if source.node.bl_idname == "ShaderNodeGroup" and source.node.name.startswith("DGPC Decal "):
        return None  # left by an earlier chain without a reroute: the input had no link of its own
    reroute = tree.nodes.new("NodeReroute")
    reroute.name = reroute.label = BASE_PREFIX + name
    reroute.location = (principled.location[0] - 250, principled.location[1])
    tree.links.new(source, reroute.inputs[0])
    return reroute.outputs[0]


def after_restack(obj, wanted) -> None:
    """Chain the decals' channel sockets into each Principled-output material's BSDF
    inputs, in stacking order; in such a material the Principled feeds the surface
    directly. Called at the end of decal_material.restack."""
    from . import decal_material

    for slot in obj.material_slots:
        mat = slot.material
        tree = mat.node_tree if mat is not None else None
        if tree is None:
            continue
        output = decal_material._output_node(tree)
        if output is None:
            continue
        principled = _principled_below(tree, output)
        if principled is None:
            continue
        # Every decal, colour ones too, mixes into the BSDF's inputs (by its mask, in its group).
        chain = [tree.nodes.get(decal_material.NODE_PREFIX + d.uid) for d in wanted]
        chain = [n for n in chain if n is not None]
        emits = bool(chain) and any("EMISSION" in active_channels(d) for d in wanted)
        for name, _ in SOCKETS:
            target = principled.inputs[principled_input(name)]
            base = _base_source(tree, principled, name)
            if not chain and base is not None and base.node.bl_idname == "NodeReroute":
                # No decal left: the material's own source, past the reroute that kept it.
                links_in = base.node.inputs[0].links
                base = links_in[0].from_socket if links_in else None
            if name == "Normal" and base is None and chain:
                geometry = tree.nodes.get(BASE_PREFIX + "Normal Geometry") or tree.nodes.new("ShaderNodeNewGeometry")
                geometry.name = geometry.label = BASE_PREFIX + "Normal Geometry"
                base = geometry.outputs["Normal"]
            if name == "Emission" and emits and not principled.inputs["Emission Strength"].is_linked:
                # The chain carries colour x strength; the BSDF's strength becomes 1 (only once a
                # decal emits: a stack without emission leaves the material's values alone).
                strength = principled.inputs["Emission Strength"].default_value
                if strength != 1.0 and base is None:
                    colour = list(target.default_value)
                    target.default_value = (*[c * strength for c in colour[:3]], 1.0)
                    principled.inputs["Emission Strength"].default_value = 1.0
            below = base
            for node in chain:
                socket = node.inputs[name]
                for link in list(socket.links):
                    tree.links.remove(link)
                if below is not None:
                    tree.links.new(below, socket)
                else:
                    value = target.default_value
                    socket.default_value = tuple(value)[:len(socket.default_value)] if hasattr(
                        socket.default_value, "__len__") else value
                below = node.outputs[name]
            for link in list(target.links):
                tree.links.remove(link)
            if below is not None:
                tree.links.new(below, target)
            if not chain:  # no decal left: the material's own link, and no helper nodes
                for helper in (BASE_PREFIX + name, BASE_PREFIX + "Normal Geometry" if name == "Normal" else None):
                    node = tree.nodes.get(helper) if helper else None
                    if node is not None:
                        tree.nodes.remove(node)
        if chain:  # the decals are in the BSDF's inputs: the Principled feeds the surface itself,
            # and the groups' shader path stays unlinked (it would make a cycle through the BSDF).
            for node in chain:
                for link in list(node.inputs[0].links):
                    tree.links.remove(link)
            tree.links.new(principled.outputs[0], output.inputs["Surface"])


def material_warnings(obj) -> list:
    """Which channels each of the object's materials cannot take into its own inputs
    (its surface is not a Principled BSDF): the decal's shader replaces it there."""
    from . import decal_material

    decals = [d for d in obj.dgpc.decals if d.kind == "LAYER" and shows(d)]
    extra = sorted({c for d in decals for c in active_channels(d)} - {"COLOR"}, key=CHANNELS.index)
    hidden = [d.name for d in decals if d.image is None]
    out = []
    for slot in obj.material_slots:
        mat = slot.material
        tree = mat.node_tree if mat is not None else None
        output = decal_material._output_node(tree) if tree is not None else None
        if output is None or not decals:
            continue
        if extra and _principled_below(tree, output) is None:
            names = ", ".join(c.lower() for c in extra)
            also = (f" (decals without a colour image do not show on it: {', '.join(hidden)})"
                    if hidden else "")
            out.append(f"material '{mat.name}' has no Principled BSDF surface: it cannot take the decals' "
                       f"{names} into its inputs; the decals' own shaders mix over it instead{also}")
    return out


# === Operator side


class ChannelOperatorProperties:
    """The stamp operator's channel settings (images by name in bpy.data.images)."""

    normal_image: bpy.props.StringProperty(name="Normal Map", description="Name of a tangent-space normal map image")
    normal_strength: FloatProperty(name="Normal Strength", default=1.0, min=0.0, soft_max=4.0)
    use_roughness: BoolProperty(name="Roughness", default=False)
    roughness: FloatProperty(name="Roughness Value", default=0.5, min=0.0, max=1.0, subtype="FACTOR")
    roughness_image: bpy.props.StringProperty(name="Roughness Map", description="Name of a roughness image")
    use_metallic: BoolProperty(name="Metallic", default=False)
    metallic: FloatProperty(name="Metallic Value", default=1.0, min=0.0, max=1.0, subtype="FACTOR")
    metallic_image: bpy.props.StringProperty(name="Metallic Map", description="Name of a metallic image")
    use_emission: BoolProperty(name="Emission", default=False)
    emission_color: FloatVectorProperty(name="Emission Color", size=3, subtype="COLOR", default=(1.0, 1.0, 1.0),
                                        min=0.0, soft_max=1.0)
    emission_image: bpy.props.StringProperty(name="Emission Map", description="Name of an emission image")
    emission_strength: FloatProperty(name="Emission Strength", default=1.0, min=0.0, soft_max=10.0)


def operator_settings(op) -> dict:
    """The record fields from the operator's channel properties; ValueError names a
    missing image."""
    out = {}
    for key in CHANNEL_FIELDS:
        value = getattr(op, key)
        default = getattr(ChannelOperatorProperties.__annotations__[key], "keywords", {}).get("default", "")
        if (tuple(value) if hasattr(value, "__len__") and not isinstance(value, str) else value) == default:
            continue  # as a new record has it: no update (each one re-chains the stack)
        if key.endswith("_image"):
            if value:
                image = bpy.data.images.get(value)
                if image is None:
                    raise ValueError(f"{key}: there is no image named '{value}' in this file")
                material.check_readable(image, value)
                value = image
            else:
                value = None
        elif hasattr(value, "__len__"):
            value = tuple(value)
        out[key] = value
    return out


class DGPC_PT_channels(bpy.types.Panel):
    """The active decal's channels, and the bake of the stack."""

    bl_label = "Channels and Bake"
    bl_idname = "DGPC_PT_channels"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "DGPC"
    bl_parent_id = "DGPC_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def draw(self, context):
        obj = context.active_object
        stack = obj.dgpc
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        if 0 <= stack.active_index < len(stack.decals):
            decal = stack.decals[stack.active_index]
            col = layout.column()
            if decal.image is None:
                mask = mask_image(decal)
                col.label(text=f"No colour image: masked by the alpha of '{mask.name}'" if mask is not None else
                          "No colour image: masked by the decal's rectangle" if shows(decal) else
                          "No image: give it a channel below (normal, roughness, metallic, emission)", icon="INFO")
            col.template_ID(decal, "normal_image", open="image.open")
            col.prop(decal, "normal_strength", text="Strength")
            for key in ("roughness", "metallic"):
                row = col.row(heading=key.title())
                row.prop(decal, f"use_{key}", text="")
                sub = row.row()
                sub.active = getattr(decal, f"use_{key}")
                sub.prop(decal, key, text="")
                col.template_ID(decal, f"{key}_image", open="image.open")
            row = col.row(heading="Emission")
            row.prop(decal, "use_emission", text="")
            row.prop(decal, "emission_color", text="")
            col.prop(decal, "emission_strength", text="Strength")
            col.template_ID(decal, "emission_image", open="image.open")
        layout.operator("dgpc.bake_decals", icon="RENDER_STILL")


PANELS = (DGPC_PT_channels,)
