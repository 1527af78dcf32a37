"""Geodesic decals: stamp a decal UV layer with discrete geodesic polar coordinates."""

bl_info = {
    "name": "DGPC Geodesic Decals",
    "author": "dgpc",
    "version": (0, 2, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > DGPC",
    "description": "Place image decals live on curved meshes with geodesic polar coordinates, "
                   "and keep a stack of decals that can be edited and re-applied",
    "category": "UV",
}

_classes = None


def register():
    # bpy is imported here, so that `import dgpc_decal.core` works without Blender.
    global _classes
    import bpy

    from . import place, relax_ops, stack_ops, ui
    from .ops import DGPC_OT_stamp_decal
    from .props import DGPC_Settings
    from .stack_props import DGPC_Decal, DGPC_ObjectDecals

    _classes = (DGPC_Settings, DGPC_Decal, DGPC_ObjectDecals, DGPC_OT_stamp_decal, *stack_ops.CLASSES,
                place.DGPC_OT_place_decal, place.DGPC_OT_edit_decal, *relax_ops.CLASSES, *ui.CLASSES)
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.dgpc = bpy.props.PointerProperty(type=DGPC_Settings)
    bpy.types.Object.dgpc = bpy.props.PointerProperty(type=DGPC_ObjectDecals)
    ui.add_menus()
    bpy.types.VIEW3D_MT_edit_mesh_vertices.append(relax_ops.draw_edit_menu)


def unregister():
    import bpy

    from . import relax_ops, stamping, ui

    bpy.types.VIEW3D_MT_edit_mesh_vertices.remove(relax_ops.draw_edit_menu)
    ui.remove_menus()
    del bpy.types.Object.dgpc
    del bpy.types.Scene.dgpc
    for cls in reversed(_classes or ()):
        bpy.utils.unregister_class(cls)
    stamping.CACHE.clear()  # drop cached native meshes
