"""Pictures for people: linear renders to 8-bit sRGB PNG files (numpy and zlib only)."""

import struct
import zlib

import numpy as np

from .files import atomic_write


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
    """Write an 8-bit RGB image (top row first) as PNG, atomically."""
    height, width, _ = rgb8.shape
    raw = b"".join(b"\0" + rgb8[y].tobytes() for y in range(height))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    atomic_write(path, png)
