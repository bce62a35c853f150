"""The furnace-scene operator: what it builds, what it leaves alone, what it writes."""

import csv
import importlib
import json
import os

import bpy
import numpy as np
import pytest

from conftest import ADDON
from test_convert import snapshot, textured_material


def user_state():
    """What the operator must not change: scenes, their objects, worlds, render settings."""
    state = {}
    for scene in bpy.data.scenes:
        state[scene.name] = (sorted(o.name for o in scene.objects), scene.world and scene.world.name,
                             scene.render.engine, scene.render.resolution_x, scene.eevee.taa_render_samples,
                             scene.cycles.samples, scene.view_settings.view_transform)
    return state


@pytest.fixture
def user_scene(empty_file):
    scene = bpy.context.scene
    scene.render.resolution_x = 777
    scene.cycles.samples = 33
    scene.world = bpy.data.worlds.new("User world")
    material = textured_material("User material")
    bpy.ops.mesh.primitive_uv_sphere_add()
    bpy.context.active_object.data.materials.append(material)
    return scene, material


def test_furnace_scene_is_new_and_leaves_user_scenes_alone(addon, user_scene):
    scene, material = user_scene
    before, tree_before = user_state(), snapshot(material.node_tree)
    for _ in range(2):  # a second run replaces its own scene, never a user's
        assert bpy.ops.compensated_pbr.furnace_scene(steps=3) == {"FINISHED"}
    furnace_scenes = [s for s in bpy.data.scenes if s.get("cpbr_owner") == "furnace_scene"]
    assert len(furnace_scenes) == 1
    assert {k: v for k, v in user_state().items() if k != furnace_scenes[0].name} == before
    assert snapshot(material.node_tree) == tree_before
    furnace = furnace_scenes[0]
    assert furnace.world.node_tree.nodes["Background"].inputs["Color"].default_value[:3] == (1.0, 1.0, 1.0)
    spheres = [o for o in furnace.objects if o.type == "MESH"]
    assert len(spheres) == 7 * 3 * 3
    assert not any(o.visible_glossy or o.visible_diffuse or o.visible_shadow for o in spheres)
    assert not [o for o in furnace.objects if o.type == "LIGHT"]


def test_only_the_needed_effects(addon):
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    scene = bpy.data.scenes.new("probe")
    furnace.configure(scene, "EEVEE", 4)
    assert not scene.eevee.use_shadows and not scene.eevee.use_raytracing
    assert not scene.render.use_motion_blur and not scene.render.use_compositing
    assert scene.view_settings.view_transform == "Standard"
    furnace.configure(scene, "CYCLES", 16)
    cycles = scene.cycles
    assert (cycles.device, cycles.max_bounces, cycles.use_denoising, cycles.use_adaptive_sampling) == \
        ("CPU", 1, False, False)
    bpy.data.scenes.remove(scene)


@pytest.mark.endpoints
def test_selected_materials_are_measured_on_copies_and_written(addon, user_scene, tmp_path):
    scene, material = user_scene
    tree_before = snapshot(material.node_tree)
    result = bpy.ops.compensated_pbr.furnace_scene(source="SELECTED", steps=2, world="GREY",
                                                   render="EEVEE", directory=str(tmp_path))
    assert result == {"FINISHED"}
    assert snapshot(material.node_tree) == tree_before and material.users == 1
    with open(tmp_path / "furnace.csv") as f:
        rows = list(csv.DictReader(f))
    report = importlib.import_module(ADDON + ".scenes.report")
    assert tuple(rows[0].keys()) == report.FIELDS
    assert len(rows) == 3 * 2 * 2  # modes x bands x roughness, EEVEE only
    assert {r["mode"] for r in rows} == {"GGX", "MULTI_GGX", "NODE"}
    data = json.loads((tmp_path / "furnace.json").read_text())
    assert data["meta"]["world"] == 0.5 and len(data["spheres"]) == len(rows)
    assert os.path.getsize(tmp_path / "furnace.png") > 1000
    readout = json.loads(bpy.data.scenes["Compensated PBR Furnace"]["cpbr_readout"])
    assert readout["engine"] == "EEVEE"


def test_selected_without_materials_is_refused(addon, empty_file):
    bpy.ops.mesh.primitive_cube_add()
    with pytest.raises(RuntimeError, match="No selected object has a material"):
        bpy.ops.compensated_pbr.furnace_scene(source="SELECTED")
    assert len(bpy.data.scenes) == 1


