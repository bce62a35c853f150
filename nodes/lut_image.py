"""The table as one packed, Non-Color image datablock per .blend file."""

import functools
import hashlib

import bpy
import numpy as np

from .. import luts
from ..luts import exr
from . import identity

IMAGE_NAME = "Compensated PBR LUT"

@functools.lru_cache(maxsize=None)
def _shipped_bytes():
    """The shipped table's file, read once per session (every conversion checks against it)."""
    with open(luts.SHIPPED_PATH, "rb") as f:
        return f.read()


@functools.lru_cache(maxsize=None)
def shipped_table():
    """The table shipped with the add-on, decoded once per session."""
    return _decode(luts.SHIPPED_PATH, _shipped_bytes())


def _decode(path, data):
    """The table in the file at ``path`` (whose bytes are ``data``), pixels decoded by
    Blender: LUTError naming the file and the problem when it is not a valid table."""
    try:
        header = exr.header(data)
        exr.check_complete(data)
    except exr.EXRFormatError as exc:
        raise luts.LUTError(path, str(exc)) from None
    image = bpy.data.images.load(path, check_existing=False)
    try:
        image.colorspace_settings.name = "Non-Color"
        rgba = _decoded_pixels(image, path)
    finally:
        bpy.data.images.remove(image)
    return luts.from_pixels(rgba, header, path)


def _decoded_pixels(image, path):
    if not image.has_data and image.size[0] * image.size[1] == 0:
        raise luts.LUTError(path, "truncated or damaged (Blender cannot decode its pixels)")
    return pixels(image)


def find_image():
    """The file's LUT image (an older table kept for the groups that read it, ``keep``, passed over)."""
    return next((image for image in bpy.data.images if identity.LUT_FORMAT in image and image.library is None
                 and not image.get(identity.LUT_KEPT)), None)


def keep(image):
    """Leave ``image``, an older table format, to the groups that read its layout and are not
    rebuilt (0.1.0's, one edited by hand): the next ``ensure_image`` makes the current table an
    image of its own."""
    image[identity.LUT_KEPT] = True
    image.name = f"{IMAGE_NAME} (format {image[identity.LUT_FORMAT]})"


def ensure_image():
    """The file's LUT image: created on first use, upgraded in place when this add-on
    ships a newer table format, otherwise reused as it is."""
    image = find_image()
    if image is None:
        image = bpy.data.images.load(luts.SHIPPED_PATH, check_existing=False)
        image.name = IMAGE_NAME
        _pack(image)
    elif image[identity.LUT_FORMAT] != luts.FORMAT_VERSION or (
            not image.get(identity.LUT_CUSTOM) and image.get(identity.LUT_SHA256) != _shipped_digest()):
        _pack(image)
    return image


def load_custom(path):
    """Pack the table in ``path`` into the file's LUT image, after validating it: a file that
    is not a valid table raises LUTError and leaves the packed table as it was."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as exc:
        raise luts.LUTError(path, f"cannot be read ({exc.strerror})") from None
    table = _decode(path, data)  # raises LUTError naming the file and the problem
    shipped = shipped_table()
    if table.rgba.shape != shipped.rgba.shape:
        raise luts.LUTError(path, f"layout {table.width}x{table.height} differs from the node "
                                  f"group's {shipped.width}x{shipped.height}")
    image = ensure_image()
    _pack(image, data)
    image[identity.LUT_CUSTOM] = True
    _problems.clear()
    return image


def repair():
    """Put the shipped table back into the file's LUT image (made anew if it is gone) and
    point every Compensated PBR group at it. Returns the image."""
    image = find_image()
    if image is None:
        image = ensure_image()
    else:
        _pack(image)
        image.pop(identity.LUT_CUSTOM, None)
    for tree in bpy.data.node_groups:
        if identity.is_local(tree):
            for node in tree.nodes:
                if node.bl_idname == "ShaderNodeTexImage":
                    node.image = image
    _problems.clear()
    return image


def _pack(image, data=None):
    data = _shipped_bytes() if data is None else data
    image.colorspace_settings.name = "Non-Color"
    image.alpha_mode = "CHANNEL_PACKED"
    image.pack(data=data, data_len=len(data))
    image.filepath_raw = "//compensated_pbr_lut.exr"
    image.reload()
    image[identity.LUT_FORMAT] = luts.FORMAT_VERSION
    image[identity.LUT_SHA256] = _digest(data)
    image[identity.LUT_PIXELS_SHA256] = _digest(pixels(image).tobytes())


def _digest(data):
    return hashlib.sha256(data).hexdigest()


@functools.lru_cache(maxsize=None)
def _shipped_digest():
    return _digest(_shipped_bytes())


def pixels(image):
    """The image's pixels as (H, W, 4) float32, bottom row first."""
    px = np.empty(image.size[0] * image.size[1] * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    return px.reshape(image.size[1], image.size[0], 4)


_problems = {}


def cached_problem(image):
    """``problem(image)``, remembered while the packed data stays the same (for UI drawing)."""
    if image is None:
        return problem(None)
    packed = image.packed_file
    # not image.size: reading it after Blender failed to decode a truncated file crashes 5.0
    key = (image.name, packed.size if packed else None, image.get(identity.LUT_SHA256))
    if key not in _problems:
        _problems[key] = problem(image)
    return _problems[key]


def problem(image):
    """Why ``image`` cannot be trusted as the table, or None when it can."""
    if image is None:
        return "the LUT image is missing"
    if image.packed_file is None:
        return f"'{image.name}' is not packed"
    data = bytes(image.packed_file.data)
    if image.get(identity.LUT_SHA256) != _digest(data):
        try:
            exr.header(data)
        except exr.EXRFormatError as exc:
            return str(exc)
        return f"'{image.name}' was replaced: its packed data is not the table it was made from"
    try:
        px = _decoded_pixels(image, image.name)
        luts.from_pixels(px, exr.header(data), image.name)
    except luts.LUTError as exc:
        return exc.problem
    expected = _expected_pixels_digest(image)
    if expected is not None and _digest(px.tobytes()) != expected:
        return f"'{image.name}' pixels differ from its packed table"
    return None


def _expected_pixels_digest(image):
    """Recorded when the table was packed. Files from 0.1.0 lack it: those holding the
    shipped file are checked against the shipped table, a custom one cannot be."""
    if identity.LUT_PIXELS_SHA256 in image:
        return image[identity.LUT_PIXELS_SHA256]
    if image[identity.LUT_SHA256] == _shipped_digest():
        return _digest(shipped_table().rgba.tobytes())
    return None
