"""The decal stack on a Blender object: stamp, place, remove, re-apply, extract.

Every decal is recorded in obj.dgpc.decals. A decal named by a UV layer (the
scripts' contract) owns that layer alone; the others share add-on layers
("DGPC Decals N"), each in its own UV tile, or become mesh-decal objects when
every layer the add-on may make already has something where they go. Mesh data
is written in Object Mode only, after everything that can fail has succeeded.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass, field, replace

import bpy
import numpy as np
from mathutils import Matrix, Vector

from . import bl_compat, bl_mesh, core, decal_compute, decal_logic, decal_material, material, stamping

CACHE = stamping.CACHE  # one native mesh per Blender mesh, shared with the scripts' path
OUTSIDE = np.array(core.OUTSIDE_UV, dtype=np.float32)
LIFT = 2e-3  # mesh-decal objects: offset along the normals, relative to the decal's size

# Modifiers that only deform or add nothing the stamp would see differently are
# still modifiers: any enabled one means the decal is computed on the cage.


@dataclass
class Report:
    covered_faces: int = 0
    max_abs_sigma: float = 0.0      # the artist's "stretch up to" (decal_logic.typical_stretch)
    warnings: list = field(default_factory=list)
    infos: list = field(default_factory=list)
    largest_abs_sigma: float = 0.0  # the largest |sigma| of an unfolded face (the scripts' report)
    source: dict = field(default_factory=dict)

    def message(self, decal) -> str:
        where = (f"layer '{decal.uv_layer}'" + (f", tile {decal.tile}" if not decal.user_layer else "")
                 if decal.kind == "LAYER" else f"mesh-decal object '{decal.decal_object.name}'")
        return (f"{decal.name}: {self.covered_faces} faces, {decal_logic.stretch_words(self.max_abs_sigma)} "
                f"({where})")


# === Object mode and arrays


object_mode = stamping.object_mode  # one rule for every stamp path (Dyntopo kept)


@dataclass
class WorldMesh:
    """The object's mesh arrays in world space (the stamp's cage) and its transform."""
    local: core.MeshArrays
    world: core.MeshArrays
    matrix: Matrix
    mirror: bool
    key: int

    def to_world(self, point) -> np.ndarray:
        return np.array(self.matrix @ Vector(tuple(point)), dtype=float)

    def to_local(self, point) -> np.ndarray:
        return np.array(self.matrix.inverted_safe() @ Vector(tuple(point)), dtype=float)

    def dir_to_world(self, d) -> np.ndarray:
        return np.array(self.matrix.to_3x3() @ Vector(tuple(d)), dtype=float)

    def dir_to_local(self, d) -> np.ndarray:
        return np.array(self.matrix.to_3x3().inverted_safe() @ Vector(tuple(d)), dtype=float)

    def entry(self, with_colors: bool = False):
        """The cached native mesh; `with_colors`: a new one fills its colour buffer
        while the mesh builds (else the first colour write makes it)."""
        return CACHE.get(self.world, False, self.key, with_colors=with_colors)


def world_mesh(obj) -> WorldMesh:
    mesh = obj.data
    if len(mesh.polygons) == 0:
        raise ValueError(f"mesh '{mesh.name}' is empty: it has no faces")
    local = bl_mesh.read_arrays(mesh, known=CACHE.known_arrays(mesh.as_pointer()))
    matrix = obj.matrix_world.copy()
    linear = np.array(matrix.to_3x3(), dtype=np.float64)
    world = local
    if matrix != Matrix.Identity(4):
        positions = local.positions.astype(np.float64) @ linear.T + np.array(matrix.translation, dtype=np.float64)
        world = replace(local, positions=positions)
    return WorldMesh(local, world, matrix, bool(np.linalg.det(linear) < 0), mesh.as_pointer())


def geometry_warnings(obj) -> list:
    """What a user should know before the stamp: a shared mesh, modifiers."""
    warnings = []
    users = obj.data.users - (1 if obj.data.use_fake_user else 0)
    if users > 1:
        warnings.append(f"mesh '{obj.data.name}' is shared by {users} objects: the decal shows on all of them "
                        "(turn on Make Single User to give this object its own)")
    mods = [m for m in obj.modifiers if m.show_viewport]
    if mods:
        names = ", ".join(m.name for m in mods)
        warnings.append(f"the decal is computed on the mesh without its modifiers ({names}); "
                        "the stretch describes that cage, not the result you see")
    return warnings


def selected_vertex(obj, base: str):
    """The base vertex for 'VERTEX' (and 'AUTO' in Edit Mode): the active vertex, else the
    only selected one. Raises ValueError when the choice is not clear; None for AUTO without one."""
    if obj.mode == "EDIT":
        import bmesh

        bm = bmesh.from_edit_mesh(obj.data)
        active = bm.select_history.active
        if isinstance(active, bmesh.types.BMVert):
            return active.index
        selected = [v.index for v in bm.verts if v.select]
    else:
        selected = list(bl_mesh.selected_vertices(obj.data))
    if len(selected) == 1:
        return int(selected[0])
    if base == "AUTO":
        return None
    if not selected:
        raise ValueError("Base 'Selected Vertex': no vertex is selected; select one in Edit Mode, "
                         "or use the 3D Cursor")
    raise ValueError(f"Base 'Selected Vertex': {len(selected)} vertices are selected and none is active; "
                     "select one vertex in Edit Mode, or use the 3D Cursor")


# === UV layer I/O


def read_uv(mesh, name: str) -> np.ndarray | None:
    layer = mesh.uv_layers.get(name)
    if layer is None:
        return None
    out = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    attr = mesh.attributes.get(name)
    if attr is not None and attr.data_type == "FLOAT2":
        attr.data.foreach_get("vector", out)
    else:
        layer.data.foreach_get("uv", out)
    return out.reshape(-1, 2)


def occupied_faces(uv: np.ndarray, face_offsets: np.ndarray) -> np.ndarray:
    """Faces whose first corner is not OUTSIDE. Each UV row is compared as one 8-byte
    word where the layout allows (5x faster at 1M faces; -1.0 has one bit pattern)."""
    if uv.dtype == np.float32 and uv.ndim == 2 and uv.shape[1] == 2 and uv.flags.c_contiguous:
        return core.row_words(uv)[face_offsets[:-1]] != core.row_words(OUTSIDE.reshape(1, 2))[0]
    first = uv[face_offsets[:-1]]
    return ~((first[:, 0] == OUTSIDE[0]) & (first[:, 1] == OUTSIDE[1]))


def _decal_faces_on_layer(uv, face_offsets, decal) -> np.ndarray:
    """Faces of `decal` on its shared layer: their u lies in its tile's span."""
    first = uv[face_offsets[:-1]]
    lo = decal.tile + min(decal.extent[0], 0.0) - 0.5 * decal_logic.TILE_GAP
    hi = decal.tile + max(decal.extent[1], 1.0) + 0.5 * decal_logic.TILE_GAP
    return occupied_faces(uv, face_offsets) & (first[:, 0] >= lo) & (first[:, 0] <= hi)


