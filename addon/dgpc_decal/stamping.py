"""One stamp on a Blender object: mode handling, base point, transforms, writes.

Shared by the operator and the background scripts. Raises ValueError with a
message fit for the user; mesh data is only touched after everything that can
fail without side effects has succeeded.
"""

import contextlib
from dataclasses import dataclass, replace

import bpy

import numpy as np
from mathutils import Matrix, Vector

from . import bl_mesh, core, decal_logic

CACHE = core.MeshCache()


@dataclass(frozen=True)
class StampRequest:
    settings: core.StampSettings    # size in world units; up in world space (or None)
    uv_layer: str = "Decal"
    base: str = "AUTO"              # 'AUTO', 'CURSOR', 'VERTEX', 'POINT'
    point: tuple | None = None      # world-space point for base 'POINT'
    vertex: int | None = None       # vertex index for base 'VERTEX' (None: the selected one)
    write_colors: bool = True
    make_active: bool = False


@dataclass
class StampReport:
    warnings: list
    covered_faces: int
    max_abs_sigma: float
    folded_faces: int
    source: dict


def attribute_names(uv_layer: str) -> tuple:
    return f"{uv_layer}_distortion", f"{uv_layer}_distance", f"{uv_layer}_angle"


def _edit_mode_vertex(obj):
    """The active vertex in Edit Mode, else the lowest selected one, else None."""
    import bmesh

    bm = bmesh.from_edit_mesh(obj.data)
    active = bm.select_history.active
    if isinstance(active, bmesh.types.BMVert):
        return active.index
    for v in bm.verts:
        if v.select:
            return v.index
    return None


def stamp_object(obj, request: StampRequest, context=None) -> StampReport:
    context = context or bpy.context
    if obj is None or obj.type != "MESH":
        raise ValueError("no active mesh object")
    if not request.uv_layer:
        raise ValueError("the UV layer name is empty")
    was_edit = obj.mode == "EDIT"
    vertex = request.vertex
    if was_edit and vertex is None:
        vertex = _edit_mode_vertex(obj)
    with object_mode(obj):
        return _stamp(obj, request, vertex, was_edit, context)


@contextlib.contextmanager
def object_mode(obj):
    """Object Mode for reads and writes (Edit and Sculpt Mode data live elsewhere;
    one switch writes them back to the mesh), and the mode the user was in
    afterwards. Sculpt Mode with dynamic topology: leaving the mode ends Dyntopo,
    and coming back turns it on again only in some versions, so it is restored."""
    mode = obj.mode
    dyntopo = mode == "SCULPT" and obj.use_dynamic_topology_sculpting
    if mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    try:
        yield
    finally:
        if mode != "OBJECT" and obj.mode != mode:
            bpy.ops.object.mode_set(mode=mode)
        if dyntopo and not obj.use_dynamic_topology_sculpting:
            bpy.ops.sculpt.dynamic_topology_toggle()


def _stamp(obj, request, vertex, was_edit, context) -> StampReport:
    mesh = obj.data
    if len(mesh.polygons) == 0:
        raise ValueError(f"mesh '{mesh.name}' is empty: it has no faces")
    color_name, distance_name, angle_name = attribute_names(request.uv_layer)
    bl_mesh.check_names(mesh, request.uv_layer, color_name if request.write_colors else None,
                        (distance_name, angle_name))
    arrays = bl_mesh.read_arrays(mesh, known=CACHE.known_arrays(mesh.as_pointer()))

    # Work in world space: the decal's size, up and distances are world quantities,
    # whatever the object's scale (also non-uniform or mirrored).
    world = obj.matrix_world
    linear = np.array(world.to_3x3(), dtype=np.float64)
    if world != Matrix.Identity(4):  # the common identity case costs nothing
        offset = np.array(world.translation, dtype=np.float64)
        positions = arrays.positions.astype(np.float64) @ linear.T + offset
        arrays = replace(arrays, positions=positions)

    base = request.base
    if base == "AUTO":
        base = "VERTEX" if vertex is not None else "CURSOR"
    if base == "VERTEX":
        if vertex is None:
            selected = bl_mesh.selected_vertices(mesh)
            if len(selected) == 0:
                raise ValueError("no vertex is selected")
            vertex = int(selected[0])
        where = core.BasePoint(vertex=int(vertex))
    elif base == "CURSOR":
        where = core.BasePoint(point=tuple(context.scene.cursor.location))
    elif base == "POINT":
        where = core.BasePoint(point=tuple(request.point))
    else:
        raise ValueError(f"unknown base point mode '{base}'")

    s = request.settings
    settings = core.StampSettings(size=s.size, rotation=s.rotation, up=s.up, eps=s.eps, margin=s.margin,
                                  strict=s.strict, up_is_hint=s.up_is_hint, mirror=np.linalg.det(linear) < 0)
    result = core.stamp(CACHE, arrays, where, settings, with_colors=request.write_colors, key=mesh.as_pointer())

    with bl_mesh.undo_new_layers_on_error(mesh, request.uv_layer, (color_name, distance_name, angle_name)):
        bl_mesh.write_uv(mesh, request.uv_layer, result.corner_uv, make_active=request.make_active)
        if request.write_colors:
            bl_mesh.write_corner_colors(mesh, color_name, result.corner_color)
        bl_mesh.write_point_floats(mesh, distance_name, result.vertex_distance)
        bl_mesh.write_point_floats(mesh, angle_name, result.vertex_angle)
    mesh.update()

    warnings = []
    defects = core.describe_defects(result.defects)
    if defects:
        warnings.append(defects)
    if result.folded_faces:
        warnings.append(decal_logic.folded_text(result.folded_faces))
    return StampReport(warnings, result.covered_faces, result.max_abs_sigma, result.folded_faces, result.source)


def view_up(context):
    """World-space up of the 3D view the operator runs in, or None outside one."""
    region = getattr(context, "region_data", None)
    if region is None:
        return None
    return tuple(region.view_rotation @ Vector((0.0, 1.0, 0.0)))
