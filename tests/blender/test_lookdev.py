"""Lookdev comparison: files, sizes, statistics, and the user's scene left as it was."""

import importlib
import json

import bpy
import numpy as np
import pytest

from conftest import ADDON
from test_convert import textured_material
from test_furnace import user_state


@pytest.fixture
def zoo(empty_file):
    """A small scene of textured Principled materials, converted, under a world and a camera."""
    scene = bpy.context.scene
    scene.world = bpy.data.worlds.new("Zoo world")
    scene.render.resolution_x, scene.render.resolution_y = 96, 64
    for i, name in enumerate(("Zoo A", "Zoo B")):
        bpy.ops.mesh.primitive_uv_sphere_add(location=(i * 2.2 - 1.1, 0, 0))
        material = textured_material(name)
        material.pass_index = 7 + i
        bpy.context.active_object.data.materials.append(material)
    bpy.ops.object.camera_add(location=(0, -6, 0), rotation=(np.pi / 2, 0, 0))
    scene.camera = bpy.context.active_object
    bpy.ops.compensated_pbr.convert_materials(scope="ALL")
    return scene


def test_lookdev_writes_images_and_statistics_and_changes_nothing(addon, zoo, tmp_path):
    library = importlib.import_module(ADDON + ".nodes.library")
    nodes = [n for m in bpy.data.materials for n in library.group_nodes(m)]
    nodes[0].inputs["Compensation"].default_value = 0.7
    before = user_state()
    indices = {m.name: m.pass_index for m in bpy.data.materials}
    result = bpy.ops.compensated_pbr.lookdev_compare(eevee_samples=1, cycles_samples=4,
                                                     with_uncompensated=True, directory=str(tmp_path))
    assert result == {"FINISHED"}
    assert user_state() == before and len(bpy.data.scenes) == 1
    assert {m.name: m.pass_index for m in bpy.data.materials} == indices
    compensation = [n.inputs["Compensation"].default_value for n in nodes]  # put back after the
    assert compensation == pytest.approx([0.7] + [1.0] * (len(nodes) - 1))   # uncompensated render
    image = bpy.data.images.load(str(tmp_path / "eevee_difference.png"))
    assert tuple(image.size) == (96, 64 + 28)  # the render and its colour bar
    sheet = bpy.data.images.load(str(tmp_path / "contact_sheet.png"))
    assert tuple(sheet.size) == (3 * 96 + 2 * 16, 64)
    stats = json.loads((tmp_path / "lookdev.json").read_text())["renders"]
    assert set(stats) == {"eevee", "eevee_uncompensated"}
    assert set(stats["eevee"]["materials"]) == {"Zoo A", "Zoo B"}
    for key in stats:
        overall = stats[key]["overall"]
        assert overall["pixels"] > 500 and 0.0 <= overall["mean"] <= overall["p95"]
        # the reference in two halves of 2 samples: a noise floor measured, and under the mean
        assert 0.0 < overall["noise"] < overall["mean"] and overall["block_noise"] < overall["noise"]
    assert not (tmp_path / "cycles_a.png").exists()  # the halves are not pictures of their own


def test_lookdev_command_judges_the_mean_difference(addon, zoo, tmp_path, capsys):
    cli = importlib.import_module(ADDON + ".cli")
    args = ["lookdev", "--samples", "4", "--eevee-samples", "1", "--out", str(tmp_path)]
    assert cli.main(args + ["--fail-above", "1000", "--report", str(tmp_path / "r.json")]) == 0
    document = json.loads((tmp_path / "r.json").read_text())
    assert document["status"] == 0 and set(document["eevee"]["materials"]) == {"Zoo A", "Zoo B"}
    mean = document["eevee"]["overall"]["mean"]
    assert f"overall: mean {mean:.2%}" in capsys.readouterr().out
    assert cli.main(args + ["--fail-above", str(100 * mean * 0.99)]) == 1
    assert "FAIL overall: mean difference above" in capsys.readouterr().out


