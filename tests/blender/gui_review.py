"""The decal stack's undo in Blender's real GUI (Debian's 3.4 under Xvfb), as an artist
uses it: every stack operator, run as the panel runs it, is one undo step. One undo
gives back the state before it exactly (mesh bytes, UV maps, attributes, materials and
their nodes, node groups, obj.dgpc.decals), one redo the result; in Object Mode and in
Edit Mode. With SCREENSHOT_DIR it saves the N-panel with a few decals.

    xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup --enable-event-simulate \\
        --python tests/blender/gui_review.py -- [SCREENSHOT_DIR]

DGPC_ADDON_PATH names the built add-on folder. Exits 0 when every check passed, else 1.
"""

import os
import sys

import bpy

sys.path.insert(0, os.environ.get("DGPC_ADDON_PATH", ""))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
SHOTS = sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv and len(sys.argv) > sys.argv.index("--") + 1 else None

import addon_utils  # noqa: E402
from mathutils import Quaternion  # noqa: E402

import numpy as np  # noqa: E402
from gui_support import check, drive, override, pixel_of, screenshot, send, view3d  # noqa: E402
from test_stack import mesh_bytes  # noqa: E402

def pattern(name, colour, size=32):
    img = np.zeros((size, size, 4), dtype=np.float32)
    img[...] = (*colour, 1.0)
    img[: size // 4] = (1.0, 1.0, 1.0, 1.0)  # a white band on top: up is visible
    image = bpy.data.images.new(name, size, size, alpha=True)
    image.pixels.foreach_set(img.ravel())
    image.pack()
    return image


def state():
    """Everything of the file a stack operator may change, by value."""
    def sockets(node):
        out = []
        for s in node.inputs:
            v = getattr(s, "default_value", None)
            try:
                out.append(tuple(round(float(x), 6) for x in v))
            except TypeError:
                out.append(round(float(v), 6) if isinstance(v, (int, float)) else None)
        return tuple(out)

    def tree(t):
        if t is None:
            return None
        return (sorted((n.name, n.bl_idname, n.label, sockets(n), getattr(getattr(n, "node_tree", None), "name", None),
                        getattr(getattr(n, "image", None), "name", None), getattr(n, "uv_map", None)) for n in t.nodes),
                sorted((l.from_node.name, l.from_socket.identifier, l.to_node.name, l.to_socket.identifier)
                       for l in t.links))

    objects = {}
    for obj in bpy.data.objects:
        if obj.mode == "EDIT":
            obj.update_from_editmode()  # the mesh as Edit Mode has it
        entry = {"parent": obj.parent.name if obj.parent else None, "slots": [s.material.name if s.material else None
                                                                             for s in obj.material_slots]}
        if obj.type == "MESH":
            mesh = obj.data
            co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
            mesh.vertices.foreach_get("co", co)
            uvs = {}
            for layer in mesh.uv_layers:  # (not attributes in 3.4)
                uv = np.empty(len(layer.data) * 2, dtype=np.float32)
                layer.data.foreach_get("uv", uv)
                uvs[layer.name] = uv.tobytes()
            entry["mode"] = obj.mode
            entry["mesh"] = (mesh.name, mesh_bytes(mesh), co.tobytes(), uvs,
                             mesh.uv_layers.active.name if mesh.uv_layers.active else None,
                             [m.name if m else None for m in mesh.materials])
            entry["decals"] = [(d.name, d.uid, d.kind, d.uv_layer, d.tile, d.opacity, d.hide,
                                d.image.name if d.image else None, d.anchor_face, tuple(d.anchor_point),
                                d.decal_object.name if d.decal_object else None) for d in obj.dgpc.decals]
            entry["active"] = obj.dgpc.active_index
        objects[obj.name] = entry
    return {"objects": objects,
            "materials": {m.name: tree(m.node_tree) for m in bpy.data.materials},
            "groups": {g.name: tree(g) for g in bpy.data.node_groups},
            "images": sorted(i.name for i in bpy.data.images)}


def first_difference(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b), key=str):
            if k not in a or k not in b:
                return f"{path}/{k}: only {'after' if k not in a else 'before'}"
            d = first_difference(a[k], b[k], f"{path}/{k}")
            if d:
                return d
        return ""
    return "" if a == b else f"{path}: differs {str(a)[:200]} | {str(b)[:200]}"


