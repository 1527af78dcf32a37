"""Bake the object's visible decal stack into new images on a target UV map (Cycles,
CPU), and give the object a copy of its material that reads them (glTF-ready).

Per channel the object's materials are copied, each copy's shaders routed to an
Emission shader of that channel's value (Cycles has no metallic pass, and an
emission bake is lighting-free and exact), and Cycles bakes EMIT into the channel's
image through the target UV map. The normal channel is Cycles' NORMAL bake in the
tangent space of the target UV map. The copies are removed afterwards; the user's
materials and image files are never changed (the originals get a fake user, so
they are kept in the file).
"""

from __future__ import annotations

import os
import time

import bpy
import numpy as np

from . import bake_logic, bl_compat, decal_logic
from . import channels as channel_fields

# Samples per texel. One is Cycles' texel centre, exactly (no jitter, no noise): every channel
# is the value there, as an emission of a constant needs. More are jittered over the texel and
# averaged: anti-aliased decal edges, for a little noise along them.
SAMPLES = 1
SHADER_SKIP = {"ShaderNodeMixShader", "ShaderNodeAddShader", "ShaderNodeGroup", "NodeReroute",
               "ShaderNodeOutputMaterial", "NodeGroupInput", "NodeGroupOutput"}


# === Checks


def target_uv_name(obj, uv_map: str) -> str:
    mesh = obj.data
    if uv_map:
        if mesh.uv_layers.get(uv_map) is None:
            names = ", ".join(f"'{l.name}'" for l in mesh.uv_layers) or "none"
            raise ValueError(f"'{obj.name}' has no UV map '{uv_map}' (it has {names})")
        name = uv_map
    else:
        render = [l for l in mesh.uv_layers if l.active_render]
        if not render:
            raise ValueError(f"'{obj.name}' has no UV map to bake into: unwrap it first (the bake needs the "
                             "asset's own UVs)")
        name = render[0].name
    decal_layers = {d.uv_layer for d in obj.dgpc.decals if d.kind == "LAYER"}
    if name in decal_layers or decal_logic.is_addon_layer(name):
        raise ValueError(f"UV map '{name}' holds decals: choose the asset's own UV map to bake into "
                         "(set it as the render UV map, or name it in UV Map)")
    return name


def _faces_under_object(obj, src) -> np.ndarray:
    """Faces of `obj` under a mesh-decal object: those nearest to its face centres (the object
    is a copy of the decal's faces, lifted off the surface a little)."""
    to_local = obj.matrix_world.inverted_safe() @ src.matrix_world
    faces = set()
    for poly in src.data.polygons:
        hit, _, _, face = obj.closest_point_on_mesh(to_local @ poly.center)
        if hit and face >= 0:
            faces.add(face)
    return np.array(sorted(faces), dtype=np.int64)


def decal_faces(obj) -> np.ndarray:
    """Faces under a visible decal: a layer decal's (any corner on its UVs) and a mesh-decal
    object's (the faces beneath it)."""
    from . import stack

    mesh = obj.data
    offsets = np.empty(len(mesh.polygons) + 1, dtype=np.int64)
    starts = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    offsets[:-1], offsets[-1] = starts, len(mesh.loops)
    under = np.zeros(len(mesh.polygons), dtype=bool)
    for d in obj.dgpc.decals:
        if d.kind != "LAYER" or d.hide or d.opacity <= 0 or mesh.uv_layers.get(d.uv_layer) is None:
            continue
        uv = stack.read_uv(mesh, d.uv_layer)
        if d.user_layer:
            under |= stack.occupied_faces(uv, offsets)
        else:
            under |= stack._decal_faces_on_layer(uv, offsets, d)
    for d in object_decals(obj):
        under[_faces_under_object(obj, d.decal_object)] = True
    return under, offsets


def check_uv(obj, uv_name: str, size: int) -> bake_logic.UVCheck:
    from . import stack

    under, offsets = decal_faces(obj)
    mesh = obj.data
    uv = stack.read_uv(mesh, uv_name)
    # The faces as Cycles rasterises them: Blender's own triangles (a concave n-gon's fan would
    # reach over its neighbours, and a stacked decal would be reported where there is none).
    mesh.calc_loop_triangles()
    n = len(mesh.loop_triangles)
    corners = np.empty(3 * n, dtype=np.int32)
    faces = np.empty(n, dtype=np.int32)
    mesh.loop_triangles.foreach_get("loops", corners)
    mesh.loop_triangles.foreach_get("polygon_index", faces)
    return bake_logic.check_target_uv(uv, offsets, under, size, uv_name, triangles=(corners, faces))


