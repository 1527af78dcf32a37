"""Installs the Blender 4.2+ extension zip (manifest + wheel) into a throw-away
user folder and stamps with it. Usage: VENV/bin/python extension_check.py ZIP USER_DIR"""

import os
import sys

zip_path, user_dir = sys.argv[1], sys.argv[2]
os.environ["BLENDER_USER_RESOURCES"] = user_dir  # never the real user's configuration

import bpy  # noqa: E402

bpy.ops.wm.read_factory_settings(use_empty=True)
assert bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default",
                                                enable_on_install=True) == {"FINISHED"}
assert hasattr(bpy.ops.dgpc, "stamp_decal"), "the extension did not register its operator"
import _dgpc  # noqa: E402  (installed from the extension's wheel)

assert os.path.realpath(_dgpc.__file__).startswith(os.path.realpath(user_dir)), _dgpc.__file__
bpy.ops.mesh.primitive_cube_add(size=2.0)
bpy.context.scene.cursor.location = (0.2, 0.1, 1.5)
assert bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", size=0.5, base="CURSOR") == {"FINISHED"}
assert "Decal" in bpy.context.active_object.data.uv_layers
bpy.ops.preferences.addon_disable(module="bl_ext.user_default.dgpc_decal")  # bpy 4.5 can hang at exit otherwise
print("1 passed, 0 failed")
