"""Lookdev comparison: files, sizes, statistics, and the user's scene left as it was."""

import importlib
import json
import os
import re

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
    sheet = bpy.data.images.load(str(tmp_path / "contact_sheet.png"))  # EEVEE, Cycles, uncompensated
    assert tuple(sheet.size) == (5 * 96 + 4 * 16, 64 + 28)               # and the two paths' light
    assert (tmp_path / "diffuse_light_difference.png").exists() and (tmp_path / "specular_light_difference.png").exists()
    assert not zoo.view_layers[0].use_pass_diffuse_direct  # the passes were asked of the copy only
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


def test_the_default_folders_sit_next_to_the_blend_or_in_the_preferences_or_the_user_folder(addon, empty_file,
                                                                                              tmp_path):
    """A path with "furnace" in it keeps it: only the folder's own name says which. An unsaved
    file writes into the add-on's user folder, not Blender's temporary one (deleted on quit)."""
    preferences = importlib.import_module(ADDON + ".preferences")
    unsaved = preferences.default_directory("lookdev")
    assert not unsaved.startswith(bpy.app.tempdir) and os.path.isdir(unsaved) and unsaved.endswith("lookdev")
    assert unsaved.startswith(bpy.utils.extension_path_user(ADDON))
    shot = tmp_path / "furnace_tests" / "shot.blend"
    shot.parent.mkdir()
    bpy.ops.wm.save_as_mainfile(filepath=str(shot))
    assert preferences.default_directory("lookdev") == str(tmp_path / "furnace_tests" / "lookdev")
    assert preferences.default_directory("furnace") == str(tmp_path / "furnace_tests" / "furnace")
    preferences.get().directory = str(tmp_path / "renders")
    try:
        assert preferences.default_directory("furnace") == str(tmp_path / "renders" / "furnace")
    finally:
        preferences.get().directory = ""
    bpy.ops.wm.read_homefile(use_empty=True)


def test_the_split_gives_the_lamps_and_world_share_and_the_rest_to_light_between_objects(addon, tmp_path):
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    rng = np.random.default_rng(2)
    cycles, isolated = ((0.2 + rng.random((40, 60, 4))).astype(np.float32) for _ in range(2))
    ids = np.ones((40, 60), dtype=int)
    images = {"cycles": cycles, "eevee": cycles * np.float32(1.05),  # 5% apart in all
              "cycles_isolated": isolated, "eevee_isolated": isolated * np.float32(1.02)}  # 2% of it lamps' and world's
    stats = lookdev._write(str(tmp_path), images, ids, {1: "M"})
    assert set(stats) == {"eevee", "split"}
    assert stats["split"]["lamps_and_world"]["overall"]["mean"] == pytest.approx(0.02, rel=1e-4)
    assert stats["split"]["between_objects"]["overall"]["mean"] == pytest.approx(0.03, rel=1e-3)
    assert stats["split"]["between_objects"]["materials"]["M"]["mean"] == pytest.approx(0.03, rel=1e-3)
    sheet = bpy.data.images.load(str(tmp_path / "contact_sheet.png"))
    assert tuple(sheet.size) == (4 * 60 + 3 * 16, 40 + 28)  # EEVEE, Cycles, the two shares' heatmaps
    summary = lookdev.summary(stats)
    assert summary["labels"] == ["eevee", "lamps and world share", "between objects share"]
    assert summary["materials"][0][0] == "M" and summary["materials"][0][2] == pytest.approx(0.02, rel=1e-4)


def test_a_material_black_when_alone_has_no_between_objects_noise_rather_than_an_error(addon, tmp_path):
    """A surface lit only by other objects (a lamp-lit floor's bounce, the lamp off when alone):
    its isolated reference is black, so it has no blocks there, and its between-objects row says
    it has no noise figure instead of failing the comparison."""
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    rng = np.random.default_rng(3)
    full = [(0.2 + rng.random((16, 16, 4))).astype(np.float32) for _ in range(2)]
    alone = [image.copy() for image in full]
    ids = np.ones((16, 16), dtype=int)
    ids[:, 8:] = 2
    for image in alone:
        image[:, 8:] = 0.0
    images = {"cycles": (full[0] + full[1]) / 2, "cycles_a": full[0], "cycles_b": full[1], "eevee": full[0],
              "cycles_isolated": (alone[0] + alone[1]) / 2, "cycles_isolated_a": alone[0],
              "cycles_isolated_b": alone[1], "eevee_isolated": alone[0]}
    between = lookdev._write(str(tmp_path), images, ids, {1: "Lit", 2: "Bounce only"})["split"]["between_objects"]
    assert between["materials"]["Bounce only"]["block_noise"] is None
    assert between["materials"]["Lit"]["block_noise"] > 0.0


