"""The add-on's settings: one PropertyGroup on the scene (Scene.dgpc)."""

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, PointerProperty, StringProperty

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
    uv_layer: StringProperty(name="UV Layer", description="UV layer to stamp into (created if missing); "
                             "empty: the decal stack chooses where the decal lives", default="Decal")
    write_colors: BoolProperty(name="Distortion Colors", description="Write the area distortion as colors",
                               default=True)
    eps: FloatProperty(name="Eps", description="Relative acceptance threshold of the propagation",
                       default=1e-12, min=0.0, max=1e-3, precision=12)
    margin: FloatProperty(name="Margin", description="Extra radius beyond the decal's half-diagonal",
                          default=0.05, min=0.0, max=2.0)
    base: EnumProperty(name="Base Point", items=BASE_ITEMS, default="AUTO")
    opacity: FloatProperty(name="Opacity", description="How much the image covers what is below it",
                           default=1.0, min=0.0, max=1.0, subtype="FACTOR")
    show_result: BoolProperty(name="Show Result", default=True,
                              description="Switch the 3D View to Material Preview, where the decal shows")


STAMP_KEYS = tuple(StampProperties.__annotations__)


class DGPC_Settings(StampProperties, bpy.types.PropertyGroup):
    # In the GUI, the stack chooses where a decal lives (scripts name a layer).
    uv_layer: StringProperty(name="UV Layer", description="UV layer to stamp into; empty (the default): the "
                             "decal stack chooses", default="")
    write_colors: BoolProperty(name="Distortion Colors", description="Show the area distortion as colors "
                               "(Solid > Attribute)", default=False)
    image: PointerProperty(name="Image", type=bpy.types.Image, description="The decal's image")
