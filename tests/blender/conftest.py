"""Tests run inside real Blender (the bpy module, or $BLENDER --background) started by
./dev test, with the extension built from this tree installed in an isolated profile."""

import importlib
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)  # `import luts` straight from the working tree
ADDON = "bl_ext.user_default.compensated_pbr"


@pytest.fixture(scope="session")
def addon():
    import bpy
    assert ADDON in bpy.context.preferences.addons, "./dev test installs and enables the extension"
    return importlib.import_module(ADDON)


@pytest.fixture
def empty_file(addon):
    """A new empty file for each test (the extension stays enabled)."""
    import bpy
    bpy.ops.wm.read_homefile(use_empty=True)
    return bpy.context
