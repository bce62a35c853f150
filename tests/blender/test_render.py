"""Renders: what EEVEE applies, numpy predictions, the white furnace, parity with Cycles.

One furnace grid (Cycles at 64 samples) serves every test here. Rows: each material as
the Compensated PBR node, Principled Multiscatter GGX and Principled GGX; a last row of
white Lambertian spheres reads what EEVEE's world lighting delivers (its "floor").
"""

import importlib

import bpy
import numpy as np
import pytest

from conftest import ADDON

ROUGHNESS = [0.0, 0.25, 0.5, 0.75, 1.0]
BAND_NOV = {"centre": 0.985, "ring": 0.6}  # middle of each readout band
GOLD = {"Base Color": (1.0, 0.766, 0.336, 1.0), "Metallic": 1.0}
COPPER = {"Base Color": (0.955, 0.638, 0.538, 1.0), "Metallic": 1.0}
RED = {"Base Color": (0.8, 0.05, 0.05, 1.0), "Metallic": 0.0}
GREY = {"Base Color": (0.5, 0.5, 0.5, 1.0), "Metallic": 0.0}
WHITE = {"Base Color": (1.0, 1.0, 1.0, 1.0), "Metallic": 0.0}

pytestmark = pytest.mark.endpoints  # every test here renders


def tilted_normal(tree, principled):
    """Normal = normalize(geometry normal + (0.15, 0, 0)): a linked Normal input."""
    geometry = tree.nodes.new("ShaderNodeNewGeometry")
    add = tree.nodes.new("ShaderNodeVectorMath")
    add.inputs[1].default_value = (0.15, 0.0, 0.0)
    normalize = tree.nodes.new("ShaderNodeVectorMath")
    normalize.operation = "NORMALIZE"
    tree.links.new(geometry.outputs["Normal"], add.inputs[0])
    tree.links.new(add.outputs[0], normalize.inputs[0])
    tree.links.new(normalize.outputs[0], principled.inputs["Normal"])


# Against Cycles' Multiscatter GGX, every input the node models. Each bound sits just above
# the case's measured max per-channel error over both bands and all roughness (Blender 5.3 and
# 4.2, Cycles 64 samples; docs/parity.md; what remains is EEVEE's, see docs/accuracy.md).
PARITY = {  # name: (Principled inputs, what else the material has, bound)
    "Gold": (GOLD, None, 0.025),
    "Copper": (COPPER, None, 0.025),
    "White metal": ({"Base Color": (1.0, 1.0, 1.0, 1.0), "Metallic": 1.0}, None, 0.02),
    "White dielectric": (WHITE, None, 0.02),
    "Grey dielectric": (GREY, None, 0.025),
    "Red dielectric": (RED, None, 0.035),
    "Coated red": (dict(RED, **{"Coat Weight": 1.0, "Coat Roughness": 0.1}), None, 0.03),  # 4.2: 2.8%
    "Grey, IOR 1.33": (dict(GREY, IOR=1.33), None, 0.025),
    "Red, specular level 0.2": (dict(RED, **{"Specular IOR Level": 0.2}), None, 0.045),  # 4.5: 4.2%
    "White, blue specular tint": (dict(WHITE, **{"Specular Tint": (0.3, 0.6, 1.0, 1.0)}), None, 0.02),
    "Grey, emissive": (dict(GREY, **{"Emission Color": (0.3, 0.2, 0.1, 1.0), "Emission Strength": 1.0}),
                       None, 0.02),
    "Gold, alpha 0.5": (dict(GOLD, Alpha=0.5), None, 0.01),  # EEVEE's Blended render method
    "Coated copper, linked normal": (dict(COPPER, **{"Coat Weight": 0.5, "Coat Roughness": 0.2}),
                                     tilted_normal, 0.025),
    "Gold, edge tint": (dict(GOLD, **{"Specular Tint": (0.9, 0.5, 0.2, 1.0)}), None, 0.05),  # F82
}
# Against the node's maths in numpy (luts/shading.py), what has no Cycles counterpart
PREDICTED = {  # name: (Principled inputs, node settings)
    "Gold, compensation 0.5": (GOLD, {"Compensation": 0.5}),
    "Gold, fast variant": (GOLD, {"variant": "ARTICLE"}),
    "Red, fast variant": (RED, {"variant": "ARTICLE"}),
    "Over-range metal": ({"Base Color": (1.6, 1.2, 1.0, 1.0), "Metallic": 1.0}, {}),  # Favg clamp
}
NUMPY_CASES = ["Gold", "Copper", "White metal", "White dielectric", "Grey dielectric", "Red dielectric",
               "Grey, IOR 1.33", "Red, specular level 0.2", "White, blue specular tint", "Gold, edge tint",
               *PREDICTED]


