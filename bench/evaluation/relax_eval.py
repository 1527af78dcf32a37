"""Figure 19 of the paper on real meshes (issue 11): local resampling on the surface
(ours: DGPC + eq. 16 + eq. 17) against 3D umbrella Laplacian smoothing, Taubin lambda/mu
smoothing and Blender's own Smooth Vertices (bpy), all on the same vertices.

    PYTHONPATH=build/python:bench .venv/bin/python -m evaluation.relax_eval --root .

Meshes: cow.off from Debian's libcgal-demo data (irregular triangles; closed), and
elephant.off from the same data made bad here: every vertex slid in its tangent plane by
up to 0.45 of its mean edge (sliver triangles; closed). The region is the geodesic disk of
8 mean edges around the vertex with the worst incident face; the moved vertices are the
disk's interior ones (all of their neighbours in the disk) for every method.

Writes docs/evaluation/relax_*.png and the section between the relax markers of
docs/evaluation.md (appended when absent; the rest of the file is left as it is)."""

from __future__ import annotations

import argparse
import io
import os
import tarfile
import time

import numpy as np

import _dgpc

CGAL_DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"  # Debian's libcgal-demo
BEGIN, END = "<!-- relax-eval:begin -->", "<!-- relax-eval:end -->"
ITERATIONS, PASSES, BETA = 10, 3, 0.5
STEPS = ITERATIONS * PASSES  # the 3D methods get as many smoothing steps as ours in all passes


# === Meshes
def read_off(data: bytes):
    words = [w for line in io.StringIO(data.decode()) for w in line.split("#")[0].split()]
    assert words[0] == "OFF"
    nv, nf = int(words[1]), int(words[2])
    pos = np.array(words[4:4 + 3 * nv], dtype=np.float64).reshape(nv, 3)
    k, faces = 4 + 3 * nv, []
    for _ in range(nf):
        n = int(words[k])
        faces.append([int(w) for w in words[k + 1:k + 1 + n]])
        k += 1 + n
    return pos, np.array(faces, dtype=np.int64)


def cgal_mesh(name):
    with tarfile.open(CGAL_DATA) as t:
        return read_off(t.extractfile(f"data/meshes/{name}").read())


def edges_of(faces):
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0)


def neighbours(n, edges):
    nb = [[] for _ in range(n)]
    for a, b in edges:
        nb[a].append(b)
        nb[b].append(a)
    return [np.array(x, dtype=np.int64) for x in nb]


def vertex_normals(pos, faces):
    fn = np.cross(pos[faces[:, 1]] - pos[faces[:, 0]], pos[faces[:, 2]] - pos[faces[:, 0]])
    vn = np.zeros_like(pos)
    for k in range(3):
        np.add.at(vn, faces[:, k], fn)
    return vn / np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), 1e-300)


def jittered(pos, faces, amount=0.45, seed=1):
    """Each vertex slid within its tangent plane by up to `amount` of its mean edge."""
    edges = edges_of(faces)
    length = np.linalg.norm(pos[edges[:, 0]] - pos[edges[:, 1]], axis=1)
    mean = np.zeros(len(pos))
    count = np.zeros(len(pos))
    for k in range(2):
        np.add.at(mean, edges[:, k], length)
        np.add.at(count, edges[:, k], 1)
    mean /= np.maximum(count, 1)
    n = vertex_normals(pos, faces)
    rng = np.random.default_rng(seed)
    d = rng.uniform(-1, 1, pos.shape)
    d -= np.sum(d * n, axis=1, keepdims=True) * n
    return pos + amount * mean[:, None] * d


def native(pos, faces):
    off = np.arange(0, 3 * len(faces) + 1, 3, dtype=np.int32)
    return _dgpc.Mesh(pos, off, faces.astype(np.int32).ravel())


# === Measures
def tri_measures(pos, faces):
    a, b, c = pos[faces[:, 0]], pos[faces[:, 1]], pos[faces[:, 2]]
    la, lb, lc = (np.linalg.norm(b - c, axis=1), np.linalg.norm(c - a, axis=1), np.linalg.norm(a - b, axis=1))

    def angle(p, q, r):
        u, v = q - p, r - p
        return np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v), axis=1), np.sum(u * v, axis=1)))

    min_angle = np.minimum(np.minimum(angle(a, b, c), angle(b, c, a)), angle(c, a, b))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    ratio = 16 * area ** 2 / np.maximum((la + lb + lc) * la * lb * lc, 1e-300)
    return min_angle, np.minimum(ratio, 1.0)


