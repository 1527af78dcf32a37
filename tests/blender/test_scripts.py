"""blender_scripts/stamp_decal.py: single jobs, batch files (workers, shards, reports) and exit codes."""

import json
import math
import os
import sys

import bpy  # first: the bpy module puts its modules on sys.path
import addon_utils  # noqa: E402
import numpy as np
import pytest

from conftest import corner_positions, corner_uvs, grid_object

SCRIPTS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "blender_scripts")
sys.path.insert(0, SCRIPTS)
import stamp_decal  # noqa: E402


def write_png(path):
    img = bpy.data.images.new("test_decal", 8, 8, alpha=True)
    img.filepath_raw = path
    img.file_format = "PNG"
    img.save()
    return path


def test_job_with_image_and_output(scene, tmp_path):
    grid_object(n=4, h=0.5)
    image = write_png(str(tmp_path / "decal.png"))
    out = str(tmp_path / "out.blend")
    stamp_decal.main(["--object", "Grid", "--point", "1", "1", "0.2", "--size", "1", "--rotation", "30",
                      "--uv-layer", "Logo", "--image", image, "--output", out])
    assert os.path.exists(out)
    obj = bpy.data.objects["Grid"]
    (decal,) = obj.dgpc.decals  # recorded in the stack, its image behind its node group
    group = bpy.data.node_groups["DGPC Decal " + decal.uid]
    tex = group.nodes["Image"]
    assert tex.extension == "CLIP" and os.path.samefile(bpy.path.abspath(tex.image.filepath), image)
    assert group.nodes["UV"].uv_map == "Logo"
    mat = obj.material_slots[0].material
    # Re-stamping the same layer replaces its decal and reuses its nodes.
    stamp_decal.main(["--object", "Grid", "--vertex", "12", "--size", "1", "--uv-layer", "Logo", "--image", image])
    assert [d.uid for d in obj.dgpc.decals] == [decal.uid]
    assert [n.name for n in mat.node_tree.nodes if n.bl_idname == "ShaderNodeGroup"] == ["DGPC Decal " + decal.uid]


# --- batch mode ------------------------------------------------------------
#
# The start scene holds "Grid", a 2 x 2 quad grid in z = 0 (h = 0.5, vertex 12 at
# its centre); tri.blend holds "Tri", the same grid triangulated and moved by
# TRI_OFFSET. On a plane geodesics are straight, so every decal's UVs are
# 0.5 + R(-rotation) (xy - p) / size, with p the base point (world space) and
# up +Y (the default where the normal is +Z).

TRI_OFFSET = (3.0, -1.0, 0.0)


def rotate(xy, degrees):
    a = math.radians(degrees)
    return xy @ np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])  # R(-a) on row vectors


def assert_planar_decal(obj, layer, p, size, rotation=0.0):
    """The layer holds the analytic planar decal; every face inside its square is covered."""
    mesh = obj.data
    uv = corner_uvs(mesh, layer)
    xyz, _ = corner_positions(mesh)
    xy = xyz[:, :2].astype(np.float64) + np.array(obj.matrix_world.translation)[:2]
    local = rotate(xy - np.asarray(p[:2]), rotation) / size
    covered = uv[:, 0] != -1.0
    np.testing.assert_allclose(uv[covered], 0.5 + local[covered], atol=1e-6)
    starts = [poly.loop_start for poly in mesh.polygons]
    inside = np.maximum.reduceat(np.abs(local).max(axis=1), starts) <= 0.5
    assert inside.sum() >= 2, "the check must not be vacuous"
    assert np.minimum.reduceat(covered, starts)[inside].all()
    # The faces whose analytic UV box meets the unit square: those the add-on counts.
    meets = ((np.minimum.reduceat(local, starts) <= 0.5).all(axis=1)
             & (np.maximum.reduceat(local, starts) >= -0.5).all(axis=1))
    return int(meets.sum())


