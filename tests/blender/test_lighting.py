"""Match Cycles lighting: the world's light read and analysed, EEVEE's settings chosen from it
with their reasons, Cycles' settings untouched, bad worlds refused with nothing changed."""

import importlib
import math
import os
import re

import bpy
import numpy as np
import pytest

from conftest import ADDON
from test_convert import snapshot

FOLDER = bpy.utils.system_resource("DATAFILES", path="studiolights/world")


@pytest.fixture
def lighting(addon, empty_file):
    return importlib.import_module(ADDON + ".lighting.settings")


@pytest.fixture(scope="module")
def world_light(addon):
    return importlib.import_module(ADDON + ".lighting.analysis")


def hdri_world(name, path=None):
    world = bpy.data.worlds.new(name)
    if world.node_tree is None:
        world.use_nodes = True
    tree = world.node_tree
    texture = tree.nodes.new("ShaderNodeTexEnvironment")
    texture.image = bpy.data.images.load(path or os.path.join(FOLDER, f"{name}.exr"), check_existing=True)
    tree.links.new(texture.outputs["Color"], tree.nodes["Background"].inputs["Color"])
    bpy.context.scene.world = world
    return world


def image_world(name, pixels):
    """A world of an equirectangular image made of ``pixels`` (H, W, 4), generated in memory."""
    height, width = pixels.shape[:2]
    image = bpy.data.images.new(name, width, height, float_buffer=True, alpha=True)
    image.pixels.foreach_set(np.ascontiguousarray(pixels[::-1], dtype=np.float32).ravel())
    world = hdri_world("Made", os.path.join(FOLDER, "city.exr"))
    world.node_tree.nodes["Environment Texture"].image = image
    return world


def eevee_state(scene):
    """Every setting EEVEE and Cycles read that the operator might touch (the world's, the
    scene's, the lamps'), and Cycles' own."""
    world = {} if scene.world is None else settings_of(scene.world)
    lamps = {light.name: settings_of(light) for light in bpy.data.lights}
    return world, settings_of(scene.eevee), lamps, cycles_state(scene)


def settings_of(struct):
    """Every writable single-valued setting of ``struct`` (but use_nodes, deprecated in 5.x)."""
    return {p.identifier: getattr(struct, p.identifier) for p in struct.bl_rna.properties
            if not p.is_readonly and p.type in {"BOOLEAN", "INT", "FLOAT", "ENUM"} and not getattr(p, "is_array", False)
            and p.identifier != "use_nodes"}


def cycles_state(scene):
    settings = [scene.cycles] + ([scene.world.cycles] if scene.world is not None else [])
    state = [settings_of(s) for s in settings]
    if scene.world is not None and scene.world.node_tree is not None:
        state.append(snapshot(scene.world.node_tree))
    return state


def exr_pixels(name):
    """The shipped HDRI as its file holds it (OpenEXR), the same in every Blender version."""
    import OpenEXR
    with OpenEXR.File(os.path.join(FOLDER, f"{name}.exr")) as file:
        return np.asarray(next(iter(file.channels().values())).pixels, dtype=np.float64)


@pytest.mark.parametrize("name, angle, share", [("city", 4.39, 0.223), ("forest", 18.61, 0.164)])
def test_a_compact_sun_is_found_with_its_size_and_share(world_light, name, angle, share):
    # the figures are 5.3.0's files; Blender 4.2 ships other pixels (city 4.2 deg, forest 14.7 deg)
    light = world_light.analyse(exr_pixels(name))
    assert light.sun is not None and light.sun.threshold == 10.0
    degrees = math.degrees(light.sun.angle)
    assert light.reason == f"{degrees:.1f} deg above 10, {100 * light.sun.share:.0f}% of the world's energy"
    if bpy.app.version >= (5, 3, 0):
        assert degrees == pytest.approx(angle, abs=0.02) and light.sun.share == pytest.approx(share, abs=0.002)
    else:
        assert degrees == pytest.approx(angle, rel=0.25) and light.sun.share == pytest.approx(share, rel=0.25)


def test_a_spread_bright_region_is_not_extracted(world_light):
    directions, _ = world_light.pixel_geometry(256, 512)
    band = np.where((np.abs(directions[..., 2] - 0.5) < 0.05)[..., None], 40.0, 0.5)  # a bright ring round the sky
    light = world_light.analyse(np.repeat(band, 3, axis=-1))
    assert light.sun is None and light.lamps == []
    assert light.reason == "no compact bright region holds 1% or more of the world's energy"


def unit(*vector):
    return np.array(vector) / np.linalg.norm(vector)


def discs_world(world_light, discs, shape=(256, 512), floor=0.5):
    """An equirectangular world of ``floor`` with bright discs [(direction, radius deg, radiance)]."""
    directions, _ = world_light.pixel_geometry(*shape)
    radiance = np.full(shape, floor)
    for direction, radius, value in discs:
        radiance = np.where(directions @ direction > np.cos(np.radians(radius)), value, radiance)
    return np.repeat(radiance[..., None], 3, axis=-1)


def test_several_separate_bright_regions_stand_in_as_lamps_each_its_own_excess(world_light):
    """Three discs, the third across the image's left and right edges (-X): one lamp each, at
    the lowest lamp threshold, with the light above it; nine alike are more lamps than EEVEE is
    given."""
    discs = [(unit(0.3, 0.4, 0.866), 4.0, 2000.0), (unit(-0.5, 0.2, 0.3), 6.0, 800.0), (unit(-1.0, 0.0, 0.2), 3.0, 3000.0)]
    radiance = discs_world(world_light, discs)
    light = world_light.analyse(radiance)
    assert light.sun is None and len(light.lamps) == 3
    assert [lamp.threshold for lamp in light.lamps] == [1.0] * 3
    assert [lamp.share for lamp in light.lamps] == sorted((lamp.share for lamp in light.lamps), reverse=True)
    directions, dw = world_light.pixel_geometry(*radiance.shape[:2])
    for direction, radius, value in discs:
        lamp = max(light.lamps, key=lambda lamp: lamp.direction @ direction)
        inside = directions @ direction > np.cos(np.radians(radius))
        assert lamp.direction @ direction == pytest.approx(1.0, abs=1e-5)
        assert math.degrees(lamp.angle) == pytest.approx(2.0 * radius, rel=0.03)
        assert lamp.irradiance == pytest.approx([((value - 1.0) * dw[inside]).sum()] * 3, rel=1e-9)
    widths = ", ".join(f"{math.degrees(lamp.angle):.1f}" for lamp in light.lamps)
    share = sum(lamp.share for lamp in light.lamps)
    assert light.reason == f"3 separate bright regions above 1 ({widths} deg), {100 * share:.0f}% of the world's energy"
    nine = [(unit(np.cos(a), np.sin(a), 0.2), 4.0, 2000.0) for a in np.linspace(0.0, 2.0 * np.pi, 9, endpoint=False)]
    crowded = world_light.analyse(discs_world(world_light, nine))
    assert crowded.sun is None and crowded.lamps == []


