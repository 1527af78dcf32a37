"""Jobs files for stamp_decal.py --batch: parsing and validation, shards, the
report, progress lines and the worker pool. Pure Python (no bpy), so that it is
testable without Blender.

A jobs file is {"jobs": [JOB, ...]}. A JOB holds "object" (required), optional
"file", "output" and "render", and its decals: either a "decals" list of DECALs
or one DECAL's keys at the top level. A DECAL holds one of "point": [x, y, z],
"vertex": k or "cursor": true, a positive "size", and optional "rotation"
(degrees), "up": [x, y, z], "image" and "uv_layer", and its material channels:
"normal" (a PNG), "roughness" and "metallic" (a PNG or a number in [0, 1]) and
"emission" (a PNG). The decal's mask is the alpha of "image", else of "normal", else
of the first PNG of "roughness", "metallic", "emission", else (numbers only) the decal's
square: a decal without "image" leaves the colour alone and sets its channels. Decal k
of a job (0-based) writes the UV layer "uv_layer", by default "Decal" for k = 0,
else "Decal_<k+1>". A job may bake its decals into the object's own UV map
("bake": true, with optional "bake_uv", "bake_size" and "bake_dir") and export
the object to glTF ("export": "out.glb" or ".gltf").
"""

import json
import math
import os
import queue
import subprocess
import threading
import time
from dataclasses import dataclass

JOB_KEYS = ("file", "object", "output", "render", "decals", "bake", "bake_uv", "bake_size", "bake_dir", "export")
DECAL_KEYS = ("point", "vertex", "cursor", "size", "rotation", "up", "image", "uv_layer", "normal", "roughness",
              "metallic", "emission")
CHANNEL_KEYS = ("normal", "roughness", "metallic", "emission")
BAKE_KEYS = ("bake_uv", "bake_size", "bake_dir")
RESULT_PREFIX = "dgpc-result: "


class UsageError(ValueError):
    """A bad jobs file or argument: exit code 2, before any job runs."""


@dataclass(frozen=True)
class Decal:
    base: str                       # 'POINT', 'VERTEX' or 'CURSOR'
    size: float
    uv_layer: str
    point: tuple | None = None
    vertex: int | None = None
    rotation: float = 0.0           # degrees, counter-clockwise
    up: tuple | None = None
    image: str | None = None
    normal: str | None = None
    roughness: str | float | None = None   # a PNG path or a value in [0, 1]
    metallic: str | float | None = None
    emission: str | None = None

    @property
    def has_channels(self) -> bool:
        return any(getattr(self, key) is not None for key in CHANNEL_KEYS)


@dataclass(frozen=True)
class Job:
    index: int
    object: str
    decals: tuple
    file: str | None = None
    output: str | None = None
    render: str | None = None
    listed: bool = False            # the decals came as a "decals" list
    bake: bool = False
    bake_uv: str | None = None      # None: the object's active render UV map
    bake_size: int = 1024
    bake_dir: str | None = None
    export: str | None = None       # .glb or .gltf


def default_uv_layer(k: int) -> str:
    return "Decal" if k == 0 else f"Decal_{k + 1}"


def _quoted(key):
    return f"'{key}'"