def start_scene():
    """An unsaved scene holding Grid (a batch run leaves its last job's file open)."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("dgpc_decal", default_set=False)
    grid_object(n=4, h=0.5)


def make_batch(tmp_path):
    """tri.blend (Tri), and a jobs file with bad jobs among good ones."""
    grid_object(n=4, h=0.5, quads=False, name="Tri").location = TRI_OFFSET
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "tri.blend"), copy=True)
    write_png(str(tmp_path / "decal.png"))
    jobs = [
        {"object": "Grid", "point": [1.0, 1.0, 0.3], "size": 1.5, "rotation": 30, "output": "out0.blend"},
        {"object": "Nope", "vertex": 0, "size": 1.0},
        {"file": "tri.blend", "object": "Tri", "output": "out2.blend",
         "decals": [{"point": [4.2, -0.2, 0.0], "size": 0.8, "image": "decal.png"},
                    {"vertex": 12, "size": 1.2, "rotation": -45, "image": "decal.png"}]},
        {"object": "Grid", "vertex": 999, "size": 1.0, "output": "out3.blend"},
        {"object": "Grid", "vertex": 6, "size": 1.0, "uv_layer": "Second", "output": "out4.blend"},
        {"file": "tri.blend", "object": "Tri", "output": "out5.blend",
         "decals": [{"vertex": 12, "size": 1.0}, {"vertex": 999, "size": 1.0}]},
    ]
    path = tmp_path / "jobs.json"
    path.write_text(json.dumps({"jobs": jobs}))
    return str(path)


# The base point and layer of each good job's decals: (layer, p, size, rotation).
EXPECTED = {
    0: ("Grid", [("Decal", (1.0, 1.0), 1.5, 30)]),
    2: ("Tri", [("Decal", (4.2, -0.2), 0.8, 0), ("Decal_2", (4.0, 0.0), 1.2, -45)]),
    4: ("Grid", [("Second", (0.5, 0.5), 1.0, 0)]),
}
ERRORS = {1: "no object named 'Nope'", 3: "vertex 999 is out of range for 25 vertices",
          5: "decals[1]: vertex 999 is out of range for 25 vertices"}


def run_batch(tmp_path, folder, *args):
    """stamp_decal.main on the jobs file, started from start_scene(), in
    tmp_path/folder (the outputs are relative); returns its exit code and report."""
    start_scene()
    work = tmp_path / folder
    work.mkdir()
    for name in ("tri.blend", "jobs.json", "decal.png"):
        os.symlink(tmp_path / name, work / name)
    cwd = os.getcwd()
    os.chdir(work)
    try:
        code = exit_code(["--batch", "jobs.json", "--report", "report.json", *args])
    finally:
        os.chdir(cwd)
    return code, json.loads((work / "report.json").read_text())


def exit_code(args):
    try:
        stamp_decal.main(args)
    except SystemExit as exit_info:
        return exit_info.code
    return 0


def without_seconds(report):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in report["jobs"]]


def output_uvs(path):
    bpy.ops.wm.open_mainfile(filepath=str(path))
    return {(o.name, l.name): corner_uvs(o.data, l.name) for o in bpy.data.objects for l in o.data.uv_layers}


def test_batch_report_and_outputs_are_the_same_in_workers(scene, tmp_path, capsys):
    make_batch(tmp_path)
    runs = {}
    for folder, args in (("inline", ()), ("one", ("--jobs", "1")), ("two", ("--jobs", "2"))):
        code, report = run_batch(tmp_path, folder, *args)
        err = capsys.readouterr().err.splitlines()
        assert code == 1 and report["failed"] == 3
        progress = [line.split() for line in err if line.startswith("job ")]
        assert sorted(int(p[1].split("/")[0]) for p in progress) == list(range(6))
        for p in progress:
            index, total = map(int, p[1].split("/"))
            assert total == 6 and p[2] == ("failed" if index in ERRORS else "ok") and float(p[3]) >= 0
            assert len(p) == 4 and p[3] == f"{float(p[3]):.3f}"
        assert [r["index"] for r in report["jobs"]] == list(range(6))
        runs[folder] = report
    assert without_seconds(runs["one"]) == without_seconds(runs["inline"])
    assert without_seconds(runs["two"]) == without_seconds(runs["inline"])

    report = runs["inline"]["jobs"]
    for r in report:
        assert r["file"] == ("tri.blend" if r["index"] in (2, 5) else None)  # the start scene was never saved
        assert r["object"] == ("Tri" if r["index"] in (2, 5) else "Grid" if r["index"] != 1 else "Nope")
        assert r["status"] == ("failed" if r["index"] in ERRORS else "ok")
        assert r["error"] == ERRORS.get(r["index"])
        assert r["seconds"] >= 0
    for folder in ("inline", "one", "two"):
        assert sorted(os.listdir(tmp_path / folder)) == sorted(
            ["jobs.json", "tri.blend", "decal.png", "report.json", "out0.blend", "out2.blend", "out4.blend"])
    outputs = {i: output_uvs(tmp_path / "inline" / f"out{i}.blend") for i in EXPECTED}
    for folder in ("one", "two"):
        for i, uvs in outputs.items():
            other = output_uvs(tmp_path / folder / f"out{i}.blend")
            assert other.keys() == uvs.keys()
            for key in uvs:
                np.testing.assert_array_equal(other[key], uvs[key])

    # Each job's decals are the analytic ones, and only its own: jobs without a
    # file start afresh from the start scene (job 4 does not see job 0's "Decal").
    for i, (name, decals) in EXPECTED.items():
        bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "inline" / f"out{i}.blend"))
        obj = bpy.data.objects[name]
        assert sorted(l.name for l in obj.data.uv_layers) == sorted(d[0] for d in decals)
        record = report[i]
        faces = [assert_planar_decal(obj, *decal) for decal in decals]
        assert [d["uv_layer"] for d in record["decals"]] == [d[0] for d in decals]
        assert [d["faces"] for d in record["decals"]] == faces and record["faces"] == sum(faces)
        assert record["max_abs_sigma"] < 1e-6
    # Job 2's decals each show the image through their own layer.
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "two" / "out2.blend"))
    groups = [bpy.data.node_groups["DGPC Decal " + d.uid] for d in bpy.data.objects["Tri"].dgpc.decals]
    assert [g.nodes["UV"].uv_map for g in groups] == ["Decal", "Decal_2"]
    assert groups[0].nodes["Image"].image == groups[1].nodes["Image"].image is not None


# --- the decal stack in the scripts' output ------------------------------------

OFFSET = (3.0, -1.0, 0.0)  # the Grid's location: records hold object-space points


def subdivide(obj):
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.mesh.subdivide(number_cuts=1)
    bpy.ops.object.mode_set(mode="OBJECT")


def test_script_decals_are_in_the_stack_of_the_saved_file(scene, tmp_path):
    """A batch's decals are recorded as the operator records them: in the saved
    file they re-apply after a subdivision and can be removed, and the scripts'
    contract (named layers, attributes, the report) holds."""
    from dgpc_decal import decal_logic

    grid_object(n=4, h=0.5).location = OFFSET
    start = str(tmp_path / "start.blend")
    bpy.ops.wm.save_as_mainfile(filepath=start, copy=True)
    image = write_png(str(tmp_path / "decal.png"))
    decals = [{"point": [3.8, -0.2, 0.3], "size": 0.8, "rotation": 30, "image": image},
              {"vertex": 12, "size": 0.6, "up": [-1, 0, 0], "image": image, "uv_layer": "Back"},  # up -X: 90 degrees
              {"point": [4.5, 0.5, 0.0], "size": 0.5}]
    out = str(tmp_path / "out.blend")
    jobs = tmp_path / "jobs.json"
    jobs.write_text(json.dumps({"jobs": [{"file": start, "object": "Grid", "output": out, "decals": decals}]}))
    assert exit_code(["--batch", str(jobs), "--report", str(tmp_path / "report.json")]) == 0
    report = json.loads((tmp_path / "report.json").read_text())["jobs"][0]
    assert [d["uv_layer"] for d in report["decals"]] == ["Decal", "Back", "Decal_3"]

    bpy.ops.wm.open_mainfile(filepath=out)
    obj = bpy.data.objects["Grid"]
    records = obj.dgpc.decals
    # (world base point, size, rotation of the image's up from +Y) of each decal
    placed = [((3.8, -0.2), 0.8, 30.0), ((4.0, 0.0), 0.6, 90.0), ((4.5, 0.5), 0.5, 0.0)]
    assert [d.name for d in records] == ["Decal", "Back", "Decal_3"] and obj.dgpc.active_index == 2
    for d, layer, ((x, y), size, _) in zip(records, ["Decal", "Back", "Decal_3"], placed):
        assert d.kind == "LAYER" and d.user_layer and d.uv_layer == layer and d.tile == 0
        np.testing.assert_allclose(d.anchor_point, (x - OFFSET[0], y - OFFSET[1], 0.0), atol=1e-6)
        polygon = np.array([obj.data.vertices[v].co for v in obj.data.polygons[d.anchor_face].vertices])
        assert decal_logic.distance_to_polygon(polygon, d.anchor_point) < 1e-6
        assert d.size == pytest.approx(size) and d.aspect == pytest.approx(1.0) and d.opacity == 1.0
        assert (d.image is not None) == (layer != "Decal_3")
    assert records[0].rotation == pytest.approx(math.radians(30)) and records[1].rotation == 0.0
    assert tuple(records[0].up) == (0.0, 0.0, 0.0)  # the default up at the base point
    np.testing.assert_allclose(records[1].up, (-1.0, 0.0, 0.0))
    assert os.path.samefile(bpy.path.abspath(records[0].image.filepath), image)

    # Exactly as the operator records a named layer's decal: the same record, the same UVs.
    bpy.context.view_layer.objects.active = obj
    bpy.context.scene.cursor.location = (3.8, -0.2, 0.3)
    assert bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", uv_layer="Op", image=records[0].image.name, size=0.8,
                                    rotation=math.radians(30), base="CURSOR", show_result=False) == {"FINISHED"}
    script, op = obj.dgpc.decals[0], obj.dgpc.decals[3]
    for key in ("anchor_face", "size", "aspect", "rotation", "opacity", "hide", "kind", "tile", "user_layer",
                "write_colors", "margin", "eps", "image"):
        assert getattr(op, key) == getattr(script, key), key
    for key in ("anchor_point", "up", "extent"):  # float32 fields; the solver's sums may differ in the last bit
        np.testing.assert_allclose(getattr(op, key), getattr(script, key), atol=1e-6, err_msg=key)
    np.testing.assert_allclose(corner_uvs(obj.data, "Op"), corner_uvs(obj.data, "Decal"), atol=1e-6)
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=3) == {"FINISHED"}

    # Re-applied after a subdivision: every decal in place, on the new faces.
    subdivide(obj)
    assert len(obj.data.polygons) == 64
    assert bpy.ops.dgpc.reapply_decals("EXEC_DEFAULT") == {"FINISHED"}
    for d, ((x, y), size, rotation) in zip(obj.dgpc.decals, placed):
        np.testing.assert_allclose(d.anchor_point, (x - OFFSET[0], y - OFFSET[1], 0.0), atol=1e-6)
        assert_planar_decal(obj, d.uv_layer, (x, y), size, rotation)
        for name in (f"{d.uv_layer}_distortion", f"{d.uv_layer}_distance", f"{d.uv_layer}_angle"):
            assert len(obj.data.attributes[name].data) == len(
                obj.data.loops if name.endswith("_distortion") else obj.data.vertices), name
    groups = {d.name: "DGPC Decal " + d.uid for d in obj.dgpc.decals}

    # Removed: its layer, its attributes and its nodes; the others stay.
    assert bpy.ops.dgpc.remove_decal("EXEC_DEFAULT", index=1) == {"FINISHED"}
    mesh = obj.data
    assert [d.name for d in obj.dgpc.decals] == ["Decal", "Decal_3"]
    assert sorted(l.name for l in mesh.uv_layers) == ["Decal", "Decal_3"]
    assert not any(name.startswith("Back") for name in mesh.attributes.keys())
    assert groups["Back"] not in bpy.data.node_groups and groups["Decal"] in bpy.data.node_groups
    tree = obj.material_slots[0].material.node_tree
    assert [n.name for n in tree.nodes if n.bl_idname == "ShaderNodeGroup"] == [groups["Decal"]]
    assert_planar_decal(obj, "Decal", *placed[0])


def test_restamping_a_file_from_before_the_stack_replaces_its_loose_nodes(scene, tmp_path):
    """A layer these scripts stamped before decals were recorded has material.py's four
    nodes; stamped again, the decal is recorded and its node group alone shows it."""
    from dgpc_decal import core, material, stamping

    obj = grid_object(n=4, h=0.5)
    old = bpy.data.images.load(write_png(str(tmp_path / "old.png")))
    for layer in ("Decal", "Other"):  # what the scripts did then
        stamping.stamp_object(obj, stamping.StampRequest(core.StampSettings(size=1.0), uv_layer=layer, base="VERTEX",
                                                         vertex=12))
        material.add_decal_layer(obj, old, layer)
    tree = obj.material_slots[0].material.node_tree
    base = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled" and material.TAG not in n)
    new = write_png(str(tmp_path / "new.png"))
    assert exit_code(["--object", "Grid", "--vertex", "12", "--size", "1", "--image", new]) == 0
    (decal,) = obj.dgpc.decals
    assert not [n.name for n in tree.nodes if n.get(material.TAG, "").endswith(":Decal")]
    # output <- the decal's group <- Other's loose Mix <- the base shader
    output = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    group = output.inputs["Surface"].links[0].from_node
    assert group.name == "DGPC Decal " + decal.uid
    other = group.inputs[0].links[0].from_node
    assert other.get(material.TAG) == "Mix:Other" and other.inputs[1].links[0].from_node == base


def test_a_file_that_is_not_an_image_fails_the_job(scene, tmp_path):
    obj = grid_object(n=4, h=0.5)
    bad = tmp_path / "not_an_image.png"
    bad.write_text("x")
    job = stamp_decal.joblib.parse_job({"object": "Grid", "vertex": 12, "size": 1.0, "image": str(bad)}, 0)
    record = stamp_decal.execute(job, None)
    assert record["status"] == "failed" and record["error"].startswith("cannot read image"), record["error"]
    assert len(obj.data.uv_layers) == 0 and not obj.dgpc.decals and not obj.material_slots


def test_a_bad_layer_name_fails_before_anything_is_written(scene, tmp_path):
    """Every decal's names are checked before the job writes its first decal: a
    decal image needs a layer name its material's UV Map node can read."""
    obj = grid_object(n=4, h=0.5)
    image = write_png(str(tmp_path / "decal.png"))
    long_name = "L" * 64  # a UV Map node keeps 63 bytes
    job = stamp_decal.joblib.parse_job({"object": "Grid", "decals": [
        {"vertex": 12, "size": 1.0, "image": image}, {"vertex": 6, "size": 1.0, "image": image, "uv_layer": long_name}]},
        0)
    record = stamp_decal.execute(job, None)
    assert record["status"] == "failed"
    assert record["error"].startswith(f"decals[1]: UV map name '{long_name}' is 64 bytes long; a material's UV Map "
                                      "node keeps at most 63"), record["error"]
    assert len(obj.data.uv_layers) == 0 and not obj.dgpc.decals and not obj.material_slots
    assert not any(name.startswith("Decal") for name in obj.data.attributes.keys())
    # The same for too many new layers: 6 maps of the user's, a job adding three.
    for k in range(6):
        obj.data.uv_layers.new(name=f"UV{k}")
    job = stamp_decal.joblib.parse_job({"object": "Grid", "decals": [
        {"vertex": 12, "size": 1.0}, {"vertex": 6, "size": 1.0}, {"vertex": 7, "size": 1.0}]}, 0)
    record = stamp_decal.execute(job, None)
    assert record["status"] == "failed" and record["error"].startswith("decals[2]: cannot add UV layer 'Decal_3'")
    assert len(obj.data.uv_layers) == 6 and not obj.dgpc.decals


