"""Every Principled feature converts: sheen, subsurface, transmission, anisotropy, thin film,
diffuse roughness, edge tint, emission (scenes/coverage.py). Cycles renders each material as
before; EEVEE renders what its built-in Principled renders where it cannot show a feature, and
moves towards Cycles where the node compensates."""

import importlib

import bpy
import numpy as np
import pytest

from conftest import ADDON
from test_render import BAND_NOV

# features EEVEE does not render at all (its built-in ignores them too) and the node does not
# compensate: its EEVEE output must be what it is without them (the rough diffuse where Cycles'
# is not EON's, 4.3 to 5.0: nodes/compat.py)
IGNORED_BY_EEVEE = {"Rough diffuse": {"Diffuse Roughness": 0.0}}


def ignored_by_eevee():
    compat = importlib.import_module(ADDON + ".nodes.compat")
    return {name: inputs for name, inputs in IGNORED_BY_EEVEE.items()
            if not (name == "Rough diffuse" and compat.CYCLES_DIFFUSE_IS_EON)}
# rows checked on their own beside the coverage scene's: a lobe alone (black base, no specular):
# the sheen reads Cycles' albedo, the subsurface Cycles' random walk's
EXTRA = {
    "Sheen alone": ({"Base Color": (0.0, 0.0, 0.0, 1.0), "Specular IOR Level": 0.0, "Sheen Weight": 1.0,
                     "Sheen Roughness": 0.6}, {}),
    "Subsurface alone": ({"Base Color": (0.9, 0.5, 0.3, 1.0), "Specular IOR Level": 0.0,
                          "Subsurface Weight": 1.0, "Subsurface Scale": 0.05}, {}),
}
# glasses beside the coverage scene's, in a scene of their own (rows added to the coverage grid
# move its spheres and EEVEE's noise with them): the glass's tint (c = sqrt(base colour) at each
# interface, Favg = c), and its refraction beside a diffuse, which EEVEE draws by what lies
# beside it (nodes/compat.py)
GLASSES = {  # first, away from the next two (Cycles' solids see their neighbours through their refraction)
    # Specular IOR Level moves the dielectric layer alone: Cycles' glass keeps the IOR as it is
    "Diamond glass, level 0.125": ({"Base Color": (1.0, 1.0, 1.0, 1.0), "Transmission Weight": 1.0, "IOR": 2.42,
                                    "Specular IOR Level": 0.125}, {}),
    "Tinted glass": ({"Base Color": (0.8, 0.3, 0.1, 1.0), "Transmission Weight": 1.0}, {}),
    "Glass beside diffuse": ({"Base Color": (1.0, 1.0, 1.0, 1.0), "Transmission Weight": 0.5}, {}),
}


def converted_renders(scene, grid, keys, materials, after_engines=("EEVEE",)):
    """``scene`` rendered in both engines (EEVEE 16 samples, Cycles 64), its ``materials``
    converted, then rendered again in ``after_engines``: (before, after, conversion report)."""
    measure = importlib.import_module(ADDON + ".scenes.measure")
    convert = importlib.import_module(ADDON + ".nodes.convert")
    before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, 64)
    report = convert.convert(sorted(materials, key=lambda m: m.name))
    return before, measure.render_all(scene, grid, keys, after_engines, 16, 64), report