def case_material(name, inputs, extra, roughness, mode, settings=None):
    import bpy
    convert = importlib.import_module(ADDON + ".nodes.convert")
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    settings = dict(settings or {})
    material = furnace.principled_material(f"{name} {mode} r{roughness}", inputs, roughness,
                                           "MULTI_GGX" if mode == "NODE" else mode)
    principled = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    if extra:
        extra(material.node_tree, principled)
    if mode == "NODE":
        assert convert.convert([material], settings.pop("variant", "KULLA_CONTY")).converted
        node = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeGroup")
        for key, value in settings.items():
            node.inputs[key].default_value = value
    if inputs.get("Alpha", 1.0) < 1.0 and hasattr(material, "surface_render_method"):
        material.surface_render_method = "BLENDED"  # EEVEE: exact, not dithered, transparency
    bpy.context.view_layer.update()
    return material


@pytest.fixture(scope="module")
def grid(addon):
    import bpy
    bpy.ops.wm.read_homefile(use_empty=True)
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    measure = importlib.import_module(ADDON + ".scenes.measure")
    keys, rows = [], []

    def add(name, mode, builder):
        keys.append((name, mode))
        rows.append((f"{name} {mode}", builder))
    for name, (inputs, extra, _) in PARITY.items():
        for mode in ("NODE", "MULTI_GGX") + (("GGX",) if name == "White metal" else ()):
            add(name, mode, (lambda n, i, e, m: lambda r: case_material(n, i, e, r, m))(name, inputs, extra, mode))
    for name, (inputs, settings) in PREDICTED.items():
        add(name, "NODE", (lambda n, i, s: lambda r: case_material(n, i, None, r, "NODE", s))(name, inputs, settings))
    add("Lambert", "DIFFUSE", furnace.white_lambert)
    scene, layout = furnace.build_scene("Parity grid", rows, ROUGHNESS)
    try:
        return measure.render_all(scene, layout, keys, ("EEVEE", "CYCLES"), 4, 64)
    finally:
        furnace.remove_scene(scene)


@pytest.fixture(scope="module")
def table(addon):
    return importlib.import_module(addon.__name__ + ".luts").load()


def values(grid, engine, preset, mode, band):
    return grid.means[engine][band][grid.row(preset, mode)]


def floor(grid, band):
    """What EEVEE's world lighting delivers to a white Lambertian sphere, per channel.

    Every surface but a mirror receives exactly 1 - 1/128 (R, G) and 1 - 1/64 (B) of a white
    world, as if EEVEE stored filtered world lighting with 6-bit (R, G) and 5-bit (B) mantissas."""
    return values(grid, "EEVEE", "Lambert", "DIFFUSE", band).mean(axis=0)


def glossy_floor(grid, band):
    """The floor for glossy closures: a mirror (roughness 0) reflects the world unfiltered."""
    return np.array([np.ones(3) if r == 0.0 else floor(grid, band) for r in ROUGHNESS])


def case_errors(grid, name, mode, band):
    """EEVEE (``mode``) against Cycles' Multiscatter GGX row of the same case: (roughness, 3)."""
    return values(grid, "EEVEE", name, mode, band) / values(grid, "CYCLES", name, "MULTI_GGX", band) - 1


@pytest.mark.parametrize("band", BAND_NOV)
def test_eevee_applies_separable_smith_albedo_to_glossy(grid, table, band):
    # Principled GGX, white metal: EEVEE's closure carries E_eevee, Cycles the true E
    NoV = BAND_NOV[band]
    eevee = values(grid, "EEVEE", "White metal", "GGX", band) / glossy_floor(grid, band)
    cycles = values(grid, "CYCLES", "White metal", "GGX", band)
    expected_eevee = np.array([table.eevee_albedo(NoV, r) for r in ROUGHNESS])[:, None]
    expected_cycles = np.array([table.ess(NoV, r) for r in ROUGHNESS])[:, None]
    print(f"E_eevee vs EEVEE ({band}): {np.abs(eevee / expected_eevee - 1).max():.4f}; "
          f"E vs Cycles: {np.abs(cycles / expected_cycles - 1).max():.4f}")
    assert np.abs(eevee / expected_eevee - 1).max() <= 0.005  # within 0.5% (measured 0.26%, docs/testing.md)
    assert np.abs(cycles / expected_cycles - 1).max() <= 0.01  # Cycles at 64 samples: its noise