def test_readout_equals_the_pixels_it_summarizes(addon):
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    readout = importlib.import_module(ADDON + ".scenes.readout")
    grid = furnace.Grid(["a", "b"], [0.0, 0.5, 1.0], 64, labelled=True)
    rng = np.random.default_rng(3)
    pixels = rng.random((grid.height, grid.width, 4)).astype(np.float32)
    means = readout.sphere_means(pixels, grid)
    masks = readout.band_masks(grid.cell_px, grid.radius_px)
    for band, mask in masks.items():
        assert mask.sum() > 50
        for r in range(2):
            for c in range(3):
                y, x = grid.top + r * 64, grid.left + c * 64
                expected = pixels[y:y + 64, x:x + 64, :3][mask].mean(axis=0)
                assert np.array_equal(means[band][r, c], expected)
        nov = readout.nov_map(grid.cell_px, grid.radius_px)[mask]
        low, high = readout.BANDS[band]
        assert nov.min() >= low and nov.max() <= high


def test_furnace_in_the_scenes_own_world_uses_it_as_it_is(addon, user_scene):
    scene, material = user_scene
    world = scene.world
    world["marker"] = 1
    assert bpy.ops.compensated_pbr.furnace_scene(steps=2, world="SCENE") == {"FINISHED"}
    assert bpy.data.scenes["Compensated PBR Furnace"].world == world
    assert bpy.ops.compensated_pbr.furnace_scene(steps=2) == {"FINISHED"}  # replaces the first
    assert bpy.data.worlds.get("User world") == world and world["marker"] == 1
    assert scene.world == world


def test_selected_materials_the_converter_refuses_are_left_out(addon, user_scene):
    scene, material = user_scene
    glass = material.copy()
    glass.name = "Glass"
    tree = glass.node_tree
    tree.nodes.remove(tree.nodes["Principled BSDF"])  # nothing the converter converts (a Beckmann Glossy BSDF)
    glossy = tree.nodes.new("ShaderNodeBsdfGlossy")
    glossy.distribution = "BECKMANN"
    tree.links.new(glossy.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    bpy.context.active_object.data.materials.append(glass)
    bpy.ops.compensated_pbr.furnace_scene(source="SELECTED", steps=2)
    furnace = bpy.data.scenes["Compensated PBR Furnace"]
    labels = {o.data.body for o in furnace.objects if o.type == "FONT"}
    assert "User material | Compensated PBR" in labels
    assert not any(label.startswith("Glass") for label in labels)


@pytest.mark.endpoints
def test_readout_errors_and_flags_follow_their_expected_values(addon, empty_file, tmp_path):
    report = importlib.import_module(ADDON + ".scenes.report")
    assert bpy.ops.compensated_pbr.furnace_scene(steps=2, render="BOTH", cycles_samples=16,
                                                 directory=str(tmp_path)) == {"FINISHED"}
    rows = json.loads((tmp_path / "furnace.json").read_text())["spheres"]
    assert len(rows) == 7 * 3 * 2 * 2 * 2  # presets x modes x engines x bands x roughness
    cycles_multi = {(r["material"], r["band"], r["roughness"]): r for r in rows
                    if r["engine"] == "CYCLES" and r["mode"] == "MULTI_GGX"}
    for row in rows:
        if row["material"] in ("White metal", "White dielectric"):
            expected = [1.0, 1.0, 1.0]  # the world's value
        else:
            reference = cycles_multi[row["material"], row["band"], row["roughness"]]
            expected = [reference[c] for c in "RGB"]
        assert [row[f"expected_{c}"] for c in "RGB"] == pytest.approx(expected, abs=1e-5)
        errors = [row[c] / row[f"expected_{c}"] - 1.0 for c in "RGB"]
        rounding = 1e-5 / min(expected) + 1e-5  # the CSV/JSON keep 5 decimals of each value
        assert [row[f"error_{c}"] for c in "RGB"] == pytest.approx(errors, abs=rounding)
        worst = max(abs(row[f"error_{c}"]) for c in "RGB")
        assert row["flagged"] == (worst > report.TOLERANCE)
    plain = [r for r in rows if r["material"] == "White metal" and r["mode"] == "GGX" and r["roughness"] == 1.0]
    assert all(r["flagged"] for r in plain)  # plain GGX loses 30-70% at roughness 1
    node = [r for r in rows if r["material"] == "Gold" and r["mode"] == "NODE" and r["engine"] == "EEVEE"]
    assert not any(r["flagged"] for r in node)
    readout = json.loads(bpy.data.scenes["Compensated PBR Furnace"]["cpbr_readout"])
    worst = {(m, mode): e for m, mode, e in readout["worst"]}
    assert worst["White metal", "GGX"] > 0.3 and worst["Gold", "NODE"] < report.TOLERANCE
