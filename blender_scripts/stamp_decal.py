"""Stamp geodesic decals in background Blender, for CI and asset pipelines.

    blender -b FILE.blend --python-exit-code 1 --python blender_scripts/stamp_decal.py -- \\
        --object NAME (--cursor | --point X Y Z | --vertex K) --size S [--rotation DEG] [--up X Y Z] \\
        [--uv-layer NAME] [--image PNG] [--normal PNG] [--roughness PNG|VALUE] [--metallic PNG|VALUE]
        [--emission PNG] [--bake [--bake-uv NAME] [--bake-size N] [--bake-dir DIR]] [--export OUT.glb]
        [--output OUT.blend] [--render OUT.png] [--report REPORT.json]
    blender -b [FILE.blend] --python-exit-code 1 --python blender_scripts/stamp_decal.py -- \\
        --batch JOBS.json [--jobs N] [--shard K/N] [--report REPORT.json]

(With PyPI's bpy module: `python blender_scripts/stamp_decal.py [--] ARGS`.)

A jobs file is {"jobs": [{...}, ...]}; the keys are described in jobs.py and the
README. --bake bakes the stamped decals (with their channels) into new images on
the object's own UV map (--bake-uv, default its render UV map), at --bake-size
texels (default 1024), into --bake-dir (default "baked" beside --export or
--output, else beside the .blend), and gives the object a copy of its material
that reads them; --export writes the object as glTF (.glb or .gltf) with
Blender's bundled exporter, after the bake. Each job starts afresh from its own "file", or else from the file
Blender was started with (its startup scene when it had none), so no job sees
another's results. --jobs N runs the jobs in N worker processes, --shard K/N
only those with index i % N == K. Each finished job prints `job I/N ok|failed
SECONDS` on stderr (I its index in the jobs file, N their number), and a failed
one also a line `stamp_decal: error: job I: ...`. Exit code 0: every job
succeeded; 1: some job failed (the others still ran); 2: a usage error (a bad
argument or jobs file, named in one line; no job ran). Points and up are in
world space, the size is in world units, rotation in degrees, counter-clockwise.
Every decal is recorded in its object's decal stack (obj.dgpc.decals) as the
operator dgpc.stamp_decal(uv_layer=...) records it, so that the saved file's
decals can be edited, moved, re-applied and removed in Blender.
"""

import argparse
import json
import math
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _addon_path  # noqa: E402
import jobs as joblib  # noqa: E402

_addon_path.install()

import bpy  # noqa: E402


def enable_addon():
    """Registers the add-on (the decal stack's records, its channels and the bake) unless it
    is already: a plain `blender -b --factory-startup` has it on sys.path only. Before any of
    its modules is imported (addon_utils would reload the package, and say so); a failure
    is each job's error (ensure_registered)."""
    if "dgpc" not in bpy.types.Object.bl_rna.properties:
        import addon_utils

        addon_utils.enable("dgpc_decal", default_set=False)


enable_addon()

from dgpc_decal import material, stamping  # noqa: E402

SCRIPT = os.path.abspath(__file__)
OPTIONS = {"object": "--object", "point": "--point", "vertex": "--vertex", "cursor": "--cursor", "size": "--size",
           "rotation": "--rotation", "up": "--up", "uv_layer": "--uv-layer", "image": "--image",
           "output": "--output", "render": "--render", "normal": "--normal", "roughness": "--roughness",
           "metallic": "--metallic", "emission": "--emission", "bake": "--bake", "bake_uv": "--bake-uv",
           "bake_size": "--bake-size", "bake_dir": "--bake-dir", "export": "--export"}


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse's usage block is in --help)
        usage_error(message)


def usage_error(message):
    print(f"stamp_decal: error: {joblib.one_line(message)}", file=sys.stderr)
    sys.exit(2)


def positive_int(text):
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got '{text}'")
    return value


