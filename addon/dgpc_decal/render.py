"""Small Cycles renders for scripts: a camera and light are added when the scene
has none. Settings kept to what Blender 3.4 and 4.x share."""

import math

import bpy
from mathutils import Vector


def frame_object(obj, direction=(1.0, -1.6, 0.9), lens=50.0):
    """A camera looking at the object's bounding box from `direction`."""
    scene = bpy.context.scene
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    center = sum(corners, Vector()) / 8.0
    radius = max((c - center).length for c in corners)
    cam_data = bpy.data.cameras.new("DGPC Camera")
    cam_data.lens = lens
    cam = bpy.data.objects.new("DGPC Camera", cam_data)
    scene.collection.objects.link(cam)
    d = Vector(direction).normalized()
    distance = radius / math.tan(cam_data.angle / 2) * 1.15
    cam.location = center + d * distance
    cam.rotation_euler = (-d).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    return cam


def ensure_light():
    scene = bpy.context.scene
    if any(o.type == "LIGHT" for o in scene.objects):
        return
    sun_data = bpy.data.lights.new("DGPC Sun", type="SUN")
    sun_data.energy = 3.0
    sun = bpy.data.objects.new("DGPC Sun", sun_data)
    sun.rotation_euler = (math.radians(40), math.radians(10), math.radians(30))
    scene.collection.objects.link(sun)


def render_png(obj, path, samples=32, resolution=(640, 480), engine="CYCLES"):
    scene = bpy.context.scene
    if scene.camera is None:
        frame_object(obj)
    if engine == "CYCLES":
        ensure_light()
        scene.render.engine = "CYCLES"
        scene.cycles.device = "CPU"
        scene.cycles.samples = samples
        scene.cycles.use_denoising = False
    else:
        scene.render.engine = "BLENDER_WORKBENCH"
        scene.display.shading.light = "FLAT"  # the colours as they are
        scene.display.shading.color_type = "VERTEX"  # Solid > Attribute: the active colour attribute
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