def test_statistics_of_known_differences(addon, tmp_path):
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    rng = np.random.default_rng(1)
    cycles = (0.2 + rng.random((40, 60, 4))).astype(np.float32)
    ids = np.zeros((40, 60), dtype=int)
    ids[:, :20], ids[:, 20:50] = 1, 2  # columns 50+ are background
    eevee = cycles.copy()
    eevee[:, :20, :3] *= 1.05          # material A 5% brighter
    eevee[:, 20:50, :3] *= 0.90        # material B 10% darker
    eevee[:, 50:, :3] *= 3.0           # the background is not counted
    eevee[:5, 20:50, :3] *= 0.5 / 0.9  # five rows of B 50% darker: its 95th percentile
    stats = lookdev._write(str(tmp_path), {"cycles": cycles, "eevee": eevee}, ids, {1: "A", 2: "B"})["eevee"]
    a, b = stats["materials"]["A"], stats["materials"]["B"]
    pixel_keys = ("pixels", "mean", "p95", "signed")
    assert {k: a[k] for k in pixel_keys} == pytest.approx({"pixels": 800, "mean": 0.05, "p95": 0.05, "signed": 0.05},
                                                          rel=1e-4)
    b_mean = (5 * 0.5 + 35 * 0.1) / 40
    assert {k: b[k] for k in pixel_keys} == pytest.approx({"pixels": 1200, "mean": b_mean, "p95": 0.5, "signed": -b_mean},
                                                          rel=1e-4)
    # 8 x 8 blocks at least half A's (columns 0-23 of rows 0-39: 15) read its uniform +5%; B's read darker
    assert (a["blocks"], a["block_mean"], a["block_signed"]) == (15, pytest.approx(0.05, rel=1e-4),
                                                                 pytest.approx(0.05, rel=1e-4))
    assert b["block_signed"] < -0.1 and 0.1 < b["block_mean"] < 0.5 and b["block_mean"] == -b["block_signed"]
    assert a["noise"] is None and a["block_noise"] is None  # no halves of the reference: not measured
    assert stats["overall"]["pixels"] == 2000
    assert stats["overall"]["mean"] == pytest.approx((800 * 0.05 + 1200 * b_mean) / 2000, rel=1e-4)
    signed = lookdev.relative_difference(eevee, cycles)
    assert signed[0, 0] == pytest.approx(0.05, rel=1e-4) and signed[10, 30] == pytest.approx(-0.1, rel=1e-4)


def test_identical_renders_give_zero_difference(addon, tmp_path):
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    rng = np.random.default_rng(0)
    image = rng.random((40, 60, 4)).astype(np.float32)
    ids = np.ones((40, 60), dtype=int)
    stats = lookdev._write(str(tmp_path), {"cycles": image, "eevee": image.copy()}, ids, {1: "M"})
    assert stats["eevee"]["overall"] == {"pixels": 2400, "mean": 0.0, "p95": 0.0, "signed": 0.0, "blocks": 35,
                                         "block_mean": 0.0, "block_signed": 0.0, "noise": None, "block_noise": None}


def test_the_noise_floor_is_half_the_difference_of_the_reference_s_halves(addon, tmp_path):
    """Halves 2% above and below the reference at random per pixel: 2% noise per pixel, which
    the 64 pixels of a block average down (about 2% / 8); their mean is the reference."""
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    rng = np.random.default_rng(3)
    reference = (0.2 + rng.random((40, 64, 4))).astype(np.float64)
    sign = rng.choice([-1.0, 1.0], size=(40, 64, 1))
    half_a, half_b = reference * (1 + 0.02 * sign), reference * (1 - 0.02 * sign)
    ids = np.ones((40, 64), dtype=int)
    images = {"cycles": (half_a + half_b) / 2, "cycles_a": half_a, "cycles_b": half_b, "eevee": reference * 0.97}
    overall = lookdev._write(str(tmp_path), images, ids, {1: "M"})["eevee"]["overall"]
    assert overall["mean"] == pytest.approx(0.03, rel=1e-6) and overall["signed"] == pytest.approx(-0.03, rel=1e-6)
    assert overall["noise"] == pytest.approx(0.02, rel=0.03)  # |a - b| / 2b = 0.02 / (1 -+ 0.02)
    assert 0.0005 < overall["block_noise"] < 0.006
    assert overall["block_mean"] == pytest.approx(0.03, rel=1e-6)


def test_no_camera_is_refused(addon, empty_file):
    with pytest.raises(RuntimeError, match="no camera"):
        bpy.ops.compensated_pbr.lookdev_compare()


