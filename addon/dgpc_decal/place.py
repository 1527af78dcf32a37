"""Live placement: the modal tools "Place Decal" (dgpc.place_decal) and "Edit Decal"
(dgpc.edit_decal). The decal follows the mouse over the object under it, drawn by
preview.Drawer; the mesh is written only on the click that commits (one undo step).

Keys: mouse move places, wheel scales, Ctrl+wheel rotates, Shift for fine steps,
left click commits, right click or Esc cancels.
"""

import math
import time

import bpy
from bpy.props import FloatProperty, FloatVectorProperty, IntProperty, StringProperty
from mathutils import Vector

from . import decal_compute, decal_logic, stack

HELP = "Place Decal: move over a mesh · Wheel: size · Ctrl+Wheel: rotate · Shift: fine · LMB: place · RMB/Esc: cancel"
ACTIVE = None  # the running session (tests and the benchmark read it)
# What the tool last gave the 3D View's header and the status bar (None: cleared).
# Blender cannot read either back, so show_keys keeps it here for the GUI test.
SHOWN = {"header": None, "status": None}


def show_keys(context, text):
    """Sets (text) or clears (None) the header of the tool's area and the status bar."""
    context.area.header_text_set(text)
    SHOWN["header"] = text
    if context.workspace is not None:
        context.workspace.status_text_set(text)
        SHOWN["status"] = text


class Session:
    """The state of one placement: the target, its Placer (cached native mesh, locator
    and solver), the decal's shape and the last preview."""

    def __init__(self, context, size, rotation, aspect, image, opacity):
        self.size, self.rotation, self.aspect, self.image, self.opacity = size, rotation, aspect, image, opacity
        self.target = None
        self.placer = None
        self.world = None
        self.point = None
        self.preview = None
        self.timings = {}
        self.moves = 0
        self.drawer = None

    def shape(self, up):
        return decal_compute.DecalShape(size=self.size, aspect=self.aspect, rotation=self.rotation,
                                        up=tuple(up) if up is not None else None, mirror=self.world.mirror)

    def retarget(self, obj):
        if obj is self.target and self.placer is not None:
            return
        self.target = obj
        self.world = stack.world_mesh(obj)
        self.placer = decal_compute.Placer(stack.CACHE, self.world.world, key=self.world.key)

    def update(self, point, up):
        """The preview at the world point `point` on the current target."""
        t0 = time.perf_counter()
        self.preview = self.placer.update(point, self.shape(up), self.timings)
        self.timings["ray"] = self.timings.get("ray", 0.0)
        if self.drawer is not None:
            t1 = time.perf_counter()
            self.drawer.set_preview(self.preview)
            self.timings["batch"] = time.perf_counter() - t1
        self.timings["update"] = time.perf_counter() - t0
        self.point = point
        self.moves += 1
        return self.preview


def target_of(obj):
    """The stack's target for an object under the mouse (a mesh-decal object stands for its target)."""
    if obj is None:
        return None
    obj = getattr(obj, "original", obj)
    name = obj.get("dgpc_decal_of")
    if isinstance(name, str) and name in bpy.data.objects:
        obj = bpy.data.objects[name]
    return obj if obj.type == "MESH" else None


def ray_hit(context, x, y):
    """(object, world point) under region pixel (x, y), or (None, None)."""
    from bpy_extras import view3d_utils

    region, rv3d = context.region, context.region_data
    origin = view3d_utils.region_2d_to_origin_3d(region, rv3d, (x, y))
    direction = view3d_utils.region_2d_to_vector_3d(region, rv3d, (x, y))
    depsgraph = context.evaluated_depsgraph_get()
    hit, location, _normal, _index, obj, _matrix = context.scene.ray_cast(depsgraph, origin, direction)
    if not hit:
        return None, None
    return target_of(obj), tuple(location)


