"""Long work in steps (jobs.py): the furnace test, the lookdev comparison and Match Cycles
Lighting closed between any two steps (what Esc does in a window) leave the file, its scenes,
worlds, materials and settings exactly as they were and write nothing; run to the end, as
headless, they give what the operators gave before."""

import importlib
import math
import os

import bpy
import pytest

from conftest import ADDON
from test_furnace import user_scene, user_state  # noqa: F401 (a fixture)
from test_lighting import eevee_state, hdri_world
from test_lookdev import zoo  # noqa: F401 (a fixture)


@pytest.fixture(scope="module")
def jobs(addon):
    return importlib.import_module(ADDON + ".jobs")


def data_names():
    """Every data-block a job may make, by kind and name (but the Render Result, every render's)."""
    kinds = ("scenes", "objects", "meshes", "cameras", "lights", "materials", "worlds", "node_groups",
             "images", "actions")
    return {kind: sorted(block.name for block in getattr(bpy.data, kind) if block.name != "Render Result")
            for kind in kinds}


def close_after(job, steps):
    """Run ``steps`` of ``job`` and close it there; the (done, total, what) it stopped before."""
    for _ in range(steps):
        stopped = next(job)
    job.close()
    return stopped


def test_a_furnace_closed_at_any_step_leaves_the_file_and_the_previous_furnace(addon, jobs, user_scene, tmp_path):
    furnace_job = importlib.import_module(ADDON + ".scenes.furnace_job")
    previous, *_ = jobs.run(furnace_job.job(steps=2))
    before, names = user_state(), data_names()
    for steps, what in ((1, "building the scene"), (2, "rendering in Cycles")):
        job = furnace_job.job(steps=2, engines=["CYCLES"], cycles_samples=1, directory=str(tmp_path))
        assert close_after(job, steps) == (steps - 1, 2, what)
        assert user_state() == before and data_names() == names
        assert previous.name == furnace_job.SCENE_NAME
    assert not os.listdir(tmp_path)
    scene, _, keys, rows, paths = jobs.run(
        furnace_job.job(steps=2, engines=["CYCLES"], cycles_samples=1, directory=str(tmp_path)))
    furnaces = [s for s in bpy.data.scenes if s.get("cpbr_owner") == "furnace_scene"]
    assert furnaces == [scene] and scene.name == furnace_job.SCENE_NAME  # the previous one replaced once whole
    assert {(row["material"], row["mode"]) for row in rows} == set(keys) and os.path.isfile(paths["csv"])


@pytest.mark.endpoints
def test_a_comparison_closed_mid_way_writes_nothing_and_leaves_the_scene(addon, jobs, zoo, tmp_path, coarse_match):
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    library = importlib.import_module(ADDON + ".nodes.library")
    nodes = [n for m in bpy.data.materials for n in library.group_nodes(m)]
    nodes[0].inputs["Compensation"].default_value = 0.7
    hdri_world("forest")
    before, names, lighting = user_state(), data_names(), eevee_state(zoo)
    for steps, what in ((1, "matching Cycles' lighting"), (5, "rendering EEVEE uncompensated"),
                        (9, "baking the bounce volume")):  # in the ladder, its matched rung timed
        job = lookdev.comparison(zoo, str(tmp_path), 1, 2, with_uncompensated=True, match_lighting=True, ladder=True)
        assert close_after(job, steps)[2] == what
        assert user_state() == before and data_names() == names and eevee_state(zoo) == lighting
        assert [n.inputs["Compensation"].default_value for n in nodes] == pytest.approx([0.7, 1.0])
    assert not os.listdir(tmp_path)


@pytest.fixture
def city_scene(empty_file):
    scene = bpy.context.scene
    hdri_world("city")  # its sun a stand-in lamp after a match
    bpy.ops.mesh.primitive_plane_add(size=6)
    bpy.ops.mesh.primitive_uv_sphere_add(location=(0, 0, 1))  # lit by the floor: a bounce volume
    bpy.ops.object.camera_add(location=(0, -6, 1), rotation=(math.pi / 2, 0, 0))
    scene.camera = bpy.context.active_object
    return scene


def test_matching_closed_before_its_bake_puts_every_setting_back(addon, jobs, city_scene):
    settings = importlib.import_module(ADDON + ".lighting.settings")
    before, names = eevee_state(city_scene), data_names()
    for steps, what in ((2, "setting EEVEE up"), (3, "baking the bounce volume")):
        assert close_after(settings.matching(city_scene), steps)[2] == what
        assert eevee_state(city_scene) == before and data_names() == names
        assert not settings.is_matched(city_scene)


def test_operators_stop_on_a_job_s_refusal_with_its_message(addon, city_scene):
    settings = importlib.import_module(ADDON + ".lighting.settings")
    settings.match(city_scene, bounce=False)
    hdri_world("forest")
    matched = eevee_state(city_scene)
    with pytest.raises(RuntimeError, match="Nothing changed: the scene's lighting was matched with world 'city'"):
        bpy.ops.compensated_pbr.match_cycles_lighting(bounce=False)
    assert eevee_state(city_scene) == matched
