"""Files converted by 0.1.0, which replaced each Principled BSDF by the group: saved by it
(``tools/converted_fixture.py`` at 0.1.0, on 4.2.23 and 5.3.0), each of ``artist_materials``
kept as built beside its converted copy "<name> (0.1.0)". Opened by this release such a file
renders as 0.1.0 rendered it, restores to the artist's materials, and converting again moves it
to this release's shape with nothing lost."""

import importlib
import os

import bpy
import numpy as np
import pytest

from conftest import ADDON, ROOT
from test_convert import snapshot
from test_graphs import restored_state

FIXTURES = os.path.join(ROOT, "tests", "blender", "fixtures")
RELEASE = "0.1.0"


def saved_on():
    """The release whose fixture this Blender opens: its own, or 4.2's (a 5.3 file does not open
    in an older Blender)."""
    return "5.3" if bpy.app.version >= (5, 3, 0) else "4.2"


@pytest.fixture
def legacy_file(addon):
    bpy.ops.wm.open_mainfile(filepath=os.path.join(FIXTURES, f"converted_{RELEASE}_{saved_on()}.blend"))
    return importlib.import_module(ADDON + ".nodes.convert")


def copies():
    return sorted((m for m in bpy.data.materials if m.name.endswith(f" ({RELEASE})")), key=lambda m: m.name)


def renders(engines=("eevee", "cycles")):
    compat = importlib.import_module(ADDON + ".nodes.compat")
    pixels = importlib.import_module(ADDON + ".pixels")
    scene = bpy.data.scenes["Converted"]
    found = {}
    for name, engine in (("eevee", compat.EEVEE_ENGINE), ("cycles", "CYCLES")):
        if name not in engines:
            continue
        scene.render.engine = engine
        found[name] = pixels.render_pixels(scene)
    return found


def by_name(tree, leave_out=()):
    """restored_state() with the nodes in name order: 0.1.0 did not record where in the tree's
    node list a Principled stood, so a restored one comes back at the end of it."""
    (nodes, links), items, paths = restored_state(tree, leave_out)
    return (sorted(nodes), links), items, paths


def original_of(material):
    return bpy.data.materials[material.name.removesuffix(f" ({RELEASE})")]


@pytest.mark.endpoints
def test_a_file_converted_by_the_previous_release_renders_restores_and_converts_again(legacy_file):
    convert = legacy_file
    legacy = importlib.import_module(ADDON + ".nodes.legacy")
    converted = copies()
    assert len(converted) == 11 and all(legacy.holds_converted(m.node_tree) for m in converted)
    first = renders()
    if bpy.app.version[:2] == tuple(int(v) for v in saved_on().split(".")):  # the release that saved it
        saved = np.load(os.path.join(FIXTURES, f"converted_{RELEASE}_{saved_on()}_renders.npz"))
        assert np.abs(first["cycles"] - saved["cycles"]).max() < 1e-4
        assert np.abs(first["eevee"] - saved["eevee"]).mean() < 1e-3
    others = [original_of(m) for m in converted]  # the artist converts the file's other materials
    assert len(convert.convert(others).converted) == len(others)
    beside = renders()  # 0.1.0's groups are neither reused nor rebuilt for them
    assert np.abs(beside["cycles"] - first["cycles"]).max() < 1e-3
    assert np.abs(beside["eevee"] - first["eevee"]).mean() < 1e-4
    assert len(convert.restore(others).restored) == len(others)
    report = convert.restore(converted)
    assert report.restored == [m.name for m in converted], report.summary("Restored")
    for material in converted:
        assert not any("cpbr_restore" in keys for *_, keys in snapshot(material.node_tree)[0]), material.name
        assert by_name(material.node_tree) == by_name(original_of(material).node_tree), material.name
        assert not any(key.startswith("cpbr_") for key in material.node_tree.keys())
    restored = renders(("cycles",))
    # Cycles rendered the Principled all along (the same scene twice can differ by 6e-4 where these
    # image-textured spheres are, measured on 4.2.23)
    assert np.abs(restored["cycles"] - first["cycles"]).max() < 1e-3
    bpy.ops.wm.open_mainfile(filepath=os.path.join(FIXTURES, f"converted_{RELEASE}_{saved_on()}.blend"))
    converted = copies()
    report = convert.convert(converted)  # straight from 0.1.0's shape
    assert report.converted == [m.name for m in converted], report.summary("Converted")
    assert f"converted by {RELEASE}, restored and converted again" in report.summary("Converted")
    engine_paths = importlib.import_module(ADDON + ".nodes.engine_paths")
    for material in converted:
        tree = material.node_tree
        ours = {node.name for node in engine_paths.added(tree)}
        assert by_name(tree, ours) == by_name(original_of(material).node_tree), material.name
        assert not legacy.holds_converted(tree)
    upgraded = renders()
    assert np.abs(upgraded["cycles"] - first["cycles"]).max() < 1e-3
    difference = np.abs(upgraded["eevee"] - first["eevee"])[..., :3]
    print(f"EEVEE, upgraded against 0.1.0's: mean {difference.mean():.2e}, max {difference.max():.2e}")
    assert difference.mean() < 1e-3 and difference.max() < 0.02  # the same maths, version 13's group