@pytest.mark.parametrize("band", BAND_NOV)
def test_numpy_predicts_the_eevee_render(grid, table, band):
    """Each pixel predicted from its N.V with the table, as the node computes it, for every
    input the prediction covers (IOR, specular level and tint, Compensation, the variants)."""
    shading = importlib.import_module(ADDON + ".luts.shading")
    readout = importlib.import_module(ADDON + ".scenes.readout")
    cell, radius = grid.grid.cell_px, grid.grid.radius_px
    mask = readout.band_masks(cell, radius)[band]
    NoV = readout.nov_map(cell, radius)[mask]
    worst = {}
    for name in NUMPY_CASES:
        inputs, settings = (PARITY[name][0], {}) if name in PARITY else PREDICTED[name]
        row = grid.row(name, "NODE")
        for c, (r, glossy_light) in enumerate(zip(ROUGHNESS, glossy_floor(grid, band))):
            _, glossy, diffuse = shading.principled(
                table, NoV, np.array(inputs["Base Color"][:3]), np.array(inputs["Metallic"]), r,
                ior=inputs.get("IOR", 1.5), specular_level=inputs.get("Specular IOR Level", 0.5),
                specular_tint=np.array(inputs.get("Specular Tint", (1.0, 1.0, 1.0))[:3]),
                compensation=settings.get("Compensation", 1.0),
                variant=settings.get("variant", "KULLA_CONTY"))
            predicted = glossy * table.eevee_albedo(NoV, r)[:, None] * glossy_light \
                + diffuse * floor(grid, band)
            pixels = grid.grid.cell(grid.pixels["EEVEE"], row, c)[..., :3][mask]
            difference = np.abs(pixels.mean(axis=0) - predicted.mean(axis=0)).max()
            worst[name] = max(worst.get(name, 0.0), difference / max(1.0, predicted.mean(axis=0).max()))
    print(f"numpy prediction vs EEVEE ({band}), max abs difference of band means: "
          + ", ".join(f"{k} {v:.5f}" for k, v in worst.items()))
    # measured up to 2.1e-3 (5.3) and 1.5e-3 (4.2), relative above 1 (the over-range metal):
    # dielectrics read up to 1e-3 low (10-bit G-buffer colours, we think), metals differ where
    # EEVEE's own albedo table differs from ours
    assert max(worst.values()) <= 3e-3


def test_white_furnace_metal_spheres_match_the_mirror(grid):
    for band in BAND_NOV:
        spheres = values(grid, "EEVEE", "White metal", "NODE", band)
        mirror = spheres[0]
        assert np.abs(mirror - 1.0).max() <= 2e-3
        # relative to what the world lighting itself delivers (a white Lambertian sphere)
        assert np.abs(spheres[1:] / floor(grid, band) - 1).max() <= 0.01
        # raw: the world-lighting floor (see floor()) costs 0.8% (R, G) and 1.6% (B)
        assert np.abs(spheres[1:, :2] / mirror[:2] - 1).max() <= 0.01
        assert np.abs(spheres[1:, 2] / mirror[2] - 1).max() <= 0.02


def test_parity_with_cycles_multiscatter_case_by_case(grid):
    ours = {name: np.abs(np.stack([case_errors(grid, name, "NODE", b) for b in BAND_NOV])) for name in PARITY}
    builtin = {name: np.abs(np.stack([case_errors(grid, name, "MULTI_GGX", b) for b in BAND_NOV]))
               for name in PARITY}
    for name, (_, _, bound) in PARITY.items():
        print(f"parity {name}: ours max {ours[name].max():.4f} mean {ours[name].mean():.4f}; "
              f"built-in max {builtin[name].max():.4f} mean {builtin[name].mean():.4f}; "
              f"worst sphere against the built-in {(ours[name] - builtin[name]).max():+.4f}")
    failures = [name for name, (_, _, bound) in PARITY.items() if ours[name].max() > bound]
    assert not failures, failures
    every = np.stack(list(ours.values()))
    assert every.mean() <= 0.6 * np.stack(list(builtin.values())).mean()
    # never worse than the built-in on any sphere by more than 0.75% (measured: 0.16% on 5.3,
    # 0.14% on 4.2, 0.58% on 4.5, the coated red). The edge-tinted gold is held below, with
    # EEVEE's world-lighting floor divided out: raw, the built-in's errors cross zero where
    # they offset the floor (+1.3% "worse" at one sphere, 5.3)
    assert max((ours[n] - builtin[n]).max() for n in PARITY if n != "Gold, edge tint") <= 0.0075