def test_a_low_key_studio_s_softboxes_are_lamps_though_no_pixel_passes_eevee_s_threshold(world_light):
    """Two softboxes of 8 over a dark studio: no pixel above EEVEE's sun threshold (10), but the
    lamps' thresholds start at 1, and each softbox stands in as a lamp."""
    radiance = discs_world(world_light, [(unit(0.3, 0.4, 0.866), 10.0, 8.0), (unit(-0.5, 0.2, 0.3), 10.0, 8.0)],
                           floor=0.05)
    light = world_light.analyse(radiance)
    assert light.sun is None and len(light.lamps) == 2
    assert light.reason.startswith("2 separate bright regions above "), light.reason


def test_regions_too_small_for_a_lamp_stay_in_eevee_s_world(world_light):
    """Fifty single bright pixels (each under 1% of the world's energy, 32% together) beside two
    discs: the discs stand in as lamps, and the lamps' regions (where EEVEE's world is cut down
    to the threshold) hold the discs and none of the pixels, whose light EEVEE's world keeps."""
    radiance = discs_world(world_light, [(unit(0.3, 0.4, 0.866), 4.0, 2000.0), (unit(-0.5, 0.2, 0.3), 6.0, 800.0)])
    rows, columns = np.arange(50) * 7 % 170 + 45, np.arange(50) * 37 % 512
    radiance[rows, columns] = 5000.0
    light = world_light.analyse(radiance)
    assert len(light.lamps) == 2 and light.reason.startswith("2 separate bright regions above 1 (8.0, 12.1 deg)")
    discs = radiance[..., 0] > 1.0
    discs[rows, columns] = False
    assert light.lamp_regions.shape == discs.shape and np.array_equal(light.lamp_regions, discs)


def test_a_night_street_s_lit_windows_are_more_lamps_than_four(world_light):
    """night.exr: more than four regions above any threshold with real light, and some of its
    light in smaller ones; the lamps hold what the model finds closest."""
    light = world_light.analyse(exr_pixels("night"))
    assert light.sun is None and 4 < len(light.lamps) <= world_light.MAX_LAMPS
    if bpy.app.version >= (5, 3, 0):  # 5.3.0: 6 above 1 (5.9, 7.0, 2.3, 1.9, 1.6, 1.5 deg), 40%
        assert light.lamps[0].threshold == 1.0 and len(light.lamps) == 6
        assert sum(lamp.share for lamp in light.lamps) == pytest.approx(0.40, abs=0.01)


def test_regions_are_connected_across_the_image_s_left_and_right_edges(world_light):
    mask = np.zeros((5, 8), dtype=bool)
    mask[1, [0, 7]] = True  # one region across the seam
    mask[2, 6] = True  # diagonal to (1, 7): the same region
    mask[4, 3:5] = True  # another
    labels = world_light.regions(mask)
    assert labels[1, 0] == labels[1, 7] == labels[2, 6] != labels[4, 3] == labels[4, 4]
    assert (labels[~mask] == -1).all() and len(np.unique(labels[mask])) == 2


def test_a_studio_s_softboxes_are_four_lamps(world_light):
    light = world_light.analyse(exr_pixels("studio"))
    assert light.sun is None and len(light.lamps) == 4
    # 5.3.0: above 1, 14.1 / 11.9 / 5.3 / 6.4 deg, 93% of the world's energy (35.4, 32.2, 17.5, 8.3%);
    # Blender 4.2 ships other pixels (4.2.23: 14.1 / 11.9 / 6.4 / 5.3 deg, 85%)
    share = sum(lamp.share for lamp in light.lamps)
    assert share > (0.9 if bpy.app.version >= (5, 3, 0) else 0.8)


def test_uniform_black_and_nan_worlds(world_light):
    uniform = world_light.analyse(np.full((64, 128, 3), 0.8))
    assert uniform.sun is None and uniform.reason == "no pixel above 1 (brightest 0.8)"
    assert uniform.energy == pytest.approx(0.8 * 4 * np.pi, rel=1e-9)  # the solid angles sum to 4 pi
    with pytest.raises(ValueError, match="the world is black"):
        world_light.analyse(np.zeros((64, 128, 3)))
    broken = np.full((64, 128, 3), 0.5)
    broken[3, 4, 1] = np.nan
    with pytest.raises(ValueError, match="1 NaN or infinite values"):
        world_light.analyse(broken)


def test_one_bright_disc_is_extracted_at_its_own_size(world_light):
    directions, _ = world_light.pixel_geometry(512, 1024)
    sun = np.array([0.3, 0.4, np.sqrt(0.75)])
    radiance = np.where((directions @ sun > np.cos(np.radians(1.5)))[..., None], 5000.0, 0.5)
    light = world_light.analyse(np.repeat(radiance, 3, axis=-1))
    assert light.sun is not None and math.degrees(light.sun.angle) == pytest.approx(3.0, abs=0.15)
    assert light.sun.direction @ sun == pytest.approx(1.0, abs=1e-4)


