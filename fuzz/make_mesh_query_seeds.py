"""Writes the seed corpus of fuzz_mesh_query (fuzz/corpus/mesh_query), in the
byte layout that mesh_query_fuzzer.cpp decodes. FuzzedDataProvider takes
integers from the end of the input, so the stream is written reversed.
    python3 fuzz/make_mesh_query_seeds.py
"""
import pathlib
import struct

OUT = pathlib.Path(__file__).parent / "corpus" / "mesh_query"


def lattice(x):  # the selector byte of the lattice value x in {-2, -1.5, ..., 2}
    return int(round(x * 2)) + 4


def probability(p):  # ConsumeProbability<double>: a uint64 over 2^64 - 1, most significant byte first
    return list(struct.pack(">Q", min(int(p * (2**64 - 1)), 2**64 - 1)))


def mesh_bytes(points, faces, flags):
    b = [len(points) - 3]
    for p in points:
        b += [lattice(x) for x in p]
    b.append(len(faces) - 1)
    for f in faces:
        b.append({3: 0, 4: 200}.get(len(f), 230 + (len(f) - 5)))
        b += list(f)
    b.append(flags)
    return b


def vertex_query(v, radius_byte):
    return [0, v, radius_byte]


def edge_query(a, b, t, radius_byte):
    return [1, a, b] + probability(t) + [radius_byte]


def face_query(f, k, u, v, radius_byte):
    return [2, f, k] + probability(u) + probability(v) + [radius_byte]


def write(name, stream):
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / name).write_bytes(bytes(reversed(stream)))


grid = [(i * 0.5, j * 0.5, 0.0) for j in range(3) for i in range(3)]
quads = [(0, 1, 4, 3), (1, 2, 5, 4), (3, 4, 7, 6), (4, 5, 8, 7)]
tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
write("quad_grid_dgpc", mesh_bytes(grid, quads, 0) + vertex_query(4, 0) + face_query(3, 0, 0.3, 0.2, 24))
write("triangle_grid_expmap", mesh_bytes(grid, tris, 2) + edge_query(4, 5, 0.25, 0) + vertex_query(0, 16))
# a tent: the middle row lifted, a hexagon and triangles, cover_faces and a direction
tent = [(x, y, 0.5 if y == 0.5 else 0.0) for (x, y, _) in grid]
write("tent_polygons", mesh_bytes(tent, [(0, 1, 2, 5, 4, 3), (3, 4, 7), (4, 8, 7), (4, 5, 8)], 4 | 8)
      + vertex_query(4, 0) + [lattice(1), lattice(0), lattice(0)] + face_query(0, 2, 0.2, 0.2, 10)
      + [lattice(0), lattice(1), lattice(0.5)])