def test_an_edge_tinted_metal_lands_on_cycles_f82_tint(grid):
    """Cycles' F82-tint metal (Specular Tint on a metal), EEVEE's world-lighting floor divided
    out (what a white Lambertian sphere receives; a mirror sees the world unfiltered): the node
    within 0.5% of Cycles on every sphere (measured 0.27%, 5.3), the built-in up to 4%."""
    errors = {}
    for mode in ("NODE", "MULTI_GGX"):
        errors[mode] = np.abs(np.stack([
            values(grid, "EEVEE", "Gold, edge tint", mode, band) / glossy_floor(grid, band)
            / values(grid, "CYCLES", "Gold, edge tint", "MULTI_GGX", band) - 1 for band in BAND_NOV]))
    print(f"edge tint, floor divided out: node max {errors['NODE'].max():.4f}, "
          f"built-in max {errors['MULTI_GGX'].max():.4f}")
    assert errors["NODE"].max() <= 0.005
    assert errors["NODE"].mean() < errors["MULTI_GGX"].mean()


def test_cycles_branch_is_cycles_multiscatter(grid):
    for name in PARITY:
        for band in BAND_NOV:
            error = values(grid, "CYCLES", name, "NODE", band) / values(grid, "CYCLES", name, "MULTI_GGX", band) - 1
            assert np.abs(error).max() <= 0.01, name  # different pixels, same shader: noise only


LAMP_PRESETS = ["Gold", "Copper", "White metal", "White dielectric", "Grey dielectric", "Red dielectric"]


@pytest.fixture(scope="module")
def lamp_grid(addon):
    """The same presets under one large area lamp (shadows off) in a black world."""
    measure = importlib.import_module(ADDON + ".scenes.measure")
    return measure.measure(LAMP_PRESETS, ["NODE", "MULTI_GGX"], [0.2, 0.6, 1.0], eevee_samples=4,
                           cycles_samples=128, lamp=True)


def test_parity_under_an_area_lamp_at_the_sphere_centre(lamp_grid):
    # each row sees the lamp from its own place: compared with its own Cycles render
    def errors(mode):
        return np.array([np.abs(values(lamp_grid, "EEVEE", p, mode, "centre")
                                / values(lamp_grid, "CYCLES", p, mode, "centre") - 1) for p in LAMP_PRESETS])
    ours, builtin = errors("NODE"), errors("MULTI_GGX")
    print(f"area lamp, centre: ours max {ours.max():.4f} mean {ours.mean():.4f}; "
          f"built-in max {builtin.max():.4f} mean {builtin.mean():.4f}")
    # docs/accuracy.md: 3.21% (256 samples); measured at 64: 3.33% on 5.3, 3.59% on 4.2, where a metal's
    # variant, carrying no zero-weight diffuse closure (as EEVEE's own metal Principled), is lit
    # by the lamp up to 0.1% brighter than the group with every lobe (3.31%)
    assert ours.max() <= 0.0375
    assert ours.mean() <= 0.8 * builtin.mean()


