"""The decal stack on an object: Object.dgpc.decals (list order = stacking order, the
last one on top) and Object.dgpc.active_index."""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, FloatVectorProperty,
                       IntProperty, PointerProperty, StringProperty)


def _opacity_changed(self, context):
    from . import decal_material

    if self.kind == "LAYER":
        decal_material.update_opacity(self)
    elif self.decal_object is not None and self.decal_object.data.materials:
        mat = self.decal_object.data.materials[0]
        node = mat.node_tree.nodes.get("Opacity") if mat.node_tree else None
        if node is not None:
            node.inputs[1].default_value = self.opacity


def _hide_changed(self, context):
    if self.kind == "OBJECT" and self.decal_object is not None:
        self.decal_object.hide_viewport = self.hide
        self.decal_object.hide_render = self.hide
    _opacity_changed(self, context)


def _image_changed(self, context):
    from . import decal_material

    if self.kind == "LAYER":
        if not self.uv_layer:  # a record being made (the stamp chains it once placed; a refused one, never)
            return
        obj = self.id_data  # the stack's object: a decal that gets (or loses) its image joins (or leaves) the chain
        if isinstance(obj, bpy.types.Object) and obj.type == "MESH":
            decal_material.restack(obj, obj.dgpc.decals)
    elif self.decal_object is not None and self.decal_object.data.materials:
        node = self.decal_object.data.materials[0].node_tree.nodes.get("Image")
        if node is not None:
            node.image = self.image


def _name_changed(self, context):
    from . import decal_material

    for obj in bpy.data.objects:  # the group nodes carry the name as their label
        for slot in getattr(obj, "material_slots", ()):
            tree = slot.material.node_tree if slot.material else None
            node = tree.nodes.get(decal_material.NODE_PREFIX + self.uid) if tree else None
            if node is not None:
                node.label = self.name
    if self.decal_object is not None:
        self.decal_object.name = f"{self.name} (decal)"


from .channels import ChannelProperties  # noqa: E402 - the channel fields (issue 12)


class DGPC_Decal(ChannelProperties, bpy.types.PropertyGroup):
    name: StringProperty(name="Name", default="Decal", update=_name_changed)
    uid: StringProperty(name="Id", description="Stable id: names the decal's node group and attributes",
                        options={"HIDDEN"})
    image: PointerProperty(name="Image", type=bpy.types.Image, update=_image_changed)
    anchor_face: IntProperty(name="Anchor Face", default=-1,
                             description="Face of the base point, used while the anchor point still lies on it")
    anchor_point: FloatVectorProperty(name="Anchor Point", size=3, subtype="TRANSLATION",
                                      description="Base point in object space")
    size: FloatProperty(name="Size", default=0.5, min=1e-6, unit="LENGTH", description="World size of the long side")
    aspect: FloatProperty(name="Aspect", default=1.0, min=1e-4, description="Width / height, from the image")
    rotation: FloatProperty(name="Rotation", default=0.0, subtype="ANGLE")
    up: FloatVectorProperty(name="Up", size=3, default=(0.0, 0.0, 1.0), subtype="DIRECTION",
                            description="The image's up in object space")
    opacity: FloatProperty(name="Opacity", default=1.0, min=0.0, max=1.0, subtype="FACTOR", update=_opacity_changed)
    hide: BoolProperty(name="Hide", default=False, update=_hide_changed)
    kind: EnumProperty(name="Kind", items=[("LAYER", "UV Layer", "UVs in a layer of the object's mesh"),
                                           ("OBJECT", "Mesh Decal", "A mesh-decal object parented to the target")],
                       default="LAYER")
    uv_layer: StringProperty(name="UV Layer")
    tile: IntProperty(name="Tile", default=0, min=0, description="UV tile of the decal in a shared layer (u offset)")
    decal_object: PointerProperty(name="Decal Object", type=bpy.types.Object)
    # Why a decal of kind 'OBJECT' is one: re-apply moves a decal that only lacked room
    # back into a layer once one has room, and keeps one extracted on request. (Files
    # from before this field read 'EXTRACTED': kept, as they were.)
    object_reason: EnumProperty(name="Why an Object", default="EXTRACTED", items=[
        ("EXTRACTED", "Extracted", "Extracted as an object on request: stays one"),
        ("NO_ROOM", "No Room", "Every UV layer the add-on may make had something where it goes: "
                               "back into a layer on re-apply when one has room")])
    # How the decal was made, for re-application.
    user_layer: BoolProperty(name="Named Layer", default=False,
                             description="The layer was named by the caller (one decal, the script contract)")
    extent: FloatVectorProperty(name="Extent", size=2, default=(0.0, 1.0), options={"HIDDEN"},
                                description="u range of the decal's faces in its tile")
    margin: FloatProperty(name="Margin", default=0.05, min=0.0, max=2.0)
    eps: FloatProperty(name="Eps", default=1e-12, min=0.0, max=1e-3, precision=12)
    write_colors: BoolProperty(name="Distortion Colors", default=False)
    stretch: FloatProperty(name="Stretch", default=0.0, options={"HIDDEN"}, description="max |sigma| of the last stamp")


class DGPC_ObjectDecals(bpy.types.PropertyGroup):
    decals: CollectionProperty(type=DGPC_Decal)
    active_index: IntProperty(name="Active Decal", default=0)
    next_uid: IntProperty(default=1, options={"HIDDEN"})
