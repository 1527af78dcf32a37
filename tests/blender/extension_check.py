"""Installs the Blender 4.2+ extension zip (manifest + wheel) into a throw-away
user folder and stamps with it. Usage: VENV/bin/python extension_check.py ZIP USER_DIR

The one zip serves Blender 4.x (CPython 3.11) and 5.x (3.13): this checks that the
running Blender loaded the build of `_dgpc` for its own Python, from the wheel."""

import glob
import os
import shutil
import sys
import sysconfig

zip_path, user_dir = sys.argv[1], sys.argv[2]
shutil.rmtree(user_dir, ignore_errors=True)  # a fresh install every run
os.environ["BLENDER_USER_RESOURCES"] = user_dir  # never the real user's configuration

import bpy  # noqa: E402

bpy.ops.wm.read_factory_settings(use_empty=True)
assert bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default",
                                                enable_on_install=True) == {"FINISHED"}
assert hasattr(bpy.ops.dgpc, "stamp_decal"), "the extension did not register its operator"
import _dgpc  # noqa: E402  (installed from the extension's wheel)

loaded = os.path.realpath(_dgpc.__file__)
assert loaded.startswith(os.path.realpath(user_dir)), loaded
# The build for this interpreter's ABI, e.g. _dgpc.cpython-313-x86_64-linux-gnu.so on 5.x ...
assert os.path.basename(loaded) == "_dgpc" + sysconfig.get_config_var("EXT_SUFFIX"), loaded
# ... installed beside the other Python's build, from the same wheel.
installed = sorted(os.path.basename(f) for f in glob.glob(os.path.join(os.path.dirname(loaded), "_dgpc.*.so")))
print(f"extension_check: Blender {bpy.app.version_string}, Python {sys.version.split()[0]}: "
      f"loaded {os.path.basename(loaded)} of {installed}")
bpy.ops.mesh.primitive_cube_add(size=2.0)
bpy.context.scene.cursor.location = (0.2, 0.1, 1.5)
assert bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", size=0.5, base="CURSOR") == {"FINISHED"}
assert "Decal" in bpy.context.active_object.data.uv_layers
bpy.ops.preferences.addon_disable(module="bl_ext.user_default.dgpc_decal")  # bpy 4.5 can hang at exit otherwise
print("1 passed, 0 failed")