# === Emission routing


def _value_source(node, channel):
    """(socket or None, default value) of the channel on a shader node."""
    inputs = node.inputs
    name = {"COLOR": "Base Color", "ROUGHNESS": "Roughness", "METALLIC": "Metallic",
            "EMISSION": bl_compat.PRINCIPLED_EMISSION}[channel]
    if node.bl_idname != "ShaderNodeBsdfPrincipled":
        if channel == "COLOR":
            name = "Color"
        elif channel == "EMISSION" and node.bl_idname == "ShaderNodeEmission":
            name = "Color"
    socket = inputs.get(name)
    if socket is None:
        return None, (0.5 if channel == "ROUGHNESS" else 0.0)
    return socket, socket.default_value


def _route_tree(tree, channel, made):
    """Replace every BSDF-like node of `tree` (a copy) by an Emission of its channel value;
    groups are copied (into `made`) and routed too."""
    nodes, links = tree.nodes, tree.links
    for node in list(nodes):
        if node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None:
            copy = node.node_tree.copy()
            made.append(copy)
            _route_tree(copy, channel, made)
            node.node_tree = copy
            continue
        if node.bl_idname in SHADER_SKIP or not any(o.type == "SHADER" for o in node.outputs):
            continue
        emit = nodes.new("ShaderNodeEmission")
        emit.location = node.location
        socket, value = _value_source(node, channel)
        strength = 1.0
        if channel == "EMISSION" and node.bl_idname in ("ShaderNodeBsdfPrincipled", "ShaderNodeEmission"):
            s = node.inputs.get("Emission Strength") or node.inputs.get("Strength")
            strength = s.default_value if s is not None and not s.is_linked else 1.0
        elif channel == "EMISSION" or socket is None and channel != "ROUGHNESS":
            socket, value = None, 0.0
        if socket is not None and socket.is_linked:
            links.new(socket.links[0].from_socket, emit.inputs["Color"])
        else:
            v = value if hasattr(value, "__len__") else (value, value, value, 1.0)
            emit.inputs["Color"].default_value = tuple(v)[:3] + (1.0,)
        emit.inputs["Strength"].default_value = strength
        out = next(o for o in node.outputs if o.type == "SHADER")
        for link in list(out.links):
            links.new(emit.outputs[0], link.to_socket)
        nodes.remove(node)
    for node in nodes:  # a displacement would move the surface the bake samples
        if node.bl_idname == "ShaderNodeOutputMaterial":
            for link in list(node.inputs["Displacement"].links):
                links.remove(link)


def _bake_materials(obj, channel, image, made):
    """Copies of the object's materials for the channel's bake, each with the target
    image node active. Returns the copies in slot order."""
    copies = []
    for slot in obj.material_slots:
        source = slot.material
        mat = source.copy() if source is not None else bpy.data.materials.new("DGPC bake")
        made.append(mat)
        bl_compat.ensure_node_tree(mat)
        tree = mat.node_tree
        if channel != "NORMAL":
            _route_tree(tree, channel, made)
        tex = tree.nodes.new("ShaderNodeTexImage")
        tex.image = image
        for n in tree.nodes:
            n.select = False
        tex.select = True
        tree.nodes.active = tex
        copies.append(mat)
    return copies


# === Mesh-decal objects: Cycles' selected-to-active bake onto the target, composited by mask


def _surface_mix(tree):
    """(output node, the Mix Shader the surface rests on or None) of a mesh-decal material:
    decal_material.decal_object_material mixes its Principled over Transparent by alpha x opacity."""
    from . import decal_material

    output = decal_material._output_node(tree)
    if output is None or not output.inputs["Surface"].is_linked:
        return output, None
    node = output.inputs["Surface"].links[0].from_node
    return output, node if node.bl_idname == "ShaderNodeMixShader" else None


