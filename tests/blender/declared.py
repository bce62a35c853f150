"""What the running Blender declares for a built-in node's socket and Python does not show: a
float or vector socket's range (``bNodeSocketValueFloat`` / ``bNodeSocketValueVector``), read
from the socket's own data. The layout is checked on every read against what Python does show
(the socket's identifier and name at their offsets, its value), so a Blender that lays the
structs out otherwise fails the read instead of returning wrong numbers."""

import ctypes

import bpy

# bNodeSocket (DNA_node_types.h): next, prev, prop (pointers), identifier[64], name[64], storage,
# type, flag, limit, in_out (shorts), typeinfo, idname[64], then default_value
_IDENTIFIER, _NAME, _DEFAULT_VALUE = 24, 88, 240


def _text(address):
    return ctypes.string_at(address, 64).split(b"\0")[0].decode()


def socket_range(socket):
    """(min, max) the running Blender declares for ``socket`` (a float or vector input)."""
    address = socket.as_pointer()
    if _text(address + _IDENTIFIER) != socket.identifier or _text(address + _NAME) != socket.name:
        raise AssertionError(f"bNodeSocket laid out otherwise than tests/blender/declared.py reads it ({socket.name})")
    data = ctypes.c_void_p.from_address(address + _DEFAULT_VALUE).value
    floats = [ctypes.c_float.from_address(data + 4 * i).value for i in range(8)]
    if socket.type == "VALUE":  # int subtype; float value, min, max
        value, low, high = floats[1:4]
        assert abs(value - socket.default_value) <= 1e-6 * max(1.0, abs(value)), socket.name
        return low, high
    # int subtype; float value[3], min, max (4.2); float value[4], min, max, int dimensions (4.5 on)
    values = floats[1:4]
    assert all(abs(a - b) < 1e-6 for a, b in zip(values, socket.default_value)), socket.name
    return (floats[4], floats[5]) if bpy.app.version < (4, 5, 0) else (floats[5], floats[6])
