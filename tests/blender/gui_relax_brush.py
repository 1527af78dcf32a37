"""The relax brush driven by simulated events in Blender's GUI (not part of ctest: it needs
a display). Checked by hand on Debian's Blender 3.4 under Xvfb, Object and Edit Mode:

    Xvfb :97 -screen 0 1400x900x24 &
    MODE=OBJECT|EDIT DISPLAY=:97 LIBGL_ALWAYS_SOFTWARE=1 DGPC_ADDON_PATH=build/addon DGPC_GUI_OUT=/tmp/out.json \
      blender --factory-startup --enable-event-simulate --python tests/blender/gui_relax_brush.py

It invokes dgpc.relax_brush in the 3D View (top, orthographic), turns the wheel (radius x 1.15),
drags one stroke across a jittered 30x30 grid, presses Esc, and writes a JSON: "moved" (vertices
the stroke moved, > 0), "max_z" (0: they stayed in the plane) and "after_undo_moved" (0: one
undo step takes the whole stroke back), plus a screenshot beside it.
"""
import sys, os, json
import bpy
sys.path.insert(0, os.environ["DGPC_ADDON_PATH"])
import addon_utils
out = {}
state = {"step": 0}

def setup():
    addon_utils.enable("dgpc_decal", default_set=False)
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    import numpy as np
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=30, y_subdivisions=30, size=4.0)
    obj = bpy.context.active_object
    me = obj.data
    rng = np.random.default_rng(1)
    co = np.empty(3 * len(me.vertices), np.float32); me.vertices.foreach_get("co", co); co = co.reshape(-1, 3)
    inner = np.all(np.abs(co[:, :2]) < 1.9, axis=1)
    co[inner, :2] += rng.uniform(-0.04, 0.04, (inner.sum(), 2)).astype(np.float32)
    me.vertices.foreach_set("co", co.ravel()); me.update()
    state["before"] = co.copy()
    win = bpy.context.window_manager.windows[0]
    area = max((a for a in win.screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
    region = next(r for r in area.regions if r.type == "WINDOW")
    rv3d = area.spaces.active.region_3d
    rv3d.view_perspective = "ORTHO"
    rv3d.view_rotation = (1, 0, 0, 0)  # top view
    rv3d.view_location = (0, 0, 0)
    rv3d.view_distance = 6.0
    state.update(win=win, area=area, region=region)
    bpy.ops.ed.undo_push(message="setup")
    if os.environ.get("MODE") == "EDIT":
        with bpy.context.temp_override(window=win, area=area, region=region):
            bpy.ops.object.mode_set(mode="EDIT")
            bpy.ops.ed.undo_push(message="edit")

def step():
    s = state["step"]; state["step"] += 1
    win, area, region = state.get("win"), state.get("area"), state.get("region")
    try:
        if s == 0:
            setup(); return 0.5
        cx, cy = region.x + region.width // 2, region.y + region.height // 2
        if s == 1:
            with bpy.context.temp_override(window=win, area=area, region=region):
                r = bpy.ops.dgpc.relax_brush("INVOKE_DEFAULT", radius=0.8)
            out["invoke"] = list(r)
            win.event_simulate(type="MOUSEMOVE", value="NOTHING", x=cx - 100, y=cy)
            return 0.3
        if s == 2:
            out["header"] = True
            win.event_simulate(type="WHEELUPMOUSE", value="PRESS", x=cx - 100, y=cy)
            win.event_simulate(type="LEFTMOUSE", value="PRESS", x=cx - 100, y=cy)
            for k in range(1, 21):
                win.event_simulate(type="MOUSEMOVE", value="NOTHING", x=cx - 100 + 10 * k, y=cy)
            win.event_simulate(type="LEFTMOUSE", value="RELEASE", x=cx + 100, y=cy)
            return 0.5
        if s == 3:
            bpy.ops.screen.screenshot(filepath=os.environ.get("DGPC_GUI_OUT", "relax_brush_gui.json") + ".png") if hasattr(bpy.ops.screen, "screenshot") else None
            win.event_simulate(type="ESC", value="PRESS", x=cx, y=cy)
            return 0.5
        if s == 4:
            import numpy as np
            out["mode"] = bpy.context.active_object.mode
            if bpy.context.active_object.mode == "EDIT":
                import bmesh
                bm = bmesh.from_edit_mesh(bpy.context.active_object.data)
                co = np.array([tuple(v.co) for v in bm.verts], np.float32)
            else:
                me = bpy.context.active_object.data
                co = np.empty(3 * len(me.vertices), np.float32); me.vertices.foreach_get("co", co); co = co.reshape(-1, 3)
            moved = np.any(co != state["before"], axis=1)
            out["moved"] = int(moved.sum()); out["max_z"] = float(np.abs(co[:, 2]).max())
            out["undo"] = [s.name for s in bpy.context.window_manager.undo_stack] if hasattr(bpy.context.window_manager, "undo_stack") else None
            with bpy.context.temp_override(window=win, area=area, region=region):
                bpy.ops.ed.undo()
            if bpy.context.active_object.mode == "EDIT":
                bpy.ops.object.mode_set(mode="OBJECT")
            me = bpy.context.active_object.data
            co2 = np.empty(3 * len(me.vertices), np.float32); me.vertices.foreach_get("co", co2)
            out["after_undo_moved"] = int(np.any(co2.reshape(-1, 3) != state["before"], axis=1).sum())
            raise SystemExit
    except SystemExit:
        json.dump(out, open(os.environ.get("DGPC_GUI_OUT", "relax_brush_gui.json"), "w")); bpy.ops.wm.quit_blender(); return None
    except Exception as e:
        import traceback; out["error"] = traceback.format_exc()
        json.dump(out, open(os.environ.get("DGPC_GUI_OUT", "relax_brush_gui.json"), "w")); bpy.ops.wm.quit_blender(); return None
    return 0.3

bpy.app.timers.register(step, first_interval=1.0, persistent=True)