def _object_bake_material(source, channel, made):
    """A copy of a mesh-decal object's material for one bake: 'MASK' emits its alpha x
    opacity; a channel emits that channel of its shader with the mask left out (NORMAL: the
    shader itself, for Cycles' NORMAL pass)."""
    mat = source.copy() if source is not None else bpy.data.materials.new("DGPC bake decal")
    made.append(mat)
    bl_compat.ensure_node_tree(mat)
    tree = mat.node_tree
    output, mix = _surface_mix(tree)
    if output is None:
        output = tree.nodes.new("ShaderNodeOutputMaterial")
    if channel == "MASK":
        emit = tree.nodes.new("ShaderNodeEmission")
        if mix is not None and mix.inputs[0].is_linked:
            tree.links.new(mix.inputs[0].links[0].from_socket, emit.inputs["Color"])
        else:
            factor = mix.inputs[0].default_value if mix is not None else 1.0
            emit.inputs["Color"].default_value = (factor, factor, factor, 1.0)
        tree.links.new(emit.outputs[0], output.inputs["Surface"])
        return mat
    if mix is not None and mix.inputs[2].is_linked:
        tree.links.new(mix.inputs[2].links[0].from_socket, output.inputs["Surface"])
        tree.nodes.remove(mix)
    if channel != "NORMAL":
        _route_tree(tree, channel, made)
    return mat


def _float_image(name, size, data):
    image = bpy.data.images.new(name, size, size, alpha=True, float_buffer=True)
    if data:
        image.colorspace_settings.name = "Non-Color"
    image.pixels.foreach_set(np.zeros(size * size * 4, dtype=np.float32))
    return image


def _pixels(image):
    px = np.empty(len(image.pixels), dtype=np.float32)
    image.pixels.foreach_get(px)
    return px.reshape(-1, 4)


def _srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def _linear_to_srgb(c):
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


def composite(base, value, mask, channel):
    """base (N x 4, the image's own encoding) with a decal's value (N x 4, linear float) over
    it by mask (N): colours mix in linear light, normals as decoded vectors, renormalised;
    the data channels as values."""
    out = base.copy()
    f = np.clip(mask, 0.0, 1.0)[:, None]
    b, v = base[:, :3].astype(np.float64), value[:, :3].astype(np.float64)
    if channel in ("COLOR", "EMISSION"):
        out[:, :3] = _linear_to_srgb(_srgb_to_linear(b) + f * (v - _srgb_to_linear(b)))
    elif channel == "NORMAL":
        n = (2 * b - 1) + f * ((2 * v - 1) - (2 * b - 1))
        length = np.linalg.norm(n, axis=1, keepdims=True)
        n = np.where(length > 1e-8, n / np.maximum(length, 1e-8), 2 * b - 1)
        out[:, :3] = 0.5 * n + 0.5
    else:
        out[:, :3] = b + f * (v - b)
    return out


def object_decals(obj) -> list:
    """The visible mesh-decal objects of the stack, in stack order (they lie over the surface,
    so over every layer decal: that is how they render, and how they are baked)."""
    out = []
    for d in obj.dgpc.decals:
        src = d.decal_object if d.kind == "OBJECT" else None
        if src is None or d.hide or d.opacity <= 0 or src.type != "MESH" or src.hide_render:
            continue
        if bpy.context.view_layer.objects.get(src.name) is None:
            continue
        out.append(d)
    return out


def _island_texels(obj, uv_name, size, made) -> np.ndarray:
    """Texels Cycles bakes on the target UV map (no margin): an emission bake of 1 into a
    cleared image; True where it wrote."""
    from . import decal_material

    image = _float_image("DGPC bake islands", size, True)
    made.append(image)  # removed once read
    for slot, mat in zip(obj.material_slots, _bake_materials(obj, "NORMAL", image, made)):
        slot.material = mat
        tree = mat.node_tree
        output = decal_material._output_node(tree) or tree.nodes.new("ShaderNodeOutputMaterial")
        emit = tree.nodes.new("ShaderNodeEmission")
        emit.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
        tree.links.new(emit.outputs[0], output.inputs["Surface"])
    result = bpy.ops.object.bake(type="EMIT", margin=0, use_clear=False, target="IMAGE_TEXTURES", uv_layer=uv_name)
    if result != {"FINISHED"}:
        raise ValueError("Cycles could not bake the target's UV islands")
    island = _pixels(image)[:, 3] > 0.5
    made.remove(image)
    bpy.data.images.remove(image)
    return island