def _face_corners(face_offsets, faces) -> np.ndarray:
    sizes = np.diff(face_offsets)[faces]
    starts = face_offsets[:-1][faces]
    if len(faces) == 0:
        return np.zeros(0, dtype=np.int64)
    return np.repeat(starts - np.cumsum(sizes) + sizes, sizes) + np.arange(int(sizes.sum()))


def addon_layers(mesh) -> list:
    names = [l.name for l in mesh.uv_layers if decal_logic.is_addon_layer(l.name)]
    return sorted(names, key=lambda n: int(n.rsplit(" ", 1)[1]))


def colour_name(decal) -> str:
    return f"{decal.uv_layer}_distortion" if decal.user_layer else f"DGPC {decal.uid}_distortion"


def _remove_attribute(mesh, name):
    attr = mesh.attributes.get(name)
    if attr is not None:
        mesh.attributes.remove(attr)


# === Records


def new_record(obj, name: str | None = None):
    settings = obj.dgpc
    decal = settings.decals.add()
    decal.uid = uuid.uuid4().hex[:10]  # names its node group and attributes: short, unique across objects
    decal.name = name or f"Decal {settings.next_uid}"
    settings.next_uid += 1
    settings.active_index = len(settings.decals) - 1
    return decal


def index_of(obj, decal) -> int:
    for k, d in enumerate(obj.dgpc.decals):
        if d.uid == decal.uid:
            return k
    raise ValueError(f"decal '{decal.name}' is not on '{obj.name}'")


