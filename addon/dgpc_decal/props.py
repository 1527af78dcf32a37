"""The add-on's settings: one PropertyGroup on the scene (Scene.dgpc)."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, StringProperty

BASE_ITEMS = [
    ("AUTO", "Auto", "The selected vertex in Edit Mode, else the 3D cursor"),
    ("CURSOR", "3D Cursor", "The surface point nearest to the 3D cursor"),
    ("VERTEX", "Selected Vertex", "The active or selected vertex"),
]


class StampProperties:
    """The stamp's settings, declared once: the scene's settings and the
    operator's redo panel both inherit them."""

    size: FloatProperty(name="Size", description="World size of the decal square", default=0.5, min=1e-6,
                        soft_max=10.0, unit="LENGTH")
    rotation: FloatProperty(name="Rotation", description="Counter-clockwise rotation of the image", default=0.0,
                            subtype="ANGLE")
    uv_layer: StringProperty(name="UV Layer", description="UV layer to stamp into (created if missing)",
                             default="Decal")
    write_colors: BoolProperty(name="Distortion Colors", description="Write the area distortion as colors",
                               default=True)
    eps: FloatProperty(name="Eps", description="Relative acceptance threshold of the propagation",
                       default=1e-12, min=0.0, max=1e-3, precision=12)
    margin: FloatProperty(name="Margin", description="Extra radius beyond the decal's half-diagonal",
                          default=0.05, min=0.0, max=2.0)
    base: EnumProperty(name="Base Point", items=BASE_ITEMS, default="AUTO")


STAMP_KEYS = tuple(StampProperties.__annotations__)


class DGPC_Settings(StampProperties, bpy.types.PropertyGroup):
    pass