def object_decal_margin(value, mask, island, size, margin):
    """A mesh-decal object's bake (value N x 4, mask N) grown into the margin around the
    target's UV islands (what Cycles' margin does for the rest): premultiplied by the mask,
    so the margin takes the mean of the island texels beside it, decal or not. Only the
    decal's box (plus the margin) is touched."""
    grid_mask = mask.reshape(size, size)
    rows, cols = np.nonzero(grid_mask > 0)
    if not len(rows) or margin <= 0:
        return value, mask
    y0, y1 = max(0, rows.min() - margin - 1), min(size, rows.max() + margin + 2)
    x0, x1 = max(0, cols.min() - margin - 1), min(size, cols.max() + margin + 2)
    box = (slice(y0, y1), slice(x0, x1))
    f = grid_mask[box].astype(np.float64)
    data = np.concatenate([value.reshape(size, size, 4)[box][..., :3] * f[..., None], f[..., None]], axis=-1)
    grid = island.reshape(size, size)[box]
    data = bake_logic.dilate(data, grid, ~grid, margin)
    value, mask = value.copy(), mask.copy()
    grown = data[..., 3]
    colour = np.where(grown[..., None] > 0, data[..., :3] / np.maximum(grown, 1e-12)[..., None], 0.0)
    value.reshape(size, size, 4)[box][..., :3] = colour
    mask.reshape(size, size)[box] = grown
    return value, mask


def _bake_object_decal(obj, decal, channel, uv_name, size, made, masks):
    """Bake one mesh-decal object onto the target's UVs: (value N x 4, mask N), the mask 0 at
    texels whose ray misses the decal object."""
    src = decal.decal_object
    extrusion = max(0.02 * float(decal.size), 1e-4)  # well above its lift off the surface
    source_mats = [slot.material for slot in src.material_slots]
    hidden = src.hide_get()
    src.hide_set(False)
    try:
        passes = ([] if decal.uid in masks else ["MASK"]) + [channel]
        for kind in passes:
            image = _float_image(f"DGPC bake {kind.lower()}", size, kind != "COLOR" and kind != "EMISSION")
            made.append(image)  # removed as soon as read (below), or with the rest on an error
            targets = _bake_materials(obj, "NORMAL", image, made)  # the active image; the shader is unused
            for slot, mat in zip(obj.material_slots, targets):
                slot.material = mat
            for slot, mat in zip(src.material_slots, source_mats):
                slot.material = _object_bake_material(mat, kind, made)
            src.select_set(True)
            obj.select_set(True)
            bpy.context.view_layer.objects.active = obj
            kwargs = dict(type="NORMAL", normal_space="TANGENT") if kind == "NORMAL" else dict(type="EMIT")
            result = bpy.ops.object.bake(margin=0, use_clear=False, target="IMAGE_TEXTURES", uv_layer=uv_name,
                                         use_selected_to_active=True, cage_extrusion=extrusion,
                                         max_ray_distance=2 * extrusion, **kwargs)
            if result != {"FINISHED"}:
                raise ValueError(f"Cycles could not bake mesh-decal object '{src.name}' ({kind.lower()})")
            if kind == "MASK":
                masks[decal.uid] = _pixels(image)[:, 0]  # alpha x opacity (the material's Opacity node)
            else:
                value = _pixels(image)
            made.remove(image)
            bpy.data.images.remove(image)
    finally:
        for slot, mat in zip(src.material_slots, source_mats):
            slot.material = mat
        src.select_set(False)
        src.hide_set(hidden)
    return value, masks[decal.uid]


# === The bake

LIVE_KEY = "dgpc_live_material"  # on a baked copy: the live-stack material it was baked from


def live_material(mat):
    """The material whose decal stack a baked copy was made from; any other material itself.
    A second bake bakes the live stack again (with its edits), not the baked textures."""
    source = mat.get(LIVE_KEY) if mat is not None else None
    return source if isinstance(source, bpy.types.Material) else mat


def _emits(image) -> bool:
    """Whether a baked emission image has any light in it."""
    return bool(image is not None and (_pixels(image)[:, :3] > 0).any())


