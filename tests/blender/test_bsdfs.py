"""Glossy, Metallic, Glass, Refraction and Sheen BSDFs convert as the Principled does (nodes/bsdfs.py): a twin
beside each with the lobes it amounts to, its inputs mirroring the node's (links, values, curves),
restored exactly; a node the group does not model is left for EEVEE to draw."""

import importlib

import bpy
import numpy as np
import pytest

from conftest import ADDON
from test_convert import added, snapshot

HAS_METALLIC = bpy.app.version >= (4, 3, 0)


@pytest.fixture
def nodes(addon, empty_file):
    return type("Nodes", (), {name: importlib.import_module(f"{ADDON}.nodes.{name}")
                              for name in ("convert", "twins", "bsdfs", "library", "lobes")})


def bsdf_material(name, bl_idname, inputs=None, **settings):
    """A material whose output is fed by one node of type ``bl_idname``."""
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    tree.nodes.remove(tree.nodes["Principled BSDF"])
    node = tree.nodes.new(bl_idname)
    node.location = (-200.0, 300.0)
    for key, value in settings.items():
        setattr(node, key, value)
    for key, value in (inputs or {}).items():
        node.inputs[key].default_value = value
    tree.links.new(node.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    return material, node


def twin_of(nodes, tree, node):
    return next(twin for bsdf, twin in nodes.twins.of(tree) if bsdf == node)


def carried(nodes, twin):
    return nodes.library.carried(twin.node_tree)


CASES = {
    "glossy": ("ShaderNodeBsdfGlossy", {"Color": (0.9, 0.6, 0.2, 1.0), "Roughness": 0.4}, {}, {"glossy"}),
    "anisotropic glossy": ("ShaderNodeBsdfGlossy", {"Anisotropy": -0.5}, {}, {"glossy", "anisotropic"}),
    "glass": ("ShaderNodeBsdfGlass", {"Color": (0.8, 0.3, 0.1, 1.0), "IOR": 1.6}, {}, {"transmission", "tinted glass"}),
    "sheen": ("ShaderNodeBsdfSheen", {"Color": (0.2, 0.5, 0.9, 1.0)}, {}, {"sheen"}),
    "refraction": ("ShaderNodeBsdfRefraction", {"Color": (0.9, 0.6, 0.2, 1.0), "IOR": 2.42}, {"distribution": "GGX"},
                   {"refraction"}),
    "refraction bubble": ("ShaderNodeBsdfRefraction", {"IOR": 0.8}, {"distribution": "GGX"}, {"refraction"}),
    "refraction, default": ("ShaderNodeBsdfRefraction", {"Color": (0.3, 0.8, 0.9, 1.0)}, {}, {"Beckmann refraction"}),
}
if HAS_METALLIC:
    CASES.update({
        "metallic F82": ("ShaderNodeBsdfMetallic", {"Edge Tint": (1.0, 1.0, 1.0, 1.0)}, {"fresnel_type": "F82"},
                         {"metal"}),
        "metallic tinted": ("ShaderNodeBsdfMetallic", {"Anisotropy": 0.3}, {"fresnel_type": "F82"},
                            {"metal", "edge tint", "anisotropic"}),
        "conductor": ("ShaderNodeBsdfMetallic", {}, {"fresnel_type": "PHYSICAL_CONDUCTOR"}, {"metal", "edge tint"}),
    })


@pytest.mark.parametrize("case", CASES)
def test_each_bsdf_gets_a_twin_of_its_lobes_and_restores_exactly(nodes, case):
    bl_idname, inputs, settings, lobes = CASES[case]
    material, node = bsdf_material(case, bl_idname, inputs, **settings)
    tree = material.node_tree
    before = snapshot(tree)
    report = nodes.convert.convert([material])
    assert report.converted == [case] and not report.skipped
    assert snapshot(tree, leave_out=added(tree)) == before
    twin = twin_of(nodes, tree, node)
    assert carried(nodes, twin) == lobes
    eevee = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial" and n.target == "EEVEE")
    assert eevee.inputs["Surface"].links[0].from_node == twin
    for source, target in nodes.bsdfs.renames(node).items():
        value = node.inputs[source].default_value
        assert tuple(twin.inputs[target].default_value)[:3] == pytest.approx(tuple(value)[:3]) \
            if hasattr(value, "__len__") else twin.inputs[target].default_value == pytest.approx(value)
    nodes.convert.restore([material])
    assert snapshot(tree) == before


def test_a_glossy_s_links_values_and_keyframes_reach_its_twin(nodes):
    material, glossy = bsdf_material("Keyed glossy", "ShaderNodeBsdfGlossy")
    tree = material.node_tree
    noise = tree.nodes.new("ShaderNodeTexNoise")
    tree.links.new(noise.outputs["Color"], glossy.inputs["Color"])
    glossy.inputs["Roughness"].default_value = 0.3
    glossy.inputs["Roughness"].keyframe_insert("default_value", frame=1)
    glossy.inputs["Roughness"].default_value = 0.9
    glossy.inputs["Roughness"].keyframe_insert("default_value", frame=10)
    nodes.convert.convert([material])
    twin = twin_of(nodes, tree, glossy)
    assert twin.inputs["Base Color"].links[0].from_socket == noise.outputs["Color"]
    animation = importlib.import_module(ADDON + ".nodes.animation")
    index = list(twin.inputs).index(twin.inputs["Roughness"])
    copies = [curve for curve in animation.curves(tree)
              if curve.data_path == f'nodes["{twin.name}"].inputs[{index}].default_value']
    keys = [tuple(key.co) for key in copies[0].keyframe_points]
    assert keys == [(1.0, pytest.approx(0.3)), (10.0, pytest.approx(0.9))]
    glossy.inputs["Anisotropy"].default_value = 0.6  # an edit: the twin gains the anisotropic lobe
    nodes.convert.sync([tree])
    assert carried(nodes, twin) == {"glossy", "anisotropic"}
    assert twin.inputs["Anisotropic"].default_value == pytest.approx(0.6)


def test_a_refraction_s_twin_follows_its_distribution(nodes):
    """Beckmann, the node's default, and GGX each have an A_r of their own (table blocks 3 Z + 1 + k
    and 2 Z + 2 + k): the twin's lobe and closure follow the node's distribution."""
    material, refraction = bsdf_material("Refraction", "ShaderNodeBsdfRefraction")
    tree = material.node_tree
    nodes.convert.convert([material])
    twin = twin_of(nodes, tree, refraction)
    closures = lambda: [n.distribution for n in twin.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfRefraction"]  # noqa: E731
    assert carried(nodes, twin) == {"Beckmann refraction"} and closures() == ["BECKMANN"]
    refraction.distribution = "GGX"
    nodes.convert.sync([tree])
    twin = twin_of(nodes, tree, refraction)
    assert carried(nodes, twin) == {"refraction"} and closures() == ["GGX"]


def test_a_node_the_group_does_not_model_is_left_to_eevee_and_the_rest_converts(nodes):
    material, beckmann = bsdf_material("Beckmann", "ShaderNodeBsdfGlossy", distribution="BECKMANN")
    tree = material.node_tree
    sheen = tree.nodes.new("ShaderNodeBsdfSheen")
    add = tree.nodes.new("ShaderNodeAddShader")
    tree.links.new(beckmann.outputs[0], add.inputs[0])
    tree.links.new(sheen.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    report = nodes.convert.convert([material])
    assert report.converted == ["Beckmann"]
    assert [bsdf.name for bsdf, _ in nodes.twins.of(tree)] == [sheen.name]
    copy = next(n for n in added(tree) if tree.nodes[n].bl_idname == "ShaderNodeAddShader")
    assert tree.nodes[copy].inputs[0].links[0].from_node == beckmann  # EEVEE draws it as before
    beckmann.distribution = "GGX"  # now the group models it: the path is made again with its twin
    nodes.convert.sync([tree])
    assert sorted(bsdf.name for bsdf, _ in nodes.twins.of(tree)) == sorted([beckmann.name, sheen.name])
    assert twin_of(nodes, tree, beckmann).inputs["Compensation"].default_value == 0.0


@pytest.mark.skipif(not HAS_METALLIC, reason="the Metallic BSDF is new in 4.3")
def test_a_physical_conductor_s_twin_holds_its_fitted_metal_and_follows_its_values(nodes):
    material, metal = bsdf_material("Conductor", "ShaderNodeBsdfMetallic", fresnel_type="PHYSICAL_CONDUCTOR")
    tree = material.node_tree
    nodes.convert.convert([material])
    twin = twin_of(nodes, tree, metal)
    conductor = importlib.import_module(ADDON + ".luts.conductor")
    gold = ((0.18299, 0.42108, 1.3734), (3.4242, 2.3459, 1.7704))
    metal.inputs["IOR"].default_value, metal.inputs["Extinction"].default_value = gold
    nodes.convert.sync([tree])
    F0, tint = conductor.f82_metal(*(tuple(v) for v in (metal.inputs["IOR"].default_value,
                                                       metal.inputs["Extinction"].default_value)))
    assert tuple(twin.inputs["Base Color"].default_value)[:3] == pytest.approx(F0, abs=1e-6)
    assert tuple(twin.inputs["Specular Tint"].default_value)[:3] == pytest.approx(tint, abs=1e-6)
    assert F0 == pytest.approx((0.943, 0.775, 0.380), abs=0.005)
    noise = tree.nodes.new("ShaderNodeTexNoise")  # n linked: a fit from values cannot follow it
    tree.links.new(noise.outputs["Color"], metal.inputs["IOR"])
    nodes.convert.sync([tree])
    assert nodes.twins.of(tree) == []
    assert "IOR linked" in nodes.bsdfs.why_not(tree, metal)


# The rows of the parity test, two roughness columns (tools/bsdf_parity.py measures every row of
# scenes/bsdf_coverage.py at four): worst channel of EEVEE / Cycles - 1 over each disc, EEVEE's
# floor divided out. The bounds hold the issue's targets with room for Cycles' noise at 64 samples
PARITY_ROWS = ("Glossy gold", "Glossy anisotropic", "Metallic F82 copper", "Conductor gold", "Glass tinted",
               "Glass white", "Sheen", "Refraction tinted", "Refraction Beckmann")
PARITY_ROUGHNESS = [0.5, 1.0]
BOUNDS = {"Glossy gold": 0.012, "Glossy anisotropic": 0.02, "Metallic F82 copper": 0.012,
          "Conductor gold": 0.012, "Glass white": 0.012, "Sheen": 0.015, "Refraction tinted": 0.03,
          "Refraction Beckmann": 0.02}
# On 4.2, 4.5 and 5.0 a rough white glass's twin reads +1.3% over Cycles at roughness 1 (5.3: within
# 0.6%; 5.1 and 5.2 not measured; +2.2-2.4% before Cycles' loss inside, luts/shading.GLASS_CYCLES_LOSS,
# was fitted per release), where EEVEE's own Glass BSDF reads -0.5%: the one sphere the never-further
# rule does not hold on (docs/user-guide.md, "Other BSDF nodes")
BEFORE_5_3 = bpy.app.version < (5, 3, 0)
if BEFORE_5_3:
    BOUNDS["Glass white"] = 0.016
NEVER_FURTHER_EXCEPT = {"Glass white"} if BEFORE_5_3 else set()


def rendered_rows(labels, roughness):
    """The BSDF coverage rows ``labels`` (those this Blender has) x ``roughness`` rendered in both
    engines, converted and rendered again: (rows, before, after, report, node, built-in), the
    last two the worst channel of each disc's error (the glasses against Cycles' solids), and
    the scene, which the caller removes."""
    coverage = importlib.import_module(ADDON + ".scenes.bsdf_coverage")
    measure = importlib.import_module(ADDON + ".scenes.measure")
    convert = importlib.import_module(ADDON + ".nodes.convert")
    rows = {label: spec for label, spec in coverage.available().items() if label in labels}
    scene, grid = coverage.build_scene(rows, roughness)
    keys = [(label, "ANY") for label in rows] + [("Lambert", "ANY")]
    materials = sorted({s.material for o in scene.objects for s in o.material_slots}, key=lambda m: m.name)
    before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, 64)
    report = convert.convert(materials)
    after = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, 64)
    solid = measure.solid_cycles(scene, grid, coverage.transmissive_rows(rows), 64, before.pixels["CYCLES"])
    node, builtin = measure.disc_errors(before, after, grid, cycles=solid)
    return (rows, before, after, report, np.abs(node).max(axis=-1), np.abs(builtin).max(axis=-1)), scene


@pytest.fixture(scope="module")
def parity(addon):
    bpy.ops.wm.read_homefile(use_empty=True)
    measured, scene = rendered_rows(PARITY_ROWS, PARITY_ROUGHNESS)
    yield measured
    importlib.import_module(ADDON + ".scenes.furnace").remove_scene(scene)


def test_every_bsdf_sphere_converts_and_cycles_renders_it_as_before(parity):
    rows, before, after, report, _, _ = parity
    assert not report.skipped and len(report.converted) == len(rows) * len(PARITY_ROUGHNESS)
    assert np.array_equal(after.pixels["CYCLES"], before.pixels["CYCLES"])


def test_eevee_lands_on_cycles_for_every_bsdf_and_never_further_than_before(parity):
    rows, _, _, _, node, builtin = parity
    for row, label in enumerate(rows):
        if label not in NEVER_FURTHER_EXCEPT:
            assert np.all(node[row] <= builtin[row] + 0.005), (label, node[row], builtin[row])
        if label in BOUNDS:
            assert node[row].max() <= BOUNDS[label], (label, node[row])
    tinted = list(rows).index("Glass tinted")  # measured 9.4% mean (128 samples); its reflections inside white: 12%
    assert node[tinted].mean() <= min(builtin[tinted].mean() / 5, 0.108), (node[tinted], builtin[tinted])


@pytest.mark.endpoints
def test_a_metallic_bsdf_under_a_thin_film_lands_on_cycles(addon):
    """The Metallic BSDF's film as the Principled's (luts/thin_film.metal_reflectance): the F82
    copper's n, k from its F0 and F82 as Cycles takes them; the Physical Conductor's from the
    fitted F0 and F82 (``bsdfs``), where Cycles uses the conductor's own (mirrors 3-5% apart in
    gold's blue). Measured (5.3.0, roughness 0.1 / 0.3 / 0.6): copper 1.0 / 0.6 / 2.6%, gold 1.7 /
    3.4 / 6.1%, where EEVEE's own node, bare, reads 18-19% and 10-12% off."""
    compat = importlib.import_module(ADDON + ".nodes.compat")
    if not compat.CYCLES_FILMS_METALS:
        pytest.skip("this Cycles renders a metal under a film bare (nodes/compat.py)")
    (rows, before, after, report, node, builtin), scene = rendered_rows(
        ("Metallic F82 filmed", "Conductor gold filmed"), [0.1, 0.3, 0.6])
    importlib.import_module(ADDON + ".scenes.furnace").remove_scene(scene)
    assert not report.skipped and np.array_equal(after.pixels["CYCLES"], before.pixels["CYCLES"])
    print(f"filmed Metallic BSDFs, worst channel per disc: ours {np.round(node, 4).tolist()}; "
          f"built-in {np.round(builtin, 4).tolist()}")
    assert node[0].max() <= 0.035 and node[1].max() <= 0.07 and np.all(node <= builtin / 2)