def parse(argv):
    p = Parser(prog="stamp_decal.py", description="Stamp geodesic decals onto mesh objects.")
    p.add_argument("--batch", metavar="JOBS.json", help="JSON file of jobs")
    p.add_argument("--jobs", type=positive_int, metavar="N", help="run the batch in N worker processes")
    p.add_argument("--shard", metavar="K/N", help="run only the batch jobs with index i %% N == K")
    p.add_argument("--report", metavar="REPORT.json", help="write a JSON report of every job run")
    p.add_argument("--object", help="name of the mesh object")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--cursor", action="store_true", default=None, help="at the surface point nearest the 3D cursor")
    where.add_argument("--point", type=float, nargs=3, metavar=("X", "Y", "Z"),
                       help="at the surface point nearest X Y Z")
    where.add_argument("--vertex", type=int, help="at vertex K")
    p.add_argument("--size", type=float, help="world size of the decal's long side (the image gives its aspect)")
    p.add_argument("--rotation", type=float, help="degrees, counter-clockwise")
    p.add_argument("--up", type=float, nargs=3, metavar=("X", "Y", "Z"), help="world up (default +Z, or +Y)")
    p.add_argument("--uv-layer", help="UV layer to write (default Decal)")
    p.add_argument("--image", help="PNG to show through the decal UVs")
    p.add_argument("--normal", help="tangent-space normal map PNG of the decal (without --image: a normal-only decal, "
                   "masked by the map's alpha)")
    p.add_argument("--roughness", help="roughness of the decal: a PNG or a value in [0, 1] (without --image and "
                   "--normal: masked by the PNG's alpha, or a value by the decal's square)")
    p.add_argument("--metallic", help="metallic of the decal: a PNG or a value in [0, 1]")
    p.add_argument("--emission", help="emission PNG of the decal")
    p.add_argument("--bake", action="store_true", default=None, help="bake the decals into the object's UV map")
    p.add_argument("--bake-uv", help="UV map to bake into (default: the object's render UV map)")
    p.add_argument("--bake-size", type=positive_int, help="baked image size in texels (default 1024)")
    p.add_argument("--bake-dir", help="folder of the baked PNGs")
    p.add_argument("--export", help="write the object as glTF here (.glb or .gltf), after the bake")
    p.add_argument("--output", help="save the .blend here")
    p.add_argument("--render", help="render a PNG with Cycles here")
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)  # internal: a --jobs worker
    p.add_argument("--worker-base", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    single = {key: getattr(args, key) for key in OPTIONS}
    if args.batch is None:
        for option in ("jobs", "shard"):
            if getattr(args, option) is not None:
                usage_error(f"--{option} needs --batch")
    else:
        given = [OPTIONS[key] for key, value in single.items() if value is not None]
        if given:
            usage_error(f"{given[0]} cannot be combined with --batch (give it in the jobs file)")
    if args.report and not os.path.isdir(os.path.dirname(os.path.abspath(args.report))):
        usage_error(f"--report {args.report}: its folder does not exist")
    try:
        args.shard = joblib.parse_shard(args.shard) if args.shard is not None else None
        args.job = None if args.batch else joblib.parse_job(single, 0, "", label=OPTIONS.get)
    except joblib.UsageError as error:
        usage_error(error)
    return args


def stamp_decals(job: joblib.Job) -> list:
    """Stamps the job's decals onto its object in the open file, saves and renders;
    returns (uv_layer, faces, max_abs_sigma) per decal."""
    obj = bpy.data.objects.get(job.object)
    if obj is None:
        raise ValueError(f"no object named '{job.object}'")
    if obj.type != "MESH":
        raise ValueError(f"object '{job.object}' is a {obj.type}, not a mesh")
    if obj.mode != "OBJECT":
        bpy.context.view_layer.objects.active = obj
        bpy.ops.object.mode_set(mode="OBJECT")

    def in_decal(k, action, *args):
        try:
            return action(*args)
        except Exception as error:
            if job.listed:
                raise ValueError(f"decals[{k}]: {error_text(error)}") from error
            raise

    # Everything a decal needs is checked for every decal before the first is written.
    # Jobs that bake or export write no distortion colours (exporters carry a mesh's
    # colours along as vertex colours).
    colours = not (job.bake or job.export)
    settings = [in_decal(k, decal_settings, obj, decal, job.bake, colours) for k, decal in enumerate(job.decals)]
    check_room(obj, job)
    # Every decal goes through the decal stack, recorded in obj.dgpc.decals as the operator
    # records them, so that the saved file's decals can be edited, moved, re-applied and removed.
    done = [in_decal(k, stamp_recorded, obj, decal, settings[k]) for k, decal in enumerate(job.decals)]
    if job.bake:
        bake_job(obj, job)
    if job.export:
        export_gltf(obj, os.path.abspath(job.export), baked=job.bake)
    if job.output:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(job.output))
    if job.render:
        from dgpc_decal import render

        render.render_png(obj, os.path.abspath(job.render))
    return done