def furnace_rows(title, rows, columns, after_engines=("EEVEE",), column_input="Roughness"):
    """A furnace scene of ``rows`` ({label: Principled inputs}) x ``columns`` (values of
    ``column_input``; Roughness 0.5 where it is another input) beside a white Lambert row,
    rendered, converted and rendered again: (before, after, ours, builtin), the last two the
    node's and the built-in's errors (``errors``) on those rows."""
    furnace = importlib.import_module(ADDON + ".scenes.furnace")

    def material_of(label, inputs):
        def material(value):
            roughness = value if column_input == "Roughness" else 0.5
            return furnace.principled_material(f"{label} {value:.1f}", dict(inputs, **{column_input: value}),
                                               roughness, "MULTI_GGX")
        return material
    grid_rows = [(label, material_of(label, inputs)) for label, inputs in rows.items()]
    grid_rows.append(furnace.LAMBERT_ROW)
    scene, grid = furnace.build_scene(title, grid_rows, columns, cell_px=64)
    keys = [(label, "ANY") for label, _ in grid_rows]
    materials = {obj.material_slots[0].material for obj in scene.objects
                 if obj.type == "MESH" and not obj.name.startswith("Lambert")}
    before, after, _ = converted_renders(scene, grid, keys, materials, after_engines)
    furnace.remove_scene(scene)
    shown = list(range(len(rows)))
    return before, after, errors(after, before, shown), errors(before, before, shown)


@pytest.fixture(scope="module")
def coverage(addon):
    """The coverage scene with a white Lambert row, rendered before and after converting it."""
    bpy.ops.wm.read_homefile(use_empty=True)
    coverage_scene = importlib.import_module(ADDON + ".scenes.coverage")
    features = dict(coverage_scene.available(), **EXTRA)
    scene, grid = coverage_scene.build_scene(features, lambert=True)
    keys = [(name, "ANY") for name in features] + [("Lambert", "ANY")]
    materials = {slot.material for obj in scene.objects for slot in obj.material_slots}
    before, after, report = converted_renders(scene, grid, keys, materials, ("EEVEE", "CYCLES"))
    # the white glass against Cycles' solid, which EEVEE's refraction closure stands for (4.2 to
    # 5.0 lose 1-2% inside a rough one: luts/shading.GLASS_CYCLES_LOSS)
    measure = importlib.import_module(ADDON + ".scenes.measure")
    readout = importlib.import_module(ADDON + ".scenes.readout")
    glass = list(features).index("Glass")
    solid = readout.sphere_means(measure.solid_cycles(scene, grid, [glass], 64, before.pixels["CYCLES"]), grid)
    for band in BAND_NOV:
        before.means["CYCLES"][band][glass] = solid[band][glass]
    yield features, grid, before, after, report, scene
    importlib.import_module(ADDON + ".scenes.furnace").remove_scene(scene)


def test_every_feature_converts_completely(coverage):
    features, _, _, _, report, scene = coverage
    assert not report.skipped and len(report.converted) == 3 * len(features)
    nodes = importlib.import_module(ADDON + ".nodes")
    spheres = [obj for obj in scene.objects if obj.type == "MESH" and not obj.name.startswith("Lambert")]
    assert len(spheres) == 3 * len(features)
    assert all(nodes.library.group_nodes(obj.material_slots[0].material) for obj in spheres)


def test_cycles_renders_every_feature_as_before(coverage):
    _, _, before, after, _, _ = coverage
    assert np.array_equal(after.pixels["CYCLES"], before.pixels["CYCLES"])


def errors(measurement, reference, rows, floor=True):
    """|EEVEE / Cycles - 1| for ``rows``: (band, row, roughness, channel). With ``floor``, EEVEE
    divided by what its world lighting delivers to a white Lambertian sphere (1 - 1/128 in R
    and G, 1 - 1/64 in B: test_render.floor), which is lighting, not material."""
    found = []
    for band in BAND_NOV:
        eevee = measurement.means["EEVEE"][band][rows]
        if floor:
            eevee = eevee / measurement.means["EEVEE"][band][-1].mean(axis=0)
        found.append(np.abs(eevee / reference.means["CYCLES"][band][rows] - 1))
    return np.stack(found)