def volume(pos, faces):
    a, b, c = pos[faces[:, 0]], pos[faces[:, 1]], pos[faces[:, 2]]
    return float(np.sum(np.einsum("ij,ij->i", a, np.cross(b, c))) / 6.0)


# === Methods: each returns the whole mesh's new positions
def ours(mesh_pos, faces, source, radius):
    m = native(mesh_pos, faces)
    r = _dgpc.relax(m, vertex=source, max_distance=radius, beta=BETA, iterations=ITERATIONS, passes=PASSES)
    out = mesh_pos.copy()
    out[r["vertices"]] = r["positions"]
    return out, r


def umbrella(pos, nb, movable, steps=STEPS, weight=BETA):
    p = pos.copy()
    for _ in range(steps):
        target = np.array([p[nb[v]].mean(axis=0) for v in movable])
        p[movable] += weight * (target - p[movable])
    return p


def taubin(pos, nb, movable, steps=STEPS, lam=0.5, mu=-0.53):
    p = pos.copy()
    for k in range(steps):
        w = lam if k % 2 == 0 else mu
        target = np.array([p[nb[v]].mean(axis=0) for v in movable])
        p[movable] += w * (target - p[movable])
    return p


def blender_smooth(pos, faces, movable, steps=STEPS, factor=BETA):
    """Blender's Edit Mode Smooth Vertices (factor, repeat) on the movable vertices."""
    import bpy  # first: the bpy module makes bmesh importable
    import bmesh

    bpy.ops.wm.read_factory_settings(use_empty=True)
    mesh = bpy.data.meshes.new("eval")
    mesh.from_pydata(pos.tolist(), [], faces.tolist())
    obj = bpy.data.objects.new("eval", mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_mode(type="VERT")
    bm = bmesh.from_edit_mesh(mesh)
    for e in list(bm.faces) + list(bm.edges) + list(bm.verts):
        e.select = False
    bm.verts.ensure_lookup_table()
    for v in movable:
        bm.verts[int(v)].select = True
    bmesh.update_edit_mesh(mesh)
    bpy.ops.mesh.vertices_smooth(factor=factor, repeat=steps)
    bpy.ops.object.mode_set(mode="OBJECT")
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    version = bpy.app.version_string.split()[0]
    out = pos.copy()
    out[movable] = co.reshape(-1, 3)[movable]  # float32 storage: only the moved vertices taken from it
    return out, version


# === One experiment
def run(name, pos, faces, out_dir):
    m = native(pos, faces)
    edges = edges_of(faces)
    mean_edge = float(np.linalg.norm(pos[edges[:, 0]] - pos[edges[:, 1]], axis=1).mean())
    diagonal = float(np.linalg.norm(pos.max(axis=0) - pos.min(axis=0)))
    nb = neighbours(len(pos), edges)
    min_angle, _ = tri_measures(pos, faces)
    worst_face = int(np.argmin(min_angle))
    source = int(faces[worst_face, 0])
    radius = 8.0 * mean_edge
    polar = _dgpc.Solver(m).compute(vertex=source, max_distance=radius)
    r = np.full(len(pos), np.inf)
    r[polar.vertices] = polar.distance
    disk = r <= radius
    movable = np.array([v for v in np.flatnonzero(disk) if np.all(disk[nb[v]])], dtype=np.int64)
    is_movable = np.zeros(len(pos), bool)
    is_movable[movable] = True
    region = np.flatnonzero(is_movable[faces].any(axis=1))
    locator = _dgpc.SurfaceLocator(m)

    results = {}
    t0 = time.perf_counter()
    results["ours"], r_ours = ours(pos, faces, source, radius)
    times = {"ours": time.perf_counter() - t0}
    t0 = time.perf_counter()
    results["3D Laplacian"] = umbrella(pos, nb, movable)
    times["3D Laplacian"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    results["Taubin"] = taubin(pos, nb, movable)
    times["Taubin"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    results["Blender"], blender_version = blender_smooth(pos, faces, movable)
    times["Blender"] = time.perf_counter() - t0

    rows = []
    base_angle, base_ratio = tri_measures(pos, faces[region])
    v0 = volume(pos, faces)
    for method, p in results.items():
        moved = np.flatnonzero(np.any(p != pos, axis=1))
        d = np.array([locator.nearest(p[v])["distance"] for v in moved]) if len(moved) else np.zeros(1)
        ang, ratio = tri_measures(p, faces[region])
        rows.append(dict(method=method, moved=len(moved), min_angle=ang.min(), mean_angle=ang.mean(),
                         min_ratio=ratio.min(), mean_ratio=ratio.mean(), max_d=d.max() / diagonal,
                         mean_d=d.mean() / diagonal, volume=(volume(p, faces) - v0) / abs(v0),
                         seconds=times[method]))
    info = dict(name=name, n=len(pos), faces=len(faces), source=source, radius=radius, mean_edge=mean_edge,
                diagonal=diagonal, movable=len(movable), region=len(region), base_angle=base_angle,
                base_ratio=base_ratio, blender=blender_version, kept=r_ours["kept"], foldovers=r_ours["foldovers"],
                outside=r_ours["outside"])
    plots(info, pos, faces, region, results, out_dir)
    return info, rows


# === Pictures
def plots(info, pos, faces, region, results, out_dir):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    key = info["name"].split()[0].lower()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    bins_a, bins_r = np.linspace(0, 60, 31), np.linspace(0, 1, 26)
    axes[0].hist(info["base_angle"], bins=bins_a, histtype="stepfilled", color="0.8", label="input")
    axes[1].hist(info["base_ratio"], bins=bins_r, histtype="stepfilled", color="0.8", label="input")
    for method, p in results.items():
        ang, ratio = tri_measures(p, faces[region])
        axes[0].hist(ang, bins=bins_a, histtype="step", linewidth=1.5, label=method)
        axes[1].hist(ratio, bins=bins_r, histtype="step", linewidth=1.5, label=method)
    axes[0].set_xlabel("smallest angle of a triangle (degrees)")
    axes[1].set_xlabel("radius ratio 2 r_in / r_out")
    for ax in axes:
        ax.set_ylabel("triangles in the region")
    axes[1].legend(fontsize=8, loc="upper left")
    fig.suptitle(f"{info['name']}: {len(region)} triangles around vertex {info['source']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, f"relax_{key}_histograms.png"), dpi=110)
    plt.close(fig)

    # Renders: the region (and one ring of faces around it), flat-shaded, same view for all.
    show = np.flatnonzero(np.isin(faces, np.unique(faces[region])).any(axis=1))
    centre = pos[np.unique(faces[show])].mean(axis=0)
    normal = vertex_normals(pos, faces)[info["source"]]
    panels = [("input", pos)] + list(results.items())
    fig = plt.figure(figsize=(3.2 * len(panels), 3.4))
    light = normal / np.linalg.norm(normal)
    extent = np.abs(pos[np.unique(faces[show])] - centre).max()
    elev = np.degrees(np.arcsin(np.clip(light[2], -1, 1)))
    azim = np.degrees(np.arctan2(light[1], light[0]))
    for k, (title, p) in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), k + 1, projection="3d")
        tris = p[faces[show]]
        fn = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        fn /= np.maximum(np.linalg.norm(fn, axis=1, keepdims=True), 1e-300)
        shade = 0.35 + 0.65 * np.abs(fn @ light)
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        coll = Poly3DCollection(tris, facecolors=np.stack([shade * 0.85, shade * 0.88, shade], axis=1),
                                edgecolors=(0.1, 0.1, 0.1, 0.6), linewidths=0.3)
        ax.add_collection3d(coll)
        ax.set_xlim(centre[0] - extent, centre[0] + extent)
        ax.set_ylim(centre[1] - extent, centre[1] + extent)
        ax.set_zlim(centre[2] - extent, centre[2] + extent)
        ax.view_init(elev=elev, azim=azim)
        ax.set_axis_off()
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, f"relax_{key}_renders.png"), dpi=110)
    plt.close(fig)


