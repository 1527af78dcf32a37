"""Times the whole stamp operator on a large mesh in background Blender.

    blender -b --factory-startup --python-exit-code 1 --python blender_scripts/bench_addon.py -- [N]
    .venv/bin/python blender_scripts/bench_addon.py [N]            # bpy 4.5
    .venv313/bin/python blender_scripts/bench_addon.py [N]         # bpy 5.2

Builds an N x N quad grid (default 1000: 1M vertices) with a gentle wave, then
stamps decals of 0.1 x the bounding-box diagonal, as the UI calls the operator
(with its undo step):

- into the named layer 'Decal' with colours (the operator's defaults and the
  scripts' contract): the first stamp (which builds the native mesh), repeated
  stamps at the centre (each replaces the layer's decal), the floor of a repeated
  stamp (an operator with the same name checks, mesh reads and writes and the same
  undo step, computing nothing), and a breakdown of one stamp;
- into the decal stack (no layer named, no colours: the GUI's defaults): new
  decals at places apart, which share one add-on layer in UV tiles, with their
  floor (the mesh reads, the reads of the add-on layers, the write of one);
- and one stamp in Edit Mode.

Prints `name,ms` lines.
"""

import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _addon_path  # noqa: E402

_addon_path.install()

import bpy  # noqa: E402  (first: the bpy module puts addon_utils on sys.path)
import addon_utils  # noqa: E402
import numpy as np  # noqa: E402

from dgpc_decal import bl_compat, bl_mesh, decal_compute, stack, stamping  # noqa: E402


