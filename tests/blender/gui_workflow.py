"""Issue 10's "Done when", as a new user does it in Blender's real GUI (Debian's 3.4 under
Xvfb, Mesa's software OpenGL), driven by simulated events as Blender's own UI tests do:

    xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup --enable-event-simulate \
        --python tests/blender/gui_workflow.py

Install the add-on from the legacy zip (DGPC_ADDON_ZIP, into the throw-away user folder
BLENDER_USER_SCRIPTS names) and enable it as Preferences does; on a subdivided Suzanne,
pick an image from a file and place three decals live with the modal tool (mouse moves,
the wheel, a click each); reorder them with the panel's arrow; edit one live; subdivide
the mesh; re-apply; render with Cycles. Asserts that every step did what the user
meant, and that the render shows each decal's image colour at its centre.

Panel buttons are their operators, invoked in the 3D View as the buttons invoke them;
the file browser of the image field is Image > Open's operator with a path. Without
DGPC_ADDON_ZIP the add-on comes from DGPC_ADDON_PATH. Exits 0 when every check passed.
"""

import math
import os
import shutil
import sys
import tempfile

import bpy

ADDON_PATH = os.environ.get("DGPC_ADDON_PATH", "")
ADDON_ZIP = os.environ.get("DGPC_ADDON_ZIP", "")
if not (ADDON_ZIP and os.path.isfile(ADDON_ZIP)):
    ADDON_ZIP = ""
    sys.path.insert(0, ADDON_PATH)

import numpy as np  # noqa: E402
from mathutils import Quaternion, Vector  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from gui_support import check, drive, install_zip, override, pixel_of, send, view3d  # noqa: E402
from test_stack import chain  # noqa: E402  (the material's decal chain, read as the background tests read it)

WORK = tempfile.mkdtemp(prefix="dgpc_gui_workflow_")

# (name, colour, world point the mouse goes to) of the three decals, seen from the front.
# They lie far enough apart that no decal covers another's centre.
DECALS = (("Red", (1.0, 0.0, 0.0), (0.0, -0.9, 0.55)),
          ("Green", (0.0, 1.0, 0.0), (0.55, -0.8, 0.05)),
          ("Blue", (0.0, 0.0, 1.0), (-0.55, -0.8, 0.05)))
SIZE = 0.3
EDITED = (0.0, -1.0, -0.35)  # where the edit moves Blue (below the nose)


def surface_under(point):
    """The world point of the surface under the mouse at `point`'s pixel (what a click hits)."""
    from bpy_extras import view3d_utils

    window, area, region = view3d()
    rv3d = area.spaces.active.region_3d
    x, y = pixel_of(point)
    xy = (x - region.x, y - region.y)
    origin = view3d_utils.region_2d_to_origin_3d(region, rv3d, xy)
    direction = view3d_utils.region_2d_to_vector_3d(region, rv3d, xy)
    hit, location, *_ = bpy.context.scene.ray_cast(bpy.context.evaluated_depsgraph_get(), origin, direction)
    return np.array(location) if hit else None


def click():
    send("LEFTMOUSE", "PRESS")
    send("LEFTMOUSE", "RELEASE")


def solid_png(name, colour):
    """A file of one colour (the user's image on disk)."""
    image = bpy.data.images.new(name, 16, 16, alpha=True)
    image.pixels.foreach_set(np.tile(np.array((*colour, 1.0), dtype=np.float32), 16 * 16))
    path = os.path.join(WORK, f"{name.lower()}.png")
    image.filepath_raw = path
    image.file_format = "PNG"
    image.save()
    bpy.data.images.remove(image)
    return path


def world_of(obj, decal):
    return np.array(obj.matrix_world @ Vector(decal.anchor_point))


def place_live(point, wheel=0):
    """The Place button, then the mouse: over `point`, `wheel` notches, a click."""
    from dgpc_decal import place

    with override():
        result = bpy.ops.dgpc.place_decal("INVOKE_DEFAULT")
    yield 0.2
    send("MOUSEMOVE", "NOTHING", *pixel_of((point[0] + 0.3, point[1], point[2] + 0.2)))  # it follows...
    yield 0.3
    send("MOUSEMOVE", "NOTHING", *pixel_of(point))  # ...to where it goes
    yield 0.3
    following = place.ACTIVE is not None and place.ACTIVE.preview is not None
    for _ in range(abs(wheel)):
        send("WHEELUPMOUSE" if wheel > 0 else "WHEELDOWNMOUSE", "PRESS")
        yield 0.2
    click()
    yield 0.5
    return result == {"RUNNING_MODAL"} and following


