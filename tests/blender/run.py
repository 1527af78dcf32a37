"""Runs the Blender tests under pytest, in whichever Blender runs this file:

    blender -b --factory-startup --python-exit-code 1 --python tests/blender/run.py -- [pytest args]
    VENV/bin/python tests/blender/run.py [pytest args]          # bpy from PyPI

The built add-on folder comes from DGPC_ADDON_PATH (ctest sets it to build/addon).
Exits with pytest's code.
"""

import os
import sys

if "--" in sys.argv:  # blender ... --python run.py -- ARGS
    argv = sys.argv[sys.argv.index("--") + 1:]
elif os.path.basename(sys.argv[0]) == os.path.basename(__file__):  # python run.py ARGS
    argv = sys.argv[1:]
else:  # blender ... --python run.py: the arguments are Blender's own
    argv = []
addon_path = os.environ.get("DGPC_ADDON_PATH")
if not addon_path or not os.path.isdir(os.path.join(addon_path, "dgpc_decal")):
    print(f"run.py: DGPC_ADDON_PATH={addon_path!r} does not hold the built dgpc_decal add-on", file=sys.stderr)
    sys.exit(2)
# Blender's Python ignores PYTHONPATH unless told otherwise; this is the one place paths are set.
sys.path.insert(0, addon_path)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import pytest  # noqa: E402

code = pytest.main(["-q", "-rs", "-p", "no:cacheprovider", os.path.dirname(os.path.abspath(__file__)), *argv])
sys.exit(int(code))