def shape_of(decal, wm: WorldMesh) -> decal_compute.DecalShape:
    up = wm.dir_to_world(decal.up)
    return decal_compute.DecalShape(size=decal.size, aspect=decal.aspect, rotation=decal.rotation,
                                    up=tuple(up) if np.linalg.norm(up) > 0 else None, margin=decal.margin,
                                    eps=decal.eps, mirror=wm.mirror)


def anchor_source(decal, wm: WorldMesh, entry) -> dict:
    return decal_compute.anchor_source(entry, wm.world, decal.anchor_face, wm.to_world(decal.anchor_point),
                                       decal.size)


# === Placing one decal


def unplace(obj, decal, wm: WorldMesh | None = None, keep_user_layer: bool = False) -> None:
    """Take the decal's UVs, colours and mesh-decal object off (its record and node group
    stay). `keep_user_layer`: the decal is written again at once, so a named layer and
    the colour attribute stay, to be written over (place() removes the colours if it
    writes none): making a corner attribute costs more than writing it."""
    mesh = obj.data
    if decal.kind == "OBJECT":
        other = decal.decal_object
        if other is not None:
            data, mats = other.data, list(other.data.materials)
            bpy.data.objects.remove(other)
            if data.users == 0:
                bpy.data.meshes.remove(data)
            for m in mats:
                if m is not None and m.users == 0:
                    bpy.data.materials.remove(m)
        decal.decal_object = None
        return
    if not keep_user_layer:
        _remove_attribute(mesh, colour_name(decal))
    if not decal.uv_layer or mesh.uv_layers.get(decal.uv_layer) is None:
        return
    if decal.user_layer:
        for name in (decal.uv_layer, *stamping.attribute_names(decal.uv_layer)[1:]):
            if name == decal.uv_layer:
                mesh.uv_layers.remove(mesh.uv_layers[name])
            else:
                _remove_attribute(mesh, name)
        return
    wm = wm or world_mesh(obj)
    uv = read_uv(mesh, decal.uv_layer)
    faces = np.flatnonzero(_decal_faces_on_layer(uv, wm.local.face_offsets, decal))
    uv[_face_corners(wm.local.face_offsets, faces)] = OUTSIDE
    if not occupied_faces(uv, wm.local.face_offsets).any():
        mesh.uv_layers.remove(mesh.uv_layers[decal.uv_layer])
    else:
        bl_mesh.write_uv(mesh, decal.uv_layer, uv)


def _colours(patch, entry) -> np.ndarray:
    """The decal's colour attribute: NEUTRAL, and the patch's colours on its corners
    (from the cache entry's buffer, updated where the last decal and this one are)."""
    inside = np.ones(len(patch.faces), dtype=bool)
    face_colours = core.distortion_colors(patch.sigma, patch.folded, inside)
    return entry.color_layer(patch.corners, core.repeat_per_corner(face_colours, patch.face_sizes))


