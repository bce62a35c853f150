"""Compensated PBR's tables, in numpy only: bake, store as EXR, load and look up.

Importable without Blender; the add-on's node group samples the same table the same way.
"""

from .table import (  # noqa: F401
    FORMAT_VERSION, NOV_MIN, SHIPPED_PATH, LUTError, Table, bake, f0_of_ior,
    from_pixels, load, save, validate, z_of_ior,
)
