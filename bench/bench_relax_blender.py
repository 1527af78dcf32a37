"""Blender's side of a relax brush dab (issue 11): the core's part against Blender's
write of the moved positions, Object Mode and Edit Mode, on grids of growing size.

    DGPC_ADDON_PATH=build/addon .venv/bin/python bench/bench_relax_blender.py [--sizes 316,1000] [--dabs 30]
    DGPC_ADDON_PATH=build/addon blender -b --factory-startup --python bench/bench_relax_blender.py -- ...

Prints CSV: blender,mode,n_vertices,dabs,moved,core_ms,write_ms (medians over the dabs)."""

import argparse
import os
import sys

import bpy
import addon_utils  # noqa: E402  (after bpy)
import numpy as np

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
parser = argparse.ArgumentParser()
parser.add_argument("--sizes", default="316,1000")
parser.add_argument("--dabs", type=int, default=30)
args = parser.parse_args(argv)
sys.path.insert(0, os.environ.get("DGPC_ADDON_PATH", "build/addon"))
bpy.ops.wm.read_factory_settings(use_empty=True)
addon_utils.enable("dgpc_decal", default_set=False)
from dgpc_decal import relax, relax_ops  # noqa: E402

print("blender,mode,n_vertices,dabs,moved,core_ms,write_ms")
for n in [int(s) for s in args.sizes.split(",")]:
    for mode in ("OBJECT", "EDIT"):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        addon_utils.enable("dgpc_decal", default_set=False)
        bpy.ops.mesh.primitive_grid_add(x_subdivisions=n, y_subdivisions=n, size=1.0)
        obj = bpy.context.active_object
        mesh = obj.data
        rng = np.random.default_rng(1)
        co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
        mesh.vertices.foreach_get("co", co)
        co = co.reshape(-1, 3)
        interior = np.all(np.abs(co[:, :2]) < 0.5 - 0.5 / n, axis=1)
        co[interior, :2] += rng.uniform(-0.3 / n, 0.3 / n, (interior.sum(), 2)).astype(np.float32)
        mesh.vertices.foreach_set("co", co.ravel())
        mesh.update()
        if mode == "EDIT":
            bpy.ops.object.mode_set(mode="EDIT")
        session = relax_ops._read_session(obj)
        radius = float(np.sqrt(2000 / np.pi) / n)
        core, write, moved = [], [], []
        for d in range(args.dabs + 1):
            x = -0.1 * radius * args.dabs + 0.2 * radius * d
            result = session.dab_at((x, 0.0, 0.0), radius)
            w = relax_ops.write_positions(obj, result.vertices, result.positions)
            if d:
                core.append(result.core_ms)
                write.append(w)
                moved.append(len(result.vertices))
        if mode == "EDIT":
            bpy.ops.object.mode_set(mode="OBJECT")
        print(f"{bpy.app.version_string.split()[0]},{mode},{len(mesh.vertices)},{args.dabs},{int(np.mean(moved))},"
              f"{np.median(core):.2f},{np.median(write):.2f}", flush=True)