# === Report
def section(experiments) -> str:
    out = [BEGIN, "", "## Local resampling on the surface (Figure 19)", "",
           "Reproduced by `bench/evaluation/relax_eval.py` (run by `scripts/evaluate.sh`). The same vertices move "
           "for every method: the interior of the geodesic disk of 8 mean edges around the vertex of the worst "
           "triangle (all of a vertex's neighbours in the disk). Ours is `_dgpc.relax` (DGPC, eq. 16 with "
           f"beta = {BETA}, {ITERATIONS} iterations, eq. 17) with {PASSES} passes reprojected onto the input; the 3D "
           f"methods get the same {STEPS} smoothing steps: the umbrella Laplacian with weight {BETA}, Taubin with "
           "lambda = 0.5, mu = -0.53 alternating, and Blender's Edit Mode Smooth Vertices (factor "
           f"{BETA}, repeat {STEPS}) through bpy on the selection. Distances are from each moved vertex to the "
           "nearest point of the input surface (exact point-triangle distances through `SurfaceLocator`), relative "
           "to the bounding-box diagonal; the volume change is of the whole closed mesh. Angles and radius ratios "
           "are over the triangles with a moved vertex.", ""]
    for info, rows in experiments:
        key = info["name"].split()[0].lower()
        out += [f"### {info['name']}", "",
                f"{info['n']} vertices, {info['faces']} triangles; region: {info['movable']} movable vertices, "
                f"{info['region']} triangles, radius {info['radius']:.4g} (diagonal {info['diagonal']:.4g}). "
                f"Ours left {info['kept']} of the disk's vertices in place (its boundary ring, and in the last pass "
                f"{info['foldovers']} on or mapped into folded faces of the polar map, {info['outside']} in no face). "
                f"Blender {info['blender']}.", "",
                "| method | moved | min angle | mean min angle | min radius ratio | mean radius ratio | "
                "max distance / diag | mean distance / diag | volume change | s |",
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
                f"| input | – | {info['base_angle'].min():.2f}° | {info['base_angle'].mean():.2f}° | "
                f"{info['base_ratio'].min():.3f} | {info['base_ratio'].mean():.3f} | – | – | – | – |"]
        for r in rows:
            out.append(f"| {r['method']} | {r['moved']} | {r['min_angle']:.2f}° | {r['mean_angle']:.2f}° | "
                       f"{r['min_ratio']:.3f} | {r['mean_ratio']:.3f} | {r['max_d']:.1e} | {r['mean_d']:.1e} | "
                       f"{r['volume']:+.1e} | {r['seconds']:.2f} |")
        by = {r["method"]: r for r in rows}
        others = [r for r in rows if r["method"] != "ours"]
        out += ["", f"Ours stays on the input surface to {by['ours']['max_d']:.1e} of the diagonal (rounding); the "
                f"others move off it by {min(r['max_d'] for r in others):.1e} to "
                f"{max(r['max_d'] for r in others):.1e}. "
                f"Mean smallest angle: ours {info['base_angle'].mean():.1f}° -> {by['ours']['mean_angle']:.1f}°, "
                f"3D Laplacian -> {by['3D Laplacian']['mean_angle']:.1f}°, "
                f"Taubin -> {by['Taubin']['mean_angle']:.1f}°. "
                f"Volume change: ours {by['ours']['volume']:+.1e} (vertices on the surface, chords across it), "
                f"3D Laplacian {by['3D Laplacian']['volume']:+.1e}, Taubin {by['Taubin']['volume']:+.1e}."]
        out += ["", f"![{info['name']}: histograms](evaluation/relax_{key}_histograms.png)", "",
                f"![{info['name']}: renders](evaluation/relax_{key}_renders.png)", ""]
    out += ["What this shows, and what it does not:", "",
            "- Vertices stay on the input surface to rounding (~1e-17 of the diagonal), as eq. 17 promises; the 3D "
            "smoothers move them off by 1e-3 to 1e-2 of it and, except Taubin, shrink the closed meshes by far more.",
            "- Blender's Smooth Vertices is the uniform umbrella operator: its rows equal the 3D Laplacian's (float32 "
            "storage aside), so its histogram lines hide those.",
            "- Face quality: on the jittered elephant ours raises the mean smallest angle and radius ratio more than "
            "the 3D Laplacian and nearly as much as Taubin; on the cow (a thin leg) less. The smallest angle of the "
            "region hardly improves: the worst slivers are the faces whose polar-map image folds over, and their "
            "vertices are left in place by design (issue 11: a vertex on a folded image stays). The 3D methods "
            "improve them by moving off the surface.",
            "- One dab of 8 mean edges, 3 passes; a brush stroke of several dabs behaves like more passes.", "",
            END, ""]
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", default=".")
    args = parser.parse_args()
    docs = os.path.join(args.root, "docs")
    out_dir = os.path.join(docs, "evaluation")
    os.makedirs(out_dir, exist_ok=True)
    cow_pos, cow_faces = cgal_mesh("cow.off")
    ele_pos, ele_faces = cgal_mesh("elephant.off")
    experiments = [
        run("Cow (libcgal-demo cow.off, irregular triangles)", cow_pos, cow_faces, out_dir),
        run("Elephant (libcgal-demo elephant.off, tangentially jittered by 0.45 mean edge: slivers)",
            jittered(ele_pos, ele_faces), ele_faces, out_dir),
    ]
    text = section(experiments)
    path = os.path.join(docs, "evaluation.md")
    old = open(path).read() if os.path.exists(path) else "# Evaluation\n"
    if BEGIN in old and END in old:
        new = old[:old.index(BEGIN)] + text + old[old.index(END) + len(END):].lstrip("\n")
    else:
        new = old.rstrip("\n") + "\n\n" + text
    with open(path, "w") as f:
        f.write(new)
    print(text)


if __name__ == "__main__":
    main()