def black_world(size):
    """The current scene under a black world at ``size`` x ``size`` pixels, and the modules."""
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    compat = importlib.import_module(ADDON + ".nodes.compat")
    scene = bpy.context.scene
    scene.world = compat.new_world("Black")
    scene.world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    scene.render.resolution_x = scene.render.resolution_y = size
    return lookdev, compat, scene


def test_each_surface_alone_is_still_lit_by_the_lamps(addon, empty_file):
    """The split's renders of each surface alone turn the objects' ray visibility off, not the
    lamps': a lamp without diffuse and glossy visibility lights nothing in either engine."""
    lookdev, compat, scene = black_world(32)
    bpy.ops.mesh.primitive_uv_sphere_add()
    bpy.context.active_object.data.materials.append(compat.new_material("Lit"))
    bpy.ops.object.light_add(type="POINT", location=(0, -3, 2))
    lamp = bpy.context.active_object
    lamp.data.energy, lamp.data.use_shadow = 500.0, False
    bpy.ops.object.camera_add(location=(0, -5, 0), rotation=(np.pi / 2, 0, 0))
    scene.camera = bpy.context.active_object
    jobs = importlib.import_module(ADDON + ".jobs")
    renders = jobs.run(lookdev._isolated_renders(scene, 1, 2, jobs.Counter(3)))
    for key in ("eevee_isolated", "cycles_isolated"):
        assert lookdev.luminance(renders[key][0]).max() > 0.1, key
    assert lamp.visible_diffuse and lamp.visible_glossy
    assert all(o.visible_diffuse for o in scene.objects)  # put back