def wave_grid(n):
    w = n + 1
    xs, ys = np.meshgrid(np.linspace(0, 1, w), np.linspace(0, 1, w))
    co = np.stack([xs.ravel(), ys.ravel(), 0.03 * np.sin(6 * xs.ravel()) * np.cos(4 * ys.ravel())], axis=1)
    j, i = np.mgrid[0:n, 0:n]
    a = (j * w + i).ravel()
    corners = np.stack([a, a + 1, a + w + 1, a + w], axis=1).ravel().astype(np.int32)
    mesh = bpy.data.meshes.new("Wave")
    mesh.vertices.add(len(co))
    mesh.vertices.foreach_set("co", co.astype(np.float32).ravel())
    mesh.loops.add(len(corners))
    mesh.loops.foreach_set("vertex_index", corners)
    mesh.polygons.add(n * n)
    bl_compat.set_faces(mesh, np.arange(0, len(corners), 4, dtype=np.int32), np.full(n * n, 4, dtype=np.int32))
    mesh.update(calc_edges=True)
    obj = bpy.data.objects.new("Wave", mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def read_layer(mesh, name, key, width, dtype=np.float32):
    if name in mesh.uv_layers:  # 3.4 lists UV maps apart from the attributes
        return stack.read_uv(mesh, name).ravel()
    out = np.empty(len(mesh.attributes[name].data) * width, dtype=dtype)
    mesh.attributes[name].data.foreach_get(key, out)
    return out


class DGPC_OT_bench_floor(bpy.types.Operator):
    """What a repeated stamp into a named layer costs Blender: the stamp's name checks,
    reads and writes of mesh data, and its undo step, with the last stamp's results
    and no computation."""

    bl_idname = "dgpc.bench_floor"
    bl_label = "Stamp floor"
    bl_options = {"REGISTER", "UNDO"}

    layers = None  # name -> flat array written (the last stamp's)

    def execute(self, context):
        mesh = context.active_object.data
        names = stamping.attribute_names("Decal")
        # In the stamp's order (stack.stamp): Blender copies each shared layer at its
        # first use after an undo step, and what the allocator then reuses follows that.
        bl_mesh.read_arrays(mesh, known=stamping.CACHE.known_arrays(mesh.as_pointer()))
        bl_mesh.check_names(mesh, "Decal", names[0], names[1:])
        layers = DGPC_OT_bench_floor.layers
        bl_mesh.write_uv(mesh, "Decal", layers["Decal"])
        bl_mesh.write_point_floats(mesh, names[1], layers[names[1]])
        bl_mesh.write_point_floats(mesh, names[2], layers[names[2]])
        bl_mesh.write_corner_colors(mesh, names[0], layers[names[0]])
        mesh.update()
        return {"FINISHED"}


class DGPC_OT_bench_stack_floor(bpy.types.Operator):
    """What a new decal of the stack (no layer named, no colours: the GUI's defaults)
    costs Blender: the mesh reads, the reads of every add-on layer (to find room),
    the write of the layer it goes to, its undo step; no computation."""

    bl_idname = "dgpc.bench_stack_floor"
    bl_label = "Stack stamp floor"
    bl_options = {"REGISTER", "UNDO"}

    target = None  # the shared layer the stamps go to

    def execute(self, context):
        mesh = context.active_object.data
        bl_mesh.read_arrays(mesh, known=stamping.CACHE.known_arrays(mesh.as_pointer()))
        read = {name: stack.read_uv(mesh, name) for name in stack.addon_layers(mesh)}
        name = DGPC_OT_bench_stack_floor.target
        bl_mesh.write_uv(mesh, name, read[name])  # what it holds: the stamp writes it whole
        mesh.update()
        return {"FINISHED"}


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            return next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        return "unknown"


CPU = {}  # name -> CPU milliseconds (all threads) of the last ms(f, name) call


def ms(f, name=None):
    """Wall milliseconds of f(); with `name`, its process CPU time goes to CPU[name]
    (steadier than wall time on a shared host)."""
    c0, t0 = time.process_time(), time.perf_counter()
    f()
    wall = 1000 * (time.perf_counter() - t0)
    if name:
        CPU.setdefault(name, []).append(1000 * (time.process_time() - c0))
    return wall


def repeated(name, stamp, floor, places):
    """`stamp` then `floor` at each place (interleaved, so that both see the same
    machine): medians of wall and CPU times, and of their differences."""
    stamps, floors = [], []
    for place in places:
        bpy.context.scene.cursor.location = place
        stamps.append(ms(stamp, name + "_stamp"))
        floors.append(ms(floor, name + "_floor"))
    print(f"{name}_stamp_ms_median,{statistics.median(stamps):.1f}")  # of len(places)
    print(f"{name}_floor_ms,{statistics.median(floors):.1f}")
    print(f"{name}_above_floor_ms,{statistics.median(r - f for r, f in zip(stamps, floors)):.1f}")
    for what in ("stamp", "floor"):
        print(f"  {name}_{what}_cpu_ms,{statistics.median(CPU[name + '_' + what]):.1f}")
    above = [r - f for r, f in zip(CPU[name + "_stamp"], CPU[name + "_floor"])]
    print(f"  {name}_above_floor_cpu_ms,{statistics.median(above):.1f}")


def main(argv):
    n = int(argv[0]) if argv else 1000
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("dgpc_decal", default_set=False)
    obj = wave_grid(n)
    mesh = obj.data
    diag = float(np.linalg.norm(np.array(obj.dimensions)))
    size = 0.1 * diag
    centre = (0.5, 0.5, 0.0)
    bpy.context.scene.cursor.location = centre
    print(f"blender,{bpy.app.version_string}")
    print(f"cpu,{cpu_model()}")
    print(f"vertices,{len(mesh.vertices)}")
    print(f"corners,{len(mesh.loops)}")

    bpy.utils.register_class(DGPC_OT_bench_floor)
    bpy.utils.register_class(DGPC_OT_bench_stack_floor)
    bpy.ops.ed.undo_push(message="start")  # background Blender starts without an undo stack
    # As the UI calls operators: with an undo step (the second positional argument).
    # The operator's defaults: the named layer 'Decal' (the scripts' contract: stamping
    # it again replaces its decal) with distortion colours.
    stamp = lambda: bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", True, size=size, base="CURSOR")  # noqa: E731
    floor = lambda: bpy.ops.dgpc.bench_floor("EXEC_DEFAULT", True)  # noqa: E731
    stamping.CACHE.clear()
    print(f"first_stamp_ms,{ms(stamp, 'first_stamp'):.1f}")
    print(f"  first_stamp_cpu_ms,{statistics.median(CPU['first_stamp']):.1f}")
    names = ("Decal", *stamping.attribute_names("Decal"))
    DGPC_OT_bench_floor.layers = dict(zip(names, (
        read_layer(mesh, names[0], "vector", 2), read_layer(mesh, names[1], "color", 4),
        read_layer(mesh, names[2], "value", 1), read_layer(mesh, names[3], "value", 1))))
    repeated("repeat", stamp, floor, [centre] * 9)

    # One stamp of the named layer, step by step, as the decal stack does it (cached
    # native mesh; after an undo step, so that Blender's copies fall where they do).
    bpy.ops.ed.undo_push(message="breakdown")
    wm = entry = source = patch = colours = None

    def read():
        nonlocal wm
        wm = stack.world_mesh(obj)

    def check():
        nonlocal entry
        entry = wm.entry()

    def locate():
        nonlocal source
        source = decal_compute.resolve_source(entry, point=centre)

    def compute():
        nonlocal patch, colours
        shape = decal_compute.DecalShape(size=size)
        patch = decal_compute.compute_patch(entry, source, shape, with_sigma=True)
        colours = stack._colours(patch, entry)

    print(f"  check_names_ms,{ms(lambda: bl_mesh.check_names(mesh, names[0], names[1], names[2:])):.1f}")
    print(f"  read_arrays_ms,{ms(read):.1f}")
    print(f"  cache_check_ms,{ms(check):.1f}")
    print(f"  nearest_ms,{ms(locate):.1f}")
    print(f"  compute_ms,{ms(compute):.1f}")
    print(f"  reached_vertices,{len(patch.polar_vertices)}")
    print(f"  write_uv_ms,{ms(lambda: bl_mesh.write_uv(mesh, names[0], entry.uv_layer(patch.corners, patch.uv))):.1f}")
    print(f"  write_colors_ms,{ms(lambda: bl_mesh.write_corner_colors(mesh, names[1], colours)):.1f}")

    def points():
        distance, angle = entry.point_layers(patch.polar_vertices, patch.polar_distance, patch.polar_angle)
        bl_mesh.write_point_floats(mesh, names[2], distance)
        bl_mesh.write_point_floats(mesh, names[3], angle)

    print(f"  write_point_attributes_ms,{ms(points):.1f}")

    # The decal stack as the GUI stamps: no layer named (the stack picks a shared
    # layer and a UV tile), no colours; each stamp is a new decal elsewhere.
    stack_stamp = lambda: bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", True, size=size, base="CURSOR",  # noqa: E731
                                                   uv_layer="", write_colors=False)
    stack_floor = lambda: bpy.ops.dgpc.bench_stack_floor("EXEC_DEFAULT", True)  # noqa: E731
    places = [(0.125 + 0.25 * i, 0.125 + 0.25 * j, 0.0) for j in range(4) for i in range(4)]  # disks apart
    bpy.context.scene.cursor.location = places[0]
    print(f"stack_first_decal_ms,{ms(stack_stamp):.1f}")  # makes the shared layer
    DGPC_OT_bench_stack_floor.target = stack.addon_layers(mesh)[0]
    repeated("stack", stack_stamp, stack_floor, places[1:10])
    print(f"  stack_layers,{len(stack.addon_layers(mesh))}")

    bpy.context.scene.cursor.location = centre
    print(f"enter_edit_mode_ms,{ms(lambda: bpy.ops.object.mode_set(mode='EDIT')):.1f}")
    print(f"edit_mode_stamp_ms,{ms(stamp):.1f}")
    print(f"leave_edit_mode_ms,{ms(lambda: bpy.ops.object.mode_set(mode='OBJECT')):.1f}")
    sys.stdout.flush()
    bpy.utils.unregister_class(DGPC_OT_bench_stack_floor)
    bpy.utils.unregister_class(DGPC_OT_bench_floor)
    addon_utils.disable("dgpc_decal", default_set=False)
    bpy.ops.wm.read_factory_settings(use_empty=True)  # frees the undo steps (bpy 4.5 can hang at exit with them)


if __name__ == "__main__":
    main(_addon_path.script_args(sys.argv) if "--" in sys.argv else sys.argv[1:])