def test_lambert_radiance_and_its_first_harmonics(world_light):
    """A uniform world: both give its radiance; a world linear in direction, L = 1 + 0.5 z: its
    harmonics hold it all, so both give 1 + z / 3 (the cosine lobe's average of 0.5 z); a small
    bright disc: the harmonics spread it, and EEVEE's de-ringing takes the negative light below
    out of them (tools/diffuse_world_light.py measures EEVEE against all three)."""
    normals = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.6, 0.0, 0.8]])
    uniform = np.full((128, 256, 3), 0.8)
    assert world_light.lambert_radiance(uniform, normals) == pytest.approx(0.8, rel=1e-3)
    assert world_light.lambert_radiance_l1(uniform, normals) == pytest.approx(0.8, rel=1e-6)
    directions, _ = world_light.pixel_geometry(128, 256)
    linear = np.repeat(1.0 + 0.5 * directions[..., 2:], 3, axis=-1)
    expected = (1.0 + normals[:, 2] / 3.0)[:, None]
    assert np.abs(world_light.lambert_radiance(linear, normals) - expected).max() <= 2e-3
    assert np.abs(world_light.lambert_radiance_l1(linear, normals) - expected).max() <= 1e-4
    disc = np.where((directions @ np.array([0.0, 0.0, 1.0]) > np.cos(np.radians(10.0)))[..., None], 100.0, 0.0)
    disc = np.repeat(disc, 3, axis=-1)
    exact, l1 = world_light.lambert_radiance(disc, normals), world_light.lambert_radiance_l1(disc, normals)
    assert exact[1] == pytest.approx(0.0, abs=1e-9) and l1[1, 0] < -0.1 * exact[0, 0]  # L1 rings negative
    # EEVEE's de-ringing scales that disc's L1 by about 1 / 3 (that of a bright direction along an
    # axis): in that limit the light below is 1 / 12 of the exact light above, no longer negative,
    # and the light above drops from 3 / 4 of the exact ((1 + 2) / 4) to 5 / 12 ((1 + 2 / 3) / 4)
    assert world_light.dering_factor(*world_light.harmonics_l1(disc)) == pytest.approx(1.0 / 3.0, rel=0.02)
    deringed = world_light.lambert_radiance_l1(disc, normals, dering=True)
    assert l1[0, 0] == pytest.approx(0.75 * exact[0, 0], rel=0.02)
    assert deringed[0, 0] == pytest.approx(5.0 / 12.0 * exact[0, 0], rel=0.02)
    assert deringed[1, 0] == pytest.approx(exact[0, 0] / 12.0, rel=0.05)
    assert world_light.dering_factor(*world_light.harmonics_l1(linear)) == 1.0  # positive as it is
    probe, sun = world_light.probe_and_sun(disc, 10.0)
    assert probe.max() == pytest.approx(10.0) and np.allclose(probe + sun, disc)


def test_match_sets_eevee_from_the_world_and_leaves_cycles(lighting):
    scene = bpy.context.scene
    world = hdri_world("city")
    bpy.ops.mesh.primitive_uv_sphere_add()  # one object: it casts shadows, nothing else to see
    cycles = cycles_state(scene)
    radiance, source = lighting.world_radiance(world)
    sun = importlib.import_module(ADDON + ".lighting.analysis").analyse(radiance).sun
    rows = {label: (old, new, why) for label, old, new, why in lighting.match(scene)}
    assert source == "image 'city.exr'" and rows["world.sun_threshold"][1] == sun.threshold
    assert rows["world.sun_threshold"][2].startswith("sun extracted: ")
    assert rows["world.sun_threshold"][2].endswith(" of the world's energy (image 'city.exr')")
    assert world.sun_angle == pytest.approx(sun.angle) and math.degrees(sun.angle) == pytest.approx(4.3, abs=0.2)
    assert world.use_sun_shadow and rows["world.use_sun_shadow"][2] == "1 object(s) cast shadows"
    assert world.probe_resolution == "2048"
    assert scene.eevee.clamp_surface_indirect == 0.0
    assert scene.eevee.use_shadows  # a caster and the extracted sun
    assert not scene.eevee.use_raytracing  # nothing else for it to reflect
    assert cycles_state(scene) == cycles
    again = lighting.match(scene)
    assert all(old == new for _, old, new, _ in again), "a second run changes nothing"