def test_each_surface_alone_does_not_reflect_the_floor_in_eevee_s_screen_space_rays(addon, empty_file):
    """A mirror sphere over a glowing floor in a black world: alone, it reflects only the black
    world in Cycles, and EEVEE's screen-space ray tracing, which sees every object on screen
    whatever its ray visibility, is off so that EEVEE's sphere is black too."""
    lookdev, compat, scene = black_world(64)
    mirror = compat.new_material("Mirror")
    principled = mirror.node_tree.nodes["Principled BSDF"]
    principled.inputs["Metallic"].default_value, principled.inputs["Roughness"].default_value = 1.0, 0.0
    bpy.ops.mesh.primitive_uv_sphere_add(location=(0, 0, 1.2))
    bpy.ops.object.shade_smooth()
    bpy.context.active_object.data.materials.append(mirror)
    glow = compat.new_material("Glow")
    tree = glow.node_tree
    emission = tree.nodes.new("ShaderNodeEmission")
    emission.inputs["Strength"].default_value = 5.0
    tree.links.new(emission.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    bpy.ops.mesh.primitive_plane_add(size=40)
    bpy.context.active_object.data.materials.append(glow)
    bpy.ops.object.camera_add(location=(0, -5, 2.0), rotation=(1.42, 0, 0))
    scene.camera = bpy.context.active_object
    scene.eevee.use_raytracing = True
    ids, names = lookdev.material_index(scene)
    sphere = ids == next(i for i, name in names.items() if name == "Mirror")
    for axis in (0, 1):  # two pixels in from the outline, where EEVEE's anti-aliasing blends in the floor
        for shift in (-2, -1, 1, 2):
            sphere &= np.roll(sphere, shift, axis=axis)
    rows = np.nonzero(sphere.any(axis=1))[0]
    sphere[:(rows[0] + rows[-1]) // 2] = False  # its lower half, which faces the floor
    jobs = importlib.import_module(ADDON + ".jobs")
    renders = jobs.run(lookdev._isolated_renders(scene, 16, 2, jobs.Counter(3)))  # EEVEE's rays gather
    for key in ("eevee_isolated", "cycles_isolated"):                                 # over its samples
        assert lookdev.luminance(renders[key][0])[sphere].mean() < 0.02, key  # 5.3.0: 0.37 with ray tracing
    assert scene.eevee.use_raytracing  # put back


@pytest.mark.endpoints
def test_the_ladder_times_each_eevee_set_up_against_one_cycles_render(addon, zoo, tmp_path, coarse_match):
    import csv
    import os
    folder = bpy.utils.system_resource("DATAFILES", path="studiolights/world")
    zoo.world.use_nodes = True
    tree = zoo.world.node_tree
    texture = tree.nodes.new("ShaderNodeTexEnvironment")
    texture.image = bpy.data.images.load(os.path.join(folder, "forest.exr"))
    tree.links.new(texture.outputs["Color"], tree.nodes["Background"].inputs["Color"])
    bpy.ops.object.light_add(type="AREA", location=(0, -3, 3))  # jittered where matched: not "as set"
    bpy.context.active_object.data.energy = 50.0
    assert bpy.ops.compensated_pbr.lookdev_compare(eevee_samples=1, cycles_samples=4,
                                                   directory=str(tmp_path / "as set")) == {"FINISHED"}
    plain = json.loads((tmp_path / "as set" / "lookdev.json").read_text())["renders"]["eevee"]["overall"]
    before, worlds, scenes = user_state(), len(bpy.data.worlds), len(bpy.data.scenes)
    settings = (zoo.world.sun_angle, zoo.world.probe_resolution, zoo.eevee.use_raytracing)
    assert bpy.ops.compensated_pbr.lookdev_compare(eevee_samples=1, cycles_samples=4, ladder=True, match_lighting=True,
                                                   directory=str(tmp_path)) == {"FINISHED"}
    assert user_state() == before and (len(bpy.data.worlds), len(bpy.data.scenes)) == (worlds, scenes)
    assert (zoo.world.sun_angle, zoo.world.probe_resolution, zoo.eevee.use_raytracing) == settings
    assert not bpy.data.lights[0].use_shadow_jitter
    renders = json.loads((tmp_path / "lookdev.json").read_text())["renders"]
    ladder = renders["ladder"]
    assert [row["setup"] for row in ladder["rungs"]] == ["as set", "matched", "matched, bounce volume",
                                                         "matched, bounce volume, 4 samples"]  # the spheres light each other
    assert [row["bake_seconds"] is not None for row in ladder["rungs"]] == [False, False, True, False]
    as_set, matched = ladder["rungs"][0]["block_mean"], ladder["rungs"][1]["block_mean"]
    assert as_set == pytest.approx(plain["block_mean"], rel=1e-6)  # the same render, the same Cycles reference
    assert abs(matched - as_set) > 1e-3  # matched lighting moves forest's sun and probe
    assert ladder["note"] is None and ladder["cycles_seconds"] > 0.0
    assert re.match(r"12 x 7 x 7 probes over 5.2 x 3 x 3: 2 object\(s\) lit by other objects", ladder["bounce_volume"])
    for row in ladder["rungs"]:
        assert row["seconds"] > 0.0 and row["of_cycles"] == pytest.approx(row["seconds"] / ladder["cycles_seconds"])
        assert set(row["materials"]) == {"Zoo A", "Zoo B"} and 0.0 < row["block_mean"] < 1.0
    with open(tmp_path / "ladder.csv") as f:
        table = list(csv.reader(f))
    assert table[0][:7] == ["setup", "eevee_samples", "seconds", "bake_seconds", "of_cycles_time", "block_mean",
                            "block_signed"]
    assert [line[0] for line in table[1:]] == ["Cycles", "as set", "matched", "matched, bounce volume",
                                               "matched, bounce volume, 4 samples"]
    assert not bpy.data.lightprobes  # the copy's volume went with the copy
    plot = importlib.import_module(ADDON + ".scenes.plot")
    drawn = bpy.data.images.load(str(tmp_path / "ladder.png"))
    assert tuple(drawn.size) == (plot.SIZE[1], plot.SIZE[0])
    drawn_rgb = np.round(255 * np.array(drawn.pixels[:]).reshape(plot.SIZE[0], plot.SIZE[1], 4)[::-1, :, :3])
    axes = plot.axes_for(ladder)
    for row in ladder["rungs"]:  # each set-up's square where its time and error put it
        assert tuple(drawn_rgb[axes.pixel(row["seconds"], row["block_mean"])]) == plot.SETUP
    assert tuple(drawn_rgb[axes.pixel(ladder["cycles_seconds"], 0.0)]) == plot.CYCLES
    assert axes.pixel(0.0, 0.0) == (plot.SIZE[0] - plot.MARGIN["bottom"], plot.MARGIN["left"])
    assert [plot.nice_step(span) for span in (0.31, 38.5, 120.0)] == pytest.approx([0.1, 10.0, 50.0])
    panel = json.loads(bpy.context.scene["cpbr_lookdev"])
    assert len(panel["ladder"]) == 4 and panel["ladder"][1].startswith("matched: ")
    assert panel["ladder"][1].endswith("Cycles' time") and "% at " in panel["ladder"][1]
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    assert [lookdev._share_of_time(r) for r in (0.04, 0.64, 2.7)] == [
        "1/25 of Cycles' time", "0.64 of Cycles' time", "2.7 times Cycles' time"]


@pytest.mark.endpoints
def test_lookdev_on_matched_lighting_with_the_split_leaves_the_scene(addon, zoo, tmp_path, coarse_match):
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
    assert set(document["renders"]["split"]) == {"lamps_and_world", "between_objects"}
    assert set(document["renders"]["split"]["lamps_and_world"]["materials"]) == {"Zoo A", "Zoo B"}
    assert "paths_words" in document["renders"]["split"]["lamps_and_world"]["overall"]
    assert any(label == "world.sun_angle" for label, *_ in document["meta"]["matched_lighting"])
    panel = json.loads(bpy.context.scene["cpbr_lookdev"])
    assert panel["labels"] == ["eevee", "lamps and world share", "between objects share"]
    assert panel["paths"][0][0] == "overall" and "light" in panel["paths"][0][1]


def light_path_channels(short, diffuse, glossy, rest=0.0, transmission=None, noise=0.0):
    """The channels of a render's passes, as a multilayer EXR holds them: ``diffuse`` and
    ``glossy`` are (colour, direct, indirect or None) of one grey; ``noise`` is added to the
    direct light's first column (a reference's half)."""
    light_paths = importlib.import_module(ADDON + ".scenes.light_paths")
    shape = (6, 8)
    channels, combined = {}, np.full(shape, rest)
    for part, values in (("diffuse", diffuse), ("glossy", glossy), ("transmission", transmission)):
        if values is None:
            continue
        colour, direct, indirect = values
        direct = np.full(shape, direct)
        direct[:, 0] += noise
        for kind, value in (("colour", np.full(shape, colour)), ("direct", direct), ("indirect", indirect)):
            if value is not None:
                name = light_paths.PASS_NAMES[part][kind][1 if short else 0]
                channels.update({f"{name}.{c}": np.broadcast_to(value, shape).astype(np.float32) for c in "RGB"})
        combined = combined + colour * (direct + (indirect or 0.0))
    channels.update({f"Combined.{c}": combined.astype(np.float32) for c in "RGB"})
    return light_paths.passes_from_channels(channels)


def test_the_light_paths_say_which_light_differs_and_add_up_to_the_difference(addon):
    light_paths = importlib.import_module(ADDON + ".scenes.light_paths")
    # Cycles (long pass names): diffuse light 0.8 direct + 0.2 from other surfaces; glossy and
    # transmission, together colour 0.3 receiving 0.23 / 0.3; EEVEE (short names, Direct only,
    # its Specular holding both): the bounce missing, specular light 10% lower, its colour 10% higher
    halves = [light_path_channels(False, (0.5, 0.8, 0.2), (0.2, 1.0, 0.0), 0.05, (0.1, 0.3, 0.0), noise)
              for noise in (0.04, -0.04)]
    eevee = light_path_channels(True, (0.5, 0.8, None), (0.33, 0.9 * 0.23 / 0.3, None), 0.05)
    mask = np.ones((6, 8), dtype=bool)
    rows = light_paths.with_noise(eevee, *halves, mask)
    diffuse, specular = rows["diffuse"], rows["specular"]
    assert diffuse["light"] == pytest.approx(-0.2) and diffuse["colour"] == pytest.approx(0.0, abs=1e-6)
    assert diffuse["indirect"] == pytest.approx(0.2) and diffuse["over_direct"] == pytest.approx(0.0, abs=1e-6)
    assert specular["colour"] == pytest.approx(0.1) and specular["light"] == pytest.approx(-0.1)
    reference = light_paths.mean_passes(*halves)
    total = lambda x: float((x["combined"] @ light_paths.LUMINANCE).sum())  # noqa: E731
    assert diffuse["part"] + specular["part"] + rows["rest"]["part"] == pytest.approx(total(eevee) / total(reference) - 1.0)
    assert (1 + specular["colour"]) * (1 + specular["light"]) == pytest.approx(
        (eevee["specular"]["light_colour"] @ light_paths.LUMINANCE).sum()
        / (reference["specular"]["light_colour"] @ light_paths.LUMINANCE).sum())
    # the halves' direct light differs by 0.08 in one column of eight: 0.4% of the diffuse light each way
    assert diffuse["noise"]["light"] == pytest.approx(abs(light_paths.figures(eevee, halves[0], mask)["diffuse"]["light"]
                                                          - light_paths.figures(eevee, halves[1], mask)["diffuse"]["light"]) / 2)
    assert 0.003 < diffuse["noise"]["light"] < 0.006
    words = light_paths.describe(rows)
    assert words.startswith("diffuse light 20% darker in EEVEE (Cycles: 20% of it from other surfaces; "
                            "EEVEE's within ")
    assert "of Cycles' direct light alone); specular light 10% darker in EEVEE; " in words
    assert words.endswith("; diffuse colour within 1%; specular colour 10% brighter in EEVEE")
    assert light_paths.describe(light_paths.with_noise(reference, *halves, mask)) == (
        "diffuse light within 1% (Cycles: 20% of it from other surfaces; EEVEE's 25% brighter than Cycles' direct"
        " light alone); specular light within 1%; colours within 1%")


@pytest.mark.endpoints
def test_the_comparison_finds_the_floor_s_bounce_missing_from_eevee(addon, empty_file, tmp_path, monkeypatch):
    """A grey sphere on a grey floor under a sky that is white above the horizon and black below:
    in Cycles a good part of the light on the sphere comes up from the lit floor; EEVEE, with no
    light probe volume, sees the black lower sky there instead and has about Cycles' direct light
    only. The comparison says so in words."""
    compat = importlib.import_module(ADDON + ".nodes.compat")
    # the bake at Match Cycles Lighting's samples, its world probe at 512: the figures the same to
    # 5 digits as at 2048, in 62 s against 90 s (5.3.0)
    monkeypatch.setattr(importlib.import_module(ADDON + ".lighting.settings"), "PROBE_RESOLUTION", "512")
    scene = bpy.context.scene
    scene.world = compat.new_world("Sky above the horizon")
    tree = scene.world.node_tree
    coordinates, axes, above = (tree.nodes.new(kind) for kind in
                                ("ShaderNodeTexCoord", "ShaderNodeSeparateXYZ", "ShaderNodeMath"))
    above.operation, above.inputs[1].default_value = "GREATER_THAN", 0.0
    tree.links.new(coordinates.outputs["Generated"], axes.inputs[0])
    tree.links.new(axes.outputs["Z"], above.inputs[0])
    tree.links.new(above.outputs[0], tree.nodes["Background"].inputs["Strength"])
    scene.render.resolution_x, scene.render.resolution_y = 64, 48
    for name, add in (("Sphere", lambda: bpy.ops.mesh.primitive_uv_sphere_add(location=(0, 0, 1))),
                      ("Floor", lambda: bpy.ops.mesh.primitive_plane_add(size=40))):
        add()
        material = compat.new_material(name)
        material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.8, 0.8, 0.8, 1.0)
        bpy.context.active_object.data.materials.append(material)
    bpy.ops.object.camera_add(location=(0, -5, 1.6), rotation=(1.45, 0, 0))
    scene.camera = bpy.context.active_object
    bpy.ops.compensated_pbr.convert_materials(scope="ALL")
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    stats = lookdev.compare(scene, str(tmp_path), eevee_samples=1, cycles_samples=16)
    sphere = stats["eevee"]["materials"]["Sphere"]
    diffuse = sphere["paths"]["diffuse"]
    print(sphere["paths_words"])
    assert diffuse["indirect"] > 0.2 and diffuse["light"] < -0.15 and abs(diffuse["over_direct"]) < 0.05
    assert abs(diffuse["colour"]) < 0.01 and diffuse["noise"]["light"] < 0.01
    assert sphere["paths_words"].startswith("diffuse light ") and "darker in EEVEE (Cycles: " in sphere["paths_words"]
    # Match Cycles Lighting bakes a probe volume around the sphere: the floor's bounce reaches it
    matched = lookdev.compare(scene, str(tmp_path / "matched"), eevee_samples=1, cycles_samples=16, match_lighting=True)
    light = matched["eevee"]["materials"]["Sphere"]["paths"]["diffuse"]["light"]
    print(matched["eevee"]["materials"]["Sphere"]["paths_words"], stats["eevee"]["overall"]["block_mean"],
          matched["eevee"]["overall"]["block_mean"])
    # measured -38% -> 5.3.0 -9%, 5.0.1 -8%; before 5.0 EEVEE draws the same volume's light weaker
    # (4.2.23 and 4.5.15: -23%, the whole image 24.7% -> 23.2% per block)
    old_eevee = bpy.app.version < (5, 0, 0)
    assert light > (-0.3 if old_eevee else -0.15) and light > diffuse["light"] + (0.1 if old_eevee else 0.2)
    assert matched["eevee"]["overall"]["block_mean"] < stats["eevee"]["overall"]["block_mean"] - (0.01 if old_eevee else 0.05)
    assert not bpy.data.lightprobes


def test_three_scenes_built_as_artists_build_them_convert_and_the_match_reads_what_they_hold(addon, empty_file,
                                                                                             tmp_path):
    """tools/lookdev_scenes.py's product shot (a glTF asset among its objects), interior and
    exterior: every Principled BSDF converts, the glTF importer's and the mixed layers' too, and
    Match Cycles Lighting reads each scene for what it holds. No render here: `./dev measure
    scenes` compares them with Cycles (docs/accuracy.md)."""
    import lookdev_scenes
    library = importlib.import_module(ADDON + ".nodes.library")
    settings = importlib.import_module(ADDON + ".lighting.settings")
    volume = importlib.import_module(ADDON + ".lighting.volume")
    expected = {"product": (6, False, 4), "interior": (8, True, 8), "exterior": (8, True, 8)}
    for name, (shaders, sun, lit) in expected.items():
        scene = lookdev_scenes.build(name, str(tmp_path))
        materials = [m for m in bpy.data.materials if m.users]

        def principled():
            return sum(n.bl_idname == "ShaderNodeBsdfPrincipled" for m in materials for n in m.node_tree.nodes)
        assert principled() == shaders
        thermos = bpy.data.materials.get("Powder-coated teal")
        assert (thermos is not None and {"ShaderNodeNormalMap", "ShaderNodeTexImage"} <= {
            n.bl_idname for n in thermos.node_tree.nodes}) == (name == "product")  # the importer's graph
        assert bpy.ops.compensated_pbr.convert_materials(scope="ALL") == {"FINISHED"}
        assert principled() == shaders and sum(len(library.group_nodes(m)) for m in materials) == shaders  # a twin each
        found = {c.label: c.value for c in settings.choices(scene)}
        assert (found["world.sun_threshold"] > 0.0) == sun, name
        assert found["eevee.use_shadows"] and found["eevee.use_raytracing"]
        fit, why = volume.plan(scene, settings._renderable(scene))
        assert fit is not None and why.startswith(f"{lit} object(s) lit by other objects"), why
