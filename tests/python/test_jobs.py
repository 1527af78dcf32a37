"""blender_scripts/jobs.py: jobs files, shards, reports and the worker pool (no Blender)."""

import json
import os
import sys
import threading

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "blender_scripts"))
import jobs  # noqa: E402


def parse(*job_list):
    return jobs.parse_jobs({"jobs": list(job_list)}, "j.json")


def test_top_level_decal_keys_are_a_one_decal_job():
    (job,) = parse({"object": "A", "point": [1, 2, 3], "size": 2, "rotation": 30, "up": [0, 1, 0],
                    "image": "a.png", "uv_layer": "Logo", "file": "a.blend", "output": "b.blend"})
    assert job.object == "A" and job.file == "a.blend" and job.output == "b.blend" and job.render is None
    assert not job.listed
    assert job.decals == (jobs.Decal(base="POINT", size=2.0, uv_layer="Logo", point=(1.0, 2.0, 3.0), rotation=30.0,
                                     up=(0.0, 1.0, 0.0), image="a.png"),)


def test_decals_get_distinct_default_uv_layers():
    (job,) = parse({"object": "A", "decals": [{"vertex": 0, "size": 1}, {"cursor": True, "size": 1},
                                              {"point": [0, 0, 0], "size": 1, "uv_layer": "Mine"},
                                              {"vertex": 3, "size": 1}]})
    assert job.listed
    assert [d.uv_layer for d in job.decals] == ["Decal", "Decal_2", "Mine", "Decal_4"]
    assert [d.base for d in job.decals] == ["VERTEX", "CURSOR", "POINT", "VERTEX"]
    assert job.decals[0].vertex == 0  # vertex 0 is a vertex, not "no vertex"
    # null means absent, as a tool writing every key would give it.
    (job,) = parse({"object": "A", "vertex": 2, "cursor": None, "point": None, "size": 1, "up": None})
    assert job.decals[0].base == "VERTEX" and job.decals[0].up is None