def undoable(label, call):
    """Run `call` (an operator as the panel runs it), then one undo and one redo."""
    before = state()
    result = call()
    yield 0.3
    after = state()
    check(f"{label}: changes something", result in ({"FINISHED"}, {"RUNNING_MODAL"}) and after != before, str(result))
    with override():
        bpy.ops.ed.undo()
    yield 0.3
    undone = state()
    check(f"{label}: one undo gives back the state before", undone == before, first_difference(before, undone))
    with override():
        bpy.ops.ed.redo()
    yield 0.3
    redone = state()
    check(f"{label}: one redo gives back the result", redone == after, first_difference(after, redone))


def op(name, **kwargs):
    """As a panel button runs it: invoked, with an undo push (bpy.ops pushes none unless told)."""
    def call():
        with override():
            return getattr(bpy.ops.dgpc, name)("INVOKE_DEFAULT", True, **kwargs)
    return call


def fits_the_sidebar(sidebar):
    """The panel's own labels, measured in the UI font: each fits the default sidebar
    next to its icon (Blender cuts the middle out of a label that does not: "Decals follo…")."""
    import blf

    from dgpc_decal import decal_logic, ui

    scale = bpy.context.preferences.system.ui_scale
    blf.size(0, 11 * scale) if bpy.app.version >= (4, 0, 0) else blf.size(0, 11 * scale, 72)
    room = sidebar.width - 70 * scale  # panel margins, the icon, the label's padding
    labels = [ui.SHARED_LABEL.format(users=12), ui.MODIFIER_LABEL, ui.NO_ROOM_LABEL,
              decal_logic.stretch_words(10.0).capitalize(), decal_logic.stretch_words(0.5).capitalize(),
              f"In {decal_logic.layer_name(6)}, tile 24"]
    for text in labels:
        width = blf.dimensions(0, text)[0]
        check(f"label fits the sidebar: {text!r}", width <= room, f"{width:.0f} px of {room:.0f}")