def _drop_previous_bake(previous, originals, ours, keep):
    """The baked copies a re-bake replaced (no user left: in the slots before this bake, or
    put aside when the stack was edited) go, with their images of the files that bake wrote
    (which the new bake has written over)."""
    ours = {os.path.normpath(p) for p in ours}
    live = {m for m in originals if m is not None}
    stale = [m for m in previous if m is not None] + [m for m in bpy.data.materials if live_material(m) in live]
    for mat in dict.fromkeys(stale):
        if mat in live or live_material(mat) is mat or mat.users > 0:
            continue
        bpy.data.materials.remove(mat)
    # Also those no material read (a black emission), once their file is written over.
    for image in [i for i in bpy.data.images if i.users == 0 and i not in keep]:
        if image.filepath and os.path.normpath(bpy.path.abspath(image.filepath)) in ours:
            bpy.data.images.remove(image)


def _new_image(name, size, channel):
    image = bpy.data.images.new(name, size, size, alpha=False, float_buffer=False)
    if channel in bake_logic.DATA_CHANNELS:
        image.colorspace_settings.name = "Non-Color"
    return image


def _folder(folder: str) -> str:
    if folder.startswith("//") and not bpy.data.filepath:
        raise ValueError(f"folder '{folder}' is relative to the .blend file, which is not saved yet: save it "
                         "first, or give an absolute folder")
    path = bpy.path.abspath(folder) if folder else os.path.dirname(bpy.data.filepath)
    if not path:
        raise ValueError("no folder for the baked images: save the .blend file, or give a folder")
    os.makedirs(path, exist_ok=True)
    return path


def baked_material(obj, originals, uv_name, images):
    """A copy of the object's (first) material, rewired to the baked images through the
    target UV map: Principled BSDF inputs as the glTF exporter reads them (roughness from
    G and metallic from B of their images, so it packs them into one texture). An emission
    image that is black everywhere is left out (Cycles would sample the object as a light, and
    the glTF would carry an emissive texture)."""
    first = next((m for m in originals if m is not None), None)
    mat = first.copy() if first is not None else bpy.data.materials.new(f"{obj.name} Baked")
    mat.name = f"{first.name if first else obj.name} Baked"
    if first is not None:
        mat[LIVE_KEY] = first
    bl_compat.ensure_node_tree(mat)
    tree = mat.node_tree
    for node in list(tree.nodes):
        tree.nodes.remove(node)
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    out.location = (400, 0)
    bsdf = tree.nodes.new("ShaderNodeBsdfPrincipled")
    bsdf.location = (100, 0)
    tree.links.new(bsdf.outputs[0], out.inputs["Surface"])
    uv = tree.nodes.new("ShaderNodeUVMap")
    uv.uv_map = uv_name
    uv.location = (-900, 0)
    y = 300
    for channel in bake_logic.CHANNELS:
        image = images.get(channel)
        if image is None or channel == "EMISSION" and not _emits(image):
            continue  # a black emission is saved, not wired: renderers and engines would take a light
        tex = tree.nodes.new("ShaderNodeTexImage")
        tex.name = tex.label = f"Baked {bake_logic.SUFFIX[channel]}"
        tex.image = image
        tex.location = (-600, y)
        y -= 300
        tree.links.new(uv.outputs["UV"], tex.inputs["Vector"])
        if channel == "COLOR":
            tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
        elif channel in ("ROUGHNESS", "METALLIC"):
            sep = tree.nodes.new("ShaderNodeSeparateColor")
            sep.location = (-250, y + 300)
            tree.links.new(tex.outputs["Color"], sep.inputs[0])
            tree.links.new(sep.outputs["Green" if channel == "ROUGHNESS" else "Blue"],
                           bsdf.inputs["Roughness" if channel == "ROUGHNESS" else "Metallic"])
        elif channel == "NORMAL":
            nm = tree.nodes.new("ShaderNodeNormalMap")
            nm.space = "TANGENT"
            nm.uv_map = uv_name
            nm.location = (-250, y + 300)
            tree.links.new(tex.outputs["Color"], nm.inputs["Color"])
            tree.links.new(nm.outputs["Normal"], bsdf.inputs["Normal"])
        elif channel == "EMISSION":
            tree.links.new(tex.outputs["Color"], bsdf.inputs[bl_compat.PRINCIPLED_EMISSION])
            bsdf.inputs["Emission Strength"].default_value = 1.0
    return mat