@pytest.fixture(scope="module")
def layered(addon):
    """Shader-combining materials (test_convert.layered_material, the 50/50 gold and red
    dielectric Mix that once moved Cycles' render, and test_groups' library groups: a shared
    group nested in another that takes a shader) rendered before and after conversion, in
    the same scene, so Cycles draws the same samples both times."""
    from test_convert import layered_material
    from test_groups import group_material, studio_layer
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    measure = importlib.import_module(ADDON + ".scenes.measure")
    convert = importlib.import_module(ADDON + ".nodes.convert")

    def half_and_half(r):
        material = layered_material(f"Half {r}", r, displacement=False)
        tree = material.node_tree
        mix = tree.nodes["Mix Shader"]
        tree.links.remove(mix.inputs["Fac"].links[0])
        mix.inputs["Fac"].default_value = 0.5
        tree.links.new(mix.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
        return material
    def library_group(r):  # nested shared groups, a shader passed into one, roughness an input
        return group_material(f"Library {r}", r, studio_layer(), {"Base Color": (0.5, 0.5, 0.5, 1.0)})
    rows = [("Layered", lambda r: layered_material(f"Layered {r}", r, displacement=False)),
            ("Half gold, half red", half_and_half), ("Library group", library_group)]
    keys = [(name, "ANY") for name, _ in rows]
    scene, grid = furnace.build_scene("Layered", rows, [0.2, 0.6, 1.0])
    materials = {slot.material for obj in scene.objects for slot in obj.material_slots if slot.material}
    # EEVEE at 16 samples: at 4, 4.2's render of the texture-driven mix is noisy enough to put one
    # sphere 1.24% further from Cycles than the built-in (0.14% at 16, -0.1% at 64)
    before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, 64)
    report = convert.convert(sorted(materials, key=lambda m: m.name))
    assert len(report.converted) == 9 and not report.skipped and not report.notes
    after = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, 64)
    furnace.remove_scene(scene)
    return before, after


def test_cycles_renders_layered_materials_as_before(layered):
    before, after = layered
    difference = np.abs(after.pixels["CYCLES"] - before.pixels["CYCLES"]).max()
    print(f"layered: Cycles max abs pixel difference after conversion {difference:.2e}")
    assert np.array_equal(after.pixels["CYCLES"], before.pixels["CYCLES"])


def test_eevee_layered_materials_move_towards_cycles(layered):
    before, after = layered
    reference = before.means["CYCLES"]
    ours = np.abs(np.stack([after.means["EEVEE"][b] / reference[b] - 1 for b in BAND_NOV]))
    builtin = np.abs(np.stack([before.means["EEVEE"][b] / reference[b] - 1 for b in BAND_NOV]))
    print(f"layered: ours max {ours.max():.4f} mean {ours.mean():.4f}; built-in max {builtin.max():.4f} "
          f"mean {builtin.mean():.4f}; worst sphere against the built-in {(ours - builtin).max():+.4f} "
          f"(band, row, roughness, channel {np.unravel_index(np.argmax(ours - builtin), ours.shape)})")
    assert ours.mean() < builtin.mean()
    assert (ours - builtin).max() <= 0.005  # the bound: never worse than the built-in by 0.5%


def test_animated_and_driven_inputs_render_the_same_at_two_frames(addon):
    """Keyframed roughness and a driven coat, in the material and inside its group: Cycles
    renders frames 1 and 10 exactly as before conversion, and EEVEE's node plays them."""
    from test_convert import layered_material
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    convert = importlib.import_module(ADDON + ".nodes.convert")

    def animated(r):
        material = layered_material(f"Animated {r}", r, displacement=False)
        tree = material.node_tree
        roughness = tree.nodes["Gold"].inputs["Roughness"]
        for frame, value in ((1, 0.2), (10, 0.9)):
            roughness.default_value = value
            roughness.keyframe_insert("default_value", frame=frame)
        tree.nodes["Grey"].inputs["Coat Weight"].driver_add("default_value").driver.expression = "frame * 0.08"
        return material
    scene, grid = furnace.build_scene("Animated", [("Animated", animated)], [0.5], cell_px=48)
    materials = [slot.material for obj in scene.objects for slot in obj.material_slots if slot.material]
    window = bpy.context.window
    previous, window.scene = window.scene, scene  # animation is evaluated in the window's scene

    def frames(engine, samples):
        out = []
        for frame in (1, 10):
            scene.frame_set(frame)
            out.append(furnace.render(scene, engine, samples))
        return out
    cycles = frames("CYCLES", 16)
    assert convert.convert(materials).converted == ["Animated 0.5"]
    assert all(np.array_equal(a, b) for a, b in zip(frames("CYCLES", 16), cycles))
    eevee = frames("EEVEE", 4)
    assert np.abs(eevee[0] - eevee[1]).max() > 0.01  # the keyframes and the driver play on the node
    assert np.abs(cycles[0] - cycles[1]).max() > 0.01
    window.scene = previous
    furnace.remove_scene(scene)


