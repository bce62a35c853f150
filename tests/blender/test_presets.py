"""Published material presets (scenes/presets.py: MaterialX's example library, OpenPBR, Standard
Surface, glTF PBR and Disney's principled BRDF, mapped onto the Principled BSDF), as authored
and 0.3 rougher, in the white furnace: every preset converts, Cycles renders each as before, and
EEVEE with the node is nearer Cycles than its built-in on average and on every sphere but the
one residue named below."""

import importlib

import numpy as np
import pytest

from conftest import ADDON


@pytest.fixture
def presets(addon):
    import bpy
    bpy.ops.wm.read_homefile(use_empty=True)
    return importlib.import_module(ADDON + ".scenes.presets")


def convert_scene(scene):
    convert = importlib.import_module(ADDON + ".nodes.convert")
    materials = {slot.material for obj in scene.objects for slot in obj.material_slots
                 if obj.type == "MESH" and not obj.name.startswith("Lambert")}
    return convert.convert(sorted(materials, key=lambda m: m.name))


def test_every_preset_converts_and_cycles_renders_it_as_before(presets):
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    scene, _ = presets.build_scene(lambert=False, cell_px=32)
    before = furnace.render(scene, "CYCLES", 4)
    report = convert_scene(scene)
    after = furnace.render(scene, "CYCLES", 4)
    furnace.remove_scene(scene)
    assert len(report.converted) == 2 * len(presets.PRESETS) >= 40 and not report.skipped
    assert np.array_equal(after, before)


# The one sphere pair where the node is further from Cycles than the built-in by more than 0.5%:
# the Standard Surface velvet's green (no base green, sheen tint 0.058: 0.0007 of the light),
# where EEVEE's deferred closure store reads a few 1e-4 under what it is given (test_features'
# deferred-store test); rendered forward (Blended) the node is the nearer (the next test).
RESIDUE = {"Standard Surface velvet"}


@pytest.mark.newest
def test_the_node_is_nearer_cycles_than_the_built_in_on_the_presets(presets):
    """Disc means, EEVEE's floor divided out; a glass against Cycles' solid sphere
    (``measure.solid_cycles``), as EEVEE's refraction closure draws it: there every glass within
    2.5% (5.3.0: 1.4% at most, the honey, a tinted glass, which read 58% off against this
    furnace's Cycles refracting once). Measured (5.3.0, 64-pixel spheres, Cycles 64, before the
    walk's albedo joined the node): the node 4.2% on average, the built-in 17%, which the
    subsurface presets (both engines 17-43% off then; at 100 pixels now the node 1-33%, the
    built-in 2-43%) and the thin films (the built-in ignores the film) dominate."""
    measure = importlib.import_module(ADDON + ".scenes.measure")
    scene, grid = presets.build_scene()
    keys = [(name, "ANY") for name in grid.rows]
    before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, 64)
    glasses = presets.transmissive()
    solid = measure.solid_cycles(scene, grid, glasses, 64, before.pixels["CYCLES"])
    convert_scene(scene)
    after = measure.render_all(scene, grid, keys, ("EEVEE",), 16, 64)
    importlib.import_module(ADDON + ".scenes.furnace").remove_scene(scene)
    signed_node, signed_builtin = measure.disc_errors(before, after, grid, cycles=solid)
    node, builtin = np.abs(signed_node).max(axis=-1), np.abs(signed_builtin).max(axis=-1)
    over = {name for name, ours, theirs in zip(presets.PRESETS, node, builtin) if (ours - theirs).max() > 0.005}
    print(f"presets, white world: node mean {np.mean(node):.4f}, built-in {np.mean(builtin):.4f}; further than the "
          f"built-in by more than 0.5%: {sorted(over)}")
    assert np.mean(node) <= 0.5 * np.mean(builtin)
    assert over <= RESIDUE
    assert node[glasses].max() <= 0.025


@pytest.mark.newest
def test_the_velvet_s_residue_is_eevee_s_deferred_store(presets):
    """Rendered forward (Blended: no closure store), the Standard Surface velvet's node lands
    nearer Cycles than the built-in, channel by channel (deferred: the node's green 35% under
    Cycles, the built-in's 13% over, 5.3.0)."""
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    measure = importlib.import_module(ADDON + ".scenes.measure")
    model, _, values = presets.PRESETS["Standard Surface velvet"]
    inputs = presets.available_inputs(presets.principled(model, values))
    rows = [("Velvet", lambda rougher: presets.material("Velvet", inputs, rougher)),
            furnace.LAMBERT_ROW]
    scene, grid = furnace.build_scene("Velvet", rows, presets.ROUGHER, cell_px=64)
    for obj in scene.objects:
        for slot in obj.material_slots:
            slot.material.surface_render_method = "BLENDED"
    keys = [("Velvet", "ANY"), ("Lambert", "ANY")]
    before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, 256)
    convert_scene(scene)
    after = measure.render_all(scene, grid, keys, ("EEVEE",), 16, 256)
    furnace.remove_scene(scene)
    node, builtin = (np.abs(e[0]) for e in measure.disc_errors(before, after, grid))
    for column, (ours, theirs) in enumerate(zip(node, builtin)):
        print(f"velvet, forward, column {column}: node {np.round(ours, 4)}, built-in {np.round(theirs, 4)}")
        assert ours.max() <= theirs.max()


def turned_world(name, degrees):
    """One of Blender's studio-light HDRIs (test_lighting's) turned about the vertical by ``degrees``."""
    import math

    from test_lighting import hdri_world
    world = hdri_world(name)
    tree = world.node_tree
    mapping = tree.nodes.new("ShaderNodeMapping")
    mapping.inputs["Rotation"].default_value[2] = math.radians(degrees)
    tree.links.new(tree.nodes.new("ShaderNodeTexCoord").outputs["Generated"], mapping.inputs["Vector"])
    tree.links.new(mapping.outputs["Vector"], tree.nodes["Environment Texture"].inputs["Vector"])
    return world


@pytest.mark.newest
def test_a_translucent_pearl_reads_cycles_from_its_lit_side_and_the_other(presets):
    """Much of the OpenPBR pearl's light crosses the sphere (radius 0.3-0.5 on it), which Cycles
    carries from where it entered; the node draws it as a diffuse facing away, lit from the far
    side. Under forest.exr as seen and turned half round, over each disc, as authored and 0.3
    rougher: the node within 7.5% in both views (measured 5.3.0: 6.1% / 5.2%; drawn where it
    leaves, as EEVEE's closure lights it, 18.1% as seen), the built-in 13.1% / 25.6% off."""
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    measure = importlib.import_module(ADDON + ".scenes.measure")
    name = "OpenPBR pearl"
    model, _, values = presets.PRESETS[name]
    inputs = presets.available_inputs(presets.principled(model, values))
    rows = [(name, lambda rougher: presets.material(name, inputs, rougher))]
    for degrees in (0, 180):
        scene, grid = furnace.build_scene("Pearl", rows, presets.ROUGHER, cell_px=64, world=turned_world("forest", degrees))
        keys = [(name, "ANY")]
        before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, 128)
        convert_scene(scene)
        after = measure.render_all(scene, grid, keys, ("EEVEE",), 16, 128)
        node, builtin = (np.abs(e[0]).max() for e in measure.disc_errors(
            before, after, grid, lambert=False, cycles=before.pixels["CYCLES"]))
        furnace.remove_scene(scene)
        print(f"pearl under forest.exr turned {degrees} deg: ours {node:.4f}, built-in {builtin:.4f}")
        assert node <= 0.075 and builtin >= 0.10, degrees