def run():
    scene = bpy.context.scene
    # === A subdivided Suzanne in front of the factory camera's view
    with override():
        bpy.ops.object.select_all(action="DESELECT")
        bpy.data.objects["Cube"].select_set(True)
        bpy.ops.object.delete()
        bpy.ops.mesh.primitive_monkey_add(size=2.0)
        suzanne = bpy.context.active_object
        bpy.ops.object.modifier_add(type="SUBSURF")
        suzanne.modifiers[-1].levels = 2
        bpy.ops.object.modifier_apply(modifier=suzanne.modifiers[-1].name)
        bpy.ops.object.shade_smooth()
    skin = bpy.data.materials.new("Skin")
    skin.diffuse_color = (0.7, 0.7, 0.7, 1.0)
    suzanne.data.materials.append(skin)
    faces = len(suzanne.data.polygons)
    check("a subdivided Suzanne", faces > 16 * 400, f"{faces} faces")
    window, area, region = view3d()
    space = area.spaces.active
    space.show_region_ui = True
    rv3d = space.region_3d
    rv3d.view_perspective = "PERSP"
    rv3d.view_rotation = Quaternion(Vector((1.0, 0.0, 0.0)), math.radians(85))  # from the front
    rv3d.view_location = (0.0, 0.0, 0.1)
    rv3d.view_distance = 6.0
    send("MOUSEMOVE", "NOTHING", window.width // 2, window.height // 2)  # the splash screen: Esc closes it
    yield 0.2
    send("ESC", "PRESS")
    send("ESC", "RELEASE")
    yield 0.5

    # === Pick an image (Image > Open in the panel's image field) and place three decals live
    scene.dgpc.size = SIZE
    for name, colour, point in DECALS:
        path = solid_png(name, colour)
        with override():
            bpy.ops.image.open(filepath=path)
        scene.dgpc.image = next(i for i in bpy.data.images if i.filepath and os.path.samefile(
            bpy.path.abspath(i.filepath), path))
        expected = surface_under(point)
        ok = yield from place_live(point, wheel=1 if name == "Green" else 0)
        decals = suzanne.dgpc.decals
        last = decals[-1] if decals else None
        check(f"{name} placed live", ok and last is not None and last.image == scene.dgpc.image and
              expected is not None and np.linalg.norm(world_of(suzanne, last) - expected) < 0.02,
              f"anchor {None if last is None else np.round(world_of(suzanne, last), 3)}, under the mouse "
              f"{None if expected is None else np.round(expected, 3)}")
    decals = suzanne.dgpc.decals
    names = [d.image.name.split(".")[0] for d in decals]
    check("three decals in the stack", names == ["red", "green", "blue"] and suzanne.dgpc.active_index == 2,
          str(names))
    check("the wheel scaled the second", len(decals) == 3 and abs(decals[1].size - 1.1 * SIZE) < 1e-6 and
          abs(decals[0].size - SIZE) < 1e-6, str([round(d.size, 4) for d in decals]))
    check("the view shows Material Preview", space.shading.type == "MATERIAL", space.shading.type)
    for d, (name, _, _) in zip(decals, DECALS):
        d.name = name  # renamed in the list (double click)
    bpy.ops.ed.undo_push(message="rename")
    space.shading.type = "SOLID"  # EEVEE's shader compilation on llvmpipe is slow: not needed further

    # === Reorder: Red one step up the stack (the panel's up arrow)
    suzanne.dgpc.active_index = 0
    with override():
        result = bpy.ops.dgpc.move_decal("INVOKE_DEFAULT", direction="UP")
    yield 0.2
    suzanne = bpy.data.objects["Suzanne"]
    order = [d.name for d in suzanne.dgpc.decals]
    check("reordered", result == {"FINISHED"} and order == ["Green", "Red", "Blue"] and chain(suzanne) == order,
          f"{order}, material chain {chain(suzanne)}")

    # === Edit Blue live: the edit button, the mouse, a click
    suzanne.dgpc.active_index = 2
    with override():
        result = bpy.ops.dgpc.edit_decal("INVOKE_DEFAULT")
    yield 0.2
    expected = surface_under(EDITED)
    send("MOUSEMOVE", "NOTHING", *pixel_of(EDITED))
    yield 0.3
    click()
    yield 0.5
    suzanne = bpy.data.objects["Suzanne"]
    blue = suzanne.dgpc.decals[2]
    check("Blue edited live", result == {"RUNNING_MODAL"} and blue.name == "Blue" and expected is not None and
          np.linalg.norm(world_of(suzanne, blue) - expected) < 0.02 and len(suzanne.dgpc.decals) == 3,
          f"anchor {np.round(world_of(suzanne, blue), 3)}, under the mouse {expected}")

    # === Subdivide the mesh (Edit Mode, select all, Subdivide), then Re-apply Decals
    anchors = {d.name: world_of(suzanne, d) for d in suzanne.dgpc.decals}
    with override():
        bpy.ops.object.mode_set(mode="EDIT")
        bpy.ops.mesh.select_all(action="SELECT")
        bpy.ops.mesh.subdivide(number_cuts=1)
        bpy.ops.object.mode_set(mode="OBJECT")
    suzanne = bpy.data.objects["Suzanne"]
    check("the mesh is subdivided", len(suzanne.data.polygons) == 4 * faces, f"{len(suzanne.data.polygons)} faces")
    with override():
        result = bpy.ops.dgpc.reapply_decals("INVOKE_DEFAULT")
    yield 0.3
    suzanne = bpy.data.objects["Suzanne"]
    moved = {d.name: float(np.linalg.norm(world_of(suzanne, d) - anchors[d.name])) for d in suzanne.dgpc.decals}
    # In place: on the new faces, at the surface point nearest the old anchor (a subdivided
    # quad that is not planar lies a little off the old one).
    check("re-applied in place", result == {"FINISHED"} and max(moved.values()) < 1e-3 * SIZE, str(moved))
    n_corners = len(suzanne.data.loops)
    for d in suzanne.dgpc.decals:
        layer = suzanne.data.uv_layers.get(d.uv_layer)
        uv = np.empty(2 * n_corners, dtype=np.float32)
        if layer is not None:
            layer.data.foreach_get("uv", uv)
        uv = uv.reshape(-1, 2)
        mine = np.any(uv != -1.0, axis=1) & (np.abs(uv[:, 0] - d.tile - 0.5) < 1.0)  # its tile of the layer
        covered = int(np.count_nonzero(mine)) if layer is not None else 0
        check(f"{d.name} has UVs on the new faces", d.kind == "LAYER" and covered > 0, f"{covered} corners")

    # === Render (F12): the factory camera aligned to the view, a sun from the front
    with override():
        bpy.ops.view3d.camera_to_view()
        bpy.ops.object.light_add(type="SUN", rotation=(math.radians(70), 0.0, 0.0))
    bpy.context.active_object.data.energy = 3.0
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 8
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 160, 100, 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = os.path.join(WORK, "render.png")
    yield 0.2
    with override():
        bpy.ops.render.render(write_still=True)
    yield 0.2
    from bpy_extras.object_utils import world_to_camera_view

    image = bpy.data.images.load(scene.render.filepath)
    width, height = image.size
    px = np.array(image.pixels[:]).reshape(height, width, 4)[:, :, :3]
    for d in suzanne.dgpc.decals:
        uvw = world_to_camera_view(scene, scene.camera, Vector(world_of(suzanne, d)))
        i, j = int(uvw.y * height), int(uvw.x * width)
        rgb = px[i, j] if 0 <= i < height and 0 <= j < width else np.zeros(3)
        want = {"Red": 0, "Green": 1, "Blue": 2}[d.name]
        others = np.delete(rgb, want)
        check(f"the render shows {d.name} at its centre", rgb[want] > 0.05 and rgb[want] > 2.0 * others.max(),
              f"pixel ({j}, {i}) {np.round(rgb, 3)}")


def start():
    if ADDON_ZIP:
        install_zip(ADDON_ZIP)
    result = bpy.ops.preferences.addon_enable(module="dgpc_decal")
    check("enabled as Preferences does", result == {"FINISHED"} and hasattr(bpy.ops.dgpc, "place_decal"))


drive("gui_workflow", start, run, cleanup=lambda: shutil.rmtree(WORK, ignore_errors=True))