def test_shards_together_run_every_job_once(scene, tmp_path, capsys):
    make_batch(tmp_path)
    code, whole = run_batch(tmp_path, "whole")
    capsys.readouterr()
    for n in (2, 4):
        seen = []
        for k in range(n):
            code, report = run_batch(tmp_path, f"shard{k}of{n}", "--shard", f"{k}/{n}")
            indices = [r["index"] for r in report["jobs"]]
            assert all(i % n == k for i in indices)
            assert code == (1 if any(i in ERRORS for i in indices) else 0)
            assert report["failed"] == sum(i in ERRORS for i in indices)
            seen += indices
            for r in report["jobs"]:
                expected = dict(whole["jobs"][r["index"]], seconds=r["seconds"])
                assert r == expected
        assert sorted(seen) == list(range(6))
        progress = [line for line in capsys.readouterr().err.splitlines() if line.startswith("job ")]
        assert sorted(int(line.split()[1].split("/")[0]) for line in progress) == list(range(6))


def test_batch_exit_code_0_when_every_job_succeeds(scene, tmp_path, capsys):
    grid_object(n=4, h=0.5)
    scene.cursor.location = (1.25, 0.75, 0.4)  # above the plane: the nearest surface point is (1.25, 0.75, 0)
    path = tmp_path / "jobs.json"
    first = str(tmp_path / "first.blend")
    path.write_text(json.dumps({"jobs": [{"object": "Grid", "vertex": 12, "size": 1.0, "output": first},
                                         {"object": "Grid", "cursor": True, "size": 1.5, "uv_layer": "Small"}]}))
    assert exit_code(["--batch", str(path)]) == 0
    assert capsys.readouterr().err.count(" ok ") == 2
    # The last job ran on the start scene opened afresh: it has its own layer only.
    grid = bpy.data.objects["Grid"]
    assert [l.name for l in grid.data.uv_layers] == ["Small"]
    assert_planar_decal(grid, "Small", (1.25, 0.75), 1.5)
    bpy.ops.wm.open_mainfile(filepath=first)
    grid = bpy.data.objects["Grid"]
    assert [l.name for l in grid.data.uv_layers] == ["Decal"]
    assert_planar_decal(grid, "Decal", (1.0, 1.0), 1.0)


