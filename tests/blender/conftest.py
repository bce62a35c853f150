"""Tests run inside real Blender (the bpy module, or $BLENDER --background) started by
./dev test, with the extension built from this tree installed in an isolated profile."""

import importlib
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)  # `import luts` straight from the working tree
sys.path.insert(0, os.path.join(ROOT, "tools"))  # the measuring scripts some tests reuse
ADDON = "bl_ext.user_default.compensated_pbr"


def pytest_configure(config):
    config.addinivalue_line("markers", "newest: a measurement of EEVEE itself, run on the newest release "
                                       "only (.ci/run leaves it out on the older ones, which it measured once)")
    config.addinivalue_line("markers", "endpoints: renders and bakes, run on the oldest and the newest release "
                                       "(.ci/run leaves them out on those between, each of whose nodes/compat.py "
                                       "branches is the oldest's or the newest's; there the coverage scene renders "
                                       "every feature, and every test that renders nothing runs)")


@pytest.fixture(scope="session")
def addon():
    import bpy
    assert ADDON in bpy.context.preferences.addons, "./dev test installs and enables the extension"
    return importlib.import_module(ADDON)


@pytest.fixture
def coarse_match(addon, monkeypatch):
    """Match Cycles Lighting's bake at 4 samples and its world probe at 512, where a test checks
    what the match and the comparison write, not the light they give (the floor-bounce comparison
    measures the bake's light at its full samples, the city grid the probe's): every EEVEE render
    after a match captures the world probe again, and at 2048 the ladder's test took 79 s here,
    at 512 about 40 s (5.3.0)."""
    monkeypatch.setattr(importlib.import_module(ADDON + ".lighting.volume"), "BAKE_SAMPLES", 4)
    monkeypatch.setattr(importlib.import_module(ADDON + ".lighting.settings"), "PROBE_RESOLUTION", "512")


@pytest.fixture
def empty_file(addon):
    """A new empty file for each test (the extension stays enabled)."""
    import bpy
    bpy.ops.wm.read_homefile(use_empty=True)
    return bpy.context


def run_blender_without_addon(script, *args):
    """Run SCRIPT in a fresh headless Blender with a clean profile and no add-on."""
    import subprocess
    import tempfile

    import bpy
    profile = tempfile.mkdtemp(prefix="cpbr-bare-profile-")
    env = dict(os.environ, BLENDER_USER_CONFIG=f"{profile}/config",
               BLENDER_USER_SCRIPTS=f"{profile}/scripts",
               BLENDER_USER_EXTENSIONS=f"{profile}/extensions",
               BLENDER_USER_DATAFILES=f"{profile}/datafiles")
    env.pop("CPBR_EXTENSION_ZIP", None)
    runner = os.path.join(ROOT, "tools", "blender_run.py")
    if bpy.app.binary_path:  # running inside a Blender binary
        command = [bpy.app.binary_path, "--background", "--factory-startup",
                   "--python-exit-code", "1", "--python", runner, "--", script, *args]
    else:  # the bpy module
        command = [sys.executable, runner, script, *args]
    return subprocess.run(command, env=env, capture_output=True, text=True)