def run():
    bpy.ops.object.select_all(action="SELECT")
    bpy.ops.object.delete()
    with override():
        bpy.ops.mesh.primitive_grid_add(x_subdivisions=24, y_subdivisions=24, size=4.0)
    plane = bpy.context.active_object
    plane.name = "Plane"
    paint = bpy.data.materials.new("Paint")
    paint.use_nodes = True
    plane.data.materials.append(paint)
    window, area, region = view3d()
    space = area.spaces.active
    space.show_region_ui = True
    rv3d = space.region_3d
    rv3d.view_perspective = "ORTHO"
    rv3d.view_rotation = Quaternion((1.0, 0.0, 0.0, 0.0))
    rv3d.view_location = (0.0, 0.0, 0.0)
    rv3d.view_distance = 6.0
    settings = bpy.context.scene.dgpc
    settings.image = pattern("Arrow", (0.1, 0.5, 1.0))
    settings.size = 1.0
    settings.show_result = False
    send("MOUSEMOVE", "NOTHING", window.width // 2, window.height // 2)
    yield 0.2
    send("ESC", "PRESS")
    send("ESC", "RELEASE")
    yield 0.5
    bpy.ops.ed.undo_push(message="start")

    for k, x in enumerate((-0.9, -0.5, 0.6)):  # Stamp, as the panel's button runs it
        bpy.context.scene.cursor.location = (x, 0.2 * k, 0.0)
        yield from undoable(f"stamp_decal {k + 1}", op("stamp_decal"))

    # Place: a live placement committed by a click
    def place_commit():
        with override():
            result = bpy.ops.dgpc.place_decal("INVOKE_DEFAULT")
        send("MOUSEMOVE", "NOTHING", *pixel_of((0.2, -1.0, 0.0)))
        return result

    before = state()
    result = place_commit()
    yield 0.4
    send("LEFTMOUSE", "PRESS")
    send("LEFTMOUSE", "RELEASE")
    yield 0.5
    after = state()
    check("place_decal commit: a fourth decal", len(bpy.data.objects["Plane"].dgpc.decals) == 4, str(result))
    with override():
        bpy.ops.ed.undo()
    yield 0.3
    check("place_decal commit: one undo gives back the state before", state() == before,
          first_difference(before, state()))
    with override():
        bpy.ops.ed.redo()
    yield 0.3
    check("place_decal commit: one redo gives back the result", state() == after, first_difference(after, state()))

    # Edit: re-enter placement for decal 1, move it, click
    before = state()
    with override():
        result = bpy.ops.dgpc.edit_decal("INVOKE_DEFAULT", index=0)
    yield 0.2
    send("MOUSEMOVE", "NOTHING", *pixel_of((-1.2, 1.2, 0.0)))
    yield 0.4
    send("LEFTMOUSE", "PRESS")
    send("LEFTMOUSE", "RELEASE")
    yield 0.5
    after = state()
    check("edit_decal commit: the decal moved", after != before, str(result))
    with override():
        bpy.ops.ed.undo()
    yield 0.3
    check("edit_decal commit: one undo gives back the state before", state() == before,
          first_difference(before, state()))
    with override():
        bpy.ops.ed.redo()
    yield 0.3
    check("edit_decal commit: one redo gives back the result", state() == after, first_difference(after, state()))

    yield from undoable("move_decal", op("move_decal", index=0, direction="UP"))
    bpy.context.scene.cursor.location = (-0.4, 0.1, 0.0)  # over decals 1 and 2: in another layer
    yield from undoable("reapply_decals", op("reapply_decals"))
    yield from undoable("extract_decal", op("extract_decal", index=1))
    yield from undoable("remove_decal (a layer decal)", op("remove_decal", index=0))
    yield from undoable("remove_decal (an object decal)", op("remove_decal", index=0))

    # Edit Mode: the stack writes in Object Mode and comes back; undo must still be exact
    with override():
        bpy.ops.object.mode_set("EXEC_DEFAULT", True, mode="EDIT")  # Tab: an undo step of its own
    yield 0.3
    bpy.context.scene.cursor.location = (1.2, -1.2, 0.0)
    yield from undoable("stamp_decal in Edit Mode", op("stamp_decal"))
    yield from undoable("remove_decal in Edit Mode", op("remove_decal", index=0))
    with override():
        bpy.ops.object.mode_set("EXEC_DEFAULT", True, mode="OBJECT")
    yield 0.3

    # Make Single User, offered for a linked duplicate
    with override():
        bpy.ops.object.duplicate_move_linked()
    yield 0.3
    bpy.context.view_layer.objects.active = bpy.data.objects["Plane"]
    bpy.ops.ed.undo_push(message="linked duplicate")
    if SHOTS:  # the panel's warnings: a shared mesh, a modifier
        plane = bpy.data.objects["Plane"]
        plane.modifiers.new("Subdivision", "SUBSURF")
        window, area, region = view3d()
        sidebar = next(r for r in area.regions if r.type == "UI")
        for _ in range(3):
            send("WHEELDOWNMOUSE", "PRESS", sidebar.x + sidebar.width - 8, sidebar.y + sidebar.height // 2, ctrl=True)
            yield 0.2
        yield 1.0
        screenshot(SHOTS, "gui_review_warnings.png")
        plane.modifiers.remove(plane.modifiers[0])
        bpy.ops.ed.undo_push(message="no modifier")
    yield from undoable("make_single_user", op("make_single_user"))

    # The panel with a few decals, at the default sidebar width
    plane = bpy.data.objects["Plane"]
    for obj in bpy.context.selected_objects:
        obj.select_set(obj == plane)
    bpy.context.view_layer.objects.active = plane
    for k, x in enumerate((-1.0, 0.0, 1.0)):
        bpy.context.scene.cursor.location = (x, -0.5, 0.0)
        with override():
            bpy.ops.dgpc.stamp_decal("INVOKE_DEFAULT", True)
        yield 0.2
    plane.dgpc.decals[-1].name = "Shop Sign Left Corner"
    sidebar = next(r for r in area.regions if r.type == "UI")
    check("the sidebar has its default width", sidebar.width < 400, str(sidebar.width))
    fits_the_sidebar(sidebar)
    for _ in range(3):
        send("WHEELDOWNMOUSE", "PRESS", sidebar.x + sidebar.width - 8, sidebar.y + sidebar.height // 2, ctrl=True)
        yield 0.2
    yield 1.0
    screenshot(SHOTS, "gui_review_panel.png")


def start():
    addon_utils.enable("dgpc_decal", default_set=False)
    check("add-on enabled", hasattr(bpy.ops.dgpc, "stamp_decal"))


drive("gui_review", start, run)