def test_batch_usage_errors_name_the_job_and_key(scene, tmp_path, capsys):
    grid_object(n=2)
    path = tmp_path / "jobs.json"
    cases = [
        ({"jobs": [{"object": "Grid", "vertex": 0, "size": 1}, {"object": "Grid", "vertex": 0, "sise": 1}]},
         "job 1: unknown key 'sise'"),
        ({"jobs": [{"object": "Grid", "decals": [{"vertex": 0, "size": "big"}]}]},
         "job 0: decals[0]: 'size' must be a positive number, got \"big\""),
        ({"jobs": [1, 2]}, "job 0: must be an object, got 1"),
        ({"jobs": [{"object": "Grid", "vertex": 0, "size": 1, "output": "a.blend"},
                   {"object": "Grid", "vertex": 1, "size": 1, "output": "a.blend"}]},
         "job 1: 'output' \"a.blend\" is also the 'output' of job 0"),
    ]
    for data, message in cases:
        path.write_text(json.dumps(data))
        with pytest.raises(SystemExit) as exit_info:
            stamp_decal.main(["--batch", str(path), "--report", str(tmp_path / "r.json")])
        assert exit_info.value.code == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith(f"stamp_decal: error: {path}: {message}"), err
        assert not (tmp_path / "r.json").exists()  # no job ran
    for args, message in [
        (["--batch", str(tmp_path / "missing.json")], "missing.json: No such file or directory"),
        (["--batch", str(path), "--shard", "2/2"], "--shard must be K/N with integers 0 <= K < N, got '2/2'"),
        (["--batch", str(path), "--jobs", "0"], "argument --jobs: must be a whole number >= 1, got '0'"),
        (["--batch", str(path), "--report", str(tmp_path / "no" / "r.json")], "r.json: its folder does not exist"),
        (["--batch", str(path), "--object", "Grid"], "--object cannot be combined with --batch"),
        (["--object", "Grid", "--vertex", "0", "--size", "1", "--jobs", "2"], "--jobs needs --batch"),
        (["--object", "Grid", "--size", "1"], "give one of --point, --vertex, --cursor"),
        (["--vertex", "0", "--size", "1"], "--object is missing"),
        (["--object", "Grid", "--cursor", "--size", "-1"], "--size must be a positive number, got -1.0"),
        (["--object", "Grid", "--cursor", "--size", "1", "--frobnicate"], "unrecognized arguments: --frobnicate"),
    ]:
        with pytest.raises(SystemExit) as exit_info:
            stamp_decal.main(args)
        assert exit_info.value.code == 2, args
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("stamp_decal: error:") and message in err[0], (args, err)