def test_the_default_folders_sit_next_to_the_blend_whatever_its_path_holds(addon, empty_file, tmp_path):
    """A path with "furnace" in it keeps it: only the folder's own name says which."""
    operators = importlib.import_module(ADDON + ".scenes.operators")
    assert operators.default_directory("lookdev").startswith(bpy.app.tempdir)  # not saved yet
    shot = tmp_path / "furnace_tests" / "shot.blend"
    shot.parent.mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(shot))
    assert operators.default_directory("lookdev") == str(tmp_path / "furnace_tests" / "lookdev")
    assert operators.default_directory("furnace") == str(tmp_path / "furnace_tests" / "furnace")
    bpy.ops.wm.read_homefile(use_empty=True)


def test_the_split_gives_the_material_share_and_the_rest_to_lighting(addon, tmp_path):
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    rng = np.random.default_rng(2)
    cycles, isolated = ((0.2 + rng.random((40, 60, 4))).astype(np.float32) for _ in range(2))
    ids = np.ones((40, 60), dtype=int)
    images = {"cycles": cycles, "eevee": cycles * np.float32(1.05),  # 5% apart in all
              "cycles_isolated": isolated, "eevee_isolated": isolated * np.float32(1.02)}  # 2% of it the material's
    stats = lookdev._write(str(tmp_path), images, ids, {1: "M"})
    assert set(stats) == {"eevee", "split"}
    assert stats["split"]["material"]["overall"]["mean"] == pytest.approx(0.02, rel=1e-4)
    assert stats["split"]["lighting"]["overall"]["mean"] == pytest.approx(0.03, rel=1e-3)
    assert stats["split"]["lighting"]["materials"]["M"]["mean"] == pytest.approx(0.03, rel=1e-3)
    sheet = bpy.data.images.load(str(tmp_path / "contact_sheet.png"))
    assert tuple(sheet.size) == (4 * 60 + 3 * 16, 40 + 28)  # EEVEE, Cycles, material, lighting heatmaps
    summary = lookdev.summary(stats)
    assert summary["labels"] == ["eevee", "material share", "lighting share"]
    assert summary["materials"][0][0] == "M" and summary["materials"][0][2] == pytest.approx(0.02, rel=1e-4)


def test_lookdev_on_matched_lighting_with_the_split_leaves_the_scene(addon, zoo, tmp_path):
    import os
    folder = bpy.utils.system_resource("DATAFILES", path="studiolights/world")
    tree = zoo.world.node_tree if zoo.world.node_tree else None
    if tree is None:
        zoo.world.use_nodes = True
        tree = zoo.world.node_tree
    texture = tree.nodes.new("ShaderNodeTexEnvironment")
    texture.image = bpy.data.images.load(os.path.join(folder, "city.exr"))
    tree.links.new(texture.outputs["Color"], tree.nodes["Background"].inputs["Color"])
    world = zoo.world
    settings = (world.sun_threshold, world.sun_angle, world.probe_resolution, zoo.eevee.clamp_surface_indirect)
    visibility = [(o.visible_glossy, o.visible_shadow, o.visible_diffuse) for o in zoo.objects]
    before = user_state()
    worlds = len(bpy.data.worlds)
    assert bpy.ops.compensated_pbr.lookdev_compare(eevee_samples=1, cycles_samples=4, match_lighting=True,
                                                   split=True, directory=str(tmp_path)) == {"FINISHED"}
    assert user_state() == before and len(bpy.data.worlds) == worlds
    assert (world.sun_threshold, world.sun_angle, world.probe_resolution,
            zoo.eevee.clamp_surface_indirect) == settings  # matched on the comparison's copy only
    assert [(o.visible_glossy, o.visible_shadow, o.visible_diffuse) for o in zoo.objects] == visibility
    document = json.loads((tmp_path / "lookdev.json").read_text())
    assert set(document["renders"]["split"]) == {"material", "lighting"}
    assert set(document["renders"]["split"]["material"]["materials"]) == {"Zoo A", "Zoo B"}
    assert any(label == "world.sun_angle" for label, *_ in document["meta"]["matched_lighting"])
    panel = json.loads(bpy.context.window_manager["cpbr_lookdev"])
    assert panel["labels"] == ["eevee", "material share", "lighting share"]
