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
