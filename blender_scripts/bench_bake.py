"""Bake speed: three decals (colour; colour + normal; colour + roughness) on a subdivided
Suzanne with its own UV map, every channel baked at each size, Cycles on the CPU.

    python blender_scripts/bench_bake.py [--samples N] [--mesh-decal] [SIZE ...]   # bpy (default 1024 2048)
    blender -b --factory-startup --python blender_scripts/bench_bake.py -- [--samples N] [--mesh-decal] [SIZE ...]

--mesh-decal extracts the third decal as a mesh-decal object (baked selected-to-active).

Comparing two Blenders' bakes (same scene, same UVs: a plane, as Suzanne's smart UV
project differs between versions):

    python blender_scripts/bench_bake.py --plane DIR_A [SIZE]         # bakes into DIR_A (default 64)
    blender -b --factory-startup --python blender_scripts/bench_bake.py -- --plane DIR_B [SIZE]
    python blender_scripts/bench_bake.py --compare DIR_A DIR_B       # per channel: mean and max |A - B|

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


def plane_scene():
    """A 2 x 2 plane (8 x 8 quads) with planar UVs (u = x / 2) and one rotated decal: colour,
    a normal map of sines, roughness 0.2."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("dgpc_decal", default_set=False)
    n, h = 8, 0.25
    verts = [(i * h, j * h, 0.0) for j in range(n + 1) for i in range(n + 1)]
    faces = [(j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i)
             for j in range(n) for i in range(n)]
    mesh = bpy.data.meshes.new("Asset")
    mesh.from_pydata(verts, [], faces)
    obj = bpy.data.objects.new("Asset", mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    layer = mesh.uv_layers.new(name="UVMap")
    for loop in mesh.loops:
        co = mesh.vertices[loop.vertex_index].co
        layer.data[loop.index].uv = (co.x * 0.5, co.y * 0.5)
    mat = bpy.data.materials.new("Asset")
    mat.use_nodes = True
    principled = next(x for x in mat.node_tree.nodes if x.bl_idname == "ShaderNodeBsdfPrincipled")
    principled.inputs["Base Color"].default_value = (0.0, 1.0, 0.0, 1.0)
    principled.inputs["Roughness"].default_value = 0.8
    mesh.materials.append(mat)
    image("Red", (1, 0, 0, 1))
    bumps = bpy.data.images.new("Bumps", 16, 16, alpha=True)
    bumps.colorspace_settings.name = "Non-Color"
    x, y = np.meshgrid((np.arange(16) + 0.5) / 16, (np.arange(16) + 0.5) / 16)
    v = np.stack([0.5 * np.sin(2 * np.pi * x), 0.4 * np.cos(2 * np.pi * y), np.ones_like(x)], axis=-1)
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    bumps.pixels.foreach_set(np.concatenate([0.5 * v + 0.5, np.ones_like(x)[..., None]], axis=-1)
                             .astype(np.float32).ravel())
    bpy.context.scene.cursor.location = (1.0, 1.0, 0.0)
    bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", uv_layer="", base="CURSOR", size=1.0, rotation=0.4,
                             show_result=False, image="Red", normal_image="Bumps", use_roughness=True,
                             roughness=0.2)
    return obj


def bake_plane(folder, size):
    from dgpc_decal import bake

    os.makedirs(folder, exist_ok=True)
    bake.bake_decals(plane_scene(), size=size, folder=os.path.abspath(folder), log=print)


def compare(a, b):
    """Mean and max |a - b| (in 1/255) of each channel's PNG in two bake folders."""
    from dgpc_decal import bake_logic

    for channel in bake_logic.CHANNELS:
        name = f"Asset_{bake_logic.SUFFIX[channel]}.png"
        px = []
        for folder in (a, b):
            img = bpy.data.images.load(os.path.abspath(os.path.join(folder, name)))
            img.colorspace_settings.name = "Non-Color"  # the stored bytes, not decoded
            p = np.empty(len(img.pixels), dtype=np.float32)
            img.pixels.foreach_get(p)
            px.append(p.reshape(-1, 4)[:, :3] * 255)
        d = np.abs(px[0] - px[1])
        print(f"{channel.lower()}: mean {d.mean():.3f}/255, max {d.max():.0f}/255, "
              f"{int((d.max(axis=1) > 2.5).sum())} of {len(d)} texels over 2/255")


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
    if args[:1] == ["--plane"]:
        bake_plane(args[1], int(args[2]) if len(args) > 2 else 64)
        raise SystemExit(0)
    if args[:1] == ["--compare"]:
        compare(args[1], args[2])
        raise SystemExit(0)
    samples = None
    if "--samples" in args:
        k = args.index("--samples")
        samples = int(args[k + 1])
        del args[k:k + 2]
    mesh_decal = "--mesh-decal" in args
    args = [a for a in args if a != "--mesh-decal"]
    main([int(a) for a in args] or [1024, 2048], samples, mesh_decal)