def _load_image(path, what, data=False):
    full = os.path.abspath(path)
    if not os.path.isfile(full):
        raise ValueError(f"{what} image '{path}' does not exist")
    try:
        image = bpy.data.images.load(full, check_existing=True)
    except RuntimeError as error:
        raise ValueError(f"cannot load {what} image '{path}': {error}") from None
    material.check_readable(image, path)
    if data and image.colorspace_settings.name != "Non-Color":
        image.colorspace_settings.name = "Non-Color"
    return image


def channel_settings(decal: joblib.Decal) -> dict:
    """The stack record's channel fields of a jobs-file decal."""
    out = {}
    if decal.normal:
        out["normal_image"] = _load_image(decal.normal, "normal", data=True)
    for key in ("roughness", "metallic"):
        value = getattr(decal, key)
        if value is None:
            continue
        out[f"use_{key}"] = True
        if isinstance(value, str):
            out[f"{key}_image"] = _load_image(value, key, data=True)
        else:
            out[key] = float(value)
    if decal.emission:
        out["use_emission"] = True
        out["emission_image"] = _load_image(decal.emission, "emission")
    return out


def decal_settings(obj, decal: joblib.Decal, bake: bool = False, colours: bool = True) -> dict:
    """The stack record's fields of a jobs-file decal, as the operator
    dgpc.stamp_decal(uv_layer=...) sets them; its layer's names and its images are
    checked here, before anything is written (ValueError)."""
    from dgpc_decal import bl_mesh, channels as channel_fields, decal_logic

    if bake and decal.image is None and not decal.has_channels:
        raise ValueError("a decal without an image or a channel cannot be baked: give it 'image', 'normal', "
                         "'roughness', 'metallic' or 'emission'")
    n_vertices = len(obj.data.vertices)
    if decal.vertex is not None and not decal.vertex < n_vertices:
        raise ValueError(f"vertex {decal.vertex} is out of range for {n_vertices} vertices")
    names = stamping.attribute_names(decal.uv_layer)
    image = None
    if decal.image is not None or decal.has_channels:
        material.check_uv_layer(decal.uv_layer)  # the material's UV Map node must read it
    bl_mesh.check_names(obj.data, decal.uv_layer, names[0] if colours else None, names[1:])
    if decal.image is not None:
        image = _load_image(decal.image, "decal")
    up = (0.0, 0.0, 0.0)  # zero: the default up at the base point
    if decal.up is not None:
        from mathutils import Vector

        up = tuple(obj.matrix_world.to_3x3().inverted_safe() @ Vector(decal.up))
    channels = channel_settings(decal)
    # The image whose alpha is the mask gives the shape: the colour image, else the normal map,
    # else the roughness, metallic or emission image; a decal of constants is square.
    shape = channel_fields.mask_image(dict(channels, image=image))
    return dict(size=decal.size, rotation=math.radians(decal.rotation), up=up, image=image,
                aspect=decal_logic.image_aspect(*shape.size) if shape is not None else 1.0,
                uv_layer=decal.uv_layer, name=decal.uv_layer, write_colors=colours, **channels)


def check_room(obj, job: joblib.Job) -> None:
    """The job's new UV layers fit in the mesh (checked per layer as each is written,
    which would leave the first decals written when a later one has no room)."""
    from dgpc_decal import bl_compat

    mesh = obj.data
    new = [(k, d.uv_layer) for k, d in enumerate(job.decals) if mesh.uv_layers.get(d.uv_layer) is None]
    room = bl_compat.MAX_UV_MAPS - len(mesh.uv_layers)
    if len(new) > room:
        k, name = new[max(room, 0)]
        message = (f"cannot add UV layer '{name}': the mesh has {len(mesh.uv_layers)} UV maps, the job's decals "
                   f"add {len(new)}, and a mesh holds at most {bl_compat.MAX_UV_MAPS}")
        raise ValueError(f"decals[{k}]: {message}" if job.listed else message)


