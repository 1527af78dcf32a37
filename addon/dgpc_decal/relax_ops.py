"""Relax on Surface in Blender: the Edit Mode operator (dgpc.relax_selected) and the
modal brush (dgpc.relax_brush). The logic is relax.py's; this file reads the mesh,
writes vertex positions (and nothing else: UVs, attributes, selection stay) and
handles events. Each stroke and each operator run is one undo step."""

import time

import bpy
import numpy as np
from bpy.props import CollectionProperty, EnumProperty, FloatProperty, FloatVectorProperty, IntProperty

from . import bl_compat, bl_mesh, relax

REPROJECT_ITEMS = [
    ("ORIGINAL", "Original Surface", "Later passes land on the surface as it was before the operation"),
    ("PREVIOUS", "Previous Pass", "Later passes land on the previous pass's surface (the paper's variant)"),
]


def _read_session(obj):
    """A RelaxSession of the object's mesh as it is now (Edit Mode data included)."""
    if obj.mode == "EDIT":
        obj.update_from_editmode()  # the edit mesh into obj.data, in bmesh's vertex order
    mesh = obj.data
    if len(mesh.polygons) == 0:
        raise ValueError(f"mesh '{mesh.name}' has no faces")
    arrays = bl_mesh.read_arrays(mesh)
    return relax.RelaxSession(arrays.positions, arrays.face_offsets, arrays.corner_vertices,
                              matrix=np.array(obj.matrix_world))


def write_positions(obj, vertices, positions) -> float:
    """Moves vertex vertices[k] of the object to positions[k] (object space): the
    edit mesh in Edit Mode, else the mesh, per vertex for a small dab on a big mesh,
    in bulk otherwise. Returns the time it took, ms."""
    t0 = time.perf_counter()
    if len(vertices) == 0:
        return 0.0
    if obj.mode == "EDIT":
        import bmesh

        bm = bmesh.from_edit_mesh(obj.data)
        bm.verts.ensure_lookup_table()
        verts = bm.verts
        for v, p in zip(vertices.tolist(), positions.tolist()):
            verts[v].co = p
        # Positions only: the loop triangles (same topology) stay valid, so they are not
        # recomputed for the whole mesh (~100 ms at 1M vertices).
        bmesh.update_edit_mesh(obj.data, loop_triangles=False, destructive=False)
    else:
        mesh = obj.data
        n = len(mesh.vertices)
        if 16 * len(vertices) < n:
            mv = mesh.vertices
            for v, p in zip(vertices.tolist(), positions.tolist()):
                mv[v].co = p
        else:
            co = np.empty(3 * n, dtype=np.float32)
            bl_compat.read_positions(mesh, co)
            co = co.reshape(n, 3)
            co[vertices] = positions
            bl_compat.write_positions(mesh, co.ravel())
        mesh.update()
    return (time.perf_counter() - t0) * 1e3


def _settings(op) -> relax.RelaxSettings:
    return relax.RelaxSettings(beta=op.strength, iterations=op.iterations, passes=op.passes,
                               reproject=op.reproject.lower())


class RelaxProperties:
    strength: FloatProperty(name="Strength", description="Smoothing weight beta of the paper's eq. 16, in (0, 1]",
                            default=0.5, min=0.01, max=1.0)
    iterations: IntProperty(name="Iterations", description="Smoothing steps per pass", default=10, min=1,
                            max=1000)
    passes: IntProperty(name="Passes", description="Times the whole operation is repeated on the moved positions",
                        default=1, min=1, max=100)
    reproject: EnumProperty(name="Reproject", items=REPROJECT_ITEMS, default="ORIGINAL")