# (mean, max) of the node's error against Cycles per feature, floor divided out: the figures of
# docs/accuracy.md's coverage table (5.3.0) with a quarter and 0.25 / 0.5 points to spare; the
# breaks docs/testing.md lists (the anisotropic scaling or the film's ratio dropped, EEVEE's sheen
# fit) read 2.4-8 % mean
FEATURE_BOUNDS = {
    "Sheen fabric": (0.0145, 0.034),  # measured 0.95% / 2.3%
    "Subsurface skin": (0.032, 0.07),  # 2.28% / 4.5%
    "Glass": (0.003, 0.006),  # 0.26% / 0.49% against the solid (0.02% / 0.07% against one interface)
    "Anisotropic metal": (0.019, 0.04),  # 1.16% / 2.8%
    "Thin-film dielectric": (0.0145, 0.03),  # 0.95% / 2.0% (4.2: 1.05% / 2.4%)
    "Rough diffuse": (0.004, 0.0075),  # 0.11% / 0.18% (Cycles' EON albedo, 5.1 on)
    "Edge-tinted gold": (0.0036, 0.0081),  # 0.09% / 0.25%
    "Emissive": (0.0044, 0.0088),  # 0.15% / 0.30%
}

# 4.5 and 5.0 (Cycles' rough diffuse not EON's): EEVEE's Lambert against it, node and built-in
# alike, 7.45% / 9.0%
ROUGH_DIFFUSE_UNCOMPENSATED = (0.08, 0.1)
# Before 5.3 Cycles' white solid glass loses 1-4% inside a rough one at IOR 1.5, more near
# grazing, which the loss's fit (flat in N.V, luts/shading.GLASS_CYCLES_LOSS) follows in part:
# the node 0.60% / 1.8% from the solid (4.2.23), its worst sphere 1.6 points over the built-in's
# (roughness 0.9), beside a diffuse 0.74% / 2.4% (4.5.15 0.66% / 2.6%); 5.3's solid keeps all its light
WHITE_GLASS_BEFORE_5_3 = (0.008, 0.03)
BEFORE_5_3 = bpy.app.version < (5, 3, 0)


def test_eevee_moves_towards_cycles_each_feature_within_its_bound(coverage):
    features, _, before, after, _, _ = coverage
    names = [name for name in features if name not in EXTRA]
    rows = [list(features).index(name) for name in names]
    ours, builtin = errors(after, before, rows), errors(before, before, rows)
    raw_ours, raw_builtin = errors(after, before, rows, floor=False), errors(before, before, rows, floor=False)
    for k, name in enumerate(names):
        print(f"coverage {name}, floor divided out: ours max {ours[:, k].max():.4f} mean {ours[:, k].mean():.4f}; "
              f"built-in max {builtin[:, k].max():.4f} mean {builtin[:, k].mean():.4f}; worst sphere against "
              f"the built-in {(ours[:, k] - builtin[:, k]).max():+.4f} at (band, roughness, channel) "
              f"{np.unravel_index(np.argmax(ours[:, k] - builtin[:, k]), ours[:, k].shape)} (raw: ours mean {raw_ours[:, k].mean():.4f}, "
              f"built-in {raw_builtin[:, k].mean():.4f}, worst {(raw_ours[:, k] - raw_builtin[:, k]).max():+.4f})")
    print(f"coverage, every feature: ours mean {ours.mean():.4f}, built-in {builtin.mean():.4f}")
    assert ours.mean() < builtin.mean()
    compat = importlib.import_module(ADDON + ".nodes.compat")
    bounds = dict(FEATURE_BOUNDS, **({} if compat.CYCLES_DIFFUSE_IS_EON else {"Rough diffuse": ROUGH_DIFFUSE_UNCOMPENSATED}),
                  **({"Glass": WHITE_GLASS_BEFORE_5_3} if BEFORE_5_3 else {}))
    for k, name in enumerate(names):  # each feature near its figure in docs/accuracy.md
        mean_bound, max_bound = bounds[name]
        assert ours[:, k].mean() <= mean_bound and ours[:, k].max() <= max_bound, name
    # never further than the built-in by 0.5% is the aim; two spheres where the built-in lands on
    # Cycles by its own errors cancelling read more (ring, roughness 0.9): the sheen fabric's blue 0.65% (4.2: 0.94%), the
    # thin film's red 0.84% (5.0: 0.70%), where the built-in's film-less Fresnel is 0.15% off;
    # EEVEE's deferred closure store puts them there (the next test). The skin's centre at
    # roughness 0.9 reads 1.8% more in red: the walk's albedo (its disc within 1%) drawn by EEVEE's
    # closure, which spreads it as a diffuse does where Cycles' walk leaves more at the rim
    skin = names.index("Subsurface skin")
    assert (ours - builtin)[:, skin].max() <= 0.025
    excepted = [skin, names.index("Glass")] if BEFORE_5_3 else [skin]
    if BEFORE_5_3:
        assert (ours - builtin)[:, names.index("Glass")].max() <= WHITE_GLASS_BEFORE_5_3[1]
    assert np.delete(ours - builtin, excepted, axis=1).max() <= 0.01