@pytest.mark.parametrize("args, message", [
    (["--object", "Nope", "--vertex", "0", "--size", "1"], "no object named 'Nope'"),
    (["--object", "Grid", "--vertex", "999", "--size", "1"], "vertex 999 is out of range"),
])
def test_errors_exit_non_zero_with_one_line(scene, capsys, args, message, tmp_path):
    grid_object(n=2)
    report = tmp_path / "r.json"
    with pytest.raises(SystemExit) as exit_info:
        stamp_decal.main([*args, "--report", str(report)])
    assert exit_info.value.code == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("stamp_decal: error:") and message in err[0]
    (record,) = json.loads(report.read_text())["jobs"]
    assert record["status"] == "failed" and message in record["error"] and record["file"] is None


def test_an_up_along_the_surface_normal_is_refused(scene, capsys, tmp_path):
    """A script's explicit up fixes the image's orientation: along the normal it fixes
    none, and the decal fails (the GUI's view up falls back to the default instead)."""
    obj = grid_object(n=4, h=0.5)
    report = tmp_path / "r.json"
    assert exit_code(["--object", "Grid", "--vertex", "12", "--size", "1", "--up", "0", "0", "-2",
                      "--report", str(report)]) == 1
    (record,) = json.loads(report.read_text())["jobs"]
    assert record["error"] == "up direction is parallel to the surface normal at the base point"
    assert len(obj.data.uv_layers) == 0 and not obj.dgpc.decals
    assert exit_code(["--object", "Grid", "--vertex", "12", "--size", "1", "--up", "0", "1", "-2"]) == 0
    assert_planar_decal(obj, "Decal", (1.0, 1.0), 1.0)  # up's part along the surface: +Y