def _remove_decal_layers(obj, originals, baked):
    """After the bake: the layer decals' UVs, attributes, node groups and records go
    (mesh-decal objects stay: they are separate objects, hide or delete them yourself). The
    kept original materials lose the decals' nodes too (their BSDF gets its own links back),
    rather than keep group nodes of removed groups; the object shows `baked` afterwards."""
    from . import decal_material

    for slot, mat in zip(obj.material_slots, originals):
        slot.material = mat
    try:
        uids = _remove_layer_decals(obj)
        decal_material.restack(obj, obj.dgpc.decals)  # their group nodes go while the groups exist
        for uid in uids:
            decal_material.remove_group(uid)
    finally:
        for slot in obj.material_slots:
            slot.material = baked


def _remove_layer_decals(obj) -> list:
    """The layer decals' records, UV layers and attributes go; returns their uids."""
    from . import stack

    decals = obj.dgpc.decals
    uids = []
    with stack.object_mode(obj):
        for k in range(len(decals) - 1, -1, -1):
            d = decals[k]
            if d.kind != "LAYER":
                continue
            stack.unplace(obj, d)
            uids.append(d.uid)
            decals.remove(k)
        for name in stack.addon_layers(obj.data):
            obj.data.uv_layers.remove(obj.data.uv_layers[name])
        obj.data.update()
    obj.dgpc.active_index = max(0, min(obj.dgpc.active_index, len(decals) - 1))
    return uids


