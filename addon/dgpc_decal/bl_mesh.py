"""Blender mesh I/O with contiguous numpy buffers (foreach_get / foreach_set).

The only module that reads or writes mesh data. Nothing here replaces a UV
layer or attribute other than the ones named by the caller.
"""

import numpy as np

from . import bl_compat, core


def read_arrays(mesh, known: core.MeshArrays | None = None) -> core.MeshArrays:
    """Positions (float32, object space), face offsets and corner vertices of an
    Object-Mode mesh. `known`, the arrays of an earlier read of this mesh, spares
    reading the face offsets when the corners show that the faces are the same."""
    n, n_faces, n_corners = len(mesh.vertices), len(mesh.polygons), len(mesh.loops)
    co = np.empty(n * 3, dtype=np.float32)
    corner_vertices = np.empty(n_corners, dtype=np.int32)
    # 4.0+: bulk copies of generic attributes, ~100x faster than the per-element paths.
    corner_edges, edge_vertices = bl_compat.read_mesh(mesh, co, corner_vertices)
    arrays = core.MeshArrays(co.reshape(n, 3), None, corner_vertices, corner_edges, edge_vertices)
    if arrays.same_faces_as(known, n_faces):
        # Face starts have no bulk path (~30 ms at 1M faces); these 2 reads cost ~3 ms.
        arrays.face_offsets = known.face_offsets
        return arrays
    offsets = np.empty(n_faces + 1, dtype=np.int32)
    bl_compat.read_face_starts(mesh, offsets[:-1])
    offsets[-1] = n_corners
    # Blender keeps each face's corners contiguous and in face order, so the
    # starts alone give the sizes (loop_total would cost another pass).
    if n_faces and (offsets[0] != 0 or np.any(offsets[1:] <= offsets[:-1])):
        raise ValueError("faces' corners are not stored contiguously in face order")
    arrays.face_offsets = offsets
    return arrays


def selected_vertices(mesh) -> np.ndarray:
    """Indices of the selected vertices (Object-Mode data)."""
    sel = np.empty(len(mesh.vertices), dtype=bool)
    mesh.vertices.foreach_get("select", sel)
    return np.flatnonzero(sel)


def _uv_layer_problem(mesh, name: str) -> str | None:
    """Why the UV layer `name` cannot be written, or None."""
    if mesh.uv_layers.get(name) is not None:
        return None
    if name in mesh.attributes:
        return f"'{name}' is already a non-UV attribute of the mesh; choose another UV layer name"
    if len(mesh.uv_layers) >= 8:
        return f"cannot add UV layer '{name}': the mesh already has the maximum of 8 UV maps"
    return None


def _attribute_problem(mesh, name: str, data_type: str, domain: str) -> str | None:
    """An attribute `name` of another type or domain belongs to the user: why it is refused, or None."""
    attr = mesh.attributes.get(name)
    if attr is not None and (attr.data_type != data_type or attr.domain != domain):
        return (f"attribute '{name}' already exists as {attr.data_type} on {attr.domain}; "
                "choose another UV layer name to stamp")
    return None


def check_names(mesh, uv_layer: str, color_name: str | None, point_names: tuple) -> None:
    """Refuse, before anything is written, names that belong to the user's data
    of another kind, and a UV map that cannot be added."""
    problems = [_uv_layer_problem(mesh, uv_layer)]
    problems += [_attribute_problem(mesh, n, "FLOAT", "POINT") for n in point_names]
    if color_name is not None:
        problems.append(_attribute_problem(mesh, color_name, "FLOAT_COLOR", "CORNER"))
    for problem in problems:
        if problem:
            raise ValueError(problem)


def write_uv(mesh, name: str, uv: np.ndarray, make_active: bool = False) -> None:
    """Write per-corner UVs into the UV layer `name`, creating it if needed.
    The active and active-render UV maps stay as they were unless `make_active`."""
    layers = mesh.uv_layers
    previous_active = layers.active.name if layers.active else None
    previous_render = next((l.name for l in layers if l.active_render), None)
    problem = _uv_layer_problem(mesh, name)
    if problem:
        raise ValueError(problem)
    layer = layers.get(name)
    if layer is None:
        layer = layers.new(name=name, do_init=False)
    bl_compat.write_uv(mesh, layer, np.ascontiguousarray(uv, dtype=np.float32).ravel())
    if make_active:
        layers.active = layer
        layer.active_render = True
        return
    # A new layer may have become active (it does when it is the first one): undo that.
    if previous_active is not None:
        layers.active = layers[previous_active]
    if previous_render is not None:
        layers[previous_render].active_render = True


def _own_attribute(mesh, name: str, data_type: str, domain: str):
    """The attribute `name` of this type and domain, created if absent. An attribute
    of that name with another type or domain belongs to the user: refuse."""
    problem = _attribute_problem(mesh, name, data_type, domain)
    if problem:
        raise ValueError(problem)
    attr = mesh.attributes.get(name)
    return attr if attr is not None else mesh.attributes.new(name=name, type=data_type, domain=domain)


def write_corner_colors(mesh, name: str, colors: np.ndarray, show: bool = True) -> None:
    """Per-corner float colours in attribute `name`; `show` makes it the displayed colour
    attribute (Solid shading > Attribute)."""
    attr = _own_attribute(mesh, name, "FLOAT_COLOR", "CORNER")
    attr.data.foreach_set("color", np.ascontiguousarray(colors, dtype=np.float32).ravel())
    if show:
        # Blender 3.2+ and 4.x alike: the colour attribute that Solid > Attribute shows.
        mesh.color_attributes.active_color = mesh.color_attributes[name]


def write_point_floats(mesh, name: str, values: np.ndarray) -> None:
    attr = _own_attribute(mesh, name, "FLOAT", "POINT")
    attr.data.foreach_set("value", np.ascontiguousarray(values, dtype=np.float32))
