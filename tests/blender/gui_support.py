"""What the GUI tests (gui_place.py, gui_workflow.py, gui_review.py) share: the checks and
their summary, the 3D View and its pixels, simulated events, and the timer that runs a
test's steps inside Blender's event loop and exits with 0 when every check passed.
Importing it starts nothing."""

import os
import traceback

import bpy
from mathutils import Vector

checks = []
NAME = {"test": "gui"}  # the prefix of every printed line: the test's name (drive sets it)


def check(name, ok, detail=""):
    checks.append((name, bool(ok), detail))
    print(f"{NAME['test']}: {'ok  ' if ok else 'FAIL'} {name} {detail}", flush=True)


def view3d():
    """The largest 3D View of the first window: (window, area, its WINDOW region)."""
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == "WINDOW")
    return window, area, region


def override():
    window, area, region = view3d()
    return bpy.context.temp_override(window=window, area=area, region=region, screen=window.screen)


def pixel_of(point):
    """Window pixel of a world point in the 3D View."""
    from bpy_extras import view3d_utils

    window, area, region = view3d()
    xy = view3d_utils.location_3d_to_region_2d(region, area.spaces.active.region_3d, Vector(point))
    return int(round(region.x + xy.x)), int(round(region.y + xy.y))


def send(kind, value="NOTHING", x=None, y=None, **mods):
    """One simulated event at (x, y), or where the last one was."""
    window = bpy.context.window_manager.windows[0]
    if x is None:
        x, y = send.last
    send.last = (x, y)
    window.event_simulate(type=kind, value=value, x=x, y=y, **mods)


send.last = (0, 0)


def screenshot(folder, name):
    """The window as `folder`/`name` (nothing without a folder)."""
    if not folder:
        return
    os.makedirs(folder, exist_ok=True)
    window, area, region = view3d()
    with bpy.context.temp_override(window=window, area=area, screen=window.screen):
        bpy.ops.screen.screenshot(filepath=os.path.join(folder, name))


def install_zip(addon_zip):
    """Installs the legacy zip as Preferences > Install does, into the throw-away user
    folder BLENDER_USER_SCRIPTS names (never the machine's own: else the test stops)."""
    user = os.environ.get("BLENDER_USER_SCRIPTS", "")
    if not user.startswith(os.path.dirname(os.path.dirname(addon_zip))):
        print(f"{NAME['test']}: DGPC_ADDON_ZIP needs BLENDER_USER_SCRIPTS inside the build folder", flush=True)
        os._exit(1)
    result = bpy.ops.preferences.addon_install(filepath=addon_zip, overwrite=True)
    check("installed from the zip", result == {"FINISHED"}, addon_zip)


def drive(test, start, steps, cleanup=lambda: None):
    """Runs start(), then the generator steps() (each value it yields is the seconds until
    its next step) from a timer, and exits the process: 0 when every check passed, else 1
    (also for an exception, whose traceback is printed). cleanup() runs before the exit."""
    NAME["test"] = test
    gen = None

    def tick():
        nonlocal gen
        try:
            if gen is None:
                start()
                gen = steps()
            return next(gen)
        except StopIteration:
            failed = [c for c in checks if not c[1]]
            print(f"{test}: {len(checks) - len(failed)} of {len(checks)} checks passed", flush=True)
            cleanup()
            os._exit(1 if failed or not checks else 0)
        except Exception:  # noqa: BLE001
            traceback.print_exc()
            cleanup()
            os._exit(1)

    bpy.app.timers.register(tick, first_interval=1.0, persistent=True)
