"""The sidebar (N-panel > DGPC): image and placement, the object's decal stack, and an
Advanced sub-panel. It only draws."""

import bpy

from . import decal_logic

# Labels that must fit the default sidebar (tests/blender/gui_review.py measures them).
SHARED_LABEL = "Mesh shared by {users} objects"
MODIFIER_LABEL = "Stamped below modifiers"  # the report says more: the stretch is the cage's
NO_ROOM_LABEL = "No room in the UV layers"


class DGPC_UL_decals(bpy.types.UIList):
    """The decal stack, top of the stack first: select, rename (double click), hide."""

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        if item.image is not None:
            row.label(text="", icon_value=layout.icon(item.image))
        else:
            row.label(text="", icon="IMAGE_DATA")
        row.prop(item, "name", text="", emboss=False)
        row.label(text="", icon="UV" if item.kind == "LAYER" else "OBJECT_DATA")
        row.prop(item, "hide", text="", emboss=False, icon="HIDE_ON" if item.hide else "HIDE_OFF")

    def filter_items(self, context, data, propname):
        items = getattr(data, propname)
        flags = [self.bitflag_filter_item] * len(items)
        order = list(range(len(items) - 1, -1, -1))  # the last decal is on top: shown first
        return flags, order


class DGPC_PT_main(bpy.types.Panel):
    bl_label = "Geodesic Decal"
    bl_idname = "DGPC_PT_main"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "DGPC"

    def draw(self, context):
        settings = context.scene.dgpc
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.template_ID(settings, "image", open="image.open")  # (no New: room for the name)
        col = layout.column()
        col.prop(settings, "size")
        col.prop(settings, "rotation")
        col.prop(settings, "opacity")
        col.prop(settings, "base", text="Place At")
        col.prop(settings, "show_result")
        col.prop(settings, "write_colors", text="Stretch Colors")
        row = layout.row(align=True)
        row.scale_y = 1.4
        row.operator("dgpc.place_decal", text="Place", icon="MOUSE_MOVE")
        row.operator("dgpc.stamp_decal", text="Stamp", icon="PIVOT_CURSOR")
        obj = context.active_object
        if obj is None or obj.type != "MESH":
            return
        users = obj.data.users - (1 if obj.data.use_fake_user else 0)
        if users > 1:
            box = layout.box()
            box.label(text=SHARED_LABEL.format(users=users), icon="ERROR")
            box.operator("dgpc.make_single_user")
        if any(m.show_viewport for m in obj.modifiers):
            layout.label(text=MODIFIER_LABEL, icon="MODIFIER")


class DGPC_PT_stack(bpy.types.Panel):
    bl_label = "Decals"
    bl_idname = "DGPC_PT_stack"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "DGPC"
    bl_parent_id = "DGPC_PT_main"

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def draw(self, context):
        obj = context.active_object
        stack = obj.dgpc
        layout = self.layout
        row = layout.row()
        row.template_list("DGPC_UL_decals", "", stack, "decals", stack, "active_index", rows=4)
        col = row.column(align=True)
        col.operator("dgpc.edit_decal", text="", icon="GREASEPENCIL")
        col.operator("dgpc.remove_decal", text="", icon="REMOVE")
        col.separator()
        col.operator("dgpc.move_decal", text="", icon="TRIA_UP").direction = "UP"
        col.operator("dgpc.move_decal", text="", icon="TRIA_DOWN").direction = "DOWN"
        layout.operator("dgpc.reapply_decals", icon="FILE_REFRESH")
        if not 0 <= stack.active_index < len(stack.decals):
            return
        decal = stack.decals[stack.active_index]
        col = layout.column()
        col.use_property_split = True
        col.use_property_decorate = False
        col.template_ID(decal, "image", open="image.open")
        col.prop(decal, "opacity")
        if decal.kind == "LAYER":
            col.label(text=f"In {decal.uv_layer}" + ("" if decal.user_layer else f", tile {decal.tile}"), icon="UV")
        elif decal.decal_object is not None:
            col.label(text=f"Object {decal.decal_object.name}", icon="OBJECT_DATA")
            if decal.object_reason == "NO_ROOM":  # re-apply moves it back into a layer with room
                col.label(text=NO_ROOM_LABEL, icon="INFO")
        col.label(text=decal_logic.stretch_words(decal.stretch).capitalize(), icon="INFO")
        if decal.kind == "LAYER":
            layout.operator("dgpc.extract_decal", icon="DUPLICATE")


class DGPC_PT_advanced(bpy.types.Panel):
    bl_label = "Advanced"
    bl_idname = "DGPC_PT_advanced"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "DGPC"
    bl_parent_id = "DGPC_PT_main"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        settings = context.scene.dgpc
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(settings, "uv_layer", text="Layer")
        layout.prop(settings, "margin")
        layout.prop(settings, "eps", text="Accept Eps")


class DGPC_MT_decals(bpy.types.Menu):
    """Object > Geodesic Decals: where F3's menu search finds the tools"""

    bl_label = "Geodesic Decals"
    bl_idname = "DGPC_MT_decals"

    def draw(self, context):
        layout = self.layout
        layout.operator("dgpc.place_decal", icon="MOUSE_MOVE")
        layout.operator("dgpc.stamp_decal", icon="PIVOT_CURSOR")
        layout.operator("dgpc.edit_decal")
        layout.operator("dgpc.reapply_decals")
        layout.operator("dgpc.extract_decal")


def _object_menu(self, context):
    self.layout.menu(DGPC_MT_decals.bl_idname)


def add_menus():
    bpy.types.VIEW3D_MT_object.append(_object_menu)


def remove_menus():
    bpy.types.VIEW3D_MT_object.remove(_object_menu)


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


CLASSES = (DGPC_UL_decals, DGPC_PT_main, DGPC_PT_stack, DGPC_PT_advanced, DGPC_MT_decals, DGPC_PT_relax)