def _write_layer(obj, decal, patch, wm: WorldMesh, occupied_by_layer: dict, make_active: bool) -> bool:
    """Write the patch into a UV layer: the named one, or a shared one with room. False
    when no layer has room (the caller makes a mesh-decal object)."""
    mesh = obj.data
    n_corners = len(wm.local.corner_vertices)
    if decal.user_layer:
        names = stamping.attribute_names(decal.uv_layer)
        entry = wm.entry()  # its buffers, updated where the last decal and this one are
        bl_mesh.write_uv(mesh, decal.uv_layer, entry.uv_layer(patch.corners, patch.uv), make_active=make_active)
        distance, angle = entry.point_layers(patch.polar_vertices, patch.polar_distance, patch.polar_angle)
        bl_mesh.write_point_floats(mesh, names[1], distance)
        bl_mesh.write_point_floats(mesh, names[2], angle)
        decal.tile, decal.extent = 0, patch.extent
        return True
    layers = addon_layers(mesh)
    n_user = len(mesh.uv_layers) - len(layers)
    occupied = []
    for name in layers:
        if name not in occupied_by_layer:
            uv = read_uv(mesh, name)
            occupied_by_layer[name] = (uv, occupied_faces(uv, wm.local.face_offsets))
        occupied.append(occupied_by_layer[name][1])
    k = decal_logic.choose_layer(occupied, patch.faces, max(decal_logic.addon_layer_budget(n_user), len(layers)))
    if k is None:
        return False
    if k < len(layers):
        name = layers[k]
        uv, taken = occupied_by_layer[name]
    else:
        used = set(layers)
        name = next(decal_logic.layer_name(j) for j in range(64) if decal_logic.layer_name(j) not in used)
        if name in mesh.attributes:
            raise ValueError(f"'{name}' is already a non-UV attribute of the mesh; rename it to stamp decals")
        uv = core.filled_rows(n_corners, core.OUTSIDE_UV)
        taken = np.zeros(len(wm.local.face_offsets) - 1, dtype=bool)
    others = [d for d in obj.dgpc.decals if d.kind == "LAYER" and d.uv_layer == name and d.uid != decal.uid
              and not d.user_layer]
    tile = decal_logic.allocate_tile([(d.tile, d.extent[0], d.extent[1]) for d in others], patch.extent)
    uv[patch.corners] = patch.uv + np.array([tile, 0.0], dtype=np.float32)
    bl_mesh.write_uv(mesh, name, uv)
    taken = taken.copy()
    taken[patch.faces] = True
    occupied_by_layer[name] = (uv, taken)
    decal.uv_layer, decal.tile, decal.extent = name, tile, patch.extent
    return True


def _vertex_normals(positions, face_offsets, corner_vertices) -> np.ndarray:
    """Area-weighted vertex normals (Newell's vector area per face)."""
    sizes = np.diff(face_offsets)
    p = positions[corner_vertices]
    nxt_index = np.arange(len(corner_vertices)) + 1
    ends = face_offsets[1:] - 1
    nxt_index[ends] = face_offsets[:-1]
    q = p[nxt_index]
    cross = np.cross(p, q)
    face_area = np.add.reduceat(cross, face_offsets[:-1], axis=0) * 0.5
    normals = np.zeros_like(positions)
    np.add.at(normals, corner_vertices, np.repeat(face_area, sizes, axis=0))
    return normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-30)


def _make_decal_object(obj, decal, patch, wm: WorldMesh, reason: str):
    """A conforming mesh-decal object: the covered faces lifted along their normals,
    with their own UVs and material, parented to the target. `reason`: 'EXTRACTED'
    (on request) or 'NO_ROOM' (every layer had something where it goes)."""
    corner_vertices = wm.world.corner_vertices[patch.corners]
    used, remap = np.unique(corner_vertices, return_inverse=True)
    offsets = np.concatenate(([0], np.cumsum(patch.face_sizes))).astype(np.int32)
    positions = np.asarray(wm.world.positions, dtype=float)[used]
    normals = _vertex_normals(positions, offsets, remap.astype(np.int64))
    sign = 1.0
    if np.dot(normals.sum(axis=0), patch.normal) < 0:
        sign = -1.0
    lift = LIFT * decal.size  # finish() lifts it again by its place in the stack
    positions = positions + lift * sign * normals
    inverse = np.array(wm.matrix.inverted_safe(), dtype=float)
    local = positions @ inverse[:3, :3].T + inverse[:3, 3]
    mesh = bpy.data.meshes.new(f"{decal.name} (decal)")
    mesh.vertices.add(len(local))
    mesh.vertices.foreach_set("co", local.astype(np.float32).ravel())
    mesh.loops.add(len(remap))
    mesh.loops.foreach_set("vertex_index", remap.astype(np.int32))
    mesh.polygons.add(len(patch.faces))
    bl_compat.set_faces(mesh, offsets[:-1], np.diff(offsets).astype(np.int32))
    mesh.update(calc_edges=True)
    layer = mesh.uv_layers.new(name="UVMap")
    layer.data.foreach_set("uv", np.ascontiguousarray(patch.uv, dtype=np.float32).ravel())
    decal_obj = bpy.data.objects.new(f"{decal.name} (decal)", mesh)
    for collection in obj.users_collection:
        collection.objects.link(decal_obj)
    decal_obj.parent = obj
    decal_obj.matrix_parent_inverse = Matrix.Identity(4)
    decal_obj["dgpc_decal_of"] = obj.name
    decal_obj["dgpc_lift"] = lift * sign  # world offset along its vertex normals (signed)
    decal_obj["dgpc_faces"] = [int(f) for f in patch.faces]  # the target's faces it covers
    decal_obj.hide_viewport = decal_obj.hide_render = decal.hide
    decal.decal_object = decal_obj
    mesh.materials.append(decal_material.decal_object_material(decal, "UVMap"))
    decal.kind, decal.uv_layer, decal.tile, decal.object_reason = "OBJECT", "", 0, reason