@pytest.mark.parametrize("job, message", [
    ({"object": "A", "vertex": 0, "size": 1, "sise": 2}, "job 0: unknown key 'sise'"),
    ({"object": "A", "decals": [{"vertex": 0, "size": 1, "colour": 1}]}, "job 0: decals[0]: unknown key 'colour'"),
    ({"object": "A", "decals": [{"vertex": 0, "size": 1, "file": "x"}]}, "job 0: decals[0]: unknown key 'file'"),
    ({"vertex": 0, "size": 1}, "job 0: 'object' is missing"),
    ({"object": 3, "vertex": 0, "size": 1}, "job 0: 'object' must be a non-empty string, got 3"),
    ({"object": "A", "vertex": 0}, "job 0: 'size' is missing"),
    ({"object": "A", "vertex": 0, "size": "1"}, "job 0: 'size' must be a positive number, got \"1\""),
    ({"object": "A", "vertex": 0, "size": -1}, "job 0: 'size' must be a positive number, got -1"),
    ({"object": "A", "vertex": 0, "size": 0}, "job 0: 'size' must be a positive number, got 0"),
    ({"object": "A", "vertex": 0, "size": float("nan")}, "job 0: 'size' must be a positive number, got NaN"),
    ({"object": "A", "vertex": 0, "size": True}, "job 0: 'size' must be a positive number, got true"),
    ({"object": "A", "vertex": 1.5, "size": 1}, "job 0: 'vertex' must be a vertex index"),
    ({"object": "A", "vertex": -1, "size": 1}, "job 0: 'vertex' must be a vertex index"),
    ({"object": "A", "vertex": True, "size": 1}, "job 0: 'vertex' must be a vertex index"),
    ({"object": "A", "point": [1, 2], "size": 1}, "job 0: 'point' must be a list of 3 numbers, got [1, 2]"),
    ({"object": "A", "point": [1, 2, "3"], "size": 1}, "job 0: 'point' must be a list of 3 numbers"),
    ({"object": "A", "cursor": "yes", "size": 1}, "job 0: 'cursor' must be true or false, got \"yes\""),
    ({"object": "A", "vertex": 0, "size": 1, "up": [0, 0, 0]}, "job 0: 'up' must not be the zero vector"),
    ({"object": "A", "vertex": 0, "size": 1, "rotation": "30"}, "job 0: 'rotation' must be a number, got \"30\""),
    ({"object": "A", "vertex": 0, "size": 1, "uv_layer": ""}, "job 0: 'uv_layer' must be a non-empty string"),
    ({"object": "A", "vertex": 0, "size": 1, "image": 7}, "job 0: 'image' must be a non-empty string, got 7"),
    ({"object": "A", "vertex": 0, "size": 1, "file": ["a"]}, "job 0: 'file' must be a non-empty string"),
    ({"object": "A", "size": 1}, "job 0: give one of 'point', 'vertex', 'cursor'"),
    ({"object": "A", "cursor": False, "size": 1}, "job 0: give one of 'point', 'vertex', 'cursor'"),
    ({"object": "A", "vertex": 0, "cursor": True, "size": 1}, "job 0: give only one of 'vertex', 'cursor'"),
    ({"object": "A", "decals": []}, "job 0: 'decals' must be a non-empty list of decals, got []"),
    ({"object": "A", "decals": {"vertex": 0}}, "job 0: 'decals' must be a non-empty list"),
    ({"object": "A", "decals": [3]}, "job 0: decals[0]: must be an object, got 3"),
    ({"object": "A", "decals": [{"vertex": 0}]}, "job 0: decals[0]: 'size' is missing"),
    ({"object": "A", "size": 1, "decals": [{"vertex": 0, "size": 1}]},
     "job 0: 'size' is a decal key: with 'decals', give it in each decal"),
    ({"object": "A", "decals": [{"vertex": 0, "size": 1}, {"vertex": 1, "size": 1, "uv_layer": "Decal"}]},
     "job 0: decals[1]: 'uv_layer' 'Decal' is already the UV layer of decals[0]"),
    ([1], "job 0: must be an object, got [1]"),
])
def test_bad_jobs_name_the_job_and_key(job, message):
    good = {"object": "A", "vertex": 0, "size": 1}
    with pytest.raises(jobs.UsageError) as info:
        parse(good, job)
    text = str(info.value)
    assert text.startswith("j.json: ") and message.replace("job 0", "job 1") in text, text
    assert "\n" not in text


@pytest.mark.parametrize("data, message", [
    ([], "must be an object {\"jobs\": [...]}"),
    ({"job": []}, "must be an object {\"jobs\": [...]}"),
    ({"jobs": [], "extra": 1}, "unknown key 'extra'"),
    ({"jobs": {"object": "A"}}, "'jobs' must be a list"),
])
def test_bad_files(data, message):
    with pytest.raises(jobs.UsageError, match="^j.json: .*" + message.replace("[", r"\[").replace("]", r"\]")
                       .replace("{", r"\{").replace("}", r"\}")):
        jobs.parse_jobs(data, "j.json")


def test_load_jobs_reports_missing_and_broken_files(tmp_path):
    with pytest.raises(jobs.UsageError, match="missing.json: No such file"):
        jobs.load_jobs(str(tmp_path / "missing.json"))
    broken = tmp_path / "broken.json"
    broken.write_text('{"jobs": [\n  {"object": "A",}\n]}')
    with pytest.raises(jobs.UsageError, match=r"broken.json: not valid JSON: .*line 2"):
        jobs.load_jobs(str(broken))
    good = tmp_path / "good.json"
    good.write_text(json.dumps({"jobs": [{"object": "A", "vertex": 0, "size": 1}]}))
    assert [j.index for j in jobs.load_jobs(str(good))] == [0]
    assert jobs.parse_jobs({"jobs": []}) == []


