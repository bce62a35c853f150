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
    """Parse EXR ``data`` (bytes). Returns (H x W x 4 float32 top row first, metadata)."""
    try:
        return _read(memoryview(data))
    except (struct.error, IndexError, zlib.error) as exc:
        raise EXRFormatError(f"truncated or damaged ({exc})") from None


def _read(buf):
    magic, version = struct.unpack_from("<ii", buf, 0)
    if magic != _MAGIC:
        raise EXRFormatError("not an EXR file (bad magic number)")
    if version & 0x1E00:  # tiled, long names, deep or multi-part
        raise EXRFormatError("only single-part scanline EXR files are supported")
    pos, attrs = 8, {}
    while buf[pos] != 0:
        name, pos = _cstring(buf, pos)
        kind, pos = _cstring(buf, pos)
        (size,) = struct.unpack_from("<i", buf, pos)
        attrs[name] = (kind, bytes(buf[pos + 4:pos + 4 + size]))
        pos += 4 + size
    pos += 1
    channels = _channels(attrs["channels"][1])
    if [c[0] for c in channels] != ["A", "B", "G", "R"] or any(c[1] != 2 for c in channels):
        raise EXRFormatError(f"expected float channels R, G, B, A, found {[c[0] for c in channels]}")
    compression = _COMPRESSION.get(attrs["compression"][1][0])
    if compression is None:
        raise EXRFormatError(f"unsupported compression {attrs['compression'][1][0]}")
    x0, y0, x1, y1 = struct.unpack("<iiii", attrs["dataWindow"][1])
    width, height = x1 - x0 + 1, y1 - y0 + 1
    lines = _LINES_PER_CHUNK[compression]
    chunks = (height + lines - 1) // lines
    offsets = struct.unpack_from(f"<{chunks}Q", buf, pos)
    planes = np.empty((height, 4, width), dtype=np.float32)  # channel order A, B, G, R
    for offset in offsets:
        y, size = struct.unpack_from("<ii", buf, offset)
        raw = bytes(buf[offset + 8:offset + 8 + size])
        if len(raw) != size:
            raise EXRFormatError("truncated pixel data")
        row = y - y0
        count = min(lines, height - row)
        expected = count * 4 * width * 4
        if compression != "none" and size < expected:
            raw = _unzip(raw)
        if len(raw) != expected:
            raise EXRFormatError("pixel data of the wrong size")
        planes[row:row + count] = np.frombuffer(raw, dtype="<f4").reshape(count, 4, width)
    rgba = planes[:, ::-1, :].transpose(0, 2, 1)  # A, B, G, R -> R, G, B, A
    metadata = {name: value.decode("utf-8", "replace")
                for name, (kind, value) in attrs.items() if kind == "string"}
    return np.ascontiguousarray(rgba), metadata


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
