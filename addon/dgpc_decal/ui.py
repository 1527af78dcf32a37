"""DGPC_PT_main: the sidebar panel (N-panel > DGPC). It only draws."""

import bpy


class DGPC_PT_main(bpy.types.Panel):
    bl_label = "Geodesic Decal"
    bl_idname = "DGPC_PT_main"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "DGPC"

    def draw(self, context):
        settings = context.scene.dgpc
        layout = self.layout
        for key in ("size", "rotation", "uv_layer", "base", "write_colors", "margin", "eps"):
            layout.prop(settings, key)
        layout.operator("dgpc.stamp_decal")


class DGPC_PT_relax(bpy.types.Panel):
    """Relax on Surface: the Edit Mode operator and the brush (relax_ops.py)."""

    bl_label = "Relax on Surface"
    bl_idname = "DGPC_PT_relax"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "DGPC"

    def draw(self, context):
        layout = self.layout
        layout.operator("dgpc.relax_brush", icon="BRUSH_DATA")
        row = layout.row()
        row.enabled = context.mode == "EDIT_MESH"
        row.operator("dgpc.relax_selected")