LOOKUPS = {  # row: what the node computes (nodes/lobes/ggx.py), and the same from luts/ (shading, table)
    "E, corner block": (lambda lobes: lobes["corners"].E, lambda t, s, NoV, r: t.ess_from_corners(NoV, r)),
    "E_eevee, corner block": (lambda lobes: lobes["corners"].E_eevee,
                              lambda t, s, NoV, r: t.eevee_albedo_from_corners(NoV, r)),
    "Eavg, computed": (lambda lobes: lobes["corners"].Eavg, lambda t, s, NoV, r: s.average_albedo(r)),
    "E, block 0": (lambda lobes: lobes["block 0"].E, lambda t, s, NoV, r: t.ess(NoV, r)),
    "E_eevee, block 0": (lambda lobes: lobes["block 0"].E_eevee, lambda t, s, NoV, r: t.eevee_albedo(NoV, r)),
    "Eavg, block 0": (lambda lobes: lobes["block 0"].Eavg, lambda t, s, NoV, r: t.eavg(r)),
    "A_r, between IOR slices": (lambda lobes: lobes["refraction"],
                                lambda t, s, NoV, r: t.refraction_albedo(NoV, r, REFRACTION_IOR)),
    "A_r of Beckmann, between IOR slices": (lambda lobes: lobes["Beckmann refraction"],
                                            lambda t, s, NoV, r: t.refraction_albedo(NoV, r, REFRACTION_IOR, "BECKMANN")),
}
REFRACTION_IOR = 1.7  # between the table's slices 7 and 8


def test_the_node_reads_the_table_as_numpy_does(addon):
    """Each table value the node reads, drawn as an emission beside the N.V the shader used for it,
    against the numpy lookup at that N.V (EEVEE, one sample, no pixel filter: each pixel is one
    shading point): within 1e-3 (measured 7e-4: half-float colours); two corners swapped in the
    corner blocks' interpolation read 2e-3 off, the polynomial's first term dropped 0.4."""
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    readout = importlib.import_module(ADDON + ".scenes.readout")
    nodes = importlib.import_module(ADDON + ".nodes")
    shading = importlib.import_module(ADDON + ".luts.shading")
    ggx, layout = nodes.lobes.ggx, nodes.layout
    image, table = nodes.lut_image.ensure_image(), nodes.lut_image.shipped_table()
    roughness = [0.1, 0.45, 0.8]

    def material(name, value, r):
        m = bpy.data.materials.new(f"{name} {r}")
        m.use_nodes = True
        m.node_tree.nodes.clear()
        b = layout.TreeBuilder(m.node_tree)
        b.frame(name)
        geometry = b.node("ShaderNodeNewGeometry", "Geometry").outputs
        NoV = b.vmath("DOT_PRODUCT", geometry["Normal"], geometry["Incoming"], label="N.V")
        lobes = {"corners": ggx.lookup(b, image, table, NoV, r),
                 "block 0": ggx.lookup(b, image, table, NoV, r, moments=True),
                 "refraction": ggx.refraction_albedo(b, image, table, NoV, r, REFRACTION_IOR),
                 "Beckmann refraction": ggx.refraction_albedo(b, image, table, NoV, r, REFRACTION_IOR, "BECKMANN")}
        color = b.node("ShaderNodeCombineXYZ", "N.V, value", [NoV, value(lobes), 0.0]).outputs[0]
        emission = b.node("ShaderNodeEmission", "Emission", {"Color": color})
        b.links.new(emission.outputs[0], b.node("ShaderNodeOutputMaterial", "Output").inputs["Surface"])
        return m

    rows = [(name, (lambda name, value: lambda r: material(name, value, r))(name, value))
            for name, (value, _) in LOOKUPS.items()]
    scene, grid = furnace.build_scene("Lookups", rows, roughness, cell_px=64)
    furnace.configure(scene, "EEVEE", 1)
    scene.render.filter_size = 0.0
    pixels = importlib.import_module(ADDON + ".pixels").render_pixels(scene)
    furnace.remove_scene(scene)
    inside = readout.disc_mask(grid.cell_px, 0.9 * grid.radius_px)
    worst = {}
    for row, (name, (_, expected)) in enumerate(LOOKUPS.items()):
        for column, r in enumerate(roughness):
            NoV, value = grid.cell(pixels, row, column)[inside][:, :2].T
            found = np.abs(value - np.maximum(expected(table, shading, NoV, np.full_like(NoV, r)), shading.E_MIN))
            worst[name] = max(worst.get(name, 0.0), float(found.max()))
    print("node lookups against numpy, max |difference|: " + ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
    assert max(worst.values()) <= 1e-3
