"""Times live placement's update, the function the modal tool calls on every mouse move,
without the GUI:

    .venv/bin/python blender_scripts/bench_place.py [N ...]                   # bpy 4.x
    blender -b --factory-startup --python-exit-code 1 --python blender_scripts/bench_place.py -- [N ...]
    xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup --python blender_scripts/bench_place.py -- [N ...]

For each N (default 316 and 1000: 100k and 1M vertices) it builds an N x N quad grid
with a gentle wave and moves a decal of 0.1 x the bounding-box diagonal along a path
of 40 mouse positions over the middle of the mesh. Each move is timed by part:
ray (Scene.ray_cast from above on the evaluated mesh), locate (nearest point on the
cage, SurfaceLocator), dgpc (the solver's window query over the decal's rectangle),
uv (_dgpc.decal_preview: the faces meeting the rectangle, their vertices' UVs and
lifted positions, triangles), triangles (the Python wrapping of that), batch (GPU
batch: only with a GPU, i.e. when Blender runs with a window, e.g. under Xvfb).
Prints `name,value` lines with medians (min-max) over the moves (after two warm-up
moves). With a window it quits Blender at the end (exit code 0).
"""

import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _addon_path  # noqa: E402

_addon_path.install()

import bpy  # noqa: E402
import addon_utils  # noqa: E402
import numpy as np  # noqa: E402
from mathutils import Vector  # noqa: E402

from bench_addon import wave_grid  # noqa: E402
from dgpc_decal import decal_compute, stack  # noqa: E402


def empty_scene():
    """Every object and mesh removed. Not wm.read_factory_settings: after it, Blender 3.4
    with a window (Xvfb) segfaults on quit, even with no add-on and nothing else run
    (`read_factory_settings(use_empty=True); quit_blender()` is enough)."""
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for mesh in list(bpy.data.meshes):
        bpy.data.meshes.remove(mesh)


def bench(n, moves=40):
    empty_scene()
    obj = wave_grid(n)
    diag = float(np.linalg.norm(np.array(obj.dimensions)))
    size = 0.1 * diag
    t0 = time.perf_counter()
    wm = stack.world_mesh(obj)
    placer = decal_compute.Placer(stack.CACHE, wm.world, key=wm.key)
    setup = time.perf_counter() - t0
    drawer = None
    if not bpy.app.background:
        from dgpc_decal import preview
        from gpu_extras.batch import batch_for_shader

        shader = preview.shader()
        drawer = lambda p: batch_for_shader(shader, "TRIS", {"pos": p.positions, "texCoord": p.uv},  # noqa: E731
                                            indices=p.indices)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    scene = bpy.context.scene
    shape = decal_compute.DecalShape(size=size, up=(0.0, 1.0, 0.0))
    parts = {k: [] for k in ("ray", "locate", "dgpc", "uv", "triangles", "batch", "total")}
    faces = []
    path = [(0.35 + 0.3 * k / moves, 0.45 + 0.1 * np.sin(k / 5)) for k in range(moves + 2)]
    for k, (x, y) in enumerate(path):
        t_ray = time.perf_counter()
        hit, location, *_ = scene.ray_cast(depsgraph, Vector((x, y, 2.0)), Vector((0.0, 0.0, -1.0)))
        ray = time.perf_counter() - t_ray
        assert hit, (x, y)
        timings = {}
        preview = placer.update(tuple(location), shape, timings)
        batch = 0.0
        if drawer is not None:
            t_batch = time.perf_counter()
            drawer(preview)
            batch = time.perf_counter() - t_batch
        if k < 2:
            continue
        timings.update(ray=ray, batch=batch)
        timings["total"] += ray + batch
        for key in parts:
            parts[key].append(1000 * timings[key])
        faces.append(len(preview.patch.faces))
    print(f"blender,{bpy.app.version_string}")
    print(f"vertices,{len(obj.data.vertices)}")
    print(f"decal_faces,{int(statistics.median(faces))}")
    print(f"setup_ms,{1000 * setup:.0f}")
    for key, values in parts.items():
        if key == "batch" and drawer is None:
            print("batch_ms,n/a (background: no GPU)")
            continue
        print(f"{key}_ms,{statistics.median(values):.2f} ({min(values):.2f}-{max(values):.2f})")


def main(argv):
    addon_utils.enable("dgpc_decal", default_set=False)
    for n in [int(a) for a in argv] or [316, 1000]:
        bench(n)


if __name__ == "__main__":
    main(_addon_path.script_args(sys.argv) if "--" in sys.argv else sys.argv[1:])
    if not bpy.app.background:
        empty_scene()  # quit saves the session to quit.blend: not a 1M-vertex grid
        bpy.ops.wm.quit_blender()
