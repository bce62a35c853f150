"""Furnace measurements: build a grid, render it in EEVEE and Cycles, read it back."""

import time

from .. import jobs
from ..pixels import render_pixels
from . import furnace, readout


class Measurement:
    """Band means of every sphere in both engines, with the rows that produced them."""

    def __init__(self, rows, roughness, grid, pixels, means, seconds):
        self.rows, self.roughness, self.grid = rows, roughness, grid
        self.pixels, self.means, self.seconds = pixels, means, seconds

    def row(self, preset, mode):
        return self.rows.index((preset, mode))


def measure(presets, modes, roughness, eevee_samples=4, cycles_samples=64, cell_px=64,
            lamp=False, lambert=False, engines=("EEVEE", "CYCLES"), labelled=False,
            name="Compensated PBR measurement"):
    """Render each preset in each mode ('GGX', 'MULTI_GGX', 'NODE'); with ``lambert`` a
    last row of white Lambertian spheres shows what the lighting itself delivers."""
    rows, builders = preset_rows(presets, modes)
    if lambert:
        rows.append(("Lambert", "DIFFUSE"))
        builders.append(("White Lambert", furnace.white_lambert))
    scene, grid = furnace.build_scene(name, builders, roughness, cell_px=cell_px, lamp=lamp,
                                      labelled=labelled)
    try:
        return render_all(scene, grid, rows, engines, eevee_samples, cycles_samples)
    finally:
        furnace.remove_scene(scene)


def preset_rows(presets, modes):
    """(keys, builders) for build_scene: each preset in each mode, keyed (preset, mode)."""
    keys, builders = [], []
    for preset in presets:
        for mode in modes:
            keys.append((preset, mode))
            builders.append((f"{preset} | {furnace.MODES[mode]}", _principled(preset, mode)))
    return keys, builders


def _principled(preset, mode):
    inputs = furnace.PRESETS[preset]
    return lambda r: furnace.principled_material(f"{preset} {mode} r{r:.2f}", inputs, r, mode)


def render_all(scene, grid, keys, engines, eevee_samples, cycles_samples):
    """Render ``scene`` in each engine and read every sphere back: a Measurement."""
    return jobs.run(render_steps(scene, grid, keys, engines, eevee_samples, cycles_samples))


def render_steps(scene, grid, keys, engines, eevee_samples, cycles_samples, steps=None):
    """``render_all`` as a job (``jobs``), one step an engine, counted on ``steps`` (a ``jobs.Counter``)."""
    steps = jobs.Counter(len(engines)) if steps is None else steps
    pixels, means, seconds = {}, {}, {}
    for engine in engines:
        yield steps.next(f"rendering in {'Cycles' if engine == 'CYCLES' else engine}")
        start = time.perf_counter()
        pixels[engine] = furnace.render(scene, engine, eevee_samples if engine == "EEVEE" else cycles_samples)
        seconds[engine] = time.perf_counter() - start
        means[engine] = readout.sphere_means(pixels[engine], grid)
    return Measurement(keys, list(grid.roughness), grid, pixels, means, seconds)


# The furnace's spheres see only the world, so in Cycles a glass sphere refracts once and shows
# the world straight through; EEVEE's refraction closure stands for the solid (in and out). So a
# transmissive sphere's reference is Cycles with that sphere alone visible to its own glossy and
# transmission rays, as many bounces as a glass needs, only its cell rendered.
SOLID_BOUNCES = 64


def solid_cycles(scene, grid, rows, samples, surface):
    """``surface`` (Cycles' render of the grid) with every sphere of ``rows`` (indices) rendered
    by Cycles as the solid it is."""
    solid = surface.copy()
    furnace.configure(scene, "CYCLES", samples)
    cycles, render = scene.cycles, scene.render
    cycles.max_bounces = cycles.glossy_bounces = cycles.transmission_bounces = SOLID_BOUNCES
    render.use_border, render.use_crop_to_border = True, False
    try:
        for row in rows:
            for column, rough in enumerate(grid.roughness):
                obj = scene.objects[furnace.sphere_name(grid.rows[row], rough)]
                obj.visible_glossy = obj.visible_transmission = True
                y, x = grid.top + row * grid.cell_px, grid.left + column * grid.cell_px
                render.border_min_x, render.border_max_x = x / grid.width, (x + grid.cell_px) / grid.width
                render.border_min_y = 1.0 - (y + grid.cell_px) / grid.height
                render.border_max_y = 1.0 - y / grid.height
                try:
                    grid.cell(solid, row, column)[...] = grid.cell(render_pixels(scene), row, column)
                finally:
                    obj.visible_glossy = obj.visible_transmission = False
    finally:
        render.use_border = False
    return solid


def disc_errors(before, after, grid, lambert=True, cycles=None):
    """EEVEE / Cycles - 1 per channel of each sphere's disc mean: (node, built-in), arrays (rows,
    columns, 3), from ``before`` (built-in EEVEE and Cycles) and ``after`` (converted EEVEE);
    ``cycles`` a Cycles image to use instead of ``before``'s (``solid_cycles``).
    With ``lambert`` the grid's last row is white Lambertian spheres, whose mean light (EEVEE's
    world-lighting floor) EEVEE is divided by, and it is left out."""
    cycles = readout.disc_means(before.pixels["CYCLES"] if cycles is None else cycles, grid)
    builtin = readout.disc_means(before.pixels["EEVEE"], grid)
    node = readout.disc_means(after.pixels["EEVEE"], grid)
    if lambert:
        floor = builtin[-1].mean(axis=-1)[:, None]
        cycles, builtin, node = cycles[:-1], builtin[:-1] / floor, node[:-1] / floor
    return node / cycles - 1, builtin / cycles - 1
