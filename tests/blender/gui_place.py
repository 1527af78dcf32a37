"""Live placement in Blender's real GUI (Debian's 3.4 under Xvfb, Mesa's software OpenGL),
driven by simulated events as Blender's own UI tests do:

    xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup --enable-event-simulate \
        --python tests/blender/gui_place.py -- [SCREENSHOT_DIR]

DGPC_ADDON_PATH names the built add-on folder. Asserts: the preview follows the mouse,
the wheel scales and Ctrl+wheel rotates, a click on empty space does nothing and keeps
the tool running, a click commits exactly one undo step (one undo gives back the mesh
byte for byte, one redo the decal), Esc leaves the mesh byte for byte unchanged, the
decal list is right, and while the tool runs the header and the status bar name its keys
(cleared when it ends, by a click or Esc). With SCREENSHOT_DIR it saves the panel, a live preview and a
stack of three decals in Material Preview. Exits 0 when every check passed, else 1.
"""

import math
import os
import sys

import bpy

ADDON_PATH = os.environ.get("DGPC_ADDON_PATH", "")
# DGPC_ADDON_ZIP: install the legacy zip as Preferences > Install does, into the
# throw-away user folder BLENDER_USER_SCRIPTS names (never the machine's own).
ADDON_ZIP = os.environ.get("DGPC_ADDON_ZIP", "")
if not (ADDON_ZIP and os.path.isfile(ADDON_ZIP)):
    ADDON_ZIP = ""
    sys.path.insert(0, ADDON_PATH)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
SHOTS = sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv and len(sys.argv) > sys.argv.index("--") + 1 else None

import addon_utils  # noqa: E402
import numpy as np  # noqa: E402
from mathutils import Quaternion, Vector  # noqa: E402

from gui_support import check, drive, install_zip, override, pixel_of, screenshot, send, view3d  # noqa: E402
from test_stack import mesh_bytes  # noqa: E402  (the same byte-for-byte snapshot as the background tests)

