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

    from .ops import DGPC_OT_stamp_decal
    from .props import DGPC_Settings
    from .ui import DGPC_PT_main

    _classes = (DGPC_Settings, DGPC_OT_stamp_decal, DGPC_PT_main)
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.dgpc = bpy.props.PointerProperty(type=DGPC_Settings)


def unregister():
    import bpy

    from . import stamping

    del bpy.types.Scene.dgpc
    for cls in reversed(_classes or ()):
        bpy.utils.unregister_class(cls)
    stamping.CACHE.clear()  # drop cached native meshes
