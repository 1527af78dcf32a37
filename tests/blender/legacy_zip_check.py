"""Installs the legacy add-on zip (Preferences > Add-ons > Install) into a throw-away
user folder and stamps with it; checks that the running Blender loaded the build of
`_dgpc` for its own Python from the installed add-on folder.

    VENV/bin/python legacy_zip_check.py ZIP USER_DIR
    blender -b --factory-startup --python-exit-code 1 --python legacy_zip_check.py -- ZIP USER_DIR"""

import os
import shutil
import sys
import sysconfig

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
zip_path, user_dir = args[0], args[1]
shutil.rmtree(user_dir, ignore_errors=True)  # a fresh install every run
os.environ["BLENDER_USER_RESOURCES"] = user_dir  # never the real user's configuration

import bpy  # noqa: E402
import addon_utils  # noqa: E402

bpy.ops.wm.read_factory_settings(use_empty=True)
assert bpy.ops.preferences.addon_install(filepath=zip_path) == {"FINISHED"}
addon_utils.enable("dgpc_decal", default_set=False)
assert hasattr(bpy.ops.dgpc, "stamp_decal"), "the add-on did not register its operator"
from dgpc_decal import native  # noqa: E402

loaded = os.path.realpath(native.load().__file__)
assert loaded.startswith(os.path.realpath(user_dir)), loaded
assert os.path.basename(loaded) == "_dgpc" + sysconfig.get_config_var("EXT_SUFFIX"), loaded
print(f"legacy_zip_check: Blender {bpy.app.version_string}, Python {sys.version.split()[0]}: "
      f"loaded {os.path.basename(loaded)}")
bpy.ops.mesh.primitive_cube_add(size=2.0)
bpy.context.scene.cursor.location = (0.2, 0.1, 1.5)
assert bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", size=0.5, base="CURSOR") == {"FINISHED"}
assert "Decal" in bpy.context.active_object.data.uv_layers
addon_utils.disable("dgpc_decal", default_set=False)  # bpy 4.5 can hang at exit otherwise
print("1 passed, 0 failed")