def test_no_two_jobs_write_one_file():
    with pytest.raises(jobs.UsageError, match=r"job 2: 'output' \"./o.blend\" is also the 'output' of job 0"):
        parse({"object": "A", "vertex": 0, "size": 1, "output": "o.blend"}, {"object": "A", "vertex": 0, "size": 1},
              {"object": "A", "vertex": 0, "size": 1, "output": "./o.blend"})
    with pytest.raises(jobs.UsageError, match=r"job 1: 'render' \"a.blend\" is also the 'file' of job 0"):
        parse({"object": "A", "vertex": 0, "size": 1, "file": "a.blend"},
              {"object": "A", "vertex": 0, "size": 1, "render": "a.blend"})
    # Saving over its own file is fine, unless another job starts from it.
    parse({"object": "A", "vertex": 0, "size": 1, "file": "a.blend", "output": "a.blend"})
    with pytest.raises(jobs.UsageError, match="job 0: 'output' \"a.blend\" is also the 'file' of job 1"):
        parse({"object": "A", "vertex": 0, "size": 1, "file": "a.blend", "output": "a.blend"},
              {"object": "A", "vertex": 0, "size": 1, "file": "a.blend"})
    started = parse({"object": "A", "vertex": 0, "size": 1},
                    {"object": "A", "vertex": 0, "size": 1, "output": "s.blend"})
    with pytest.raises(jobs.UsageError, match="is also the file Blender was started with, which job 0 starts from"):
        jobs.check_written_paths(started, "j.json", start_file="s.blend")


def test_option_labels_for_the_command_line():
    label = {"size": "--size", "uv_layer": "--uv-layer", "point": "--point", "vertex": "--vertex",
             "cursor": "--cursor"}.get
    with pytest.raises(jobs.UsageError, match="^--size must be a positive number, got -1$"):
        jobs.parse_job({"object": "A", "vertex": 0, "size": -1}, 0, "", label)
    with pytest.raises(jobs.UsageError, match="^give one of --point, --vertex, --cursor$"):
        jobs.parse_job({"object": "A", "size": 1}, 0, "", label)


@pytest.mark.parametrize("n_jobs", [0, 1, 5, 12])
@pytest.mark.parametrize("n", [1, 2, 3, 7])
def test_shards_cover_every_job_once(n_jobs, n):
    shards = [jobs.shard_indices(n_jobs, (k, n)) for k in range(n)]
    together = sorted(i for shard in shards for i in shard)
    assert together == list(range(n_jobs))
    for k, shard in enumerate(shards):
        assert all(i % n == k for i in shard)
    assert jobs.shard_indices(n_jobs, None) == list(range(n_jobs))


@pytest.mark.parametrize("text", ["2/2", "-1/2", "0/0", "1", "a/b", "1/2/3", "", "1.0/2"])
def test_bad_shards(text):
    with pytest.raises(jobs.UsageError, match="^--shard must be K/N with integers 0 <= K < N"):
        jobs.parse_shard(text)


def test_parse_shard():
    assert jobs.parse_shard("0/1") == (0, 1)
    assert jobs.parse_shard("3/4") == (3, 4)


def test_records_and_report(tmp_path):
    job = parse({"object": "A", "vertex": 0, "size": 1})[0]
    ok = jobs.record(job, "a.blend", "ok", None, 1.23456, [("Decal", 10, 0.25), ("Decal_2", 4, 0.5)])
    assert ok == {"index": 0, "file": "a.blend", "object": "A", "status": "ok", "error": None, "faces": 14,
                  "max_abs_sigma": 0.5, "seconds": 1.235,
                  "decals": [{"uv_layer": "Decal", "faces": 10, "max_abs_sigma": 0.25},
                             {"uv_layer": "Decal_2", "faces": 4, "max_abs_sigma": 0.5}]}
    bad = jobs.record(jobs.Job(3, "B", ()), None, "failed", "it broke\n  badly", 0.5)
    assert bad["error"] == "it broke badly" and bad["faces"] is None and bad["max_abs_sigma"] is None
    path = tmp_path / "r.json"
    jobs.write_report(str(path), [bad, ok])
    assert json.loads(path.read_text()) == {"jobs": [ok, bad], "failed": 1}
    assert os.listdir(tmp_path) == ["r.json"]