def stamp_recorded(obj, decal: joblib.Decal, settings: dict) -> tuple:
    """One decal through the decal stack: its named layer's contract ([0, 1] UVs inside,
    (-1, -1) elsewhere, its _distortion, _distance and _angle attributes), its image's
    node group and channels, and its record in obj.dgpc.decals."""
    from dgpc_decal import stack

    where = {"vertex": decal.vertex} if decal.base == "VERTEX" else {
        "point": tuple(decal.point) if decal.base == "POINT" else tuple(bpy.context.scene.cursor.location)}
    record, report = stack.stamp(obj, settings, where, strict_up=True)  # a given up along the normal fails
    drop_unrecorded_nodes(obj, decal.uv_layer)
    for warning in report.warnings:
        print(f"stamp_decal: warning: {decal.uv_layer}: {warning}", file=sys.stderr)
    print(f"stamp_decal: stamped '{decal.uv_layer}' on {obj.name}: {report.covered_faces} faces, "
          f"max |sigma| {report.largest_abs_sigma:.3f}, source {report.source.get('kind', '?')}", flush=True)
    return decal.uv_layer, int(report.covered_faces), float(report.largest_abs_sigma)


def drop_unrecorded_nodes(obj, uv_layer: str) -> None:
    """Files these scripts wrote before decals were recorded mix a layer's image with
    four loose nodes (UV Map, Image, Principled, Mix; material.py's): the layer's decal
    now has its node group, so they go, and what they mixed over is linked on."""
    for slot in obj.material_slots:
        tree = slot.material.node_tree if slot.material else None
        if tree is None:
            continue
        nodes = [n for n in tree.nodes if n.get(material.TAG, "").partition(":")[2] == uv_layer]
        for mix in (n for n in nodes if n.get(material.TAG, "").startswith("Mix:")):
            below = mix.inputs[1].links[0].from_socket if mix.inputs[1].is_linked else None
            for link in list(mix.outputs[0].links):
                if below is not None:
                    tree.links.new(below, link.to_socket)
        for node in nodes:
            tree.nodes.remove(node)


def bake_job(obj, job: joblib.Job):
    from dgpc_decal import bake

    folder = job.bake_dir
    if folder is None:
        beside = job.export or job.output
        folder = os.path.join(os.path.dirname(os.path.abspath(beside)), "baked") if beside else "//baked"
    result = bake.bake_decals(obj, uv_map=job.bake_uv or "", size=job.bake_size, folder=os.path.abspath(folder)
                              if not folder.startswith("//") else folder,
                              log=lambda line: print(line, flush=True))
    for warning in result["warnings"]:
        print(f"stamp_decal: warning: bake: {warning}", file=sys.stderr)


def export_gltf(obj, path: str, baked: bool = False):
    """The object alone, with Blender's bundled glTF exporter; after a bake, without the
    decals' UV layers (the baked material reads the asset's own UV map only)."""
    import addon_utils

    from dgpc_decal import bake

    if not addon_utils.check("io_scene_gltf2")[1]:
        addon_utils.enable("io_scene_gltf2", default_set=False)
    folder = os.path.dirname(path)
    if not os.path.isdir(folder):
        raise ValueError(f"export '{path}': its folder does not exist")
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    fmt = "GLB" if path.lower().endswith(".glb") else "GLTF_SEPARATE"
    if baked:
        with bake.export_without_decal_layers(obj):
            bpy.ops.export_scene.gltf(filepath=path, export_format=fmt, use_selection=True, **bake.gltf_options())
    else:
        bpy.ops.export_scene.gltf(filepath=path, export_format=fmt, use_selection=True, **bake.gltf_options())
    print(f"stamp_decal: exported {obj.name} to {path}", flush=True)


def open_fresh(path: str):
    if not os.path.isfile(path):
        raise ValueError(f"file '{path}' does not exist")
    stamping.CACHE.clear()  # meshes of the previous file are gone (their addresses may be reused)
    bpy.ops.wm.open_mainfile(filepath=os.path.abspath(path))


