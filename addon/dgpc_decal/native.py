"""Loads the compiled core that ships inside this add-on's folder (no bpy)."""

import glob
import importlib
import os
import re
import sys

BUILD_HINT = (
    "build it with `bash scripts/build.sh` in the dgpc checkout (it needs CPython "
    f"{sys.version_info.major}.{sys.version_info.minor}), then reinstall the add-on from build/addon"
)


def built_pythons(files) -> list:
    """The CPython versions ('3.11', ...) that the `_dgpc` files were built for, from
    their ABI suffixes (`_dgpc.cpython-311-x86_64-linux-gnu.so`)."""
    found = set()
    for f in files:
        m = re.match(r"_dgpc\.cpython-(\d)(\d+)", os.path.basename(f))
        if m:
            found.add((int(m.group(1)), int(m.group(2))))
    return [f"{a}.{b}" for a, b in sorted(found)]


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
        built = sorted(os.path.basename(f) for f in glob.glob(os.path.join(here, "_dgpc*.so")))
        if built and "No module named" in message:
            has = ", ".join(built_pythons(built)) or ", ".join(built)
            raise ImportError(
                f"dgpc: this Blender runs Python {sys.version.split()[0]}, but the add-on's native module "
                f"is built only for Python {has}; {BUILD_HINT}") from error
        if "No module named" in message:
            raise ImportError(f"dgpc: the native module is missing from the add-on; {BUILD_HINT}") from error
        raise ImportError(
            f"dgpc: the native module does not load in this Python ({sys.version.split()[0]}): "
            f"{message}; {BUILD_HINT}"
        ) from error
