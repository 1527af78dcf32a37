"""README pictures: a stack of three decals (colour; colour + normal map; colour +
roughness) on a subdivided Suzanne with its own UV map, rendered live, then baked,
exported to .glb, re-imported into an empty scene and rendered again the same way.

    python blender_scripts/bake_before_after.py OUT_DIR [SIZE]     # bpy 4.5 / 5.x

Writes OUT_DIR/bake_live.png and OUT_DIR/bake_reimported.png and prints the mean
absolute difference of the two renders.
"""

import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _addon_path  # noqa: E402

_addon_path.install()

import bpy  # noqa: E402
import numpy as np  # noqa: E402
from mathutils import Vector  # noqa: E402

import bench_bake  # noqa: E402


def bumps(name, n=64):
    image = bpy.data.images.new(name, n, n, alpha=True)
    image.colorspace_settings.name = "Non-Color"
    x, y = np.meshgrid((np.arange(n) + 0.5) / n, (np.arange(n) + 0.5) / n)
    v = np.stack([0.6 * np.sin(6 * np.pi * x), 0.6 * np.sin(6 * np.pi * y), np.ones_like(x)], axis=-1)
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    image.pixels.foreach_set(np.concatenate([0.5 * v + 0.5, np.ones_like(x)[..., None]], axis=-1)
                             .astype(np.float32).ravel())
    return image


def stage():
    scene = bpy.context.scene
    cam_data = bpy.data.cameras.new("Camera")
    cam = bpy.data.objects.new("Camera", cam_data)
    cam.location = (0.8, -4.6, 1.0)
    cam.rotation_euler = (Vector((0, 0, 0)) - cam.location).to_track_quat("-Z", "Y").to_euler()
    scene.collection.objects.link(cam)
    scene.camera = cam
    sun_data = bpy.data.lights.new("Sun", type="SUN")
    sun_data.energy = 4.0
    sun = bpy.data.objects.new("Sun", sun_data)
    sun.rotation_euler = (math.radians(55), 0.0, math.radians(25))
    scene.collection.objects.link(sun)
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 32
    scene.cycles.seed = 1
    scene.cycles.use_denoising = False
    scene.view_settings.view_transform = "Standard"
    scene.render.resolution_x, scene.render.resolution_y = 320, 240
    scene.render.resolution_percentage = 100


def render(path):
    bpy.context.scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(path)
    px = np.empty(len(image.pixels), dtype=np.float32)
    image.pixels.foreach_get(px)
    bpy.data.images.remove(image)
    return px.reshape(-1, 4)[:, :3]


def main(out_dir, size):
    from dgpc_decal import bake

    obj = bench_bake.scene()  # Suzanne, its own UVs, three decals
    bpy.ops.object.shade_smooth()
    mat_name = obj.material_slots[0].material.name
    decal = obj.dgpc.decals[1]
    decal.normal_image = bumps("Bumps")
    stage()
    live = render(os.path.join(out_dir, "bake_live.png"))
    with tempfile.TemporaryDirectory() as folder:
        bake.bake_decals(obj, size=size, folder=folder, log=print)
        glb = os.path.join(folder, "suzanne.glb")
        for o in bpy.context.view_layer.objects:
            o.select_set(o == obj)
        with bake.export_without_decal_layers(obj):  # as stamp_decal.py --export: the asset's UV map only
            bpy.ops.export_scene.gltf(filepath=glb, export_format="GLB", use_selection=True, **bake.gltf_options())
        bpy.ops.wm.read_factory_settings(use_empty=True)
        if "bool" not in vars(np):  # Debian's 3.4.1 importer still uses np.bool, gone from its NumPy
            np.bool = bool
        bpy.ops.import_scene.gltf(filepath=glb)
        stage()
        again = render(os.path.join(out_dir, "bake_reimported.png"))
    print(f"mean |live - re-imported| = {np.abs(live - again).mean() * 255:.2f}/255 "
          f"(material {mat_name}, bake {size}x{size})")


if __name__ == "__main__":
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    main(os.path.abspath(args[0]), int(args[1]) if len(args) > 1 else 1024)