class _Checker:
    """Type checks with messages naming where the value is ("job 3: decals[1]: ")
    and the key (label(key): 'size' in a jobs file, --size on the command line)."""

    def __init__(self, where: str, label=_quoted):
        self.where = where
        self.label = label

    def fail(self, key, message):
        raise UsageError(f"{self.where}{self.label(key)} {message}")

    def string(self, value, key, required=False):
        if value is None:
            if required:
                self.fail(key, "is missing")
            return None
        if not isinstance(value, str) or not value:
            self.fail(key, f"must be a non-empty string, got {json.dumps(value)}")
        return value

    def number(self, value, key, positive=False):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(key, f"must be a {'positive ' if positive else ''}number, got {json.dumps(value)}")
        if positive and value <= 0:
            self.fail(key, f"must be a positive number, got {json.dumps(value)}")
        return float(value)

    def path_or_unit(self, value, key):
        """A PNG path, or a number in [0, 1] (a string that reads as a number is one)."""
        if isinstance(value, str):
            try:
                value = float(value)
            except ValueError:
                return self.string(value, key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 1.0:
            self.fail(key, f"must be an image file or a number in [0, 1], got {json.dumps(value)}")
        return float(value)

    def vector(self, value, key, nonzero=False):
        ok = isinstance(value, (list, tuple)) and len(value) == 3 and all(
            not isinstance(x, bool) and isinstance(x, (int, float)) and math.isfinite(x) for x in value)
        if not ok:
            self.fail(key, f"must be a list of 3 numbers, got {json.dumps(value)}")
        if nonzero and not any(value):
            self.fail(key, "must not be the zero vector")
        return tuple(float(x) for x in value)


def parse_decal(data: dict, k: int, where: str, label=_quoted) -> Decal:
    """One decal from a dict of DECAL_KEYS (None meaning absent)."""
    check = _Checker(where, label)
    given = [key for key in ("point", "vertex", "cursor") if data.get(key) is not None and data.get(key) is not False]
    if len(given) != 1:
        names = ", ".join(label(key) for key in ("point", "vertex", "cursor"))
        raise UsageError(f"{where}give one of {names}" if not given else
                         f"{where}give only one of {', '.join(label(key) for key in given)}")
    point = vertex = None
    if data.get("cursor") is not None and not isinstance(data["cursor"], bool):
        check.fail("cursor", f"must be true or false, got {json.dumps(data['cursor'])}")
    if given[0] == "point":
        base, point = "POINT", check.vector(data["point"], "point")
    elif given[0] == "vertex":
        value = data["vertex"]
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            check.fail("vertex", f"must be a vertex index (an integer >= 0), got {json.dumps(value)}")
        base, vertex = "VERTEX", value
    else:
        base = "CURSOR"
    if data.get("size") is None:
        check.fail("size", "is missing")
    size = check.number(data["size"], "size", positive=True)
    rotation = check.number(data["rotation"], "rotation") if data.get("rotation") is not None else 0.0
    up = check.vector(data["up"], "up", nonzero=True) if data.get("up") is not None else None
    uv_layer = check.string(data.get("uv_layer"), "uv_layer") or default_uv_layer(k)
    image = check.string(data.get("image"), "image")
    normal = check.string(data.get("normal"), "normal")
    emission = check.string(data.get("emission"), "emission")
    roughness, metallic = (check.path_or_unit(data[key], key) if data.get(key) is not None else None
                           for key in ("roughness", "metallic"))
    return Decal(base=base, size=size, uv_layer=uv_layer, point=point, vertex=vertex, rotation=rotation, up=up,
                 image=image, normal=normal, roughness=roughness, metallic=metallic, emission=emission)


def parse_bake(data: dict, check) -> dict:
    """The job's bake and export keys (None meaning absent)."""
    bake = data.get("bake")
    if bake is not None and not isinstance(bake, bool):
        check.fail("bake", f"must be true or false, got {json.dumps(bake)}")
    out = {"bake": bool(bake)}
    for key in BAKE_KEYS:
        if data.get(key) is not None and not bake:
            raise UsageError(f"{check.where}{check.label(key)} needs {check.label('bake')}")
    out["bake_uv"] = check.string(data.get("bake_uv"), "bake_uv")
    out["bake_dir"] = check.string(data.get("bake_dir"), "bake_dir")
    size = data.get("bake_size")
    if size is not None:
        if isinstance(size, bool) or not isinstance(size, int) or not 1 <= size <= 16384:
            check.fail("bake_size", f"must be a whole number of texels in 1..16384, got {json.dumps(size)}")
        out["bake_size"] = size
    export = check.string(data.get("export"), "export")
    if export is not None and os.path.splitext(export)[1].lower() not in (".glb", ".gltf"):
        check.fail("export", f"must name a .glb or .gltf file, got {json.dumps(export)}")
    out["export"] = export
    return out


def _unknown(keys, allowed, where):
    unknown = sorted(set(keys) - set(allowed))
    if unknown:
        raise UsageError(f"{where}unknown key '{unknown[0]}' (known: {', '.join(allowed)})")


def parse_job(data, index: int, where: str | None = None, label=_quoted) -> Job:
    """One job from its JSON object; UsageError names the job and the key at fault."""
    where = f"job {index}: " if where is None else where
    if not isinstance(data, dict):
        raise UsageError(f"{where}must be an object, got {json.dumps(data)}")
    _unknown(data, JOB_KEYS + DECAL_KEYS, where)
    check = _Checker(where, label)
    obj = check.string(data.get("object"), "object", required=True)
    file, output, render = (check.string(data.get(key), key) for key in ("file", "output", "render"))
    baking = parse_bake(data, check)
    if data.get("decals") is not None:
        inline = [key for key in DECAL_KEYS if data.get(key) is not None]
        if inline:
            raise UsageError(f"{where}{label(inline[0])} is a decal key: with 'decals', give it in each decal")
        listed = data["decals"]
        if not isinstance(listed, list) or not listed:
            check.fail("decals", f"must be a non-empty list of decals, got {json.dumps(listed)}")
        decals = []
        for k, item in enumerate(listed):
            at = f"{where}decals[{k}]: "
            if not isinstance(item, dict):
                raise UsageError(f"{at}must be an object, got {json.dumps(item)}")
            _unknown(item, DECAL_KEYS, at)
            decals.append(parse_decal(item, k, at, label))
        seen = {}
        for k, decal in enumerate(decals):
            if decal.uv_layer in seen:
                raise UsageError(f"{where}decals[{k}]: {label('uv_layer')} '{decal.uv_layer}' is already the UV "
                                 f"layer of decals[{seen[decal.uv_layer]}]: give each decal its own")
            seen[decal.uv_layer] = k
        return Job(index, obj, tuple(decals), file, output, render, listed=True, **baking)
    return Job(index, obj, (parse_decal(data, 0, where, label),), file, output, render, **baking)


def parse_jobs(data, source: str = "jobs file") -> list:
    """All jobs of a jobs file's JSON, validated before any of them runs."""
    if not isinstance(data, dict) or "jobs" not in data:
        raise UsageError(f"{source}: must be an object {{\"jobs\": [...]}}")
    _unknown(data, ("jobs",), f"{source}: ")
    if not isinstance(data["jobs"], list):
        raise UsageError(f"{source}: 'jobs' must be a list, got {json.dumps(data['jobs'])}")
    jobs = [parse_job(job, i, f"{source}: job {i}: ") for i, job in enumerate(data["jobs"])]
    check_written_paths(jobs, source)
    return jobs


def check_written_paths(jobs, source: str = "jobs file", start_file: str | None = None) -> None:
    """Jobs may run at once, in any order: no two may write one file, and none may
    write a file that another job starts from (its "file", or for jobs without
    one, start_file). A job may save over its own "file"."""
    readers = {}
    for j in jobs:
        start = j.file or start_file
        if start:
            readers.setdefault(os.path.abspath(start), []).append(j)
    written = {}
    for job in jobs:
        for key in ("output", "render", "export"):
            path = getattr(job, key)
            if not path:
                continue
            full = os.path.abspath(path)
            other = written.get(full)
            if other is None:
                reader = next((j for j in readers.get(full, ()) if j is not job), None)
                if reader is not None:
                    other = (f"the 'file' of job {reader.index}" if reader.file else
                             f"the file Blender was started with, which job {reader.index} starts from")
            if other:
                raise UsageError(f"{source}: job {job.index}: '{key}' {json.dumps(path)} is also {other}")
            written[full] = f"the '{key}' of job {job.index}"


def load_jobs(path: str) -> list:
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as error:
        raise UsageError(f"{path}: {error.strerror or error}") from None
    except ValueError as error:  # json.JSONDecodeError, UnicodeDecodeError
        raise UsageError(f"{path}: not valid JSON: {error}") from None
    return parse_jobs(data, path)


def parse_shard(text: str) -> tuple:
    """'K/N' -> (K, N) with 0 <= K < N."""
    parts = text.split("/")
    try:
        k, n = (int(p) for p in parts)
    except ValueError:
        raise UsageError(f"--shard must be K/N with integers 0 <= K < N, got '{text}'") from None
    if n < 1 or not 0 <= k < n:
        raise UsageError(f"--shard must be K/N with integers 0 <= K < N, got '{text}'")
    return k, n


def shard_indices(n_jobs: int, shard: tuple | None) -> list:
    """The 0-based job indices i that shard (K, N) runs: i % N == K."""
    if shard is None:
        return list(range(n_jobs))
    k, n = shard
    return [i for i in range(n_jobs) if i % n == k]


def one_line(message) -> str:
    return " ".join(str(message).split())


def record(job: Job, file, status: str, error, seconds: float, decals=()) -> dict:
    """One report record. decals: (uv_layer, faces, max_abs_sigma) per stamped decal."""
    ok = status == "ok"
    return {"index": job.index, "file": file, "object": job.object, "status": status,
            "error": None if ok else one_line(error),
            "faces": sum(d[1] for d in decals) if ok else None,
            "max_abs_sigma": max(d[2] for d in decals) if ok else None,
            "seconds": round(seconds, 3),
            "decals": [{"uv_layer": d[0], "faces": d[1], "max_abs_sigma": d[2]} for d in decals] if ok else []}


def report(records) -> dict:
    jobs = sorted(records, key=lambda r: r["index"])
    return {"jobs": jobs, "failed": sum(r["status"] != "ok" for r in jobs)}


def write_report(path: str, records) -> None:
    """Written whole to a temporary file, then renamed: never a half report."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(report(records), f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


def progress_line(index: int, total: int, status: str, seconds: float) -> str:
    return f"job {index}/{total} {status} {seconds:.3f}"


def is_blender(binary_path: str | None) -> bool:
    """Whether bpy.app.binary_path is a Blender executable (the bpy module gives '')."""
    if not binary_path or not os.path.isfile(binary_path) or not os.access(binary_path, os.X_OK):
        return False
    return not os.path.basename(binary_path).lower().startswith("python")


# Blender options of the parent that its workers get too.
PASSED_FLAGS = ("--factory-startup", "-y", "--enable-autoexec", "-Y", "--disable-autoexec", "--python-use-system-env")


def worker_command(binary_path, executable, script, script_args, blender_argv=()) -> list:
    """The command of one worker: Blender running the script in the background, or
    (the bpy module) the Python interpreter running it."""
    if is_blender(binary_path):
        script_pos = len(blender_argv) if "--" not in blender_argv else list(blender_argv).index("--")
        flags = [a for a in list(blender_argv)[:script_pos] if a in PASSED_FLAGS]
        return [binary_path, "-b", *dict.fromkeys(flags), "--python-exit-code", "1", "--python", script, "--",
                *script_args]
    return [executable, script, "--", *script_args]


def run_pool(indices, workers: int, command, on_record, on_output=None, make_failure=None):
    """Runs the jobs `indices` in `workers` processes started with `command` (a list).

    A worker reads job indices from stdin, one a line, and answers each with
    RESULT_PREFIX + its JSON record + a newline on stdout (written at once);
    its other stdout lines go to on_output(line). Calls on_record(record) once per job as it finishes (from
    one thread at a time). A worker that exits during a job fails that job
    (make_failure(index, message, seconds) gives its record) and is replaced."""
    todo = queue.Queue()
    for i in indices:
        todo.put(i)
    lock = threading.Lock()

    def deliver(rec):
        with lock:
            on_record(rec)

    def output(line):
        if on_output is not None:
            with lock:
                on_output(line)

    def serve():
        proc = None
        try:
            while True:
                try:
                    index = todo.get_nowait()
                except queue.Empty:
                    return
                start = time.perf_counter()
                result = None
                try:
                    if proc is None:
                        proc = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                                                bufsize=1)
                    proc.stdin.write(f"{index}\n")
                    proc.stdin.flush()
                    for line in proc.stdout:
                        # Anywhere in the line: Blender's C output is block-buffered
                        # into the same pipe, so a piece of it may come first.
                        at = line.find(RESULT_PREFIX)
                        if at >= 0:
                            if at > 0:
                                output(line[:at])
                            result = json.loads(line[at + len(RESULT_PREFIX):])
                            break
                        output(line.rstrip("\n"))
                except OSError as error:  # no such executable, or a broken pipe
                    if proc is None:
                        deliver(make_failure(index, f"cannot start a worker: {error}", time.perf_counter() - start))
                        continue
                except ValueError:  # a garbled result line
                    result = None
                if isinstance(result, dict) and result.get("index") == index:
                    deliver(result)
                else:
                    code = _finish(proc, output)
                    proc = None
                    deliver(make_failure(index, f"the worker process exited during the job (exit code {code})",
                                         time.perf_counter() - start))
        finally:
            if proc is not None:
                _finish(proc, output)

    threads = [threading.Thread(target=serve, daemon=True) for _ in range(max(1, min(workers, len(indices))))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def _finish(proc, output) -> int:
    """Close a worker's stdin (it exits at the end of its input), pass on the rest of
    its output, and wait for it; its pipes are closed whatever happens."""
    with proc:  # on leaving: stdout and stdin closed, and the process waited for
        try:
            proc.stdin.close()
        except OSError:
            pass
        try:
            for line in proc.stdout:
                output(line.rstrip("\n"))
        except (OSError, ValueError):
            pass
    return proc.returncode