class DGPC_OT_relax_selected(RelaxProperties, bpy.types.Operator):
    """Move the selected vertices to better-shaped places on the surface itself (geodesic polar
    coordinates, Laplacian smoothing in the plane, and back onto the original faces)"""

    bl_idname = "dgpc.relax_selected"
    bl_label = "Relax on Surface"
    bl_options = {"REGISTER", "UNDO"}

    radius: FloatProperty(name="Radius", description="Geodesic radius of the disk; 0: the selection's extent "
                          "around its centre", default=0.0, min=0.0, soft_max=10.0, unit="LENGTH")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH" and obj.mode == "EDIT"

    def execute(self, context):
        obj = context.active_object
        try:
            session = _read_session(obj)
            selected = bl_mesh.selected_vertices(obj.data)
            source, extent = session.selection_disk(selected)
            radius = self.radius if self.radius > 0.0 else extent
            result = session.dab(source, radius, _settings(self), movable=selected)
            write_positions(obj, result.vertices, result.positions)
        except (ValueError, ImportError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        s = result.stats
        self.report({"INFO"}, f"relaxed {s['moved']} vertices, kept {s['kept']}; min angle "
                    f"{s['min_angle_before']:.1f}\u00b0 -> {s['min_angle_after']:.1f}\u00b0")
        return {"FINISHED"}


class DGPC_RelaxStrokePoint(bpy.types.PropertyGroup):
    location: FloatVectorProperty(name="Location", size=3, subtype="XYZ", description="World-space dab centre")


class DGPC_OT_relax_brush(RelaxProperties, bpy.types.Operator):
    """Brush over the mesh to relax its faces on the surface (drag with the left mouse button;
    wheel: radius, Shift+wheel: strength; Esc, right mouse or Enter: finish)"""

    bl_idname = "dgpc.relax_brush"
    bl_label = "Relax on Surface Brush"
    bl_options = {"REGISTER", "UNDO"}

    radius: FloatProperty(name="Radius", description="World radius of the brush; 0: four mean edge lengths",
                          default=0.0, min=0.0, soft_max=10.0, unit="LENGTH")
    spacing: IntProperty(name="Spacing", description="A dab every this many pixels of mouse motion", default=4,
                         min=1, max=200)
    stroke: CollectionProperty(type=DGPC_RelaxStrokePoint, description="Dab centres, replayed by Execute")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH" and obj.mode in {"OBJECT", "EDIT"}

    # === Execute: replays `stroke` (scripts, tests, redo)
    def execute(self, context):
        obj = context.active_object
        try:
            session = _read_session(obj)
            radius = self.radius if self.radius > 0.0 else 4.0 * session.mean_edge
            moved = set()
            for point in self.stroke:
                result = session.dab_at(tuple(point.location), radius, _settings(self))
                write_positions(obj, result.vertices, result.positions)
                moved.update(result.vertices.tolist())
        except (ValueError, ImportError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        self.report({"INFO"}, f"{len(self.stroke)} dabs moved {len(moved)} vertices")
        return {"FINISHED"}

    # === Interactive
    def invoke(self, context, event):
        if context.area is None or context.area.type != "VIEW_3D":
            self.report({"ERROR"}, "the brush runs in a 3D Viewport")
            return {"CANCELLED"}
        obj = context.active_object
        try:
            self._session = _read_session(obj)
        except (ValueError, ImportError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        if self.radius <= 0.0:
            self.radius = 4.0 * self._session.mean_edge
        self._object = obj
        self._bvh = None
        if obj.mode == "EDIT":
            # The surface the stroke starts on (vertices stay on it): built once, in C.
            import bmesh
            from mathutils.bvhtree import BVHTree

            self._bvh = BVHTree.FromBMesh(bmesh.from_edit_mesh(obj.data))
        self._stroking = False
        self._last_px = None
        self._mouse = (event.mouse_region_x, event.mouse_region_y)
        self._strokes = 0
        self._timing = []  # (core ms, write ms) per dab
        self._draw = bpy.types.SpaceView3D.draw_handler_add(self._draw_cursor, (context,), "WINDOW", "POST_PIXEL")
        self._header(context)
        context.window_manager.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _header(self, context):
        context.area.header_text_set(relax.header_text(self.radius, self.strength))
        context.area.tag_redraw()

    def _finish(self, context):
        context.area.header_text_set(None)
        bpy.types.SpaceView3D.draw_handler_remove(self._draw, "WINDOW")
        context.area.tag_redraw()
        if self._timing:
            core = sorted(t[0] for t in self._timing)[len(self._timing) // 2]
            write = sorted(t[1] for t in self._timing)[len(self._timing) // 2]
            self.report({"INFO"}, f"{self._strokes} strokes, {len(self._timing)} dabs; median core {core:.1f} ms, "
                        f"Blender write {write:.1f} ms")
        # Every stroke already is its own undo step (pushed at release): nothing more to record.
        return {"CANCELLED"}

    def _hit(self, context, px):
        """The world point under the mouse on the object, or None."""
        from bpy_extras import view3d_utils
        from mathutils import Vector

        region, rv3d = context.region, context.region_data
        origin = view3d_utils.region_2d_to_origin_3d(region, rv3d, px)
        direction = view3d_utils.region_2d_to_vector_3d(region, rv3d, px)
        inverse = self._object.matrix_world.inverted()
        local_origin = inverse @ origin
        local_direction = (inverse.to_3x3() @ direction).normalized()
        if self._bvh is not None:  # Edit Mode: Object.ray_cast does not see the edit mesh
            location, _, _, _ = self._bvh.ray_cast(local_origin, local_direction)
            hit = location is not None
        else:
            hit, location, _, _ = self._object.ray_cast(local_origin, local_direction,
                                                         depsgraph=context.evaluated_depsgraph_get())
        return tuple(self._object.matrix_world @ Vector(location)) if hit else None

    def _dab(self, context, px):
        point = self._hit(context, px)
        if point is None:
            return
        result = self._session.dab_at(point, self.radius, _settings(self))
        write_ms = write_positions(self._object, result.vertices, result.positions)
        self._timing.append((result.core_ms, write_ms))
        item = self.stroke.add()
        item.location = point
        self._last_px = px

    def _draw_cursor(self, context):
        import gpu
        from bpy_extras import view3d_utils
        from gpu_extras.batch import batch_for_shader

        px = getattr(self, "_mouse", None)
        point = self._hit(context, px) if px else None
        if point is None:
            return
        # The brush radius at the hit's depth, in pixels.
        from mathutils import Vector

        rv3d = context.region_data
        side = rv3d.view_rotation @ Vector((1.0, 0.0, 0.0))
        centre = view3d_utils.location_3d_to_region_2d(context.region, rv3d, Vector(point))
        edge = view3d_utils.location_3d_to_region_2d(context.region, rv3d, Vector(point) + self.radius * side)
        if centre is None or edge is None:
            return
        r = (edge - centre).length
        angles = np.linspace(0.0, 2.0 * np.pi, 49)
        coords = [(centre.x + r * np.cos(a), centre.y + r * np.sin(a)) for a in angles]
        shader = bl_compat.uniform_color_shader()
        batch = batch_for_shader(shader, "LINE_STRIP", {"pos": coords})
        shader.bind()
        shader.uniform_float("color", (1.0, 1.0, 1.0, 0.4 + 0.6 * self.strength))
        gpu.state.blend_set("ALPHA")
        batch.draw(shader)
        gpu.state.blend_set("NONE")

    def modal(self, context, event):
        if event.type == "MOUSEMOVE":
            self._mouse = (event.mouse_region_x, event.mouse_region_y)
            if self._stroking and relax.stroke_spacing_reached(self._last_px, self._mouse, self.spacing):
                self._dab(context, self._mouse)
            context.area.tag_redraw()
            return {"RUNNING_MODAL"}
        if event.type == "LEFTMOUSE":
            if event.value == "PRESS":
                self._stroking = True
                self._last_px = None
                self._mouse = (event.mouse_region_x, event.mouse_region_y)
                self._dab(context, self._mouse)
            elif event.value == "RELEASE" and self._stroking:
                self._stroking = False
                self._strokes += 1
                bpy.ops.ed.undo_push(message="Relax on Surface Stroke")
            return {"RUNNING_MODAL"}
        if event.type in {"WHEELUPMOUSE", "WHEELDOWNMOUSE"}:
            up = event.type == "WHEELUPMOUSE"
            if event.shift:
                self.strength = relax.clamp_strength(self.strength + (0.05 if up else -0.05))
            else:
                self.radius *= 1.15 if up else 1.0 / 1.15
            self._header(context)
            return {"RUNNING_MODAL"}
        if event.type in {"ESC", "RIGHTMOUSE", "RET", "NUMPAD_ENTER"} and event.value == "PRESS":
            if self._stroking:  # finishing mid-stroke still records it
                self._stroking = False
                self._strokes += 1
                bpy.ops.ed.undo_push(message="Relax on Surface Stroke")
            return self._finish(context)
        return {"PASS_THROUGH"}  # view navigation and the rest


def draw_edit_menu(self, context):
    self.layout.operator(DGPC_OT_relax_selected.bl_idname)


CLASSES = (DGPC_RelaxStrokePoint, DGPC_OT_relax_selected, DGPC_OT_relax_brush)
