"""Float EXR files: written and read with OpenEXR outside Blender (bake, tests, bench).

Inside Blender, Blender decodes the pixels (``bpy.data.images.load``). Two things its
Python API does not give, so this module reads them from the bytes itself, and nothing more:

* ``header``: the string attributes of a file's header, where a table keeps its format
  version and layout (``bpy.types.Image`` exposes no EXR attributes, 4.2 to 5.3);
* ``read_uncompressed``: the channels of an uncompressed scanline EXR, which is how the
  lookdev comparison has Blender write its Material Index pass (``Image.pixels`` of a
  multi-layer EXR is empty: size (0, 0), "does not have any image data", measured on 5.3).
"""

import os
import struct
import tempfile

import numpy as np

_MAGIC = 20000630
_PIXEL_TYPES = {1: np.dtype("<f2"), 2: np.dtype("<f4")}


class EXRFormatError(ValueError):
    """The bytes are not an EXR image this module can read."""


def write(path, rgba, metadata):
    """Write ``rgba`` (H x W x 4 float32, top row first) with string ``metadata``.

    The file is written to a temporary name beside ``path`` and renamed over it, so a
    failed write never leaves a half-written table behind.
    """
    import OpenEXR

    rgba = np.ascontiguousarray(rgba, dtype=np.float32)
    header = {key: str(value) for key, value in metadata.items()}  # OpenEXR's default: ZIP scanlines
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(suffix=".exr", dir=folder)
    os.close(fd)
    try:
        with OpenEXR.File(header, {"RGBA": rgba}) as exr:
            exr.write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def read(path):
    """An RGBA float EXR file, with OpenEXR: (H x W x 4 float32 top row first, metadata)."""
    import OpenEXR

    with open(path, "rb") as f:
        header(f.read(1 << 16))  # a clear reason for files that are not EXR at all
    try:
        with OpenEXR.File(path) as exr:  # the File empties what it read when it closes
            channels = {name: channel.pixels for name, channel in exr.channels().items()}
            attributes = dict(exr.header())
    except (RuntimeError, ValueError) as exc:
        raise EXRFormatError(f"truncated or damaged ({exc})") from None
    rgba = channels.get("RGBA")
    if rgba is None or rgba.dtype != np.float32 or rgba.shape[-1:] != (4,):
        raise EXRFormatError(f"expected float channels R, G, B, A, found {sorted(channels)}")
    return rgba, {k: v for k, v in attributes.items() if isinstance(v, str)}


def header(data):
    """The string attributes of the (first) header of EXR ``data`` (bytes)."""
    try:
        attributes, _ = _header(memoryview(data), _check_magic(data)[0])
    except (struct.error, IndexError, ValueError) as exc:
        if isinstance(exc, EXRFormatError):
            raise
        raise EXRFormatError(f"truncated or damaged header ({exc})") from None
    return {name: value.decode("utf-8", "replace")
            for name, (kind, value) in attributes.items() if kind == "string"}


# scanlines per chunk of each compression (OpenEXR file layout): NONE, RLE, ZIPS, ZIP, PIZ,
# PXR24, B44, B44A, DWAA, DWAB
_LINES_PER_CHUNK = {0: 1, 1: 1, 2: 1, 3: 16, 4: 32, 5: 16, 6: 32, 7: 32, 8: 32, 9: 256}


def check_complete(data):
    """Raise EXRFormatError unless every pixel chunk of single-part scanline EXR ``data`` lies
    inside it: Blender 5.0 crashes reading the size of an image it failed to load from a
    truncated file, so nothing truncated is handed to it."""
    try:
        pos, multipart = _check_magic(data)
        attributes, pos = _header(memoryview(data), pos)
        if multipart:
            raise EXRFormatError("only single-part EXR files are tables")
        lines = _LINES_PER_CHUNK.get(attributes["compression"][1][0])
        if lines is None:
            raise EXRFormatError(f"unknown compression {attributes['compression'][1][0]}")
        _, y0, _, y1 = struct.unpack("<iiii", attributes["dataWindow"][1])
        chunks = (y1 - y0 + lines) // lines
        for index, offset in enumerate(struct.unpack_from(f"<{chunks}Q", data, pos)):
            (size,) = struct.unpack_from("<i", data, offset + 4)
            if offset + 8 + size > len(data):
                raise EXRFormatError(f"truncated (pixel chunk {index} of {chunks} ends past the file)")
    except (struct.error, IndexError, KeyError, ValueError) as exc:
        if isinstance(exc, EXRFormatError):
            raise
        raise EXRFormatError(f"truncated or damaged ({exc})") from None


