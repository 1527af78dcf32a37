"""DGPC_OT_stamp_decal: settings -> stamping.stamp_object -> report."""

import bpy
from bpy.props import BoolProperty

from . import core
from .props import STAMP_KEYS, StampProperties


class DGPC_OT_stamp_decal(StampProperties, bpy.types.Operator):
    """Stamp a decal UV layer around the 3D cursor or the selected vertex"""

    bl_idname = "dgpc.stamp_decal"
    bl_label = "Stamp Decal"
    bl_options = {"REGISTER", "UNDO"}

    make_active: BoolProperty(name="Make Active UV Map", default=False,
                              description="Also make the decal layer the active and render UV map")

    def invoke(self, context, event):
        settings = context.scene.dgpc
        for key in STAMP_KEYS:
            setattr(self, key, getattr(settings, key))
        return self.execute(context)

    def execute(self, context):
        from . import stamping

        request = stamping.StampRequest(
            settings=core.StampSettings(size=self.size, rotation=self.rotation, up=stamping.view_up(context),
                                        eps=self.eps, margin=self.margin, up_is_hint=True),
            uv_layer=self.uv_layer, base=self.base, write_colors=self.write_colors, make_active=self.make_active)
        try:
            report = stamping.stamp_object(context.active_object, request, context)
        except (ValueError, ImportError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        except Exception as error:  # noqa: BLE001 - a report, not a traceback, for anything else
            self.report({"ERROR"}, f"dgpc: unexpected error: {type(error).__name__}: {error}")
            return {"CANCELLED"}
        for warning in report.warnings:
            self.report({"WARNING"}, warning)
        self.report({"INFO"}, f"decal on {report.covered_faces} faces, max |sigma| {report.max_abs_sigma:.3f}")
        return {"FINISHED"}
