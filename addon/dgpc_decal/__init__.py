"""Geodesic decals: stamp a decal UV layer with discrete geodesic polar coordinates."""

bl_info = {
    "name": "DGPC Geodesic Decals",
    "author": "dgpc",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > DGPC",
    "description": "Stamp decal UVs around the 3D cursor or a vertex with geodesic polar coordinates, "
                   "and show the area distortion as colors",
    "category": "UV",
}

_classes = None


def register():
    # bpy is imported here, so that `import dgpc_decal.core` works without Blender.
    global _classes
    import bpy

    from . import relax_ops
    from .ops import DGPC_OT_stamp_decal
    from .props import DGPC_Settings
    from .ui import DGPC_PT_main, DGPC_PT_relax

    _classes = (DGPC_Settings, DGPC_OT_stamp_decal, DGPC_PT_main) + relax_ops.CLASSES + (DGPC_PT_relax,)
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.dgpc = bpy.props.PointerProperty(type=DGPC_Settings)
    bpy.types.VIEW3D_MT_edit_mesh_vertices.append(relax_ops.draw_edit_menu)


def unregister():
    import bpy

    from . import relax_ops, stamping

    bpy.types.VIEW3D_MT_edit_mesh_vertices.remove(relax_ops.draw_edit_menu)
    del bpy.types.Scene.dgpc
    for cls in reversed(_classes or ()):
        bpy.utils.unregister_class(cls)
    stamping.CACHE.clear()  # drop cached native meshes