@pytest.mark.newest
def test_the_two_spheres_over_the_bar_are_eevee_s_deferred_colour_store(addon):
    """EEVEE's deferred pipeline (the default, Dithered render method) keeps each closure's
    colour a little under what it is given: a diffuse 0.1 reads 0.1 x the floor less 0.00046
    (5.3; 4.2 0.00034, 4.5 and 5.0 0.00033), every closure alike, node or built-in. On the sheen
    fabric and the thin film (albedo about 0.1, two closures) that is 0.7-0.9% of the light, which
    puts the node's ring at roughness 0.9 over the bar where the built-in's own errors cancel. Rendered forward (Blended: no closure
    store), the diffuse reads 0.1 x the floor and the node is the nearer on every sphere."""
    coverage_scene = importlib.import_module(ADDON + ".scenes.coverage")
    rows = ["Sheen fabric", "Thin-film dielectric"]
    features = {name: coverage_scene.FEATURES[name] for name in rows}
    features["Diffuse 0.1"] = ({"Base Color": (0.1, 0.1, 0.1, 1.0), "Specular IOR Level": 0.0}, {})
    scene, grid = coverage_scene.build_scene(features, lambert=True)
    keys = [(name, "ANY") for name in features] + [("Lambert", "ANY")]
    measure = importlib.import_module(ADDON + ".scenes.measure")
    deferred = measure.render_all(scene, grid, keys, ("EEVEE",), 16, 64)
    materials = {slot.material for obj in scene.objects for slot in obj.material_slots}
    for material in materials:
        material.surface_render_method = "BLENDED"
    before, after, _ = converted_renders(scene, grid, keys, materials)
    importlib.import_module(ADDON + ".scenes.furnace").remove_scene(scene)
    diffuse = list(features).index("Diffuse 0.1")
    for band in BAND_NOV:
        for pipeline, measurement, low, high in (("deferred", deferred, 2e-4, 6e-4), ("forward", before, -3e-5, 3e-5)):
            floor = measurement.means["EEVEE"][band][-1].mean(axis=0)
            deficit = 0.1 * floor - measurement.means["EEVEE"][band][diffuse]
            print(f"diffuse 0.1, {band}, {pipeline}: 0.1 x floor less {deficit.mean():.6f}")
            assert low <= deficit.min() and deficit.max() <= high
    ours, builtin = errors(after, before, [0, 1]), errors(before, before, [0, 1])
    print(f"forward, sheen fabric and thin film: worst sphere against the built-in {(ours - builtin).max():+.4f}")
    assert (ours - builtin).max() <= 0.005


def test_sheen_alone_lands_on_cycles_sheen(coverage):
    """EEVEE's own fit reads 30% under Cycles at the centre, 9% over on the ring."""
    features, _, before, after, _, _ = coverage
    row = [list(features).index("Sheen alone")]
    ours, builtin = errors(after, before, row), errors(before, before, row)
    print(f"sheen alone: ours max {ours.max():.4f}, built-in max {builtin.max():.4f}")
    assert ours.max() <= 0.02 and builtin.max() >= 0.25


