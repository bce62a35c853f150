"""Float EXR files: written with OpenEXR, read back by a small reader of our own.

Blender's bundled Python has numpy but not the OpenEXR module, so the add-on reads the
table with ``read`` below; it understands what ``write`` produces (scanline, FLOAT
channels, no or ZIP compression) and refuses anything else with a clear reason.
"""

import os
import struct
import tempfile
import zlib

import numpy as np

_MAGIC = 20000630
_COMPRESSION = {0: "none", 2: "zips", 3: "zip"}
_LINES_PER_CHUNK = {"none": 1, "zips": 1, "zip": 16}


class EXRFormatError(ValueError):
    """The bytes are not an EXR image this reader understands."""


def write(path, rgba, metadata):
    """Write ``rgba`` (H x W x 4 float32, top row first) with string ``metadata``.

    The file is written to a temporary name beside ``path`` and renamed over it, so a
    failed write never leaves a half-written table behind.
    """
    import OpenEXR

    rgba = np.ascontiguousarray(rgba, dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    header.update({key: str(value) for key, value in metadata.items()})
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


def read(data):
    """Parse an RGBA float EXR (``data``: bytes): (H x W x 4 float32 top row first, metadata)."""
    channels, metadata = read_channels(data)
    if sorted(channels) != ["A", "B", "G", "R"] or any(c.dtype != np.float32 for c in channels.values()):
        raise EXRFormatError(f"expected float channels R, G, B, A, found {sorted(channels)}")
    return np.stack([channels[c] for c in "RGBA"], axis=-1), metadata


def read_channels(data):
    """Parse a scanline EXR: ({channel name: H x W array, top row first}, string metadata).
    Half channels come back as float16, float channels as float32."""
    try:
        return _read(memoryview(data))
    except (struct.error, IndexError, ValueError, zlib.error) as exc:
        if isinstance(exc, EXRFormatError):
            raise
        raise EXRFormatError(f"truncated or damaged ({exc})") from None


_PIXEL_TYPES = {1: np.dtype("<f2"), 2: np.dtype("<f4")}


def _read(buf):
    magic, version = struct.unpack_from("<ii", buf, 0)
    if magic != _MAGIC:
        raise EXRFormatError("not an EXR file (bad magic number)")
    if version & 0xA00:  # tiled or deep (long names and several parts are fine)
        raise EXRFormatError("only scanline EXR files are supported")
    multipart = bool(version & 0x1000)
    headers, pos = [], 8
    while True:
        attrs, pos = _header(buf, pos)
        headers.append(attrs)
        if not multipart or buf[pos] == 0:
            break
    pos += 1 if multipart else 0
    parts = [_Part(attrs) for attrs in headers]
    for part in parts:
        part.offsets = struct.unpack_from(f"<{part.chunks}Q", buf, pos)
        pos += 8 * part.chunks
    out = {}
    for index, part in enumerate(parts):
        for offset in part.offsets:
            if multipart:
                (number,) = struct.unpack_from("<i", buf, offset)
                offset += 4
                if number != index:
                    raise EXRFormatError("chunk of another part in this part's offset table")
            part.read_chunk(buf, offset)
        out.update(part.planes)  # channel names are unique across parts
    metadata = {name: value.decode("utf-8", "replace")
                for attrs in headers for name, (kind, value) in attrs.items() if kind == "string"}
    return out, metadata


def _header(buf, pos):
    attrs = {}
    while buf[pos] != 0:
        name, pos = _cstring(buf, pos)
        kind, pos = _cstring(buf, pos)
        (size,) = struct.unpack_from("<i", buf, pos)
        attrs[name] = (kind, bytes(buf[pos + 4:pos + 4 + size]))
        pos += 4 + size
    return attrs, pos + 1


class _Part:
    """One image part: its channels, size, compression and the pixels read so far."""

    def __init__(self, attrs):
        self.channels = _channels(attrs["channels"][1])
        if any(pixel_type not in _PIXEL_TYPES for _, pixel_type in self.channels):
            raise EXRFormatError("only half and float channels are supported")
        self.compression = _COMPRESSION.get(attrs["compression"][1][0])
        if self.compression is None:
            raise EXRFormatError(f"unsupported compression {attrs['compression'][1][0]}")
        x0, self.y0, x1, y1 = struct.unpack("<iiii", attrs["dataWindow"][1])
        self.width, self.height = x1 - x0 + 1, y1 - self.y0 + 1
        self.lines = _LINES_PER_CHUNK[self.compression]
        self.chunks = (self.height + self.lines - 1) // self.lines
        self.dtypes = [_PIXEL_TYPES[t] for _, t in self.channels]
        self.line_bytes = sum(self.width * d.itemsize for d in self.dtypes)
        self.planes = {name: np.empty((self.height, self.width), dtype=d)
                       for (name, _), d in zip(self.channels, self.dtypes)}

    def read_chunk(self, buf, offset):
        y, size = struct.unpack_from("<ii", buf, offset)
        raw = bytes(buf[offset + 8:offset + 8 + size])
        if len(raw) != size:
            raise EXRFormatError("truncated pixel data")
        row = y - self.y0
        count = min(self.lines, self.height - row)
        if self.compression != "none" and size < count * self.line_bytes:
            raw = _unzip(raw)
        if len(raw) != count * self.line_bytes:
            raise EXRFormatError("pixel data of the wrong size")
        at = 0
        for line in range(row, row + count):
            for (name, _), d in zip(self.channels, self.dtypes):
                self.planes[name][line] = np.frombuffer(raw, dtype=d, count=self.width, offset=at)
                at += self.width * d.itemsize


def _cstring(buf, pos):
    end = bytes(buf[pos:pos + 256]).index(b"\0")
    return bytes(buf[pos:pos + end]).decode("ascii"), pos + end + 1


def _channels(raw):
    out, pos = [], 0
    while raw[pos] != 0:
        end = raw.index(b"\0", pos)
        name = raw[pos:end].decode("ascii")
        (pixel_type,) = struct.unpack_from("<i", raw, end + 1)
        out.append((name, pixel_type))
        pos = end + 1 + 16
    return out


def _unzip(raw):
    # OpenEXR's ZIP: zlib, then a byte-delta predictor, then the two halves interleaved.
    delta = np.frombuffer(zlib.decompress(raw), dtype=np.uint8).astype(np.int64)
    delta[1:] -= 128
    t = np.cumsum(delta) & 0xFF
    half = (t.size + 1) // 2
    out = np.empty(t.size, dtype=np.uint8)
    out[0::2] = t[:half]
    out[1::2] = t[half:]
    return out.tobytes()
