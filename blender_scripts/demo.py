"""The main job: stamp a decal image onto a subdivided Suzanne, save the .blend,
render it with Cycles and render the distortion view (Solid > Attribute).

    blender -b --factory-startup --python-exit-code 1 --python blender_scripts/demo.py -- [OUT_DIR]

Writes OUT_DIR/decal.png (the image), demo.blend, demo.png and demo_distortion.png.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _addon_path  # noqa: E402

_addon_path.install()

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import stamp_decal  # noqa: E402
from dgpc_decal import bl_compat, render  # noqa: E402


def decal_image(path, size=512):
    """A checkerboard square with an arrow pointing up (+v): shows scale and orientation."""
    v, u = np.mgrid[0:size, 0:size] / size
    checker = ((np.floor(u * 8) + np.floor(v * 8)) % 2).astype(float)
    rgba = np.zeros((size, size, 4))
    rgba[..., 0] = 0.95 - 0.25 * checker
    rgba[..., 1] = 0.55 - 0.35 * checker
    rgba[..., 2] = 0.10 + 0.10 * checker
    rgba[..., 3] = 1.0
    arrow = ((np.abs(u - 0.5) < 0.06) & (v > 0.2) & (v < 0.6)) | ((v >= 0.6) & (v < 0.85) & (np.abs(u - 0.5) < (0.85 - v) * 0.8))
    rgba[arrow, :3] = (0.05, 0.05, 0.08)
    border = (u < 0.02) | (u > 0.98) | (v < 0.02) | (v > 0.98)
    rgba[border, :3] = (0.05, 0.05, 0.08)
    img = bpy.data.images.new("decal", size, size, alpha=True)
    img.pixels.foreach_set(rgba.astype(np.float32).ravel())
    img.filepath_raw = path
    img.file_format = "PNG"
    img.save()
    return path


def suzanne_scene():
    """An empty scene with a subdivided, smooth Suzanne in a blue-grey material, a world
    and a camera framing her; returns her object."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.mesh.primitive_monkey_add(size=2.0)
    suzanne = bpy.context.active_object
    suzanne.name = "Suzanne"
    modifier = suzanne.modifiers.new("Subdivision", "SUBSURF")
    modifier.levels = 2
    bpy.ops.object.modifier_apply(modifier=modifier.name)
    bpy.ops.object.shade_smooth()
    base = bpy.data.materials.new("Skin")
    bl_compat.ensure_node_tree(base)  # 5.x: every material has one (use_nodes is deprecated)
    base.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.35, 0.45, 0.6, 1.0)
    suzanne.data.materials.append(base)

    world = bpy.data.worlds.new("Studio")
    world.color = (0.6, 0.62, 0.66)
    bpy.context.scene.world = world
    render.frame_object(suzanne, direction=(0.5, -1.0, 1.1))
    return suzanne


def main(argv):
    out = os.path.abspath(argv[0] if argv else os.path.join(_addon_path.ROOT, "out"))
    os.makedirs(out, exist_ok=True)
    suzanne = suzanne_scene()
    image = decal_image(os.path.join(out, "decal.png"))
    job = stamp_decal.joblib.parse_job({
        "object": "Suzanne", "point": [0.0, -0.4, 2.0], "size": 0.9, "up": [0.0, 0.0, 1.0],
        "image": image, "output": os.path.join(out, "demo.blend"), "render": os.path.join(out, "demo.png"),
    }, 0)
    record = stamp_decal.execute(job, None)  # the batch's one-job path, on the scene as it is
    if record["status"] != "ok":
        raise RuntimeError(f"demo: the stamp failed: {record['error']}")
    print("demo:", record)
    render.render_png(suzanne, os.path.join(out, "demo_distortion.png"), engine="WORKBENCH")
    print(f"demo: wrote {out}/demo.blend, demo.png (Cycles) and demo_distortion.png (distortion view)")


if __name__ == "__main__":
    main(_addon_path.script_args(sys.argv))