def test_subsurface_alone_reads_cycles_random_walk(coverage):
    """EEVEE's closure reflects its colour; Cycles' walk on this sphere (the default radius x
    0.05, no specular: k A, more in red, whose radius lets light through) does not. The node gives
    the closure the walk's albedo (luts/subsurface.object_ratio, from the object's dimensions):
    over each disc within 2% where the built-in is 5.2% off, EEVEE's world floor divided out. EEVEE's
    closure spreads it as a diffuse does (the centre bright, the rim dark in both). Before 5.2,
    whose Cycles walks otherwise, the closure stays the built-in's."""
    readout = importlib.import_module(ADDON + ".scenes.readout")
    features, grid, before, after, _, _ = coverage
    row = list(features).index("Subsurface alone")
    if not importlib.import_module(ADDON + ".nodes.compat").CYCLES_RANDOM_WALK_AS_FITTED:
        for column in range(len(grid.roughness)):  # EEVEE's own closure where Cycles walks otherwise
            ours, builtin = (grid.cell(m.pixels["EEVEE"], row, column) for m in (after, before))
            assert ours.max() > 0.05 and np.abs(ours - builtin).max() <= 2e-3, column
        return
    discs = {(m, engine): readout.disc_means(m.pixels[engine], grid) for m, engine in
             ((before, "CYCLES"), (before, "EEVEE"), (after, "EEVEE"))}
    cycles = discs[before, "CYCLES"][row]
    # EEVEE's world-lighting floor (its white Lambertian sphere, the last row) divided out
    ours, builtin = (np.abs(discs[m, "EEVEE"][row] / discs[m, "EEVEE"][-1].mean(axis=0) / cycles - 1)
                     for m in (after, before))
    print(f"subsurface alone over its discs: ours max {ours.max():.4f}, built-in max {builtin.max():.4f}")
    assert ours.max() <= 0.02 and builtin.max() >= 0.04


# walks whose radius lets light through most of the 0.9 sphere (past luts/subsurface.RHO_MAX): a
# thin, dark object; (method, anisotropy, Subsurface Radius at Scale 0.05, largest channel error)
THIN_WALKS = [("RANDOM_WALK", 0.0, 8.0, 0.075), ("RANDOM_WALK", 0.45, 4.0, 0.035), ("RANDOM_WALK", 0.9, 1.0, 0.035),
              ("RANDOM_WALK_SKIN", 0.0, 8.0, 0.035)]


@pytest.mark.endpoints
def test_a_walk_through_a_thin_object_reads_cycles_albedo(addon):
    """Past the cubic's end the light the object absorbs falls as Cycles' walk's does: colours
    (0.2, 0.5, 0.8), no specular, over each disc with EEVEE's floor divided out, the node within
    3.5% (7.5% at radius x scale 0.4; measured 5.3.0: 6.5%, 1.5%, 2.8%, 2.0%) where the built-in
    reads 37-46% dark and T held at RHO_MAX read 17-30% (29% at 0.4, the test broken so). Walks this Blender's Cycles walks otherwise are left out
    (nodes/lobes/subsurface.FITTED)."""
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    readout = importlib.import_module(ADDON + ".scenes.readout")
    convert = importlib.import_module(ADDON + ".nodes.convert")
    fitted = importlib.import_module(ADDON + ".nodes.lobes.subsurface").FITTED
    walks = [w for w in THIN_WALKS if w[0] in fitted]

    def material_for(method, anisotropy, radius):
        def make(_):
            inputs = {"Base Color": (0.2, 0.5, 0.8, 1.0), "Specular IOR Level": 0.0, "Subsurface Weight": 1.0,
                      "Subsurface Radius": (radius,) * 3, "Subsurface Scale": 0.05,
                      "Subsurface Anisotropy": anisotropy}
            material = furnace.principled_material(f"{method} {anisotropy} {radius}", inputs, 0.5, "MULTI_GGX")
            next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"
                 ).subsurface_method = method
            return material
        return make
    rows = [(str(w), material_for(*w[:3])) for w in walks] + [furnace.LAMBERT_ROW]
    scene, grid = furnace.build_scene("Thin walks", rows, [0.5], cell_px=64)
    materials = sorted({o.material_slots[0].material for o in scene.objects
                        if o.type == "MESH" and not o.name.startswith("Lambert")}, key=lambda m: m.name)
    render = lambda engine, spp: readout.disc_means(furnace.render(scene, engine, spp), grid)[:, 0]
    cycles, builtin = render("CYCLES", 256), render("EEVEE", 16)
    convert.convert(materials)
    ours = render("EEVEE", 16)
    furnace.remove_scene(scene)
    for row, (method, anisotropy, radius, bound) in enumerate(walks):
        node, eevee = (np.abs(m[row] / m[-1].mean() / cycles[row] - 1).max() for m in (ours, builtin))
        print(f"{method}, anisotropy {anisotropy}, radius {radius}: ours {node:.4f}, built-in {eevee:.4f}")
        assert node <= bound and eevee >= 0.15