@pytest.mark.skipif(not os.path.basename(bpy.app.binary_path or "").startswith("blender"),
                    reason="needs a Blender executable (the bpy module has none)")
def test_the_command_line_as_pipelines_run_it(scene, tmp_path):
    import subprocess

    grid_object(n=4, h=0.5)
    scene_file = str(tmp_path / "scene.blend")
    bpy.ops.wm.save_as_mainfile(filepath=scene_file)
    script = os.path.join(SCRIPTS, "stamp_decal.py")
    out = str(tmp_path / "out.blend")
    env = dict(os.environ)
    run = lambda *args: subprocess.run(  # noqa: E731
        [bpy.app.binary_path, "-b", scene_file, "--factory-startup", "--python-exit-code", "1", "--python", script,
         "--", *args], capture_output=True, text=True, env=env, timeout=120)
    ok = run("--object", "Grid", "--vertex", "12", "--size", "1", "--output", out)
    assert ok.returncode == 0, ok.stderr
    assert "stamped 'Decal' on Grid" in ok.stdout and os.path.exists(out)
    bad = run("--object", "Nope", "--vertex", "0", "--size", "1")
    assert bad.returncode == 1
    errors = [l for l in bad.stderr.splitlines() if l.startswith("stamp_decal:")]
    assert errors == ["stamp_decal: error: no object named 'Nope'"]


