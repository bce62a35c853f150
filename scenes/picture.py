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


# 3 x 5 pixel glyphs for labels (the colour bar's, the ladder plot's): fewer lines than binding a
# font renderer to an image would take
_GLYPHS = {"0": "111101101101111", "1": "010110010010111", "2": "111001111100111",
           "3": "111001111001111", "4": "101101111001001", "5": "111100111001111",
           "6": "111100111101111", "7": "111001001001001", "8": "111101111101111",
           "9": "111101111001111", "%": "101001010100101", "+": "000010111010000",
           "-": "000000111000000", ".": "000000000000010", ",": "000000000010100",
           "/": "001001010100100", "(": "010100100100010", ")": "010001001001010", ":": "000010000010000",
           " ": "0" * 15,
           "A": "010101111101101", "B": "110101110101110", "C": "011100100100011", "D": "110101101101110",
           "E": "111100110100111", "F": "111100110100100", "G": "011100101101011", "H": "101101111101101",
           "I": "111010010010111", "J": "001001001101010", "K": "101101110101101", "L": "100100100100111",
           "M": "101111111101101", "N": "110101101101101", "O": "010101101101010", "P": "110101110100100",
           "Q": "010101101110011", "R": "110101110101101", "S": "011100010001110", "T": "111010010010010",
           "U": "101101101101111", "V": "101101101101010", "W": "101101111111101", "X": "101101010101101",
           "Y": "101101010010010", "Z": "111001010100111"}
TEXT_SCALE = 2


def text_width(text, scale=TEXT_SCALE):
    return len(text) * 4 * scale - scale


def draw_text(image, text, x, y, scale=TEXT_SCALE, colour=(0, 0, 0)):
    """``text`` (upper-cased) in black on an 8-bit RGB image, its top left corner at (x, y); a
    glyph that does not fit is left out."""
    for char in text.upper():
        glyph = np.array([int(b) for b in _GLYPHS.get(char, "0" * 15)]).reshape(5, 3)
        block = np.kron(glyph, np.ones((scale, scale), dtype=int)).astype(bool)
        h, w = block.shape
        if 0 <= x and x + w <= image.shape[1] and 0 <= y and y + h <= image.shape[0]:
            image[y:y + h, x:x + w][block] = colour
        x += w + scale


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


def show(context, path):
    """Load the picture at ``path`` (again, if it was loaded before) and show it in an Image
    Editor: one of the window's, or else a new window's."""
    image = bpy.data.images.load(path, check_existing=True)
    image.reload()
    area = next((a for a in context.window.screen.areas if a.type == "IMAGE_EDITOR"), None)
    if area is None:
        with context.temp_override(window=context.window):
            bpy.ops.wm.window_new()
        area = context.window_manager.windows[-1].screen.areas[0]
        area.type = "IMAGE_EDITOR"
    area.spaces.active.image = image
