"""Puts the built add-on (build/addon of this checkout, or $DGPC_ADDON_PATH) on
sys.path, so that the scripts run straight from a build without installing it."""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ADDON_PATH = os.environ.get("DGPC_ADDON_PATH", os.path.join(ROOT, "build", "addon"))


def install():
    if not os.path.isdir(os.path.join(ADDON_PATH, "dgpc_decal")):
        raise SystemExit(f"dgpc: no built add-on in {ADDON_PATH}; run `bash scripts/build.sh` first")
    if ADDON_PATH not in sys.path:
        sys.path.insert(0, ADDON_PATH)


def script_args(argv):
    """The arguments after `--` (Blender's own come before it)."""
    return argv[argv.index("--") + 1:] if "--" in argv else []
