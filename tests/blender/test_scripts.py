"""blender_scripts/stamp_decal.py: single jobs, batch files and error exits."""

import json
import os
import sys

import bpy  # first: the bpy module puts its modules on sys.path
import pytest

from conftest import corner_uvs, grid_object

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
    message = stamp_decal.run_job({"object": "Grid", "point": [1.0, 1.0, 0.2], "size": 1.0, "rotation": 30,
                                   "uv_layer": "Logo", "image": image, "output": out})
    assert "stamped 'Logo' on Grid" in message
    assert os.path.exists(out)
    mat = bpy.data.objects["Grid"].material_slots[0].material
    tex = mat.node_tree.nodes["DGPC Logo Image"]
    assert tex.extension == "CLIP" and os.path.samefile(bpy.path.abspath(tex.image.filepath), image)
    assert mat.node_tree.nodes["DGPC Logo UV"].uv_map == "Logo"
    # Re-stamping the same layer reuses its nodes.
    stamp_decal.run_job({"object": "Grid", "vertex": 12, "size": 1.0, "uv_layer": "Logo", "image": image})
    assert sum(n.name.startswith("DGPC Logo") for n in mat.node_tree.nodes) == 4


def test_batch_stamps_many_objects(scene, tmp_path):
    grid_object(n=4, h=0.5, name="A")
    grid_object(n=4, h=0.5, name="B")
    jobs = {"jobs": [{"object": "A", "vertex": 12, "size": 1.0},
                     {"object": "B", "point": [0.5, 0.5, 0.0], "size": 0.5, "uv_layer": "Small"}]}
    path = tmp_path / "jobs.json"
    path.write_text(json.dumps(jobs))
    stamp_decal.main(["--batch", str(path)])
    assert "Decal" in bpy.data.objects["A"].data.uv_layers
    uv = corner_uvs(bpy.data.objects["B"].data, "Small")
    assert (uv[:, 0] != -1.0).any()


@pytest.mark.parametrize("args, message", [
    (["--object", "Nope", "--vertex", "0", "--size", "1"], "no object named 'Nope'"),
    (["--object", "Grid", "--vertex", "999", "--size", "1"], "vertex 999 is out of range"),
    (["--object", "Grid", "--cursor", "--size", "-1"], "decal size must be a positive number"),
])
def test_errors_exit_non_zero_with_one_line(scene, capsys, args, message):
    grid_object(n=2)
    with pytest.raises(SystemExit) as exit_info:
        stamp_decal.main(args)
    assert exit_info.value.code == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("stamp_decal: error:") and message in err[0]


def test_bad_batch_files_fail_in_one_line(scene, tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"jobs": [1, 2]}')
    for path in (str(tmp_path / "missing.json"), str(bad)):
        with pytest.raises(SystemExit) as exit_info:
            stamp_decal.main(["--batch", path])
        assert exit_info.value.code == 1
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("stamp_decal: error:")


def test_usage_errors(scene):
    with pytest.raises(SystemExit) as exit_info:
        stamp_decal.main(["--object", "Grid", "--size", "1"])
    assert exit_info.value.code == 2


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