def test_progress_line():
    assert jobs.progress_line(3, 10, "ok", 1.2) == "job 3/10 ok 1.200"


def test_worker_command(tmp_path):
    blender = tmp_path / "blender"
    blender.write_text("#!/bin/sh\n")
    blender.chmod(0o755)
    argv = ["blender", "-b", "--factory-startup", "scene.blend", "--python", "x.py", "--", "--factory-startup"]
    assert jobs.worker_command(str(blender), "/py", "s.py", ["--worker"], argv) == [
        str(blender), "-b", "--factory-startup", "--python-exit-code", "1", "--python", "s.py", "--", "--worker"]
    assert jobs.worker_command("", "/py", "s.py", ["--worker"], argv) == ["/py", "s.py", "--", "--worker"]
    assert not jobs.is_blender(str(tmp_path / "nothing"))
    assert not jobs.is_blender(sys.executable)  # a Python is not a Blender


FAKE_WORKER = r"""
import json, os, sys
for line in sys.stdin:
    i = int(line)
    if i == 3:
        os._exit(5)                       # a crash in the middle of job 3
    print("chatter", i, flush=True)
    sys.stdout.write(f"part of {i}: ")   # like Blender's block-buffered C output, cut mid-line
    print("dgpc-result: " + json.dumps({"index": i, "status": "ok", "pid": os.getpid()}), flush=True)
"""


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_pool_runs_each_job_once_and_survives_a_crash(tmp_path, workers):
    script = tmp_path / "worker.py"
    script.write_text(FAKE_WORKER)
    got, out = [], []

    def failure(index, message, seconds):
        return {"index": index, "status": "failed", "error": message}

    run = threading.Thread(target=jobs.run_pool, daemon=True,
                           args=([0, 2, 3, 5, 6, 8], workers, [sys.executable, str(script)], got.append, out.append,
                                 failure))
    run.start()
    run.join(60)
    assert not run.is_alive(), "the pool waits for a result it missed"
    assert sorted(r["index"] for r in got) == [0, 2, 3, 5, 6, 8]
    crashed = [r for r in got if r["status"] == "failed"]
    assert [r["index"] for r in crashed] == [3]
    assert crashed[0]["error"] == "the worker process exited during the job (exit code 5)"
    done = (0, 2, 5, 6, 8)
    assert sorted(out) == sorted([f"chatter {i}" for i in done] + [f"part of {i}: " for i in done])
    assert len({r["pid"] for r in got if r["status"] == "ok"}) <= workers + 1  # one replacement at most


def test_pool_without_a_worker_fails_each_job(tmp_path):
    got = []
    jobs.run_pool([1, 4], 2, [str(tmp_path / "no-such-program")], got.append, None,
                  lambda i, message, s: {"index": i, "error": message})
    assert sorted(r["index"] for r in got) == [1, 4]
    assert all(r["error"].startswith("cannot start a worker:") for r in got)


def test_pool_closes_its_workers_pipes(tmp_path):
    """No worker's pipe is left to the garbage collector (a ResourceWarning), for
    workers that finish and for one that crashes."""
    import gc
    import warnings

    script = tmp_path / "worker.py"
    script.write_text(FAKE_WORKER)
    got = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ResourceWarning)
        jobs.run_pool([0, 2, 3, 5], 2, [sys.executable, str(script)], got.append, None,
                      lambda i, message, s: {"index": i, "status": "failed"})
        gc.collect()
    assert sorted(r["index"] for r in got) == [0, 2, 3, 5]
    assert [str(w.message) for w in caught if issubclass(w.category, ResourceWarning)] == []