def place(obj, decal, wm: WorldMesh, source: dict | None = None, occupied_by_layer: dict | None = None,
          make_active: bool = False, force_object: bool = False, before_write=None, strict_up: bool = False) -> Report:
    """Compute the decal at its anchor (or at `source`) and write it where it fits:
    its named layer, else the first shared layer with room, else a mesh-decal
    object. A decal extracted as an object on request stays one (`force_object`
    extracts). The record's anchor, extent and layer follow. `before_write` runs
    once the computation has succeeded, before anything is written. `strict_up`: an up
    along the surface normal is refused (the scripts' explicit up) rather than replaced
    by the default up (a view looking straight at the surface)."""
    entry = wm.entry()
    if source is None:
        source = anchor_source(decal, wm, entry)
    patch = decal_compute.compute_patch(entry, source, shape_of(decal, wm), with_sigma=True)
    if len(patch.faces) == 0 and not decal.user_layer:
        raise ValueError(f"decal '{decal.name}' covers no face there")
    up = shape_of(decal, wm).up
    if strict_up and up is not None and np.linalg.norm(np.cross(up, patch.normal)) <= 1e-6 * np.linalg.norm(
            up) * np.linalg.norm(patch.normal):  # where decal_compute would put the default up instead
        raise ValueError("up direction is parallel to the surface normal at the base point")
    if decal.user_layer:  # refused names are refused before anything is written
        names = stamping.attribute_names(decal.uv_layer)
        bl_mesh.check_names(obj.data, decal.uv_layer, names[0] if decal.write_colors else None, names[1:])
        from . import channels

        if channels.shows(decal):  # its material's UV Map node must be able to read the layer
            material.check_uv_layer(decal.uv_layer)
    if before_write is not None:
        before_write()
    face, point = decal_compute.source_face_point(patch.source, wm.world)
    if face < 0:
        face = int(source.get("face", -1))
    decal.anchor_face, decal.anchor_point = face, tuple(wm.to_local(point))
    decal.stretch = patch.max_abs_sigma
    mesh = obj.data
    occupied_by_layer = {} if occupied_by_layer is None else occupied_by_layer
    extracted = decal.kind == "OBJECT" and decal.object_reason == "EXTRACTED" and not decal.user_layer
    if force_object or extracted:
        _make_decal_object(obj, decal, patch, wm, "EXTRACTED")
    elif not decal.user_layer and _covers_an_object_below(obj, decal, patch.faces):
        # In a layer it would show under that object, which lies above the surface:
        # an object too, lifted above it (finish() lifts objects in stacking order).
        _make_decal_object(obj, decal, patch, wm, "NO_ROOM")
    else:
        decal.kind = "LAYER"
        if not _write_layer(obj, decal, patch, wm, occupied_by_layer, make_active):
            _make_decal_object(obj, decal, patch, wm, "NO_ROOM")
    if decal.kind == "LAYER" and decal.write_colors:
        bl_mesh.write_corner_colors(mesh, colour_name(decal), _colours(patch, entry))
    else:
        _remove_attribute(mesh, colour_name(decal))  # a stale colour of this decal (or of its layer, now an object)
    mesh.update()
    unfolded = np.abs(patch.sigma[~patch.folded]) if patch.sigma is not None else np.zeros(0)
    report = Report(len(patch.faces), patch.max_abs_sigma, largest_abs_sigma=float(unfolded.max(initial=0.0)),
                    source=patch.source)
    if patch.folded.any():
        report.warnings.append(decal_logic.folded_text(int(patch.folded.sum())))
    defects = core.describe_defects(entry.mesh.defects)
    if defects:
        report.warnings.append(defects)
    return report