def pattern(name, colour, size=64):
    """An image with a coloured body, a white frame and a dark arrow pointing up (+v)."""
    img = np.zeros((size, size, 4), dtype=np.float32)
    img[...] = (*colour, 1.0)
    img[:3], img[-3:], img[:, :3], img[:, -3:] = 1.0, 1.0, 1.0, 1.0
    for row in range(size // 4, 3 * size // 4):
        half = max(1, (3 * size // 4 - row) // 3)
        img[row, size // 2 - half:size // 2 + half, :3] = 0.05
    image = bpy.data.images.new(name, size, size, alpha=True)
    image.pixels.foreach_set(img.ravel())
    image.pack()
    return image


# The keys a modal tool names, as Blender's own do (issue 10): in the header and the status bar.
KEYS = ("Wheel: size", "Ctrl+Wheel: rotate", "Shift: fine", "LMB: place", "RMB/Esc: cancel")


def check_keys_shown(when):
    from dgpc_decal import place

    for where in ("header", "status"):
        text = place.SHOWN[where] or ""
        missing = [k for k in KEYS if k not in text]
        check(f"the {where} names the keys {when}", not missing, f"missing {missing} in {text!r}")


def check_keys_cleared(when):
    from dgpc_decal import place

    for where in ("header", "status"):
        check(f"the {where} is cleared {when}", place.SHOWN[where] is None, repr(place.SHOWN[where]))


def run():
    from dgpc_decal import place

    # === Scene: a subdivided plane seen from the top, the N-panel open
    bpy.ops.object.select_all(action="SELECT")
    bpy.ops.object.delete()
    with override():
        bpy.ops.mesh.primitive_grid_add(x_subdivisions=40, y_subdivisions=40, size=4.0)
    plane = bpy.context.active_object
    plane.name = "Plane"
    window, area, region = view3d()
    space = area.spaces.active
    space.show_region_ui = True
    rv3d = space.region_3d
    rv3d.view_perspective = "ORTHO"
    rv3d.view_rotation = Quaternion((1.0, 0.0, 0.0, 0.0))  # looking down -Z, +Y up
    rv3d.view_location = (0.0, 0.0, 0.0)
    rv3d.view_distance = 6.0
    bpy.context.scene.dgpc.image = pattern("Arrow", (0.1, 0.5, 1.0))
    bpy.context.scene.dgpc.size = 1.0
    # The splash screen of a factory start-up: Esc over it closes it.
    send("MOUSEMOVE", "NOTHING", window.width // 2, window.height // 2)
    yield 0.2
    send("ESC", "PRESS")
    send("ESC", "RELEASE")
    yield 0.5
    # The sidebar's DGPC tab: Ctrl+wheel over the tabs cycles them.
    sidebar = next(r for r in area.regions if r.type == "UI")
    for _ in range(3):
        send("WHEELDOWNMOUSE", "PRESS", sidebar.x + sidebar.width - 8, sidebar.y + sidebar.height // 2, ctrl=True)
        yield 0.2
    screenshot(SHOTS, "gui_panel.png")

    # === Place: the preview follows the mouse
    bpy.ops.ed.undo_push(message="start")
    before = mesh_bytes(plane.data)
    with override():
        result = bpy.ops.dgpc.place_decal("INVOKE_DEFAULT")
    check("place_decal starts modal", result == {"RUNNING_MODAL"}, str(result))
    yield 0.2
    check_keys_shown("while placing")
    targets = [(-0.5, 0.3, 0.0), (0.6, -0.4, 0.0)]
    for point in targets:
        send("MOUSEMOVE", "NOTHING", *pixel_of(point))
        yield 0.3
        session = place.ACTIVE
        ok = session is not None and session.preview is not None
        centre = session.preview.centre if ok else None
        check("preview follows the mouse", ok and np.allclose(centre[:2], point[:2], atol=0.06),
              f"centre {None if centre is None else np.round(centre, 3)} for {point}")
        if ok:
            uv = session.preview.uv
            xyz = session.preview.positions
            inside = np.all((uv > 0.05) & (uv < 0.95), axis=1)
            check("preview shows the decal there", inside.any() and
                  np.all(np.abs(xyz[inside, 0] - point[0]) <= 0.5 * session.size + 0.1), "")
    check("nothing written while moving", mesh_bytes(plane.data) == before)
    size0 = place.ACTIVE.size
    send("WHEELUPMOUSE", "PRESS")
    yield 0.2
    check("wheel scales", abs(place.ACTIVE.size - 1.1 * size0) < 1e-9, f"{size0} -> {place.ACTIVE.size}")
    check("the header shows the new size", f"size {place.ACTIVE.size:.3g}" in (place.SHOWN["header"] or ""),
          str(place.SHOWN["header"]))
    send("WHEELUPMOUSE", "PRESS", ctrl=True)
    yield 0.2
    check("ctrl+wheel rotates", abs(place.ACTIVE.rotation - math.radians(15)) < 1e-9, f"{place.ACTIVE.rotation}")
    send("WHEELUPMOUSE", "PRESS", ctrl=True, shift=True)
    yield 0.2
    check("shift gives fine steps", abs(place.ACTIVE.rotation - math.radians(16)) < 1e-9, f"{place.ACTIVE.rotation}")
    send("MOUSEMOVE", "NOTHING", *pixel_of(targets[1]))
    yield 1.0
    screenshot(SHOTS, "gui_live_preview.png")

    # === A click on empty space does nothing and says so
    empty = (region.x + 15, region.y + 15)
    send("MOUSEMOVE", "NOTHING", *empty)
    yield 0.2
    send("LEFTMOUSE", "PRESS")
    send("LEFTMOUSE", "RELEASE")
    yield 0.3
    check("click on empty space keeps the tool running", place.ACTIVE is not None)
    check("click on empty space writes nothing", len(plane.dgpc.decals) == 0 and mesh_bytes(plane.data) == before)

    # === Click commits one undo step
    send("MOUSEMOVE", "NOTHING", *pixel_of(targets[1]))
    yield 0.3
    send("LEFTMOUSE", "PRESS")
    send("LEFTMOUSE", "RELEASE")
    yield 0.5
    plane = bpy.data.objects["Plane"]
    check("click commits", place.ACTIVE is None and len(plane.dgpc.decals) == 1, f"{len(plane.dgpc.decals)} decals")
    check_keys_cleared("after the click")
    if len(plane.dgpc.decals) == 1:
        d = plane.dgpc.decals[0]
        check("committed where the preview was", np.allclose(d.anchor_point[:2], targets[1][:2], atol=0.06)
              and abs(d.size - 1.1) < 1e-6 and abs(d.rotation - math.radians(16)) < 1e-6,
              f"{tuple(d.anchor_point)} size {d.size} rotation {d.rotation}")
    check("the view shows Material Preview", area.spaces.active.shading.type == "MATERIAL")
    committed = mesh_bytes(plane.data)
    with override():
        bpy.ops.ed.undo()
    yield 0.3
    plane = bpy.data.objects["Plane"]
    check("one undo gives back the mesh byte for byte", len(plane.dgpc.decals) == 0 and mesh_bytes(plane.data) == before)
    with override():
        bpy.ops.ed.redo()
    yield 0.3
    plane = bpy.data.objects["Plane"]
    check("one redo gives back the decal", len(plane.dgpc.decals) == 1 and mesh_bytes(plane.data) == committed)

    # === Esc cancels: the mesh stays byte for byte
    before = mesh_bytes(plane.data)
    with override():
        bpy.ops.dgpc.place_decal("INVOKE_DEFAULT")
    yield 0.2
    send("MOUSEMOVE", "NOTHING", *pixel_of((-0.8, -0.8, 0.0)))
    yield 0.3
    send("WHEELDOWNMOUSE", "PRESS")
    yield 0.2
    send("ESC", "PRESS")
    send("ESC", "RELEASE")
    yield 0.3
    plane = bpy.data.objects["Plane"]
    check("esc ends the tool", place.ACTIVE is None)
    check_keys_cleared("after esc")
    check("esc leaves the mesh byte for byte", mesh_bytes(plane.data) == before and len(plane.dgpc.decals) == 1)

    # === Two more decals, then the list; edit one live
    for name, colour, point in (("Green", (0.2, 0.8, 0.2), (0.0, 0.0, 0.0)), ("Orange", (1.0, 0.5, 0.0), (-0.5, 0.5, 0.0))):
        bpy.context.scene.dgpc.image = pattern(name, colour)
        with override():
            bpy.ops.dgpc.place_decal("INVOKE_DEFAULT")
        yield 0.2
        send("MOUSEMOVE", "NOTHING", *pixel_of(point))
        yield 0.3
        send("LEFTMOUSE", "PRESS")
        send("LEFTMOUSE", "RELEASE")
        yield 0.4
    plane = bpy.data.objects["Plane"]
    names = [d.image.name if d.image else None for d in plane.dgpc.decals]
    check("decal list is right", names == ["Arrow", "Green", "Orange"] and plane.dgpc.active_index == 2, str(names))
    with override():
        result = bpy.ops.dgpc.edit_decal("INVOKE_DEFAULT", index=1)
    yield 0.2
    check_keys_shown("while editing")
    send("MOUSEMOVE", "NOTHING", *pixel_of((0.9, 0.9, 0.0)))
    yield 0.3
    send("LEFTMOUSE", "PRESS")
    send("LEFTMOUSE", "RELEASE")
    yield 0.4
    plane = bpy.data.objects["Plane"]
    d = plane.dgpc.decals[1]
    check("edit moves that decal", len(plane.dgpc.decals) == 3 and np.allclose(d.anchor_point[:2], (0.9, 0.9), atol=0.06),
          f"{tuple(d.anchor_point)}")

    # === Reorder with the list's arrow, subdivide, re-apply: the decals stay where they were
    anchors = [tuple(np.round(d.anchor_point, 6)) for d in plane.dgpc.decals]
    plane.dgpc.active_index = 0
    with override():
        bpy.ops.dgpc.move_decal("INVOKE_DEFAULT", direction="UP")
    yield 0.2
    plane = bpy.data.objects["Plane"]
    names = [d.image.name for d in plane.dgpc.decals]
    check("move up puts the decal over the next one", names == ["Green", "Arrow", "Orange"], str(names))
    with override():
        bpy.ops.object.mode_set(mode="EDIT")
        bpy.ops.mesh.select_all(action="SELECT")
        bpy.ops.mesh.subdivide(number_cuts=1)
        bpy.ops.object.mode_set(mode="OBJECT")
        result = bpy.ops.dgpc.reapply_decals("INVOKE_DEFAULT")
    yield 0.3
    plane = bpy.data.objects["Plane"]
    after = [tuple(np.round(d.anchor_point, 6)) for d in plane.dgpc.decals]
    check("re-apply after a subdivision keeps the decals in place", result == {"FINISHED"} and
          sorted(after) == sorted(anchors) and len(plane.data.polygons) == 4 * 1600, str(result))

    # === Screenshot: three decals on a subdivided Suzanne in Material Preview
    if SHOTS:
        yield from suzanne_stack()


def suzanne_stack():
    bpy.ops.object.select_all(action="SELECT")
    bpy.ops.object.delete()
    with override():
        bpy.ops.mesh.primitive_monkey_add(size=2.0)
    suzanne = bpy.context.active_object
    mod = suzanne.modifiers.new("Subdivision", "SUBSURF")
    mod.levels = 2
    with override():
        bpy.ops.object.modifier_apply(modifier=mod.name)
        bpy.ops.object.shade_smooth()
    skin = bpy.data.materials.new("Skin")
    skin.diffuse_color = (0.8, 0.65, 0.55, 1.0)
    suzanne.data.materials.append(skin)
    window, area, region = view3d()
    rv3d = area.spaces.active.region_3d
    rv3d.view_perspective = "PERSP"
    rv3d.view_rotation = Quaternion(Vector((1.0, 0.0, 0.0)), math.radians(80))  # from the front, a little above
    rv3d.view_location = (0.0, 0.0, 0.2)
    rv3d.view_distance = 6.5
    bpy.context.scene.dgpc.size = 0.55
    yield 0.3
    for name, colour, point in (("Blue", (0.1, 0.4, 1.0), (0.0, -0.9, 0.62)),
                                ("Green", (0.2, 0.8, 0.2), (0.22, -0.9, 0.45)),
                                ("Orange", (1.0, 0.5, 0.0), (-0.22, -0.9, 0.42))):
        bpy.context.scene.dgpc.image = pattern(name + " decal", colour)
        with override():
            bpy.ops.dgpc.place_decal("INVOKE_DEFAULT")
        yield 0.2
        send("MOUSEMOVE", "NOTHING", *pixel_of(point))
        yield 0.4
        send("LEFTMOUSE", "PRESS")
        send("LEFTMOUSE", "RELEASE")
        yield 0.5
    check("three decals on Suzanne", len(suzanne.dgpc.decals) == 3, str(len(suzanne.dgpc.decals)))
    area.spaces.active.shading.type = "MATERIAL"
    for k in range(60):  # EEVEE compiles its shaders on the CPU: wait for it
        yield 1.0
        running = getattr(bpy.app, "is_job_running", None)
        if k >= 10 and (running is None or not running("SHADER_COMPILATION")):
            break
    yield 3.0
    screenshot(SHOTS, "gui_stack_material_preview.png")
    with override():
        bpy.ops.dgpc.place_decal("INVOKE_DEFAULT")
    yield 0.2
    send("MOUSEMOVE", "NOTHING", *pixel_of((0.2, -0.95, -0.2)))
    yield 3.0
    screenshot(SHOTS, "gui_live_preview_suzanne.png")
    send("ESC", "PRESS")
    yield 0.2


def start():
    if ADDON_ZIP:
        install_zip(ADDON_ZIP)
    addon_utils.enable("dgpc_decal", default_set=False)
    check("add-on enabled", hasattr(bpy.ops.dgpc, "place_decal"))


drive("gui_place", start, run)
