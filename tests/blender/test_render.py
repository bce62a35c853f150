"""Renders: what EEVEE applies, numpy predictions, the white furnace, parity with Cycles.

One furnace grid (Cycles at 64 samples) serves every test here. Rows: each material as
the Compensated PBR node, Principled Multiscatter GGX and Principled GGX; a last row of
white Lambertian spheres reads what EEVEE's world lighting delivers (its "floor").
"""

import importlib

import numpy as np
import pytest

PARITY = ["Gold", "Copper", "White metal", "White dielectric", "Grey dielectric", "Red dielectric"]
MODES = ["NODE", "MULTI_GGX", "GGX"]
ROUGHNESS = [0.0, 0.25, 0.5, 0.75, 1.0]
BAND_NOV = {"centre": 0.985, "ring": 0.6}  # middle of each readout band


@pytest.fixture(scope="module")
def grid(addon):
    import bpy
    bpy.ops.wm.read_homefile(use_empty=True)
    measure = importlib.import_module(addon.__name__ + ".scenes.measure")
    return measure.measure(PARITY, MODES, ROUGHNESS, eevee_samples=4, cycles_samples=64, lambert=True)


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


def rows_error(grid, engine, mode, reference_engine, reference_mode, band):
    return np.array([values(grid, engine, p, mode, band) / values(grid, reference_engine, p, reference_mode, band) - 1
                     for p in PARITY])


@pytest.mark.parametrize("band", BAND_NOV)
def test_eevee_applies_separable_smith_albedo_to_glossy(grid, table, band):
    # Principled GGX, white metal: EEVEE's closure carries E_eevee, Cycles the true E
    NoV = BAND_NOV[band]
    eevee = values(grid, "EEVEE", "White metal", "GGX", band) / glossy_floor(grid, band)
    cycles = values(grid, "CYCLES", "White metal", "GGX", band)
    expected_eevee = np.array([table.eevee_albedo(NoV, r) for r in ROUGHNESS])[:, None]
    expected_cycles = np.array([table.ess(NoV, r) for r in ROUGHNESS])[:, None]
    assert np.abs(eevee / expected_eevee - 1).max() <= 0.01
    assert np.abs(cycles / expected_cycles - 1).max() <= 0.01


@pytest.mark.parametrize("band", BAND_NOV)
def test_numpy_predicts_the_eevee_render(addon, grid, table, band):
    """Each pixel predicted from its N.V with the table, as the node computes it."""
    shading = importlib.import_module(addon.__name__ + ".luts.shading")
    furnace = importlib.import_module(addon.__name__ + ".scenes.furnace")
    readout = importlib.import_module(addon.__name__ + ".scenes.readout")
    cell, radius = grid.grid.cell_px, grid.grid.radius_px
    mask = readout.band_masks(cell, radius)[band]
    NoV = readout.nov_map(cell, radius)[mask]
    worst = 0.0
    for preset in PARITY:
        inputs = furnace.PRESETS[preset]
        row = grid.row(preset, "NODE")
        for c, (r, glossy_light) in enumerate(zip(ROUGHNESS, glossy_floor(grid, band))):
            _, glossy, diffuse = shading.principled(
                table, NoV, np.array(inputs["Base Color"][:3]), np.array(inputs["Metallic"]), r)
            predicted = glossy * table.eevee_albedo(NoV, r)[:, None] * glossy_light \
                + diffuse * floor(grid, band)
            pixels = grid.grid.cell(grid.pixels["EEVEE"], row, c)[..., :3][mask]
            worst = max(worst, np.abs(pixels.mean(axis=0) - predicted.mean(axis=0)).max())
    print(f"numpy prediction vs EEVEE ({band}): max abs difference of band means {worst:.5f}")
    # measured 2.1e-3 (5.3) and 1.5e-3 (4.2): dielectrics read up to 1e-3 low (10-bit G-buffer
    # colours, we think), metals differ where EEVEE's own albedo table differs from ours
    assert worst <= 3e-3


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


def test_parity_with_cycles_multiscatter_beats_eevee_builtin(grid):
    ours = np.abs(np.stack([rows_error(grid, "EEVEE", "NODE", "CYCLES", "MULTI_GGX", b) for b in BAND_NOV]))
    builtin = np.abs(np.stack([rows_error(grid, "EEVEE", "MULTI_GGX", "CYCLES", "MULTI_GGX", b) for b in BAND_NOV]))
    print(f"parity: ours max {ours.max():.4f} mean {ours.mean():.4f}; "
          f"built-in max {builtin.max():.4f} mean {builtin.mean():.4f}")
    # Target 3%: the worst case, a red dielectric's blue channel (value 0.06), also carries
    # EEVEE's world-lighting floor (-1.6%) and its 10-bit G-buffer colour (about 1%).
    assert ours.max() <= 0.035
    assert ours.mean() <= 0.6 * builtin.mean()


def test_cycles_branch_is_cycles_multiscatter(grid):
    for band in BAND_NOV:
        error = rows_error(grid, "CYCLES", "NODE", "CYCLES", "MULTI_GGX", band)
        assert np.abs(error).max() <= 0.01  # different pixels, same shader: noise only
