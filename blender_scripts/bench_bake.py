"""Bake speed: three decals (colour; colour + normal; colour + roughness) on a subdivided
Suzanne with its own UV map, every channel baked at each size, Cycles on the CPU.

    python blender_scripts/bench_bake.py [--samples N] [--mesh-decal] [SIZE ...]   # bpy (default 1024 2048)
    blender -b --factory-startup --python blender_scripts/bench_bake.py -- [--samples N] [--mesh-decal] [SIZE ...]

--mesh-decal extracts the third decal as a mesh-decal object (baked selected-to-active).

Prints one line per channel and a total per size (samples per texel: the bake's default, 1).
"""

import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _addon_path  # noqa: E402

_addon_path.install()

import bpy  # noqa: E402
import addon_utils  # noqa: E402
import numpy as np  # noqa: E402


def image(name, rgba, data=False):
    img = bpy.data.images.new(name, 64, 64, alpha=True)
    if data:
        img.colorspace_settings.name = "Non-Color"
    img.pixels.foreach_set(np.tile(np.asarray(rgba, dtype=np.float32), 64 * 64))
    return img


def scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("dgpc_decal", default_set=False)
    bpy.ops.mesh.primitive_monkey_add()
    obj = bpy.context.active_object
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.mesh.subdivide(number_cuts=1)
    bpy.ops.uv.smart_project(island_margin=0.02)
    bpy.ops.object.mode_set(mode="OBJECT")
    image("Red", (1, 0, 0, 1))
    image("Blue", (0, 0, 1, 1))
    image("Tilted", (0.65, 0.5, 0.977, 1), data=True)
    stamps = [((0.0, -3.0, 0.45), dict(image="Red")),
              ((0.45, -3.0, -0.1), dict(image="Blue", normal_image="Tilted")),
              ((-0.45, -3.0, -0.1), dict(image="Red", use_roughness=True, roughness=0.2))]
    from mathutils import Vector

    for origin, kwargs in stamps:
        hit, location, _, _ = obj.ray_cast(Vector(origin), Vector((0, 1, 0)))
        bpy.context.scene.cursor.location = location
        bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", uv_layer="", base="CURSOR", size=0.3, show_result=False, **kwargs)
    return obj


def main(sizes, samples=None, mesh_decal=False):
    from dgpc_decal import bake

    samples = samples or bake.SAMPLES
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    print(f"Blender {bpy.app.version_string}, {cpu}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}, "
          f"{samples} samples per texel")
    for size in sizes:
        obj = scene()
        if mesh_decal:
            bpy.ops.dgpc.extract_decal("EXEC_DEFAULT", index=2)
        print(f"{len(obj.data.vertices)} vertices, {len(obj.data.polygons)} faces, 3 decals"
              f"{' (one a mesh-decal object)' if mesh_decal else ''}, size {size}")
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            bake.bake_decals(obj, size=size, folder=folder, samples=samples, log=print)
            print(f"total {size}x{size}: {time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    samples = None
    if "--samples" in args:
        k = args.index("--samples")
        samples = int(args[k + 1])
        del args[k:k + 2]
    mesh_decal = "--mesh-decal" in args
    args = [a for a in args if a != "--mesh-decal"]
    main([int(a) for a in args] or [1024, 2048], samples, mesh_decal)