# === Stack operations


def _covers_an_object_below(obj, decal, faces) -> bool:
    """Whether `faces` meet the faces of a mesh-decal object lower in the stack."""
    decals = list(obj.dgpc.decals)
    below = decals[:next((k for k, d in enumerate(decals) if d.uid == decal.uid), len(decals))]
    covered = set()
    for d in below:
        other = d.decal_object if d.kind == "OBJECT" else None
        if other is not None:
            covered.update(other.get("dgpc_faces", ()))
    return bool(covered) and not covered.isdisjoint(int(f) for f in faces)


def _relift(obj) -> None:
    """Lift the mesh-decal objects in stacking order: each a step above the ones below
    it, so that overlapping ones show in the stack's order (coplanar ones flicker, and
    a Cycles ray through them goes black)."""
    parts = [d for d in obj.dgpc.decals if d.kind == "OBJECT" and d.decal_object is not None]
    if not parts:
        return
    base = LIFT * min(d.size for d in parts)
    for rank, d in enumerate(parts):
        other = d.decal_object
        old = float(other.get("dgpc_lift", LIFT * d.size))
        sign = 1.0 if old >= 0 else -1.0
        new = sign * base * (1.0 + 0.25 * rank)
        if abs(new - old) <= 1e-9 * base:
            continue
        mesh = other.data
        local = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
        mesh.vertices.foreach_get("co", local)
        matrix = np.array(other.matrix_world if other.parent is None else obj.matrix_world, dtype=float)
        world = local.reshape(-1, 3) @ matrix[:3, :3].T + matrix[:3, 3]
        offsets = np.empty(len(mesh.polygons) + 1, dtype=np.int64)
        mesh.polygons.foreach_get("loop_start", offsets[:-1])
        offsets[-1] = len(mesh.loops)
        corners = np.empty(len(mesh.loops), dtype=np.int64)
        mesh.loops.foreach_get("vertex_index", corners)
        world = world + (new - old) * _vertex_normals(world, offsets, corners)
        inverse = np.linalg.inv(matrix)
        local = world @ inverse[:3, :3].T + inverse[:3, 3]
        mesh.vertices.foreach_set("co", local.astype(np.float32).ravel())
        mesh.update()
        other["dgpc_lift"] = new


def finish(obj) -> None:
    """Chain the groups over the object's materials in stacking order, and lift the
    mesh-decal objects in that order."""
    _relift(obj)
    decal_material.restack(obj, obj.dgpc.decals)


def decal_index(obj, index: int) -> int:
    """The decal `index` names in obj's stack (-1: the active one); ValueError if none."""
    decals = obj.dgpc.decals
    index = obj.dgpc.active_index if index < 0 else index
    if not 0 <= index < len(decals):
        raise ValueError(f"no decal {index} on '{obj.name}' ({len(decals)} decals)")
    return index


def remove(obj, index: int) -> str:
    index = decal_index(obj, index)
    decals = obj.dgpc.decals
    decal = decals[index]
    name, uid = decal.name, decal.uid
    with object_mode(obj):
        unplace(obj, decal)
        obj.data.update()
    decals.remove(index)
    finish(obj)
    decal_material.remove_group(uid)
    obj.dgpc.active_index = min(obj.dgpc.active_index, len(decals) - 1)
    return name


def move(obj, index: int, direction: str) -> int:
    index = decal_index(obj, index)
    decals = obj.dgpc.decals
    target = index + (1 if direction == "UP" else -1)  # up the stack = later in the list = on top
    if not 0 <= target < len(decals):
        return index
    decals.move(index, target)
    obj.dgpc.active_index = target
    if _layer_decal_over_an_object(obj):
        # A layer decal now above a mesh-decal object it overlaps would show under it:
        # place the stack again in its new order (it becomes an object above that one).
        try:
            reapply(obj)
        except Exception:
            decals.move(target, index)
            obj.dgpc.active_index = index
            finish(obj)
            raise
        return target
    finish(obj)
    return target


