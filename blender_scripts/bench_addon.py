"""Times the whole stamp operator on a large mesh in background Blender.

    blender -b --factory-startup --python-exit-code 1 --python blender_scripts/bench_addon.py -- [N]
    .venv/bin/python blender_scripts/bench_addon.py [N]            # bpy 4.x

Builds an N x N quad grid (default 1000: 1M vertices) with a gentle wave, then
stamps a decal of 0.1 x the bounding-box diagonal at its centre: the first stamp
(which builds the native mesh), repeated stamps (cached topology), a breakdown of
one stamp, and the same in Edit Mode. Prints `name,ms` lines.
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

from dgpc_decal import bl_compat, bl_mesh, core, stamping  # noqa: E402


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


def ms(f):
    t0 = time.perf_counter()
    f()
    return 1000 * (time.perf_counter() - t0)


def main(argv):
    n = int(argv[0]) if argv else 1000
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("dgpc_decal", default_set=False)
    obj = wave_grid(n)
    mesh = obj.data
    diag = float(np.linalg.norm(np.array(obj.dimensions)))
    size = 0.1 * diag
    bpy.context.scene.cursor.location = (0.5, 0.5, 0.0)
    print(f"blender,{bpy.app.version_string}")
    print(f"vertices,{len(mesh.vertices)}")
    print(f"corners,{len(mesh.loops)}")

    stamp = lambda: bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", size=size, base="CURSOR")  # noqa: E731
    stamping.CACHE.clear()
    print(f"first_stamp_ms,{ms(stamp):.1f}")
    repeats = [ms(stamp) for _ in range(5)]
    print(f"repeat_stamp_ms_median,{statistics.median(repeats):.1f}")

    # One stamp, step by step (cached native mesh).
    arrays = None

    def read():
        nonlocal arrays
        arrays = bl_mesh.read_arrays(mesh, known=stamping.CACHE.known_arrays(mesh.as_pointer()))

    print(f"  read_arrays_ms,{ms(read):.1f}")
    print(f"  cache_check_ms,{ms(lambda: stamping.CACHE.get(arrays, False, mesh.as_pointer())):.1f}")
    result = None

    def compute():
        nonlocal result
        result = core.stamp(stamping.CACHE, arrays, core.BasePoint(point=(0.5, 0.5, 0.0)), core.StampSettings(size=size),
                            key=mesh.as_pointer())

    print(f"  compute_ms,{ms(compute):.1f}")
    reached = int(np.count_nonzero(result.vertex_distance >= 0))
    print(f"  reached_vertices,{reached}")
    print(f"  write_uv_ms,{ms(lambda: bl_mesh.write_uv(mesh, 'Decal', result.corner_uv)):.1f}")
    print(f"  write_colors_ms,{ms(lambda: bl_mesh.write_corner_colors(mesh, 'Decal_distortion', result.corner_color)):.1f}")
    print(f"  write_point_attributes_ms,{ms(lambda: bl_mesh.write_point_floats(mesh, 'Decal_distance', result.vertex_distance)):.1f}")

    print(f"enter_edit_mode_ms,{ms(lambda: bpy.ops.object.mode_set(mode='EDIT')):.1f}")
    print(f"edit_mode_stamp_ms,{ms(stamp):.1f}")
    print(f"leave_edit_mode_ms,{ms(lambda: bpy.ops.object.mode_set(mode='OBJECT')):.1f}")


if __name__ == "__main__":
    main(_addon_path.script_args(sys.argv) if "--" in sys.argv else sys.argv[1:])