def bake_decals(obj, uv_map="", size=1024, margin=8, folder="//baked", channels=bake_logic.CHANNELS,
                keep_decal_layers=True, samples=SAMPLES, progress=None, log=None) -> dict:
    """Bake and rewire; returns {'material', 'images': {channel: path}, 'warnings', 'seconds'}.
    progress(k, n) after each channel; log(line) one line per channel."""
    if obj is None or obj.type != "MESH":
        raise ValueError("no active mesh object")
    if int(size) < 1 or int(size) > 16384:
        raise ValueError(f"size must be 1 to 16384 texels, got {size}")
    if int(margin) < 0:
        raise ValueError(f"margin must be >= 0 texels, got {margin}")
    if int(samples) < 1:
        raise ValueError(f"samples must be >= 1 per texel, got {samples}")
    channels = bake_logic.parse_channels(channels)
    if obj.mode != "OBJECT":
        bpy.context.view_layer.objects.active = obj
        bpy.ops.object.mode_set(mode="OBJECT")
    uv_name = target_uv_name(obj, uv_map)
    check = check_uv(obj, uv_name, size)
    if not check.ok:
        raise ValueError("; ".join(check.errors))
    warnings = list(check.warnings)
    on_top = object_decals(obj)
    path = _folder(folder)
    if not obj.material_slots:
        obj.data.materials.append(bpy.data.materials.new(f"{obj.name} Base"))
    previous = [slot.material for slot in obj.material_slots]  # a baked copy, after an earlier bake
    originals = [live_material(m) for m in previous]
    scene = bpy.context.scene
    render = scene.render
    saved = dict(engine=render.engine, device=scene.cycles.device if hasattr(scene, "cycles") else None)
    mesh = obj.data
    saved_uv = (mesh.uv_layers.active.name if mesh.uv_layers.active else None,
                next((l.name for l in mesh.uv_layers if l.active_render), None))
    selected = [o for o in bpy.context.view_layer.objects if o.select_get()]
    active = bpy.context.view_layer.objects.active
    ours = [bpy.path.abspath(p) for p in obj.get("dgpc_baked_files", [])]
    images, files, made, masks, island = {}, {}, [], {}, None
    start = time.perf_counter()
    try:
        render.engine = "CYCLES"
        scene.cycles.device = "CPU"
        saved["samples"] = scene.cycles.samples
        scene.cycles.samples = int(samples)
        saved["adaptive"] = scene.cycles.use_adaptive_sampling
        scene.cycles.use_adaptive_sampling = False  # every texel gets its samples
        # A bake has nothing to denoise, and where Cycles is built without OpenImageDenoise
        # (Debian's 3.4.1) a denoised bake silently writes zeros into every texel.
        saved["denoising"] = scene.cycles.use_denoising
        scene.cycles.use_denoising = False
        for o in selected:
            o.select_set(False)
        obj.select_set(True)
        bpy.context.view_layer.objects.active = obj
        for slot, mat in zip(obj.material_slots, originals):  # the live stack, also after an earlier bake
            slot.material = mat
        target = mesh.uv_layers[uv_name]
        # Cycles bakes through the active UV map (its uv_layer option is not honoured by every
        # version) with tangents from the render one: both are the target for the bake.
        mesh.uv_layers.active_index = mesh.uv_layers.find(uv_name)
        target.active_render = True
        for k, channel in enumerate(channels):
            t0 = time.perf_counter()
            image = _new_image(bake_logic.image_name(obj.name, channel), int(size), channel)
            images[channel] = image
            copies = _bake_materials(obj, channel, image, made)
            for slot, mat in zip(obj.material_slots, copies):
                slot.material = mat
            kwargs = dict(type="NORMAL", normal_space="TANGENT") if channel == "NORMAL" else dict(type="EMIT")
            result = bpy.ops.object.bake(margin=int(margin), use_clear=True, target="IMAGE_TEXTURES",
                                         uv_layer=uv_name, **kwargs)
            if result != {"FINISHED"}:
                raise ValueError(f"Cycles could not bake the {channel.lower()} channel")
            for slot, mat in zip(obj.material_slots, originals):
                slot.material = mat
            if on_top:
                px = _pixels(image)
                if island is None and int(margin) > 0:
                    island = _island_texels(obj, uv_name, int(size), made)
                for decal in on_top:
                    if channel not in channel_fields.active_channels(decal):
                        continue  # a channel the decal object does not carry: what is below shows
                    value, mask = _bake_object_decal(obj, decal, channel, uv_name, int(size), made, masks)
                    if island is not None:
                        value, mask = object_decal_margin(value, mask, island, int(size), int(margin))
                    hit = mask > 0  # the texels under the decal object (and its margin)
                    px[hit] = composite(px[hit], value[hit], mask[hit], channel)
                for slot, mat in zip(obj.material_slots, originals):
                    slot.material = mat
                image.pixels.foreach_set(px.astype(np.float32).ravel())
            file = bake_logic.file_path(path, obj.name, channel, os.path.exists, ours)
            image.filepath_raw = file
            image.file_format = "PNG"
            image.save()
            if bpy.data.filepath:
                try:
                    image.filepath = bpy.path.relpath(file)
                except ValueError:  # another drive
                    image.filepath = file
            files[channel] = file
            if log is not None:
                log(f"dgpc bake: {channel.lower()} {size}x{size} in {time.perf_counter() - t0:.2f} s -> {file}")
            if progress is not None:
                progress(k + 1, len(channels))
    except Exception:
        for image in images.values():
            bpy.data.images.remove(image)
        raise
    finally:
        for slot, mat in zip(obj.material_slots, previous):
            slot.material = mat
        for block in made:
            if isinstance(block, bpy.types.Material):
                bpy.data.materials.remove(block)
            elif isinstance(block, bpy.types.Image):
                bpy.data.images.remove(block)
            else:
                bpy.data.node_groups.remove(block)
        render.engine = saved["engine"]
        if saved["device"] is not None:
            scene.cycles.device = saved["device"]
        if "samples" in saved:
            scene.cycles.samples = saved["samples"]
        if "adaptive" in saved:
            scene.cycles.use_adaptive_sampling = saved["adaptive"]
        if "denoising" in saved:
            scene.cycles.use_denoising = saved["denoising"]
        if saved_uv[0]:
            mesh.uv_layers.active_index = mesh.uv_layers.find(saved_uv[0])
        if saved_uv[1]:
            mesh.uv_layers[saved_uv[1]].active_render = True
        obj.select_set(False)
        for o in selected:
            o.select_set(True)
        bpy.context.view_layer.objects.active = active
    mat = baked_material(obj, originals, uv_name, images)
    for m in originals:
        if m is not None:
            m.use_fake_user = True  # kept in the file, to go back to the live stack
    for slot in obj.material_slots:
        slot.material = mat
    _drop_previous_bake(previous, originals, ours, set(images.values()))
    mat.name = f"{next((m.name for m in originals if m is not None), obj.name)} Baked"  # the name it had
    for channel, image in images.items():
        image.name = bake_logic.image_name(obj.name, channel)
    obj["dgpc_baked_files"] = list(files.values())
    if not keep_decal_layers:
        if LIVE_KEY in mat:  # no live stack left: a later bake starts from these baked textures
            del mat[LIVE_KEY]
        _remove_decal_layers(obj, originals, mat)
    return {"material": mat, "images": files, "warnings": warnings, "uv_map": uv_name,
            "seconds": time.perf_counter() - start}


