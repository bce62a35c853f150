"""Measure Cycles' Multiscatter GGX glass in a white furnace, the rows tests/luts holds:
./dev run tools/glass_albedo.py [--solid | --white] [--spp N] [--cell PX] --out FILE.npy

Flat quads, one per (N.V, IOR, base colour, specular tint) row and roughness column, each tilted
to its N.V, a Principled BSDF with Transmission Weight 1. The quads are seen only by the camera,
so what a quad refracts reaches the world at once: it reads its directional albedo, reflection
and refraction, which luts/shading.glass models (a black base: the reflection alone). Writes
rows (N.V, IOR, base, tinted, roughness, R, G, B), tinted meaning Specular Tint
``TINT``, and prints how far the model is from them.

With ``--solid``: spheres of tinted glass, each rendered by Cycles as the solid it is
(``scenes/measure.solid_cycles``: in, around inside, out), read in bands of N.V: rows (IOR,
base R, G, B, roughness, N.V, R, G, B) against luts/shading.glass with the interior's M(c)
(``glass_interior``). With ``--white``: the same rows for white solids over WHITE_IORS, where
Cycles' rough interior loses light at high IOR.
"""

import argparse

import bpy
import numpy as np
from common import addon_module, quad_albedos


furnace = addon_module("scenes.furnace")
luts = addon_module("luts")
shading = addon_module("luts.shading")

NOV = [1.0, 0.7, 0.4, 0.15]
# (IOR, base colour, specular tinted)
MATERIALS = [(ior, base, False) for ior in (1.33, 1.5, 2.0) for base in (0.0, 0.25, 1.0)] + \
            [(1.5, 0.0, True), (1.5, 1.0, True)]
ROUGHNESS = [0.0, 0.2, 0.5, 0.9, 1.0]
TINT = (1.0, 0.5, 0.25)


def measure(spp, cell_px):
    def material(ior, base, tinted):
        inputs = {"Base Color": (base, base, base, 1.0), "Transmission Weight": 1.0, "IOR": ior}
        if tinted:
            inputs["Specular Tint"] = (*TINT, 1.0)
        return lambda r: furnace.principled_material(f"Glass {ior} {base} {tinted} {r:.1f}", inputs, r, "MULTI_GGX")

    keys = [(NoV, *spec) for NoV in NOV for spec in MATERIALS]
    rows = [(f"N.V {NoV:.2f} {ior} {base} {tinted}", material(ior, base, tinted)) for NoV, ior, base, tinted in keys]
    albedo = quad_albedos("Glass albedo", rows, ROUGHNESS, spp, cell_px)
    return np.array([(NoV, ior, base, float(tinted), r, *albedo[row, column])
                     for row, (NoV, ior, base, tinted) in enumerate(keys) for column, r in enumerate(ROUGHNESS)])

SOLID_IORS = [1.2, 1.5, 2.0]
SOLID_BASES = [(0.8, 0.3, 0.1), (0.5, 0.1, 0.02), (1.0, 1.0, 1.0)]
SOLID_ROUGHNESS = [0.2, 0.4, 0.6, 0.8, 0.9, 1.0]
NOV_BANDS = [(0.95, 1.0), (0.8, 0.9), (0.55, 0.65), (0.3, 0.4)]
WHITE_IORS = [1.1, 1.2, 1.33, 1.5, 1.8, 2.0, 2.2, 2.42, 2.7, 3.0]


def measure_solid(spp, cell_px, keys=None):
    measure, readout = addon_module("scenes.measure"), addon_module("scenes.readout")

    def material(ior, base):
        inputs = {"Base Color": (*base, 1.0), "Transmission Weight": 1.0, "IOR": ior}
        return lambda r: furnace.principled_material(f"Solid {ior} {base} {r:.1f}", inputs, r, "MULTI_GGX")

    keys = keys or [(ior, base) for ior in SOLID_IORS for base in SOLID_BASES]
    scene, grid = furnace.build_scene("Solid glass", [(f"{ior} {base}", material(ior, base)) for ior, base in keys],
                                      SOLID_ROUGHNESS, cell_px=cell_px)
    solid = measure.solid_cycles(scene, grid, range(len(keys)), spp, np.zeros((grid.height, grid.width, 4)))
    furnace.remove_scene(scene)
    NoV, disc = readout.nov_map(grid.cell_px, grid.radius_px), readout.disc_mask(grid.cell_px, grid.radius_px)
    rows = []
    for row, (ior, base) in enumerate(keys):
        for column, r in enumerate(SOLID_ROUGHNESS):
            cell = grid.cell(solid, row, column)[..., :3]
            for low, high in NOV_BANDS:
                band = disc & (NoV >= low) & (NoV <= high)
                rows.append((ior, *base, r, NoV[band].mean(), *cell[band].mean(axis=0)))
    return np.array(rows)


def model_solid(samples, table):
    """luts/shading.solid_glass for each solid row, R G B."""
    ior, base, roughness, NoV = samples[:, 0], samples[:, 1:4], samples[:, 4], samples[:, 5]
    return shading.solid_glass(table, ior, NoV, roughness, base)


def model(samples, table):
    """shading.glass for each row: reflection + refraction, R G B."""
    NoV, ior, base, tinted, roughness = samples[:, :5].T
    tint = np.where(tinted[:, None] > 0, np.array(TINT), 1.0)
    reflection, refraction = shading.glass(table, ior, NoV, roughness, base[:, None] * np.ones(3), tint)
    return reflection + refraction


def main():
    parser = argparse.ArgumentParser(prog="tools/glass_albedo.py")
    parser.add_argument("--solid", action="store_true", help="solid spheres of tinted glass instead of quads")
    parser.add_argument("--white", action="store_true", help="solid spheres of white glass at WHITE_IORS")
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--cell", type=int, default=32)
    parser.add_argument("--out", required=True, help="write the measured rows here (.npy)")
    args = parser.parse_args()
    if args.solid or args.white:
        keys = [(ior, (1.0, 1.0, 1.0)) for ior in WHITE_IORS] if args.white else None
        samples = measure_solid(args.spp, 2 * args.cell, keys)
        error = model_solid(samples, luts.load()) - samples[:, 6:]
        measured = samples[:, 6:]
    else:
        samples = measure(args.spp, args.cell)
        error = model(samples, luts.load()) - samples[:, 5:]
        measured = samples[:, 5:]
    np.save(args.out, samples)
    print(f"Blender {bpy.app.version_string}: the model against Cycles, max |error| {np.abs(error).max():.4f}, "
          f"relative {np.abs(error / measured).max():.4f}")


if __name__ == "__main__":
    main()
