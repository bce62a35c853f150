"""Pictures for people: linear renders to 8-bit sRGB PNG files, written by Blender's image writer."""

import bpy
import numpy as np

from .files import atomic_path


def to_srgb8(linear):
    """Linear RGB in [0, 1] (values outside are clipped) to 8-bit sRGB (IEC 61966-2-1)."""
    c = np.clip(np.asarray(linear, dtype=np.float64)[..., :3], 0.0, 1.0)
    srgb = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1.0 / 2.4) - 0.055)
    return np.round(srgb * 255.0).astype(np.uint8)


def side_by_side(images, gap=8, background=255):
    """8-bit RGB images, top row first, placed left to right on a common height."""
    height = max(image.shape[0] for image in images)
    width = sum(image.shape[1] for image in images) + gap * (len(images) - 1)
    sheet = np.full((height, width, 3), background, dtype=np.uint8)
    x = 0
    for image in images:
        sheet[:image.shape[0], x:x + image.shape[1]] = image
        x += image.shape[1] + gap
    return sheet


def write_png(path, rgb8):
    """Write an 8-bit RGB image (top row first) as PNG, atomically. The image is a byte buffer,
    so Blender stores the values as given (no colour conversion)."""
    height, width, _ = rgb8.shape
    image = bpy.data.images.new("Compensated PBR picture", width, height)
    try:
        rgba = np.ones((height, width, 4), dtype=np.float32)
        rgba[..., :3] = rgb8[::-1] / 255.0  # Blender's rows are bottom first
        image.pixels.foreach_set(rgba.ravel())
        with atomic_path(path) as tmp:
            image.filepath_raw = tmp
            image.file_format = "PNG"
            image.save()
    finally:
        bpy.data.images.remove(image)