def gltf_options() -> dict:
    """Keyword arguments for Blender's glTF exporter of a baked object: no vertex colours.
    The stack's geodesic colour attributes are not part of the look; Blender 3.x's exporter
    writes every colour attribute as COLOR_0, which importers multiply into the base colour
    (4.x only writes those a material reads, and the baked material reads none)."""
    props = bpy.ops.export_scene.gltf.get_rna_type().properties
    return {"export_colors": False} if "export_colors" in props else {}


def decal_uv_layers(obj) -> list:
    """The UV layers of the object's layer decals (and the add-on's shared ones): what a baked
    material no longer reads."""
    from . import stack

    mesh = obj.data
    names = {d.uv_layer for d in obj.dgpc.decals if d.kind == "LAYER"} | set(stack.addon_layers(mesh))
    return [l.name for l in mesh.uv_layers if l.name in names]


class export_without_decal_layers:
    """While in it, the object shows a copy of its mesh (same name) without the decals' UV
    layers, for an exporter after a bake: the glTF gets the asset's own UV maps only (engines
    take few), not one TEXCOORD per decal. The object's own mesh is untouched."""

    def __init__(self, obj):
        self.obj, self.mesh, self.copy = obj, obj.data, None

    def __enter__(self):
        drop = decal_uv_layers(self.obj)
        if not drop:
            return self.obj
        name = self.mesh.name
        self.copy = self.mesh.copy()
        for layer in drop:
            self.copy.uv_layers.remove(self.copy.uv_layers[layer])
        self.mesh.name = name + " (dgpc export)"
        self.copy.name = name
        self.obj.data = self.copy
        return self.obj

    def __exit__(self, *exc):
        if self.copy is not None:
            name = self.copy.name
            self.obj.data = self.mesh
            bpy.data.meshes.remove(self.copy)
            self.mesh.name = name
        return False


class DGPC_OT_bake_decals(bpy.types.Operator):
    """Bake the visible decal stack into new images on the object's own UV map, and give it a
    copy of its material that reads them (for glTF and game engines)"""

    bl_idname = "dgpc.bake_decals"
    bl_label = "Bake Decals"
    bl_options = {"REGISTER", "UNDO"}

    uv_map: bpy.props.StringProperty(name="UV Map", default="",
                                     description="UV map to bake into (empty: the object's active render UV map)")
    size: bpy.props.IntProperty(name="Size", default=1024, min=1, max=16384, description="Image width and height")
    margin: bpy.props.IntProperty(name="Margin", default=8, min=0, max=64,
                                  description="Texels the bake extends past the UV islands")
    folder: bpy.props.StringProperty(name="Folder", default="//baked", subtype="DIR_PATH",
                                     description="Where the baked PNGs go ('//': next to the .blend)")
    channels: bpy.props.EnumProperty(
        name="Channels", options={"ENUM_FLAG"},
        items=[(c, c.title(), f"Bake the {c.lower()} channel") for c in bake_logic.CHANNELS],
        default=set(bake_logic.CHANNELS))
    keep_decal_layers: bpy.props.BoolProperty(name="Keep Decal Layers", default=True,
                                              description="Keep the decals' UV layers and stack records")
    samples: bpy.props.IntProperty(name="Samples", default=SAMPLES, min=1, soft_max=64, max=4096,
                                   description="Cycles samples per texel: 1 takes each texel's centre exactly; "
                                               "more average jittered samples over the texel (anti-aliased "
                                               "decal edges)")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def execute(self, context):
        obj = context.active_object
        wm = context.window_manager
        background = bpy.app.background

        def progress(k, total):
            if not background:
                wm.progress_update(k)

        def log(line):
            if background:
                print(line, flush=True)

        if not background:
            wm.progress_begin(0, len(self.channels) or 1)
        try:
            result = bake_decals(obj, self.uv_map, self.size, self.margin, self.folder, self.channels,
                                 self.keep_decal_layers, samples=self.samples, progress=progress, log=log)
        except (ValueError, RuntimeError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        finally:
            if not background:
                wm.progress_end()
        for warning in result["warnings"]:
            self.report({"WARNING"}, warning)
        self.report({"INFO"}, f"baked {len(result['images'])} channels on '{result['uv_map']}' in "
                              f"{result['seconds']:.1f} s into material '{result['material'].name}'")
        return {"FINISHED"}


CLASSES = (DGPC_OT_bake_decals,)
