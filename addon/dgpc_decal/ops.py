"""DGPC_OT_stamp_decal: settings -> stack.stamp (recorded in obj.dgpc.decals) -> report."""

import os

import bpy
from bpy.props import BoolProperty, StringProperty
from mathutils import Vector

from . import material
from .channels import ChannelOperatorProperties
from .props import STAMP_KEYS, StampProperties


def resolve_image(name: str, filepath: str):
    """The decal image: `filepath` loaded (or the image already loaded from it), else the
    bpy.data.images entry `name`, else None. Raises ValueError naming what is missing."""
    if filepath:
        path = bpy.path.abspath(filepath)
        if not os.path.isfile(path):
            raise ValueError(f"image file '{filepath}' does not exist")
        try:
            image = bpy.data.images.load(path, check_existing=True)
        except RuntimeError as error:
            raise ValueError(f"cannot load image '{filepath}': {error}") from None
        material.check_readable(image, filepath)
        return image
    if name:
        image = bpy.data.images.get(name)
        if image is None:
            raise ValueError(f"there is no image named '{name}' in this file")
        material.check_readable(image, name)
        return image
    return None


def show_material_preview(context) -> bool:
    """Material Preview in the 3D View that runs the operator; True if it was switched."""
    space = getattr(context, "space_data", None)
    if space is None or space.type != "VIEW_3D" or space.shading.type in {"MATERIAL", "RENDERED"}:
        return False
    space.shading.type = "MATERIAL"
    return True


class DGPC_OT_stamp_decal(ChannelOperatorProperties, StampProperties, bpy.types.Operator):
    """Stamp a decal around the 3D cursor or the selected vertex, and add it to the object's decal stack"""

    bl_idname = "dgpc.stamp_decal"
    bl_label = "Stamp Decal"
    bl_options = {"REGISTER", "UNDO"}

    make_active: BoolProperty(name="Make Active UV Map", default=False,
                              description="Also make the decal layer the active and render UV map")
    image: StringProperty(name="Image", description="Name of the decal's image (an entry of bpy.data.images)")
    filepath: StringProperty(name="Image File", description="Image file to load as the decal's image",
                             subtype="FILE_PATH")
    single_user: BoolProperty(name="Make Single User", default=False,
                              description="Give the object its own copy of a mesh shared with other objects")
    name: StringProperty(name="Name", description="Name of the decal in the stack (empty: Decal N)")

    def invoke(self, context, event):
        settings = context.scene.dgpc
        for key in STAMP_KEYS:
            setattr(self, key, getattr(settings, key))
        if settings.image is not None and not self.image and not self.filepath:
            self.image = settings.image.name
        return self.execute(context)

    def execute(self, context):
        from . import decal_logic, stack, stamping

        obj = context.active_object
        try:
            if obj is None or obj.type != "MESH":
                raise ValueError("no active mesh object")
            image = resolve_image(self.image, self.filepath)
            if image is not None:
                self.image, self.filepath = image.name, ""
            warnings = []
            if self.single_user and obj.data.users > 1:
                obj.data = obj.data.copy()
                warnings.append(f"'{obj.name}' now has its own mesh '{obj.data.name}'")
            warnings += stack.geometry_warnings(obj)
            where = self._base_point(context, obj)
            up = stamping.view_up(context)
            # The view's up, kept in object space (zero: the default up at the base point).
            up_local = tuple(obj.matrix_world.to_3x3().inverted_safe() @ Vector(up)) if up else (0.0, 0.0, 0.0)
            from . import channels

            settings = dict(size=self.size, rotation=self.rotation, up=up_local, margin=self.margin, eps=self.eps,
                            write_colors=self.write_colors, opacity=self.opacity, image=image,
                            uv_layer=self.uv_layer, name=self.name)
            settings.update(channels.operator_settings(self))
            shape = channels.mask_image(settings)  # the image whose alpha is the mask; None: square
            settings["aspect"] = decal_logic.image_aspect(*shape.size) if shape is not None else 1.0
            decal, report = stack.stamp(obj, settings, where, make_active=self.make_active)
        except (ValueError, ImportError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        except Exception as error:  # noqa: BLE001 - a report, not a traceback, for anything else
            self.report({"ERROR"}, f"dgpc: unexpected error: {type(error).__name__}: {error}")
            return {"CANCELLED"}
        from . import channels

        for warning in warnings + report.warnings + channels.material_warnings(obj):
            self.report({"WARNING"}, warning)
        message = report.message(decal)
        if image is not None and self.show_result and show_material_preview(context):
            message += "; switched this 3D View to Material Preview to show it"
        self.report({"INFO"}, message)
        return {"FINISHED"}

    def _base_point(self, context, obj) -> dict:
        from . import stack

        base = self.base
        if base in {"VERTEX", "AUTO"} and (base == "VERTEX" or obj.mode == "EDIT"):
            vertex = stack.selected_vertex(obj, base)
            if vertex is not None:
                return {"vertex": vertex}
        return {"point": tuple(context.scene.cursor.location)}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        for key in ("image", "size", "rotation", "opacity", "base", "show_result", "write_colors", "single_user",
                    "uv_layer", "make_active", "margin"):
            layout.prop(self, key)