class _PlaceBase:
    bl_options = {"REGISTER", "UNDO", "BLOCKING"}

    size: FloatProperty(name="Size", default=0.5, min=1e-6, unit="LENGTH", description="World size of the long side")
    rotation: FloatProperty(name="Rotation", default=0.0, subtype="ANGLE")
    location: FloatVectorProperty(name="Location", size=3, subtype="TRANSLATION",
                                  description="World point the decal is placed at (set by the mouse)")
    target: StringProperty(name="Target", description="Object the decal is placed on (set by the mouse)")
    up: FloatVectorProperty(name="Up", size=3, default=(0.0, 0.0, 0.0),
                            description="World up of the image (zero: the default up at the point)")

    # === Shared set-up

    def _decal(self, context):
        return None

    def _start(self, context):
        from . import ops

        settings = context.scene.dgpc
        decal = self._decal(context)
        if decal is not None:
            image, aspect, opacity = decal.image, decal.aspect, decal.opacity
            self.size, self.rotation = decal.size, decal.rotation
        else:
            image = ops.resolve_image(settings.image.name if settings.image else "", "")
            aspect = decal_logic.image_aspect(*image.size) if image is not None else 1.0
            opacity = settings.opacity
            self.size, self.rotation = settings.size, settings.rotation
        return Session(context, self.size, self.rotation, aspect, image, opacity)

    @classmethod
    def poll(cls, context):
        return context.mode == "OBJECT"

    def invoke(self, context, event):
        global ACTIVE
        if context.area is None or context.area.type != "VIEW_3D":
            self.report({"ERROR"}, "Place Decal runs in a 3D View")
            return {"CANCELLED"}
        try:
            self.session = self._start(context)
        except ValueError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        decal = self._decal(context)
        if decal is not None:
            obj = context.active_object
            self.session.retarget(obj)
            self.target = obj.name
        from . import preview

        self.session.drawer = preview.Drawer()
        self.session.drawer.set_image(self.session.image)
        self.session.drawer.opacity = 0.85 * self.session.opacity
        if decal is not None:
            point = self.session.world.to_world(decal.anchor_point)
            self._follow(context, point)
        ACTIVE = self.session
        context.window_manager.modal_handler_add(self)
        self._status(context)
        return {"RUNNING_MODAL"}

    def _status(self, context, extra=""):
        s = self.session
        show_keys(context, f"{HELP}   |   size {s.size:.3g}, rotation {math.degrees(s.rotation):.0f}°{extra}")

    def _view_up(self, context):
        rv3d = context.region_data
        return tuple(rv3d.view_rotation @ Vector((0.0, 1.0, 0.0))) if rv3d is not None else None

    def _follow(self, context, point):
        try:
            self.session.update(point, self._view_up(context))
            return True
        except ValueError as error:
            self._status(context, f"   |   {error}")
            return False

    def _end(self, context):
        global ACTIVE
        if self.session.drawer is not None:
            self.session.drawer.remove()
        show_keys(context, None)
        context.area.tag_redraw()
        ACTIVE = None

    def modal(self, context, event):
        s = self.session
        if event.type == "MOUSEMOVE":
            t0 = time.perf_counter()
            obj, point = ray_hit(context, event.mouse_region_x, event.mouse_region_y)
            ray = time.perf_counter() - t0
            if obj is not None and (self._decal(context) is None or obj == s.target):
                try:
                    s.retarget(obj)
                except ValueError as error:
                    self._status(context, f"   |   {error}")
                    return {"RUNNING_MODAL"}
                if self._follow(context, point):
                    s.timings["ray"] = ray
                    self._status(context)
            context.area.tag_redraw()
            return {"RUNNING_MODAL"}
        if event.type in {"WHEELUPMOUSE", "WHEELDOWNMOUSE"} and event.value == "PRESS":
            sign = 1.0 if event.type == "WHEELUPMOUSE" else -1.0
            if event.ctrl:
                s.rotation += sign * math.radians(1.0 if event.shift else 15.0)
            else:
                s.size *= (1.02 if event.shift else 1.1) ** sign
            if s.point is not None:
                self._follow(context, s.point)
            self._status(context)
            context.area.tag_redraw()
            return {"RUNNING_MODAL"}
        if event.type == "LEFTMOUSE" and event.value == "PRESS":
            obj, point = ray_hit(context, event.mouse_region_x, event.mouse_region_y)
            if obj is None or (self._decal(context) is not None and obj != s.target):
                self.report({"WARNING"}, "nothing to place the decal on under the mouse: "
                                         "click on the mesh (Esc cancels)")
                self._status(context, "   |   nothing under the mouse")
                return {"RUNNING_MODAL"}
            s.retarget(obj)
            self.location, self.target, self.size, self.rotation = point, obj.name, s.size, s.rotation
            self.up = self._view_up(context) or (0.0, 0.0, 0.0)
            self._end(context)
            return self.execute(context)
        if event.type in {"RIGHTMOUSE", "ESC"} and event.value == "PRESS":
            self._end(context)
            self.report({"INFO"}, "placement cancelled: nothing changed")
            return {"CANCELLED"}
        if event.type in {"MIDDLEMOUSE", "TRACKPADPAN", "TRACKPADZOOM"} or event.type.startswith("NDOF"):
            return {"PASS_THROUGH"}  # the view can still be orbited
        return {"RUNNING_MODAL"}

    # === Commit (also the redo panel's and scripts' path)

    def execute(self, context):
        from . import ops

        obj = bpy.data.objects.get(self.target) if self.target else context.active_object
        obj = target_of(obj)
        try:
            if obj is None:
                raise ValueError("no mesh to place the decal on: give target= or make a mesh active")
            if obj.mode != "OBJECT":
                raise ValueError("Place Decal works in Object Mode")
            decal = self._decal(context, obj)
            scene = context.scene.dgpc
            given = self.properties.is_property_set
            up = Vector(self.up)
            settings = {}
            if up.length > 0 or decal is None:
                settings["up"] = tuple(obj.matrix_world.to_3x3().inverted_safe() @ up) if up.length > 0 else (0, 0, 0)
            for key in ("size", "rotation"):  # unset: the decal's own, or the panel's for a new one
                if given(key):
                    settings[key] = getattr(self, key)
                elif decal is None:
                    settings[key] = getattr(scene, key)
            if decal is None:
                image = scene.image
                settings.update(margin=scene.margin, eps=scene.eps, write_colors=scene.write_colors,
                                opacity=scene.opacity, image=image,
                                aspect=decal_logic.image_aspect(*image.size) if image is not None else 1.0)
            warnings = stack.geometry_warnings(obj)
            decal, report = stack.stamp(obj, settings, {"point": tuple(self.location)}, edit=decal)
        except (ValueError, ImportError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        for warning in warnings + report.warnings:
            self.report({"WARNING"}, warning)
        context.view_layer.objects.active = obj
        message = report.message(decal)
        if decal.image is not None and context.scene.dgpc.show_result and ops.show_material_preview(context):
            message += "; switched this 3D View to Material Preview to show it"
        self.report({"INFO"}, message)
        return {"FINISHED"}


class DGPC_OT_place_decal(_PlaceBase, bpy.types.Operator):
    """Place a new decal live under the mouse: wheel scales, Ctrl+wheel rotates, click places"""

    bl_idname = "dgpc.place_decal"
    bl_label = "Place Decal"

    def _decal(self, context, obj=None):
        return None


class DGPC_OT_edit_decal(_PlaceBase, bpy.types.Operator):
    """Move, scale or rotate a decal of the stack live under the mouse"""

    bl_idname = "dgpc.edit_decal"
    bl_label = "Edit Decal"
    index: IntProperty(name="Index", default=-1, description="Decal in the stack (-1: the active one)")

    def _decal(self, context, obj=None):
        obj = target_of(obj or context.active_object)
        if obj is None:
            raise ValueError("no active mesh object")
        return obj.dgpc.decals[stack.decal_index(obj, self.index)]

    def invoke(self, context, event):
        try:
            self._decal(context)
        except ValueError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        return super().invoke(context, event)
