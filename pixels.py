"""Rendering a scene to a numpy array. Depends on bpy and numpy only, so that a script
can load this file by path and render in a Blender where the add-on is not installed."""

import os
import tempfile

import bpy
import numpy as np


def set_exr_output(image_settings, multilayer=False):
    """32-bit float EXR output. From 5.0 the format sits under a media type (image,
    multi-layer image, video) that has to be chosen first."""
    if hasattr(image_settings, "media_type"):
        image_settings.media_type = "MULTI_LAYER_IMAGE" if multilayer else "IMAGE"
    image_settings.file_format = "OPEN_EXR_MULTILAYER" if multilayer else "OPEN_EXR"
    image_settings.color_depth = "32"


def render_pixels(scene):
    """Render ``scene`` with its current settings: (H, W, 4) float32, top row first."""
    set_exr_output(scene.render.image_settings)
    fd, path = tempfile.mkstemp(suffix=".exr", dir=bpy.app.tempdir or None)
    os.close(fd)
    scene.render.filepath = path
    try:
        bpy.ops.render.render(write_still=True, scene=scene.name)
        image = bpy.data.images.load(path, check_existing=False)
        try:
            pixels = np.empty(image.size[0] * image.size[1] * 4, dtype=np.float32)
            image.pixels.foreach_get(pixels)
        finally:
            bpy.data.images.remove(image)
    finally:
        os.remove(path)
    width = scene.render.resolution_x * scene.render.resolution_percentage // 100
    height = scene.render.resolution_y * scene.render.resolution_percentage // 100
    return pixels.reshape(height, width, 4)[::-1]