def error_text(error) -> str:
    text = str(error) if isinstance(error, ValueError) else f"{type(error).__name__}: {error}"
    return joblib.one_line(text)


def ensure_registered():
    """The decal stack (obj.dgpc) exists once the add-on is registered (enable_addon);
    a job says so when it could not be."""
    enable_addon()
    if "dgpc" not in bpy.types.Object.bl_rna.properties:
        raise RuntimeError("the dgpc_decal add-on could not be registered")


def execute(job: joblib.Job, base: str | None) -> dict:
    """Runs one job and returns its report record (file as in the job). base: the
    file a job without "file" starts from, or None to stamp the open file as it is."""
    start = time.perf_counter()
    try:
        ensure_registered()
        start_file = job.file or base
        if start_file:
            open_fresh(start_file)
        decals = stamp_decals(job)
        return joblib.record(job, job.file, "ok", None, time.perf_counter() - start, decals)
    except Exception as error:  # noqa: BLE001 - any error fails this job only
        text = error_text(error)
        print(f"stamp_decal: error: {f'job {job.index}: ' if base is not None else ''}{text}", file=sys.stderr)
        return joblib.record(job, job.file, "failed", text, time.perf_counter() - start)


def worker(jobs: list, base: str):
    """A --jobs worker: job indices on stdin, one record line each on stdout."""
    for line in sys.stdin:
        line = line.strip()
        if line:
            rec = execute(jobs[int(line)], base)
            print(joblib.RESULT_PREFIX + json.dumps(rec), flush=True)


def snapshot_start() -> tuple:
    """The file jobs without "file" start from: the one Blender was started with, or
    (none, or the bpy module's unsaved scene) a copy of the scene as it is now."""
    if bpy.data.filepath:
        return bpy.data.filepath, None
    folder = tempfile.mkdtemp(prefix="dgpc_batch_")
    path = os.path.join(folder, "start.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path, copy=True, check_existing=False)
    return path, folder


def run_batch(args, jobs: list) -> list:
    selected = joblib.shard_indices(len(jobs), args.shard)
    start_name = bpy.data.filepath or None
    try:
        joblib.check_written_paths(jobs, args.batch, start_name)
    except joblib.UsageError as error:
        usage_error(error)
    base, folder = snapshot_start() if selected else (None, None)
    records = []

    def finished(rec):
        rec["file"] = rec["file"] or start_name
        records.append(rec)
        print(joblib.progress_line(rec["index"], len(jobs), rec["status"], rec["seconds"]), file=sys.stderr,
              flush=True)

    def crashed(index, message, seconds):
        print(f"stamp_decal: error: job {index}: {message}", file=sys.stderr)
        return joblib.record(jobs[index], jobs[index].file, "failed", message, seconds)

    try:
        if args.jobs is None:
            for i in selected:
                finished(execute(jobs[i], base))
        else:
            command = joblib.worker_command(bpy.app.binary_path, sys.executable, SCRIPT,
                                            ["--batch", args.batch, "--worker", "--worker-base", base], sys.argv)
            joblib.run_pool(selected, args.jobs, command, finished, on_output=print, make_failure=crashed)
    finally:
        if folder:
            shutil.rmtree(folder, ignore_errors=True)
    return records


def main(argv):
    args = parse(argv)
    if args.batch is not None:
        try:
            jobs = joblib.load_jobs(args.batch)
        except joblib.UsageError as error:
            usage_error(error)
        if args.worker:
            worker(jobs, args.worker_base)
            return
        records = run_batch(args, jobs)
    else:
        records = [execute(args.job, None)]
        records[0]["file"] = bpy.data.filepath or None
    if args.report:
        try:
            joblib.write_report(args.report, records)
        except OSError as error:
            print(f"stamp_decal: error: --report {args.report}: {error.strerror or error}", file=sys.stderr)
            sys.exit(1)
    if any(r["status"] != "ok" for r in records):
        sys.exit(1)


def script_args(argv):
    """The arguments after `--`; without one, those after the script when it runs in
    a plain Python with the bpy module (Blender's own come before the script)."""
    if "--" in argv:
        return argv[argv.index("--") + 1:]
    return [] if joblib.is_blender(bpy.app.binary_path) else argv[1:]


if __name__ == "__main__":
    main(script_args(sys.argv))
