"""What differs between the supported Blenders (Debian's 3.4, 4.5 LTS, 5.x),
in one place. bl_mesh.py and material.py call these; nothing else in the add-on
looks at the version.

- Mesh storage: 4.0+ keeps positions, corner vertices, corner edges and edge
  vertices as generic attributes (a bulk copy each); 3.x has only the per-element
  vertices/loops paths. UV maps are FLOAT2 corner attributes from 3.5 on.
- Names: 3.4 stores at most 63 bytes of a layer name (and may cut a UTF-8
  sequence in the middle), 4.x refuses attribute names past 67 bytes and cuts UV
  map names there, 5.x keeps names of any length. UV maps and attributes share
  one namespace everywhere, but 3.4 lists UV maps apart from `mesh.attributes`.
- Materials: 5.0 deprecates `Material.use_nodes` (every material has a node tree).
"""

import bpy

VERSION = tuple(bpy.app.version)

MAX_UV_MAPS = 8
# Longest layer names, in UTF-8 bytes, that the running Blender stores as given
# (None: no limit). 4.x UV maps keep 63 so that the 4-byte prefixes of their
# selection and pin layers still fit in 67.
if VERSION < (4, 0, 0):
    UV_NAME_MAX_BYTES, ATTRIBUTE_NAME_MAX_BYTES = 63, 63
elif VERSION < (5, 0, 0):
    UV_NAME_MAX_BYTES, ATTRIBUTE_NAME_MAX_BYTES = 63, 67
else:
    UV_NAME_MAX_BYTES, ATTRIBUTE_NAME_MAX_BYTES = None, None

# (name, data type, domain, foreach key) of the 4.0+ generic mesh attributes read in bulk.
_GENERIC = {
    "position": ("FLOAT_VECTOR", "POINT", "vector"),
    ".corner_vert": ("INT", "CORNER", "value"),
    ".corner_edge": ("INT", "CORNER", "value"),
    ".edge_verts": ("INT32_2D", "EDGE", "value"),
}


def _generic(mesh):
    """The generic attributes of _GENERIC, or None where any is missing or of another
    type or domain (3.x; or a version that changed them: then the slow paths serve)."""
    found = {}
    for name, (data_type, domain, _) in _GENERIC.items():
        attr = mesh.attributes.get(name)
        if attr is None or attr.data_type != data_type or attr.domain != domain:
            return None
        found[name] = attr
    return found


def read_mesh(mesh, co, corner_vertices):
    """Fill `co` (3n float32) and `corner_vertices` (int32); return the corner edges and
    edge vertices where they come cheaply (4.0+), else (None, None)."""
    attrs = _generic(mesh)
    if attrs is None:
        mesh.vertices.foreach_get("co", co)
        mesh.loops.foreach_get("vertex_index", corner_vertices)
        return None, None
    import numpy as np

    corner_edges = np.empty(len(corner_vertices), dtype=np.int32)
    edge_vertices = np.empty(2 * len(mesh.edges), dtype=np.int32)
    attrs["position"].data.foreach_get("vector", co)
    attrs[".corner_vert"].data.foreach_get("value", corner_vertices)
    attrs[".corner_edge"].data.foreach_get("value", corner_edges)
    attrs[".edge_verts"].data.foreach_get("value", edge_vertices)
    return corner_edges, edge_vertices


def read_face_starts(mesh, out):
    """Each face's first corner into `out` (int32, one per face)."""
    mesh.polygons.foreach_get("loop_start", out)


def set_faces(mesh, face_starts, face_sizes):
    """Face starts and sizes of faces just added (3.x stores sizes; 4.0+ derives them)."""
    mesh.polygons.foreach_set("loop_start", face_starts)
    if VERSION < (4, 0, 0):
        mesh.polygons.foreach_set("loop_total", face_sizes)


def write_uv(mesh, layer, flat_uv):
    """Per-corner UVs (2C float32) into the UV map `layer`."""
    attr = mesh.attributes.get(layer.name)
    if attr is not None and attr.data_type == "FLOAT2" and attr.domain == "CORNER":
        attr.data.foreach_set("vector", flat_uv)  # UV maps are attributes: a bulk copy
    else:
        layer.data.foreach_set("uv", flat_uv)


def names_in_use(mesh) -> set:
    """Every layer name of the mesh: attributes and UV maps (3.4 lists them apart)."""
    return set(mesh.attributes.keys()) | set(mesh.uv_layers.keys())


def name_problem(name: str, uv_map: bool) -> str | None:
    """Why the running Blender would not store `name` as given, or None."""
    limit = UV_NAME_MAX_BYTES if uv_map else ATTRIBUTE_NAME_MAX_BYTES
    size = len(name.encode("utf-8"))
    if limit is not None and size > limit:
        what = "UV map" if uv_map else "attribute"
        return (f"{what} name '{name}' is {size} bytes long; Blender {bpy.app.version_string.split()[0]} "
                f"keeps at most {limit}: choose a shorter UV layer name")
    return None


def ensure_node_tree(mat):
    """`mat`'s node tree, made where the material has none (3.x/4.x without nodes).
    Returns True when the tree was made just now."""
    if mat.node_tree is not None:  # always in 5.x, where touching use_nodes is deprecated
        return False
    mat.use_nodes = True
    return True


def read_positions(mesh, co):
    """All vertex positions into `co` (3n float32): the 4.0+ attribute in bulk, else vertices."""
    attr = mesh.attributes.get("position")
    if attr is not None and attr.data_type == "FLOAT_VECTOR" and attr.domain == "POINT":
        attr.data.foreach_get("vector", co)
    else:
        mesh.vertices.foreach_get("co", co)


def write_positions(mesh, co):
    """All vertex positions from `co` (3n float32); nothing else of the mesh changes."""
    attr = mesh.attributes.get("position")
    if attr is not None and attr.data_type == "FLOAT_VECTOR" and attr.domain == "POINT":
        attr.data.foreach_set("vector", co)
    else:
        mesh.vertices.foreach_set("co", co)


def uniform_color_shader():
    """The built-in flat-colour shader for drawing in the viewport (renamed in 4.0)."""
    import gpu

    return gpu.shader.from_builtin("2D_UNIFORM_COLOR" if VERSION < (3, 4, 0) else "UNIFORM_COLOR")