def glass_errors(name, ours, builtin):
    """(ours max, built-in mean, ours mean) of a glass's errors, printed."""
    print(f"{name}, floor divided out: ours mean {ours.mean():.4f} max {ours.max():.4f}; "
          f"built-in mean {builtin.mean():.4f} max {builtin.max():.4f}; "
          f"worst against the built-in {(ours - builtin).max():+.4f} (band, row, roughness, channel "
          f"{np.unravel_index((ours - builtin).argmax(), ours.shape)})")
    return ours.max(), builtin.mean(), ours.mean()


def test_a_white_glass_lands_on_cycles_glass(coverage):
    """A white glass against Cycles' solid (5.3: whole, invisible in the furnace; before, 1-4%
    lost inside a rough one); EEVEE's built-in squares its refraction's colour, the Fresnel's
    transmittance included, and reads 3.5% off on average (4.9% at most; 4.2 2.6%)."""
    features, _, coverage_before, coverage_after, _, _ = coverage
    ours, builtin = (errors(m, coverage_before, [list(features).index("Glass")]) for m in (coverage_after, coverage_before))
    worst, builtin_mean, _ = glass_errors("Glass", ours, builtin)
    assert worst <= (WHITE_GLASS_BEFORE_5_3[1] if BEFORE_5_3 else 0.005) and builtin_mean >= 0.02


@pytest.mark.endpoints
def test_tinted_half_and_high_ior_glasses_land_on_cycles_solids(addon):
    """Glasses against Cycles' solid spheres (``measure.solid_cycles``: in, around inside, out),
    which EEVEE's refraction closure stands for. A tinted glass: its rough interior keeps less of
    a tinted light (``luts.shading.glass_interior``, its first meeting inside following N.V): the
    node 0.63% mean, 2.9% at most, the built-in 9.8% / 41%; with the first meeting spread as the
    later ones 2.2% / 9.7% (the centre at roughness 0.5), the two interfaces' c^2 alone 14.6% /
    54% (5.3.0). A white glass beside a diffuse, which EEVEE draws by what lies beside it
    (nodes/compat.py). A white diamond glass at Specular IOR Level 0.125, which moves Cycles'
    dielectric layer but not its glass: the node 1.7% mean, 3.5% at most, the built-in 11% /
    14%; with the glass's F0 and IOR moved by the level too (as before 0.5.0) 7.3% / 19%."""
    coverage_scene = importlib.import_module(ADDON + ".scenes.coverage")
    measure = importlib.import_module(ADDON + ".scenes.measure")
    readout = importlib.import_module(ADDON + ".scenes.readout")
    scene, grid = coverage_scene.build_scene(GLASSES, lambert=True)
    keys = [(name, "ANY") for name in GLASSES] + [("Lambert", "ANY")]
    glasses = {obj.material_slots[0].material for obj in scene.objects
               if obj.type == "MESH" and not obj.name.startswith("Lambert")}
    before, after, _ = converted_renders(scene, grid, keys, glasses)
    rows = list(range(len(GLASSES)))
    solid = readout.sphere_means(measure.solid_cycles(scene, grid, rows, 64, before.pixels["CYCLES"]), grid)
    importlib.import_module(ADDON + ".scenes.furnace").remove_scene(scene)
    for band in BAND_NOV:
        before.means["CYCLES"][band][rows] = solid[band][rows]
    found = {name: glass_errors(name, *(errors(m, before, [k]) for m in (after, before)))
             for k, name in enumerate(GLASSES)}
    assert found["Tinted glass"][0] <= 0.04 and found["Tinted glass"][2] <= 0.01 and found["Tinted glass"][1] >= 0.07
    assert found["Glass beside diffuse"][0] <= (WHITE_GLASS_BEFORE_5_3[1] if BEFORE_5_3 else 0.005) and \
        found["Glass beside diffuse"][1] >= 0.015
    assert found["Diamond glass, level 0.125"][0] <= 0.05 and found["Diamond glass, level 0.125"][1] >= 0.05


