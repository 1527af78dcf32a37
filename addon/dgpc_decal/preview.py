"""The live preview of a decal, drawn with Blender's gpu module in the 3D View: the
covered faces' triangles with the image through the decal's UVs, clipped outside
[0, 1], over the surface. Nothing is written to the mesh."""

import bpy
import gpu
import numpy as np
from gpu_extras.batch import batch_for_shader

_VERTEX = """
uniform mat4 ModelViewProjectionMatrix;
in vec3 pos;
in vec2 texCoord;
out vec2 uv;
void main()
{
  uv = texCoord;
  gl_Position = ModelViewProjectionMatrix * vec4(pos, 1.0);
}
"""

_FRAGMENT = """
uniform sampler2D image;
uniform float opacity;
uniform int has_image;
in vec2 uv;
out vec4 fragColor;
void main()
{
  if (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0) {
    discard;
  }
  vec4 c = has_image != 0 ? texture(image, uv) : vec4(0.2, 0.6, 1.0, 1.0);
  float edge = min(min(uv.x, 1.0 - uv.x), min(uv.y, 1.0 - uv.y));
  if (edge < 0.01) {
    c = vec4(1.0, 0.55, 0.1, 1.0);  /* the decal's outline */
  }
  fragColor = vec4(c.rgb, c.a * opacity);
}
"""

_shader = None


def shader():
    """The preview's shader: made once, from create-info where Blender has it (4.x), else
    from sources (3.x)."""
    global _shader
    if _shader is not None:
        return _shader
    if hasattr(gpu.types, "GPUShaderCreateInfo") and bpy.app.version >= (4, 0, 0):
        info = gpu.types.GPUShaderCreateInfo()
        info.push_constant("MAT4", "ModelViewProjectionMatrix")
        info.push_constant("FLOAT", "opacity")
        info.push_constant("INT", "has_image")
        info.sampler(0, "FLOAT_2D", "image")
        info.vertex_in(0, "VEC3", "pos")
        info.vertex_in(1, "VEC2", "texCoord")
        iface = gpu.types.GPUStageInterfaceInfo("dgpc_decal_iface")
        iface.smooth("VEC2", "uv")
        info.vertex_out(iface)
        info.fragment_out(0, "VEC4", "fragColor")
        strip = lambda src: "\n".join(l for l in src.splitlines()  # noqa: E731
                                      if not l.strip().startswith(("uniform", "in ", "out ")))
        info.vertex_source(strip(_VERTEX))
        info.fragment_source(strip(_FRAGMENT))
        _shader = gpu.shader.create_from_info(info)
    else:
        _shader = gpu.types.GPUShader(_VERTEX, _FRAGMENT)
    return _shader


class Drawer:
    """Holds the batch of the current preview and draws it after the scene (POST_VIEW)."""

    def __init__(self):
        self.batch = None
        self.texture = None
        self.opacity = 0.85
        self.handle = bpy.types.SpaceView3D.draw_handler_add(self.draw, (), "WINDOW", "POST_VIEW")

    def set_image(self, image):
        self.texture = gpu.texture.from_image(image) if image is not None else None

    def set_preview(self, preview):
        """A new batch for `preview` (decal_compute.Preview), or none."""
        if preview is None or len(preview.indices) == 0:
            self.batch = None
            return
        self.batch = batch_for_shader(shader(), "TRIS", {"pos": preview.positions, "texCoord": preview.uv},
                                      indices=preview.indices)

    def draw(self):
        if self.batch is None:
            return
        sh = shader()
        gpu.state.blend_set("ALPHA")
        gpu.state.depth_test_set("LESS_EQUAL")
        sh.bind()
        sh.uniform_float("ModelViewProjectionMatrix", gpu.matrix.get_projection_matrix() @ gpu.matrix.get_model_view_matrix())
        sh.uniform_float("opacity", self.opacity)
        sh.uniform_int("has_image", 1 if self.texture is not None else 0)
        if self.texture is not None:
            sh.uniform_sampler("image", self.texture)
        self.batch.draw(sh)
        gpu.state.depth_test_set("NONE")
        gpu.state.blend_set("NONE")

    def remove(self):
        if self.handle is not None:
            bpy.types.SpaceView3D.draw_handler_remove(self.handle, "WINDOW")
            self.handle = None
        self.batch = None


def batch_arrays(preview):
    """The arrays a batch is made of, as the GPU takes them (for the benchmark)."""
    return (np.ascontiguousarray(preview.positions, dtype=np.float32),
            np.ascontiguousarray(preview.uv, dtype=np.float32),
            np.ascontiguousarray(preview.indices, dtype=np.int32))
