"""Loads the compiled core that ships inside this add-on's folder (no bpy)."""

import glob
import importlib
import os
import sys

BUILD_HINT = (
    "build it with `bash scripts/build.sh` in the dgpc checkout (it needs CPython "
    f"{sys.version_info.major}.{sys.version_info.minor}), then reinstall the add-on from build/addon"
)


def load():
    """Return the `_dgpc` extension module, or raise ImportError saying how to build it."""
    try:
        return importlib.import_module(f"{__package__}._dgpc")  # legacy add-on: the module sits beside us
    except ImportError:
        pass
    try:
        return importlib.import_module("_dgpc")  # Blender 4.2+ extension: installed from its wheel
    except ImportError as error:
        message = str(error)
        here = os.path.dirname(os.path.abspath(__file__))
        built = [os.path.basename(f) for f in glob.glob(os.path.join(here, "_dgpc*.so"))]
        if built and "No module named" in message:
            raise ImportError(
                f"dgpc: the native module {built[0]} was built for another Python; this Blender runs "
                f"{sys.version.split()[0]}; {BUILD_HINT}") from error
        if "No module named" in message:
            raise ImportError(f"dgpc: the native module is missing from the add-on; {BUILD_HINT}") from error
        raise ImportError(
            f"dgpc: the native module does not load in this Python ({sys.version.split()[0]}): "
            f"{message}; {BUILD_HINT}"
        ) from error