@pytest.mark.endpoints
def test_a_glass_of_ior_below_1_keeps_its_total_internal_reflection(addon):
    """Light leaving the denser side (IOR 0.75): a smooth glass reflects all of it beyond the
    critical angle, which the table (holding IOR 1 / 0.75) misses: the ring read 94% dark before
    the exact Fresnel joined. Roughness 0 included: there EEVEE's floor, which a mirror does not
    see, makes 1.6% of the error."""
    inputs = {"Base Color": (1.0, 1.0, 1.0, 1.0), "Transmission Weight": 1.0, "IOR": 0.75}
    _, _, ours, builtin = furnace_rows("Inside glass", {"Glass, IOR 0.75": inputs}, [0.0, 0.2, 0.5])
    print(f"glass, IOR 0.75, floor divided out: ours mean {ours.mean():.4f} max {ours.max():.4f}; "
          f"built-in mean {builtin.mean():.4f} max {builtin.max():.4f}")
    assert ours.max() <= 0.02 and builtin.max() >= 0.1


@pytest.mark.endpoints
def test_a_rough_coloured_anisotropic_metal_is_compensated_at_cycles_roughness(addon):
    """Cycles compensates a stretched lobe as an isotropic one of r' = (alpha_x alpha_y)^(1/4),
    below r once alpha_x clamps at 1 (r > 0.56 at anisotropy 1): a copper at roughness 0.9
    compensated at r read 21% dark in one channel (its Kulla-Conty colour is r's, not r''s);
    at r' 2.6% (5.3.0). Over the discs the albedo averaged over the view's azimuth against the
    tangent read 3.5% dark; following the azimuth per pixel, 1.5%."""
    measure = importlib.import_module(ADDON + ".scenes.measure")
    inputs = {"Base Color": (0.95, 0.64, 0.54, 1.0), "Metallic": 1.0, "Anisotropic": 1.0}
    before, after, ours, builtin = furnace_rows("Anisotropic copper", {"Anisotropic copper": inputs},
                                                [0.5, 0.9, 1.0])
    discs, _ = measure.disc_errors(before, after, before.grid)
    print(f"anisotropic copper, floor divided out: ours mean {ours.mean():.4f} max {ours.max():.4f}; "
          f"built-in mean {builtin.mean():.4f} max {builtin.max():.4f}; discs: ours max {np.abs(discs).max():.4f}")
    assert ours.max() <= 0.06 and ours.mean() <= 0.03 and builtin.mean() >= 0.1
    assert np.abs(discs).max() <= 0.02


# metals under a thin film (film IOR 1.33), as Cycles renders them from 5.0 (nodes/compat.py)
FILMED_METALS = {
    "Grey, 250 nm": {"Base Color": (0.8, 0.8, 0.8, 1.0), "Thin Film Thickness": 250.0},
    "Grey, 500 nm": {"Base Color": (0.8, 0.8, 0.8, 1.0), "Thin Film Thickness": 500.0},
    "Gold, 800 nm": {"Base Color": (1.0, 0.766, 0.336, 1.0), "Thin Film Thickness": 800.0},
    "Tinted copper, 500 nm": {"Base Color": (0.955, 0.638, 0.538, 1.0), "Specular Tint": (0.9, 0.6, 0.5, 1.0),
                              "Thin Film Thickness": 500.0},
}