def test_a_rendered_world_is_laid_out_as_an_environment_texture_reads_its_image(lighting, world_light):
    """courtyard.exr through a Mix (so the world is rendered, not read): the panorama lands on
    the image itself, not turned or mirrored (it was turned a quarter before: the integrals of
    tools/diffuse_world_light.py over a Sky Texture read 87% off Cycles)."""
    world = hdri_world("courtyard")
    read, how = lighting.world_radiance(world)
    assert how.startswith("image")
    tree = world.node_tree
    background = tree.nodes["Background"]
    mix = tree.nodes.new("ShaderNodeMix")
    mix.data_type = "RGBA"
    mix.inputs["Factor"].default_value = 0.0
    tree.links.new(background.inputs["Color"].links[0].from_socket, mix.inputs["A"])
    tree.links.new(next(o for o in mix.outputs if o.enabled and o.type == "RGBA"), background.inputs["Color"])
    rendered, how = lighting.world_radiance(world)
    assert how == "rendered by Cycles"
    read = world_light.block_mean(read, read.shape[1] // rendered.shape[1])
    luminance = np.array([0.2126, 0.7152, 0.0722])
    error = np.abs(rendered @ luminance - read @ luminance) / (read @ luminance + 0.05)
    turned = np.abs(np.roll(rendered, rendered.shape[1] // 4, axis=1) @ luminance - read @ luminance) / (read @ luminance + 0.05)
    mirrored = np.abs(rendered[:, ::-1] @ luminance - read @ luminance) / (read @ luminance + 0.05)
    print(f"rendered against read: median {np.median(error):.4f}, turned {np.median(turned):.4f}, mirrored {np.median(mirrored):.4f}")
    assert np.median(error) <= 0.05 and np.median(turned) >= 0.2 and np.median(mirrored) >= 0.2


@pytest.mark.parametrize("camera", ["none", "sun behind", "sun ahead"])
def test_a_procedural_sky_is_rendered_then_its_sun_disc_extracted_unless_the_camera_faces_it(lighting, camera):
    """Its sun (0.55 deg) extracted at 10 with the Sky Texture's own Sun Size and the probe at
    2048, where EEVEE's default 1024 leaves the sun 17% dim; all left as it is when the camera
    looks towards the sun, where EEVEE's highlights of a sun are too bright already."""
    scene = bpy.context.scene
    world = bpy.data.worlds.new("Sky")
    if world.node_tree is None:
        world.use_nodes = True
    sky = world.node_tree.nodes.new("ShaderNodeTexSky")
    kinds = [i.identifier for i in sky.bl_rna.properties["sky_type"].enum_items]
    sky.sky_type = "MULTIPLE_SCATTERING" if "MULTIPLE_SCATTERING" in kinds else "NISHITA"
    sky.sun_elevation = math.radians(20.0)  # sun_rotation 0: towards +Y
    world.node_tree.links.new(sky.outputs["Color"], world.node_tree.nodes["Background"].inputs["Color"])
    scene.world = world
    if camera != "none":
        obj = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
        obj.rotation_euler = (math.pi / 2, 0.0, 0.0 if camera == "sun ahead" else math.pi)  # looking along +Y / -Y
        scene.collection.objects.link(obj)
        scene.camera = obj
    scenes, objects = len(bpy.data.scenes), len(bpy.data.objects)
    before = (world.sun_threshold, world.sun_angle, world.probe_resolution, scene.eevee.clamp_surface_indirect)
    rows = {label: (old, new, why) for label, old, new, why in lighting.match(scene)}
    assert (len(bpy.data.scenes), len(bpy.data.objects)) == (scenes, objects)  # the bake scene is gone
    if camera == "sun ahead":
        assert (world.sun_threshold, world.sun_angle, world.probe_resolution, scene.eevee.clamp_surface_indirect) == before
        assert set(rows) == {"world.sun_threshold", "eevee.use_shadows", "eevee.use_raytracing", "world lamps",
                             "bounce volume"}
        assert re.fullmatch(re.escape(lighting.SKY_AHEAD) + r" \(the sun 2\d deg off the camera's view; "
                            r"\d\.\d deg above \d+, \d+% of the world's energy, rendered by Cycles\)",
                            rows["world.sun_threshold"][2]), rows["world.sun_threshold"][2]
        return
    assert (world.sun_threshold, world.probe_resolution, scene.eevee.clamp_surface_indirect) == (10.0, "2048", 0.0)
    assert world.sun_angle == pytest.approx(sky.sun_size)
    assert rows["world.sun_threshold"][2].startswith("sun extracted: the Sky Texture's sun disc above 10, its glow "
                                                     "with it (the world's bright region: ")
    assert rows["world.sun_angle"][2] == "the Sky Texture's Sun Size"
    again = lighting.match(scene)
    assert all(old == new for _, old, new, _ in again), "a second run changes nothing"


@pytest.mark.parametrize("case", ["no world", "no output", "no image", "missing file", "black", "nan"])
def test_bad_worlds_are_refused_and_nothing_changes(lighting, case, tmp_path):
    scene = bpy.context.scene
    if case == "no world":
        scene.world = None
        expected = "the scene has no world"
    elif case == "no output":
        world = hdri_world("city")
        world.node_tree.nodes.remove(world.node_tree.nodes["World Output"])
        expected = "world 'city' has no World Output with a surface"
    elif case == "no image":
        hdri_world("city").node_tree.nodes["Environment Texture"].image = None
        expected = "world 'city': its Environment Texture has no image"
    elif case == "missing file":
        path = str(tmp_path / "gone.exr")
        with open(os.path.join(FOLDER, "city.exr"), "rb") as source, open(path, "wb") as copy:
            copy.write(source.read())
        hdri_world("gone", path)
        os.remove(path)
        bpy.data.images["gone.exr"].reload()
        expected = f"world 'gone': image file '{path}' is missing"
    elif case == "black":
        image_world("Black", np.zeros((32, 64, 4)))
        expected = "world 'Made' (image 'Black'): the world is black: it gives no light"
    else:
        pixels = np.full((32, 64, 4), 0.5)
        pixels[1, 2, 0] = np.nan
        image_world("Broken", pixels)
        expected = "world 'Made' (image 'Broken'): the world image has 1 NaN or infinite values"
    before = eevee_state(scene)
    with pytest.raises(lighting.LightingError) as error:
        lighting.match(scene)
    assert str(error.value) == expected
    assert eevee_state(scene) == before
    refusal = "The scene has no world to match EEVEE's lighting to" if case == "no world" \
        else "Nothing changed: " + expected  # without a world the operator is greyed out, saying why
    with pytest.raises(RuntimeError, match=re.escape(refusal)):
        bpy.ops.compensated_pbr.match_cycles_lighting()
    assert eevee_state(scene) == before


def test_a_uniform_world_extracts_nothing_and_keeps_the_probe(lighting):
    scene = bpy.context.scene
    world = image_world("Grey", np.full((32, 64, 4), 0.5))
    probe = world.probe_resolution
    rows = {label: (new, why) for label, _, new, why in lighting.match(scene)}
    assert rows["world.sun_threshold"] == (0.0, "sun not extracted: no pixel above 1 (brightest 0.5) (image 'Grey')")
    assert "world.probe_resolution" not in rows and world.probe_resolution == probe  # nothing to resolve: no dearer


def small_grid(world, capsys):
    """lighting_parity's grid, small: gold, white and red dielectric at roughness 0.2 / 0.6 / 1,
    Cycles 128 samples, EEVEE 16; prints its figures."""
    import lighting_parity
    result = lighting_parity.study(world, 128, 16, presets=["Gold", "White dielectric", "Red dielectric"],
                                   roughness=[0.2, 0.6, 1.0])
    default, matched = result["default NODE"], result["matched NODE"]
    with capsys.disabled():
        print(f"\n{world}, small grid: defaults mean {default['mean']:.4f} max {default['max']:.4f}; "
              f"matched mean {matched['mean']:.4f} max {matched['max']:.4f}; "
              f"built-in matched mean {result['matched MULTI_GGX']['mean']:.4f}")
    return result


@pytest.mark.newest
def test_matched_lighting_moves_eevee_towards_cycles_under_city(addon, capsys):
    """A small grid under Blender's city.exr (roughness 0 left out: at this size a mirror's
    sun spot is aliased, docs/accuracy.md): the node with matched lighting against Cycles."""
    result = small_grid("city", capsys)
    default, matched = result["default NODE"], result["matched NODE"]
    assert result["cycles_unchanged"] == 0.0  # Cycles pixel for pixel the same
    assert matched["mean"] < default["mean"] and matched["max"] < default["max"]
    assert matched["mean"] < result["matched MULTI_GGX"]["mean"]
    # measured, defaults -> matched (built-in matched): 5.3.0 1.08% / 4.04% -> 0.61% / 3.47% (2.03%);
    # 4.2.23, whose city.exr holds other pixels, 2.14% / 4.44% -> 1.41% / 3.85% (3.00%); 4.5.15
    # 2.01% / 4.07% -> 1.85% / 3.90% (3.32%); 5.0.1 1.99% / 4.05% -> 1.83% / 3.88% (3.30%)
    assert matched["mean"] <= (0.008 if bpy.app.version >= (5, 3, 0) else 0.02) and matched["max"] <= 0.04


@pytest.mark.newest
def test_a_studio_s_softboxes_as_lamps_bring_eevee_to_cycles(addon, capsys):
    """The same small grid under studio.exr, whose four softboxes EEVEE's one sun cannot hold:
    with a lamp standing in for each, the node lands within a few percent of Cycles, where
    lighting them through the probe alone left it about 9% off."""
    result = small_grid("studio", capsys)
    matched = result["matched NODE"]
    assert result["cycles_unchanged"] == 0.0
    assert any(label == "world lamps" and new.startswith("4 sun lamps") for label, _, new, _ in result["changes"])
    assert matched["mean"] < result["matched MULTI_GGX"]["mean"]
    # measured, defaults -> matched (built-in matched): 5.3.0 25.4% / 35.0% -> 2.23% / 6.57% (3.41%);
    # without the lamps (the probe alone) about 9% (docs/accuracy.md, 128-pixel spheres: 9.15%)
    assert matched["mean"] <= 0.04 and matched["max"] <= 0.1


def cycles_render(scene):
    pixels = importlib.import_module(ADDON + ".pixels")
    scene.render.engine, scene.cycles.samples, scene.cycles.seed = "CYCLES", 2, 0
    scene.render.resolution_x = scene.render.resolution_y = 24
    return pixels.render_pixels(scene)


def eevee_render(scene):
    """One EEVEE sample at 48 x 48, top row first."""
    pixels = importlib.import_module(ADDON + ".pixels")
    compat = importlib.import_module(ADDON + ".nodes.compat")
    scene.render.engine, scene.eevee.taa_render_samples = compat.EEVEE_ENGINE, 1
    scene.render.resolution_x = scene.render.resolution_y = 48
    return pixels.render_pixels(scene)


def luminance(rgba):
    return rgba[..., :3] @ np.array([0.2126, 0.7152, 0.0722])


def test_restore_puts_every_matched_setting_back_and_cycles_never_moves(lighting):
    scene = bpy.context.scene
    world = hdri_world("city")
    bpy.ops.mesh.primitive_uv_sphere_add()
    bpy.ops.object.light_add(type="AREA", location=(2, -2, 3))  # its shadow jittered by the match
    bpy.ops.object.camera_add(location=(0, -4, 0), rotation=(math.pi / 2, 0, 0))
    scene.camera = bpy.context.active_object
    world.sun_angle, scene.eevee.clamp_surface_indirect = 0.2, 3.0  # the user's own, not the defaults
    cycles = cycles_render(scene)
    bpy.ops.ed.undo_push(message="built")
    before = eevee_state(scene)
    assert bpy.ops.compensated_pbr.match_cycles_lighting() == {"FINISHED"}
    matched = eevee_state(scene)
    assert matched != before and bpy.ops.compensated_pbr.restore_lighting.poll()
    record = scene[identity().MATCHED_LIGHTING]
    assert bpy.ops.compensated_pbr.match_cycles_lighting() == {"CANCELLED"}  # again: nothing changes,
    assert eevee_state(scene) == matched and scene[identity().MATCHED_LIGHTING] == record  # nor the record
    world.sun_angle = 0.5  # the user edits a matched setting, and matching again sets it back:
    assert bpy.ops.compensated_pbr.match_cycles_lighting() == {"FINISHED"}  # the record still holds 0.2
    assert eevee_state(scene) == matched
    assert np.array_equal(cycles_render(scene), cycles)
    bpy.ops.ed.undo_push(message="matched")
    assert bpy.ops.compensated_pbr.restore_lighting() == {"FINISHED"}
    assert eevee_state(scene) == before and identity().MATCHED_LIGHTING not in scene
    assert not bpy.ops.compensated_pbr.restore_lighting.poll()  # nothing left to restore
    assert np.array_equal(cycles_render(scene), cycles)
    bpy.ops.ed.undo_push(message="restored")
    bpy.ops.ed.undo()
    assert eevee_state(bpy.context.scene) == matched  # the restore is undone


def identity():
    return importlib.import_module(ADDON + ".nodes.identity")


def lamp(kind, name, **settings):
    bpy.ops.object.light_add(type=kind, location=(1, -2, 3))
    light = bpy.context.active_object.data
    light.name = name
    for key, value in settings.items():
        setattr(light, key, value)
    return light


def test_lamps_with_a_size_get_jittered_shadows_where_objects_cast_them_and_restore_puts_them_back(lighting):
    scene = bpy.context.scene
    world = hdri_world("city")  # its sun extracted 4.4 deg wide
    bpy.ops.mesh.primitive_uv_sphere_add()
    caster = bpy.context.active_object
    soft = [lamp("AREA", "Key.001", size=1.0), lamp("SPOT", 'Spot "rim"', shadow_soft_size=0.2),
            lamp("SUN", "Wide sun", angle=math.radians(5.0))]
    hard = [lamp("POINT", "Hard point", shadow_soft_size=0.0), lamp("SUN", "Narrow sun", angle=math.radians(1.0)),
            lamp("AREA", "No shadow", size=2.0, use_shadow=False)]
    bpy.ops.object.light_add(type="AREA")
    bpy.context.active_object.data = soft[0]  # a second lamp of the same light: one setting
    rows = {label: (old, new, why) for label, old, new, why in lighting.match(scene, bounce=False)}
    jittered = {label: row for label, row in rows.items() if label.endswith("jitter")}
    assert jittered == {
        'lights["Key.001"].use_shadow_jitter': (False, True, "an area lamp 1 m wide: unjittered, EEVEE draws "
                                                             "its shadow too light"),
        'lights["Spot \\"rim\\""].use_shadow_jitter': (False, True, "a spot lamp of radius 0.2 m: unjittered, "
                                                                      "EEVEE draws its shadow too light"),
        'lights["Wide sun"].use_shadow_jitter': (False, True, "a sun lamp 5.0 deg wide: unjittered, EEVEE draws "
                                                              "its shadow too light"),
        "world.use_sun_shadow_jitter": (False, True, jittered["world.use_sun_shadow_jitter"][2])}
    assert re.fullmatch(r"the extracted sun is 4\.[2-4] deg wide: unjittered, EEVEE draws its shadow too light",
                        jittered["world.use_sun_shadow_jitter"][2])  # city.exr's pixels differ in 4.2
    assert all(light.use_shadow_jitter for light in soft) and not any(light.use_shadow_jitter for light in hard)
    assert world.use_sun_shadow_jitter
    bpy.data.lights.remove(soft[2])  # deleted after the match: nothing of it to put back
    restored = {label for label, _, _ in lighting.restore(scene)}
    assert {'lights["Key.001"].use_shadow_jitter', "world.use_sun_shadow_jitter"} <= restored
    assert not any("Wide sun" in label for label in restored)
    assert not soft[0].use_shadow_jitter and not soft[1].use_shadow_jitter and not world.use_sun_shadow_jitter
    caster.visible_shadow = False  # nothing casts a shadow: nothing to jitter
    assert not any(label.endswith("jitter") for label, *_ in lighting.match(scene, bounce=False))


@pytest.mark.endpoints
def test_the_jittered_shadow_of_an_area_lamp_lands_on_cycles_where_eevee_s_default_is_too_light(lighting):
    """A sphere on a floor under a 2 m area lamp, in a world too dim to count, direct light only
    in both engines (Cycles at 0 bounces, EEVEE without ray tracing): EEVEE's shadow before and
    after Match Cycles Lighting against Cycles, per 8 x 8 block."""
    lookdev = importlib.import_module(ADDON + ".scenes.lookdev")
    scene = bpy.context.scene
    image_world("Dim", np.full((32, 64, 4), 1e-4))
    bpy.ops.mesh.primitive_plane_add(size=8.0)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5, location=(0.0, 0.0, 0.5))
    bpy.ops.object.shade_smooth()
    lamp("AREA", "Key", size=2.0, energy=300.0)
    key = bpy.context.active_object
    key.location, key.rotation_euler = (-2.0, -2.0, 3.0), (math.radians(40.0), 0.0, math.radians(-45.0))
    bpy.ops.object.camera_add(location=(0.0, -6.0, 3.0), rotation=(math.radians(62.0), 0.0, 0.0))
    scene.camera = bpy.context.active_object
    scene.render.resolution_x, scene.render.resolution_y = 160, 96
    scene.cycles.max_bounces = 0
    reference, _ = lookdev.render_engine(scene, "CYCLES", 64)
    drawn = np.ones(reference.shape[:2], dtype=bool)
    scene.eevee.use_raytracing = False
    before = lookdev.block_statistics(lookdev.render_engine(scene, "EEVEE", 16)[0], reference, drawn)
    lighting.match(scene, bounce=False)
    assert bpy.data.lights["Key"].use_shadow_jitter
    scene.eevee.use_raytracing = False  # matched on for the floor's reflections: direct light only here
    after = lookdev.block_statistics(lookdev.render_engine(scene, "EEVEE", 16)[0], reference, drawn)
    print(f"unjittered {before}, jittered {after}")
    # measured: unjittered 101% (+99.7%: the umbra, near black in Cycles, lit), jittered 2.1% on 5.3.0;
    # 4.2.23 92% (+78%) and 8.1% (-7.7%)
    assert before["block_signed"] > 0.3 and after["block_mean"] < (0.05 if bpy.app.version >= (5, 3, 0) else 0.1)


def test_a_world_of_separate_bright_regions_gets_a_lamp_for_each_that_cycles_never_sees(lighting, world_light):
    """studio.exr over a sphere on a floor: its softboxes as sun lamps with shadows, EEVEE's own
    World Output keeping their regions (a packed mask image) up to the threshold; Cycles pixel for
    pixel as before, after a second match and after Restore Lighting, which takes every lamp, node
    and the image away."""
    lamps = importlib.import_module(ADDON + ".lighting.lamps")
    scene = bpy.context.scene
    world = hdri_world("studio")
    bpy.ops.mesh.primitive_plane_add(size=6.0)
    bpy.ops.mesh.primitive_uv_sphere_add(location=(0.0, 0.0, 1.0))
    bpy.ops.object.camera_add(location=(0, -5, 1.5), rotation=(math.radians(80.0), 0, 0))
    scene.camera = bpy.context.active_object
    cycles, before = cycles_render(scene), eevee_state(scene)
    found = world_light.analyse(lighting.world_radiance(world)[0])
    regions = found.lamps
    rows = {label: (old, new, why) for label, old, new, why in lighting.match(scene, bounce=False)}
    added = sorted((o for o in scene.objects if o.type == "LIGHT"), key=lambda o: o.name)
    assert [o.name for o in added] == [f"{lamps.NAME} {k}" for k in range(1, len(regions) + 1)] and len(added) == 4
    for lamp, region in zip(added, regions):
        light = lamp.data
        assert light.type == "SUN" and light.use_shadow and light.angle == pytest.approx(region.angle)
        assert light.use_shadow_jitter == (math.degrees(region.angle) >= lighting.SOFT_SUN_DEG)
        assert np.multiply(light.color, light.energy) == pytest.approx(region.irradiance, rel=1e-5)
        assert -np.array(lamp.rotation_euler.to_matrix().col[2]) @ region.direction == pytest.approx(-1.0, abs=1e-5)
    assert world.sun_threshold == 0.0 and rows["world lamps"][1] == "4 sun lamps (" + ", ".join(
        f"{math.degrees(r.angle):.1f}" for r in regions) + " deg)"
    outputs = [n for n in world.node_tree.nodes if n.bl_idname == "ShaderNodeOutputWorld"]
    assert sorted(n.target for n in outputs) == ["CYCLES", "EEVEE"]  # each engine its own
    image = bpy.data.images[lamps.REGIONS]
    stored = np.empty(len(image.pixels), dtype=np.float32)
    image.pixels.foreach_get(stored)
    assert image.packed_file is not None and tuple(image.size) == (1024, 512)
    assert np.array_equal(stored.reshape(512, 1024, 4)[::-1, :, 0] > 0.5, found.lamp_regions)
    assert scene.eevee.use_shadows
    assert np.array_equal(cycles_render(scene), cycles)
    matched = eevee_state(scene)
    lighting.match(scene, bounce=False)  # again: the same lamps, not more
    assert eevee_state(scene) == matched and len([o for o in scene.objects if o.type == "LIGHT"]) == 4
    assert [i.name for i in bpy.data.images if i.name.startswith(lamps.REGIONS)] == [lamps.REGIONS]
    restored = {label for label, _, _ in lighting.restore(scene)}
    assert "world lamps" in restored and not any(o.type == "LIGHT" for o in scene.objects)
    assert lamps.REGIONS not in bpy.data.images
    assert eevee_state(scene) == before and len(bpy.data.lights) == 0  # the world's nodes too (cycles_state)
    assert np.array_equal(cycles_render(scene), cycles)


def test_eevee_s_world_beside_the_lamps_keeps_the_light_they_do_not_hold(lighting, world_light):
    """Two discs stand in as lamps, fifty bright pixels (32% of the world's energy) do not: with
    the lamps hidden, a white diffuse sphere in EEVEE is lit by EEVEE's world as the model of it
    says when the world keeps those pixels (``world_less_lamps``: the regions' mask lined up with
    the world's image), not as when it loses them."""
    radiance = discs_world(world_light, [(unit(0.3, -0.6, 0.5), 6.0, 2000.0), (unit(-0.5, -0.4, 0.3), 8.0, 800.0)])
    radiance[np.arange(50) * 7 % 170 + 45, np.arange(50) * 37 % 512] = 5000.0
    image_world("Specks", np.concatenate([radiance, np.ones(radiance.shape[:2] + (1,))], axis=-1))
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_uv_sphere_add(segments=64, ring_count=32)
    bpy.ops.object.shade_smooth()
    bpy.context.active_object.data.materials.append(importlib.import_module(ADDON + ".scenes.furnace").white_lambert())
    bpy.ops.object.camera_add(location=(0, -4, 0), rotation=(math.pi / 2, 0, 0))
    scene.camera = bpy.context.active_object
    scene.camera.data.type, scene.camera.data.ortho_scale = "ORTHO", 2.4
    light = world_light.analyse(radiance)
    lighting.match(scene, bounce=False)
    stand_ins = [o for o in scene.objects if o.type == "LIGHT"]
    assert len(stand_ins) == len(light.lamps) == 2
    for lamp in stand_ins:
        lamp.hide_render = True
    rendered = eevee_render(scene)
    # the disc's normals, pixel by pixel (48 pixels over 2.4 m: the unit sphere's radius is 20 pixels)
    x, z = np.meshgrid((np.arange(48) + 0.5 - 24) / 20, (24 - np.arange(48) - 0.5) / 20)
    inside = x * x + z * z < 0.8
    normals = np.stack([x[inside], -np.sqrt(1 - x[inside] ** 2 - z[inside] ** 2), z[inside]], axis=-1)
    threshold = light.lamps[0].threshold
    kept = world_light.world_less_lamps(radiance, threshold, light.lamp_regions)
    lost, _ = world_light.probe_and_sun(radiance, threshold)
    eevee = rendered[..., :3][inside].mean()
    expected, without = (world_light.lambert_radiance_l1(w, normals, dering=True).mean() for w in (kept, lost))
    whole = world_light.lambert_radiance_l1(radiance, normals, dering=True).mean()
    # 5.3.0: EEVEE 3.33, the model 2.81 with the pixels kept (EEVEE's probe of single 5000 pixels
    # 19% brighter), 0.51 with them lost, 18.6 with the world whole (the mask not lined up)
    assert abs(eevee / expected - 1.0) < 0.25 and eevee > 3.0 * without and eevee < 0.5 * whole


def test_a_mapped_world_image_gets_its_lamps_where_the_world_shows_its_regions(lighting, world_light):
    """studio.exr turned 90 deg about Z by a Mapping node: the world is read as it shows it (Cycles'
    panorama), so each lamp stands where its softbox is seen, the unmapped image's direction turned
    by -90 deg; Cycles renders as before."""
    directions = [lamp.direction for lamp in world_light.analyse(exr_pixels("studio")).lamps]
    world = hdri_world("studio")
    tree = world.node_tree
    mapping = tree.nodes.new("ShaderNodeMapping")
    mapping.inputs["Rotation"].default_value[2] = math.radians(90.0)
    tree.links.new(tree.nodes.new("ShaderNodeTexCoord").outputs["Generated"], mapping.inputs["Vector"])
    tree.links.new(mapping.outputs["Vector"], tree.nodes["Environment Texture"].inputs["Vector"])
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_uv_sphere_add()
    bpy.ops.object.camera_add(location=(0, -4, 0), rotation=(math.pi / 2, 0, 0))
    scene.camera = bpy.context.active_object
    cycles = cycles_render(scene)
    rows = {label: (old, new, why) for label, old, new, why in lighting.match(scene, bounce=False)}
    assert rows["world lamps"][1].startswith("4 sun lamps") and "rendered by Cycles" in rows["world.sun_threshold"][2]
    turn = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # -90 deg about Z
    for lamp in (o for o in scene.objects if o.type == "LIGHT"):
        towards = np.array(lamp.rotation_euler.to_matrix().col[2])  # a sun lamp shines along its -Z
        assert max(towards @ (turn @ d) for d in directions) > 0.999  # 5.3.0: each within 0.03 deg
    assert np.array_equal(cycles_render(scene), cycles)


def test_restore_and_a_new_match_refuse_when_the_world_changed_and_change_nothing(lighting):
    scene = bpy.context.scene
    city = hdri_world("city")
    bpy.ops.mesh.primitive_uv_sphere_add()
    lighting.match(scene)
    hdri_world("forest")  # the user swaps the world: matching it now would lose city's record
    before = eevee_state(scene)
    with pytest.raises(lighting.LightingError, match="matched with world 'city': restore it first"):
        lighting.match(scene)
    assert eevee_state(scene) == before
    bpy.data.worlds.remove(city)
    record = scene[identity().MATCHED_LIGHTING]
    with pytest.raises(RuntimeError, match="Nothing changed: world 'city', whose settings were matched, is no longer in the file"):
        bpy.ops.compensated_pbr.restore_lighting()
    assert scene[identity().MATCHED_LIGHTING] == record and eevee_state(scene) == before


@pytest.fixture
def bounds(addon):
    return importlib.import_module(ADDON + ".lighting.bounds")


def box(bounds, name, centre, half, rotation_z=0.0):
    c, s = math.cos(rotation_z), math.sin(rotation_z)
    matrix = [[c, -s, 0, centre[0]], [s, c, 0, centre[1]], [0, 0, 1, centre[2]], [0, 0, 0, 1]]
    return bounds.Box(name, matrix, [-h for h in half], half)


def test_objects_lit_by_others_and_the_volume_that_holds_them(bounds):
    floor = box(bounds, "Floor", (0, 0, 0), (20, 20, 0))
    sphere = box(bounds, "Sphere", (0, 0, 1), (1, 1, 1))
    lit = {b.name: share for b, share in bounds.lit_by_others([sphere, floor])}
    assert lit.keys() == {"Sphere", "Floor"} and abs(lit["Sphere"] - 0.5) < 0.03  # the floor fills half its view
    fit = bounds.volume_fit([b for b, _ in bounds.lit_by_others([sphere, floor])])
    spacing = 2.0 / bounds.PROBES_PER_OBJECT  # a quarter of the sphere
    # one spacing beyond the sphere on every side but the floor's: the volume stops at the floor
    assert np.allclose(fit.centre, (0, 0, 1 + spacing / 2)) and np.allclose(fit.half, (1 + spacing, 1 + spacing, 1 + spacing / 2))
    assert fit.resolution == (7, 7, 6)
    far = box(bounds, "Far", (10, 0, 5), (1, 1, 1))  # four metres of gap: 3% of its view
    assert bounds.lit_by_others([far, box(bounds, "Other", (14, 0, 5), (1, 1, 1))]) == []
    # a box turned 45 degrees: a ray just past its unturned corner still meets it
    turned = box(bounds, "Turned", (0, 0, 0), (1, 1, 1), rotation_z=math.pi / 4)
    rays = np.array([[0.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
    assert turned.hit(np.array([1.3, -5.0, 0.0]), rays[:1]).tolist() == [True]
    assert box(bounds, "Square", (0, 0, 0), (1, 1, 1)).hit(np.array([1.3, -5.0, 0.0]), rays[:1]).tolist() == [False]
    assert turned.hit(np.array([1.5, -5.0, 0.0]), rays[:1]).tolist() == [False]


def test_the_bake_s_surfels_follow_the_probe_spacing_within_a_budget_and_thin_out_where_eevee_cannot_allocate_them(
        lighting, monkeypatch):
    """SURFELS_PER_SPACING surfels per probe spacing (EEVEE counts them per unit of the volume's
    own space), fewer where SURFEL_BUDGET spread over the surfaces in the bake's reach is fewer,
    never under EEVEE's default; halved until the bake fits in what the GPU can allocate, any
    other error raised. The light this buys is measured by `./dev measure room`."""
    volume = importlib.import_module(ADDON + ".lighting.volume")
    bounds = importlib.import_module(ADDON + ".lighting.bounds")
    room = bounds.Fit((0.0, 0.0, 1.4), (2.95, 2.45, 1.8), (21, 18, 13))  # the interior's: probes 0.288 apart
    assert room.spacing == pytest.approx(4.9 / 17) and volume.surfel_density(room, 0.0) == 62  # 6 / 0.288 * 2.95
    assert volume.surfel_density(room, 400.0) == 47  # sqrt(100 000 / 400 m^2) = 15.8 per metre
    assert volume.surfel_density(room, 1e6) == 20  # EEVEE's default
    assert volume.surfel_density(bounds.Fit((0, 0, 1), (1.5, 1.5, 1.25), (7, 7, 6)), 0.0) == 20  # 18: the default
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(0.0, 0.0, 0.0))
    near = bpy.context.active_object
    near.scale = (2.0, 2.0, 2.0)  # 16 m^2
    bpy.ops.mesh.primitive_plane_add(size=2.0, location=(30.0, 0.0, 0.0))  # 27 m past the box: out of reach
    far = bpy.context.active_object
    assert volume.surface_area([near, far], room, 20.0) == pytest.approx(16.0)
    assert volume.surface_area([near, far], room, 30.0) == pytest.approx(20.0)
    tried = []

    def bake(scene, probe, sun=None):  # the GPU's limit, as EEVEE reports it, above 25
        tried.append(probe.data.surfel_density)
        if probe.data.surfel_density > 25:
            raise RuntimeError('Error: Cannot allocate enough video memory to bake "OBProbe" (246 / 128 MBytes).')
        return 1.0
    monkeypatch.setattr(volume, "bake", bake)
    probe = bpy.data.objects.new("Probe", bpy.data.lightprobes.new("Probe", "VOLUME"))
    assert volume.refit(bpy.context.scene, probe, room, []) == 1.0 and tried == [62, 31, 20]
    assert probe.data.surfel_density == 20 and tuple(probe.scale) == pytest.approx(room.half)

    def failing(scene, probe, sun=None):
        raise RuntimeError("Error: something else")
    monkeypatch.setattr(volume, "bake", failing)
    with pytest.raises(RuntimeError, match="something else"):
        volume.refit(bpy.context.scene, probe, room, [])


@pytest.mark.endpoints
def test_match_bakes_a_bounce_volume_for_objects_on_a_floor_and_restore_removes_it(lighting, coarse_match):
    """The volume only when asked and where objects light one another, fitted, baked, listed with
    its reason; a second match leaves it; restore removes it and its data; Cycles never moves."""
    volume = importlib.import_module(ADDON + ".lighting.volume")
    scene = bpy.context.scene
    hdri_world("city")
    bpy.ops.mesh.primitive_uv_sphere_add(location=(0, 0, 1))
    bpy.ops.mesh.primitive_plane_add(size=40)
    bpy.ops.object.camera_add(location=(0, -6, 1.5), rotation=(1.5, 0, 0))
    scene.camera = bpy.context.active_object
    active = scene.view_layers[0].objects.active
    cycles = cycles_render(scene)
    assert bpy.ops.compensated_pbr.match_cycles_lighting(bounce=False) == {"FINISHED"}
    assert not bpy.data.lightprobes  # not asked for
    rows = {label: (old, new, why) for label, old, new, why in lighting.match(scene)}
    old, new, why = rows["bounce volume"]
    assert old == "none" and new == "7 x 7 x 6 probes over 3 x 3 x 2.5"
    assert re.fullmatch(r"2 object\(s\) lit by other objects \(share of their view: Plane 50%, Sphere 4\d%\), whose "
                        r"light from them EEVEE has only through a baked probe volume; baked at 4 samples, surfel "
                        r"resolution 20, in \d+ s, "
                        r"the extracted sun lighting the bake as a lamp \(EEVEE's bake leaves it out\)", why)
    probes = [o for o in scene.objects if o.type == "LIGHT_PROBE"]
    assert [o.name for o in probes] == [volume.NAME] and probes[0].data.capture_world
    assert scene.view_layers[0].objects.active == active  # the user's active object back after the bake
    assert not bpy.data.lights  # the bake's sun lamp gone with the bake
    sun_bounced = eevee_render(scene)
    volume.bake(scene, probes[0])  # as EEVEE bakes by itself: city's extracted sun bounces off nothing
    under_sphere = (slice(30, 36), slice(21, 34))  # its lower half, which sees the floor
    gain = luminance(sun_bounced[under_sphere]).sum() / luminance(eevee_render(scene)[under_sphere]).sum()
    assert gain > 1.08  # measured 1.15 (5.3.0)
    again = lighting.match(scene)[-1]
    assert again[1] == again[2] == new and len(bpy.data.lightprobes) == 1  # a second match leaves it
    assert np.array_equal(cycles_render(scene), cycles)
    scene.objects["Sphere"].location.x = 3.0  # the sphere moved: the same volume refitted, baked again
    cycles = cycles_render(scene)
    moved = lighting.match(scene)[-1]
    assert moved[1] == new and moved[2] != new and len(bpy.data.lightprobes) == 1
    assert re.search(r"; baked at 4 samples, surfel resolution 20, in \d+ s", moved[3])
    assert scene.objects[volume.NAME].location.x == pytest.approx(3.0)
    restored = lighting.restore(scene)
    assert ("bounce volume", moved[2], "none") in restored
    assert not bpy.data.lightprobes and volume.NAME not in bpy.data.objects
    assert np.array_equal(cycles_render(scene), cycles)
    bpy.data.objects.remove(scene.objects["Plane"])  # a sphere alone: no volume
    rows = {label: (old, new, why) for label, old, new, why in lighting.match(scene)}
    assert rows["bounce volume"] == ("none", "none", "no object is lit by other objects (none fills 10% of another's view)")
