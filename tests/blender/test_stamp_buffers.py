"""Repeated stamps write what a fresh stamp writes.

The stamp keeps full-size UV, colour and distance buffers per mesh and updates
them only where the last decal and the new one are (core._Entry). Whatever the
history (a stamp elsewhere before, an undo in between), every layer a stamp
writes must hold, byte for byte, what the same stamp writes on a fresh copy of
the mesh."""

import bpy
import numpy as np

from conftest import add_object

SIZE = 1.0
A, B, C = (1.0, 1.0, 0.0), (1.6, 1.4, 0.0), (2.2, 0.8, 0.0)  # B overlaps A, C overlaps B only


def wave_object(name, n=14, h=0.25):
    w = n + 1
    vertices = [(i * h, j * h, 0.2 * np.sin(1.3 * i * h) * np.cos(0.9 * j * h)) for j in range(w) for i in range(w)]
    faces = [[j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i] for j in range(n) for i in range(n)]
    return add_object(name, vertices, faces)


def layer_bytes(mesh, name):
    """The layer's values as raw 32-bit words (a bitwise comparison, NaN-safe)."""
    if name in mesh.uv_layers:  # 3.4 lists UV maps apart from the attributes
        out = np.empty(len(mesh.loops) * 2, dtype=np.float32)
        mesh.uv_layers[name].data.foreach_get("uv", out)
        return out.view(np.uint32)
    attr = mesh.attributes[name]
    key, width = {"FLOAT2": ("vector", 2), "FLOAT_COLOR": ("color", 4), "FLOAT": ("value", 1)}[attr.data_type]
    out = np.empty(len(attr.data) * width, dtype=np.float32)
    attr.data.foreach_get(key, out)
    return out.view(np.uint32)


def stamp_at(obj, where, **kwargs):
    bpy.context.view_layer.objects.active = obj
    bpy.context.scene.cursor.location = where
    assert bpy.ops.dgpc.stamp_decal("EXEC_DEFAULT", True, size=SIZE, base="CURSOR", **kwargs) == {"FINISHED"}


def fresh_layers(where, names, **kwargs):
    """The named layers after one stamp at `where` on a new copy of the wave."""
    obj = wave_object("Fresh")
    stamp_at(obj, where, **kwargs)
    layers = {n: layer_bytes(obj.data, n) for n in names}
    bpy.data.objects.remove(obj)
    return layers


NAMED = ("Decal", "Decal_distortion", "Decal_distance", "Decal_angle")


def assert_layers(mesh, expected):
    for name, words in expected.items():
        np.testing.assert_array_equal(layer_bytes(mesh, name), words, err_msg=name)


def test_a_named_layer_stamped_again_elsewhere_holds_a_fresh_stamp(scene):
    obj = wave_object("Wave")
    stamp_at(obj, A)
    stamp_at(obj, B)
    assert_layers(obj.data, fresh_layers(B, NAMED))
    stamp_at(obj, C)
    assert_layers(obj.data, fresh_layers(C, NAMED))


def test_undo_between_stamps_restores_and_the_next_stamp_is_fresh(scene):
    obj = wave_object("Wave")
    bpy.ops.ed.undo_push(message="start")  # background Blender starts without an undo stack
    stamp_at(obj, A)
    after_a = {n: layer_bytes(obj.data, n) for n in NAMED}
    stamp_at(bpy.data.objects["Wave"], B)
    bpy.ops.ed.undo()
    obj = bpy.data.objects["Wave"]  # references do not survive undo
    assert_layers(obj.data, after_a)
    stamp_at(obj, C)
    expected = fresh_layers(C, NAMED)
    assert_layers(bpy.data.objects["Wave"].data, expected)


def test_stack_decals_keep_their_own_colours(scene):
    # No layer named: each stamp is a new decal with its own colour attribute,
    # written from one shared buffer; each must hold only its own decal's colours.
    obj = wave_object("Wave")
    stamp_at(obj, A, uv_layer="", write_colors=True)
    stamp_at(obj, C, uv_layer="", write_colors=True)
    first, second = (f"DGPC {d.uid}_distortion" for d in obj.dgpc.decals)
    for name, where in ((first, A), (second, C)):
        reference = wave_object("Fresh")
        stamp_at(reference, where, uv_layer="", write_colors=True)
        expected = layer_bytes(reference.data, f"DGPC {reference.dgpc.decals[0].uid}_distortion")
        bpy.data.objects.remove(reference)
        np.testing.assert_array_equal(layer_bytes(obj.data, name), expected, err_msg=name)
