"""Stamp geodesic decals in background Blender, for CI and asset pipelines.

    blender -b FILE.blend --python-exit-code 1 --python blender_scripts/stamp_decal.py -- \\
        --object NAME (--cursor | --point X Y Z | --vertex K) --size S [--rotation DEG] [--up X Y Z] \\
        [--uv-layer NAME] [--image PNG] [--output OUT.blend] [--render OUT.png]
    blender -b --python-exit-code 1 --python blender_scripts/stamp_decal.py -- --batch JOBS.json

A batch file holds {"jobs": [{...}, ...]}; each job takes the options above as keys
("object", "cursor": true | "point": [x, y, z] | "vertex": k, "size", "rotation",
"up", "uv_layer", "image", "output", "render") plus an optional "file" to open first.
Any error exits non-zero with one line naming it. Points and up are in world space;
the size is in world units; rotation is in degrees, counter-clockwise.
"""

import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _addon_path  # noqa: E402

_addon_path.install()

import bpy  # noqa: E402

from dgpc_decal import core, material, stamping  # noqa: E402


def parse(argv):
    p = argparse.ArgumentParser(prog="stamp_decal.py", description="Stamp a geodesic decal onto a mesh object.")
    p.add_argument("--batch", help="JSON file of jobs")
    p.add_argument("--object", help="name of the mesh object")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--cursor", action="store_true", help="at the surface point nearest the 3D cursor")
    where.add_argument("--point", type=float, nargs=3, metavar=("X", "Y", "Z"), help="at the surface point nearest X Y Z")
    where.add_argument("--vertex", type=int, help="at vertex K")
    p.add_argument("--size", type=float, help="world size of the decal square")
    p.add_argument("--rotation", type=float, default=0.0, help="degrees, counter-clockwise")
    p.add_argument("--up", type=float, nargs=3, metavar=("X", "Y", "Z"), help="world up (default +Z, or +Y)")
    p.add_argument("--uv-layer", default="Decal")
    p.add_argument("--image", help="PNG to show through the decal UVs")
    p.add_argument("--output", help="save the .blend here")
    p.add_argument("--render", help="render a PNG with Cycles here")
    args = p.parse_args(argv)
    if args.batch is None and (args.object is None or args.size is None):
        p.error("give --object and --size (or --batch)")
    if args.batch is None and not (args.cursor or args.point or args.vertex is not None):
        p.error("give one of --cursor, --point X Y Z, --vertex K")
    return args


def job_from_args(args) -> dict:
    job = {"object": args.object, "size": args.size, "rotation": args.rotation, "up": args.up,
           "uv_layer": args.uv_layer, "image": args.image, "output": args.output, "render": args.render}
    if args.cursor:
        job["cursor"] = True
    elif args.point:
        job["point"] = args.point
    else:
        job["vertex"] = args.vertex
    return job


def run_job(job: dict) -> str:
    if job.get("file"):
        bpy.ops.wm.open_mainfile(filepath=job["file"])
    name = job.get("object")
    obj = bpy.data.objects.get(name) if name else None
    if obj is None:
        raise ValueError(f"no object named '{name}'")
    if obj.type != "MESH":
        raise ValueError(f"object '{name}' is a {obj.type}, not a mesh")
    if "size" not in job or job["size"] is None:
        raise ValueError("the job has no size")
    if obj.mode != "OBJECT":
        bpy.context.view_layer.objects.active = obj
        bpy.ops.object.mode_set(mode="OBJECT")
    if job.get("cursor"):
        base, point, vertex = "CURSOR", None, None
    elif job.get("point") is not None:
        base, point, vertex = "POINT", tuple(job["point"]), None
    elif job.get("vertex") is not None:
        base, point, vertex = "VERTEX", None, int(job["vertex"])
    else:
        raise ValueError("the job needs cursor, point or vertex")
    settings = core.StampSettings(size=float(job["size"]), rotation=math.radians(float(job.get("rotation") or 0.0)),
                                  up=tuple(job["up"]) if job.get("up") else None)
    uv_layer = job.get("uv_layer") or "Decal"
    report = stamping.stamp_object(obj, stamping.StampRequest(settings, uv_layer=uv_layer, base=base, point=point,
                                                              vertex=vertex))
    for warning in report.warnings:
        print(f"stamp_decal: warning: {warning}", file=sys.stderr)
    if job.get("image"):
        image = bpy.data.images.load(os.path.abspath(job["image"]), check_existing=True)
        material.add_decal_layer(obj, image, uv_layer)
    if job.get("output"):
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(job["output"]))
    if job.get("render"):
        from dgpc_decal import render

        render.render_png(obj, os.path.abspath(job["render"]))
    return (f"stamped '{uv_layer}' on {obj.name}: {report.covered_faces} faces, "
            f"max |sigma| {report.max_abs_sigma:.3f}, source {report.source['kind']}")


def fail(message):
    print(f"stamp_decal: error: {message}".replace("\n", " "), file=sys.stderr)
    sys.exit(1)


def main(argv):
    args = parse(argv)
    try:
        if args.batch:
            with open(args.batch) as f:
                jobs = json.load(f)["jobs"]
            if not isinstance(jobs, list) or not all(isinstance(j, dict) for j in jobs):
                raise ValueError("'jobs' must be a list of objects")
        else:
            jobs = [job_from_args(args)]
    except (OSError, ValueError, KeyError, TypeError) as error:
        fail(f"{args.batch}: {error}")
    for k, job in enumerate(jobs):
        try:
            print("stamp_decal:", run_job(job))
        except Exception as error:  # noqa: BLE001 - any error: one line and a non-zero exit
            fail(f"{'job %d: ' % k if args.batch else ''}{type(error).__name__ + ': ' if not isinstance(error, ValueError) else ''}{error}")


if __name__ == "__main__":
    main(_addon_path.script_args(sys.argv))