@pytest.mark.endpoints
def test_a_metal_under_a_thin_film_lands_on_cycles(addon):
    """Cycles' metal under a film (n, k from F0 and F82, the Airy sum with the conductor's
    phases: luts/thin_film.metal_reflectance) against EEVEE, which draws the bare metal."""
    compat = importlib.import_module(ADDON + ".nodes.compat")
    measure = importlib.import_module(ADDON + ".scenes.measure")
    if not compat.CYCLES_FILMS_METALS:
        pytest.skip("this Cycles renders a metal under a film bare (nodes/compat.py)")
    rows = {label: dict(inputs, Metallic=1.0) for label, inputs in FILMED_METALS.items()}
    before, after, ours, builtin = furnace_rows("Filmed metals", rows, [0.1, 0.3, 0.6], ("EEVEE", "CYCLES"))
    assert np.array_equal(after.pixels["CYCLES"], before.pixels["CYCLES"])
    node, eevee = (np.abs(d).max(axis=-1) for d in measure.disc_errors(before, after, before.grid))
    print(f"filmed metals, worst channel per disc: ours {np.round(node, 4).tolist()}; "
          f"built-in {np.round(eevee, 4).tolist()}")
    assert node.max() <= 0.03 and eevee[:, 0].min() >= 0.05


def test_a_rough_diffuse_reflects_cycles_oren_nayar_albedo(addon):
    """Cycles' EON Oren-Nayar reflects less than rho for a colour (luts/diffuse.py), EEVEE's
    Lambert rho: greys 0.8 / 0.5 / 0.2 at Diffuse Roughness 0.5 and 1 read within 0.4% of Cycles
    with the node, up to 17.6% over it with the built-in (5.3.0); Cycles unchanged."""
    compat = importlib.import_module(ADDON + ".nodes.compat")
    if not compat.CYCLES_DIFFUSE_IS_EON:
        pytest.skip("this Cycles' rough diffuse is not EON's (nodes/compat.py)")
    greys = {f"Grey {rho}": {"Base Color": (rho, rho, rho, 1.0)} for rho in (0.8, 0.5, 0.2)}
    before, after, ours, builtin = furnace_rows("Rough diffuse", greys, [0.5, 1.0], ("EEVEE", "CYCLES"),
                                                column_input="Diffuse Roughness")
    assert np.array_equal(after.pixels["CYCLES"], before.pixels["CYCLES"])
    print(f"rough diffuse, floor divided out: ours mean {ours.mean():.4f} max {ours.max():.4f}; "
          f"built-in mean {builtin.mean():.4f} max {builtin.max():.4f}")
    assert ours.max() <= 0.01 and builtin.max() >= 0.1


@pytest.mark.endpoints
def test_features_eevee_cannot_show_leave_its_render_unchanged(coverage):
    """The node draws what it draws without thin film or diffuse roughness, as EEVEE's built-in
    does; Cycles gets them through its own Principled."""
    features, grid, _, after, _, scene = coverage
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    nodes = importlib.import_module(ADDON + ".nodes")
    ignored = ignored_by_eevee()
    changed = [name for name in ignored if name in features]
    for obj in (obj for obj in scene.objects if obj.type == "MESH"):
        feature = obj.name.rsplit(" r", 1)[0]
        material = obj.material_slots[0].material
        for node in nodes.convert.bsdf_nodes(material.node_tree) if feature in changed else ():
            for key, value in ignored[feature].items():
                node.inputs[key].default_value = value  # its twin follows
    bpy.context.view_layer.update()
    without = furnace.render(scene, "EEVEE", 16)
    for name in changed:
        row = list(features).index(name)
        for column in range(len(grid.roughness)):
            assert np.abs(grid.cell(without, row, column) - grid.cell(after.pixels["EEVEE"], row, column)).max() <= 1e-5