def test_a_batch_from_the_command_line(scene, tmp_path):
    """The batch as a farm runs it: Blender (or the bpy module's Python) started on a
    saved file, a shard, a worker, a report and the exit codes."""
    import subprocess

    grid_object(n=4, h=0.5)
    scene_file = str(tmp_path / "scene.blend")
    bpy.ops.wm.save_as_mainfile(filepath=scene_file)
    jobs = [{"object": "Grid", "vertex": 12, "size": 1.0, "output": "o0.blend"},
            {"object": "Grid", "vertex": 12, "size": 1.0, "output": "skipped.blend"},  # shard 1/2
            {"object": "Nope", "vertex": 0, "size": 1.0}]
    (tmp_path / "jobs.json").write_text(json.dumps({"jobs": jobs}))
    script = os.path.join(SCRIPTS, "stamp_decal.py")
    if os.path.basename(bpy.app.binary_path or "").startswith("blender"):
        command = [bpy.app.binary_path, "-b", scene_file, "--factory-startup", "--python-exit-code", "1",
                   "--python", script, "--"]
    else:  # the bpy module: no start file (jobs without one start from its startup scene), no "--" needed
        command = [sys.executable, script]
        jobs[0]["file"] = "scene.blend"
        (tmp_path / "jobs.json").write_text(json.dumps({"jobs": jobs}))
    run = lambda *args: subprocess.run([*command, *args], capture_output=True, text=True, cwd=tmp_path,  # noqa: E731
                                       timeout=300)
    done = run("--batch", "jobs.json", "--shard", "0/2", "--jobs", "1", "--report", "report.json")
    assert done.returncode == 1, done.stderr
    report = json.loads((tmp_path / "report.json").read_text())
    assert [(r["index"], r["status"], r["error"]) for r in report["jobs"]] == [
        (0, "ok", None), (2, "failed", "no object named 'Nope'")]
    assert report["failed"] == 1
    if jobs[0].get("file") is None:
        assert [r["file"] for r in report["jobs"]] == [scene_file, scene_file]
    progress = [line.split()[:3] for line in done.stderr.splitlines() if line.startswith("job ")]
    assert sorted(progress) == [["job", "0/3", "ok"], ["job", "2/3", "failed"]]
    assert os.path.exists(tmp_path / "o0.blend") and not os.path.exists(tmp_path / "skipped.blend")
    usage = run("--batch", "jobs.json", "--shard", "2/2")
    assert usage.returncode == 2
    assert [l for l in usage.stderr.splitlines() if l.startswith("stamp_decal:")] == [
        "stamp_decal: error: --shard must be K/N with integers 0 <= K < N, got '2/2'"]


def test_the_demo_scene_uses_no_deprecated_api(scene):
    """demo.py's scene set-up prints no deprecation warning (5.x deprecates
    Material.use_nodes: bl_compat.ensure_node_tree sets it only where needed)."""
    import warnings

    import demo

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        suzanne = demo.suzanne_scene()
    addon_utils.enable("dgpc_decal", default_set=False)  # the set-up starts from factory settings
    assert [str(w.message) for w in caught if issubclass(w.category, DeprecationWarning)] == []
    colour = suzanne.data.materials["Skin"].node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value
    assert tuple(colour) == pytest.approx((0.35, 0.45, 0.6, 1.0))
