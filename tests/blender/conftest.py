"""Blender test fixtures: a clean scene per test with the add-on enabled."""

import bpy  # first: the bpy module puts addon_utils on sys.path
import addon_utils  # noqa: E402
import numpy as np
import pytest


@pytest.fixture
def scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("dgpc_decal", default_set=False)
    yield bpy.context.scene
    addon_utils.disable("dgpc_decal", default_set=False)


def add_object(name, vertices, faces):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([tuple(v) for v in vertices], [], [tuple(f) for f in faces])
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def grid_object(n=8, h=0.25, quads=True, name="Grid"):
    w = n + 1
    vertices = [(i * h, j * h, 0.0) for j in range(w) for i in range(w)]
    faces = []
    for j in range(n):
        for i in range(n):
            a = j * w + i
            faces += [[a, a + 1, a + w + 1, a + w]] if quads else [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]]
    return add_object(name, vertices, faces)


def corner_uvs(mesh, name):
    uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    mesh.uv_layers[name].data.foreach_get("uv", uv)
    return uv.reshape(-1, 2)


def corner_positions(mesh):
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    vi = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", vi)
    return co.reshape(-1, 3)[vi], vi


def point_values(mesh, name):
    out = np.empty(len(mesh.vertices), dtype=np.float32)
    mesh.attributes[name].data.foreach_get("value", out)
    return out