def _layer_decal_over_an_object(obj) -> bool:
    """Whether a layer decal overlaps a mesh-decal object lower in the stack."""
    mesh = obj.data
    offsets = np.empty(len(mesh.polygons) + 1, dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", offsets[:-1])
    offsets[-1] = len(mesh.loops)
    covered = set()
    for d in obj.dgpc.decals:
        if d.kind == "OBJECT" and d.decal_object is not None:
            covered.update(int(f) for f in d.decal_object.get("dgpc_faces", ()))
        elif d.kind == "LAYER" and covered and d.uv_layer and mesh.uv_layers.get(d.uv_layer) is not None:
            uv = read_uv(mesh, d.uv_layer)
            faces = occupied_faces(uv, offsets) if d.user_layer else _decal_faces_on_layer(uv, offsets, d)
            if not covered.isdisjoint(np.flatnonzero(faces).tolist()):
                return True
    return False


def reapply(obj) -> list:
    """Recompute every decal at its anchor, in stacking order (after the mesh was edited).
    Each goes where a new decal would: a mesh-decal object made for want of room
    goes back into the first layer where it now overlaps nothing (its object is
    removed); one extracted on request stays an object. The list order stays."""
    reports = []
    with object_mode(obj):
        wm = world_mesh(obj)
        mesh = obj.data
        for decal in obj.dgpc.decals:
            if decal.kind == "OBJECT" or decal.user_layer:
                unplace(obj, decal, wm, keep_user_layer=True)
            else:
                _remove_attribute(mesh, colour_name(decal))
        for name in addon_layers(mesh):  # every shared layer is made again, in stacking order
            mesh.uv_layers.remove(mesh.uv_layers[name])
        occupied = {}
        for decal in obj.dgpc.decals:
            reports.append(place(obj, decal, wm, occupied_by_layer=occupied))
    finish(obj)
    return reports


def extract(obj, index: int) -> Report:
    index = decal_index(obj, index)
    decals = obj.dgpc.decals
    decal = decals[index]
    with object_mode(obj):
        wm = world_mesh(obj)
        unplace(obj, decal, wm)
        decal.user_layer = False
        report = place(obj, decal, wm, force_object=True)
    finish(obj)
    return report


def stamp(obj, decal_settings: dict, where: dict, make_active: bool = False, edit=None, strict_up: bool = False):
    """A new decal (or `edit`, an existing record, moved) at `where` ({'point': world}
    or {'vertex': k}). Returns (decal, report). `strict_up`: see place()."""
    with object_mode(obj):
        wm = world_mesh(obj)
        entry = wm.entry(with_colors=bool(decal_settings.get("write_colors")))
        source = decal_compute.resolve_source(entry, **where)
        uv_layer = decal_settings.get("uv_layer") or ""
        if edit is None and uv_layer:
            # The scripts' contract: that layer holds one decal; stamping it again replaces it.
            edit = next((d for d in obj.dgpc.decals if d.user_layer and d.uv_layer == uv_layer), None)
        decal = edit
        created = decal is None
        saved = {}
        if created:
            decal = new_record(obj, decal_settings.get("name"))
        else:
            saved = {key: getattr(decal, key) for key in decal_settings if key not in ("uv_layer", "name")}
            saved = {k: (tuple(v) if hasattr(v, "__len__") and not isinstance(v, str) else v) for k, v in saved.items()}
        old = edit
        try:
            for key, value in decal_settings.items():
                if key in ("uv_layer", "name"):
                    continue
                setattr(decal, key, value)
            if uv_layer:
                decal.user_layer, decal.uv_layer, decal.kind = True, uv_layer, "LAYER"
            elif created:
                decal.user_layer = False
            moved = (lambda: unplace(obj, old, wm, keep_user_layer=True)) if old is not None else None
            report = place(obj, decal, wm, source=source, make_active=make_active, before_write=moved,
                           strict_up=strict_up)
        except Exception:
            if created:
                obj.dgpc.decals.remove(len(obj.dgpc.decals) - 1)
                obj.dgpc.active_index = len(obj.dgpc.decals) - 1
            else:
                for key, value in saved.items():
                    setattr(decal, key, value)
            raise
    if edit is not None and _layer_decal_over_an_object(obj):
        reapply(obj)  # the edited decal became an object under a layer decal above it: place them in order
        decal = next(d for d in obj.dgpc.decals if d.uid == edit.uid)
        return decal, report
    finish(obj)
    return decal, report