def read_uncompressed(data):
    """{channel name: H x W array, top row first} of an uncompressed scanline EXR, single-
    or multi-part (``data``: bytes); half channels come back as float16, float as float32."""
    buf = memoryview(data)
    try:
        return _read_uncompressed(buf)
    except (struct.error, IndexError, KeyError, ValueError) as exc:
        if isinstance(exc, EXRFormatError):
            raise
        raise EXRFormatError(f"truncated or damaged ({exc})") from None


def _read_uncompressed(buf):
    pos, multipart = _check_magic(buf)
    parts = []
    while True:
        attributes, pos = _header(buf, pos)
        parts.append(_Part(attributes))
        if not multipart or buf[pos] == 0:
            break
    pos += 1 if multipart else 0
    for part in parts:
        part.offsets = struct.unpack_from(f"<{part.height}Q", buf, pos)
        pos += 8 * part.height
    planes = {}
    for index, part in enumerate(parts):
        for offset in part.offsets:  # one line per chunk: [part], y, byte count, the line
            if multipart:
                if struct.unpack_from("<i", buf, offset)[0] != index:
                    raise EXRFormatError("chunk of another part in this part's offset table")
                offset += 4
            part.read_line(buf, offset)
        planes.update(part.planes)  # channel names are unique across parts
    return planes


class _Part:
    """One image part: its channels, size and the pixels read so far."""

    def __init__(self, attributes):
        if attributes["compression"][1][0] != 0:
            raise EXRFormatError("only uncompressed files are read here")
        self.channels = _channels(attributes["channels"][1])
        x0, self.y0, x1, y1 = struct.unpack("<iiii", attributes["dataWindow"][1])
        self.width, self.height = x1 - x0 + 1, y1 - self.y0 + 1
        self.planes = {name: np.empty((self.height, self.width), dtype=dtype)
                       for name, dtype in self.channels}

    def read_line(self, buf, offset):
        y, size = struct.unpack_from("<ii", buf, offset)
        if size != self.width * sum(dtype.itemsize for _, dtype in self.channels):
            raise EXRFormatError("pixel data of the wrong size")
        at = offset + 8
        for name, dtype in self.channels:
            self.planes[name][y - self.y0] = np.frombuffer(buf, dtype=dtype, count=self.width, offset=at)
            at += self.width * dtype.itemsize


def _check_magic(data):
    """(position after the magic number and version, whether the file is multi-part)."""
    if len(data) < 8:
        raise EXRFormatError(f"truncated ({len(data)} bytes)")
    magic, version = struct.unpack_from("<ii", data, 0)
    if magic != _MAGIC:
        raise EXRFormatError("not an EXR file (bad magic number)")
    if version & 0xA00:  # tiled or deep (long names and several parts are fine)
        raise EXRFormatError("only scanline EXR files are read here")
    return 8, bool(version & 0x1000)


def _header(buf, pos):
    attributes = {}
    while buf[pos] != 0:
        name, pos = _cstring(buf, pos)
        kind, pos = _cstring(buf, pos)
        (size,) = struct.unpack_from("<i", buf, pos)
        value = bytes(buf[pos + 4:pos + 4 + size])
        if len(value) != size:
            raise EXRFormatError("truncated header")
        attributes[name] = (kind, value)
        pos += 4 + size
    return attributes, pos + 1


def _cstring(buf, pos):
    end = bytes(buf[pos:pos + 256]).index(b"\0")
    return bytes(buf[pos:pos + end]).decode("ascii"), pos + end + 1


def _channels(raw):
    out, pos = [], 0
    while raw[pos] != 0:
        end = raw.index(b"\0", pos)
        (pixel_type,) = struct.unpack_from("<i", raw, end + 1)
        if pixel_type not in _PIXEL_TYPES:
            raise EXRFormatError("only half and float channels are read here")
        out.append((raw[pos:end].decode("ascii"), _PIXEL_TYPES[pixel_type]))
        pos = end + 1 + 16
    return out
