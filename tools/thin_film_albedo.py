"""Measure Cycles' thin-film dielectric or metal in a white furnace, the rows tests/luts holds:
./dev run tools/thin_film_albedo.py [--spp N] [--cell PX] [--base V] [--metal] --out FILE.npy

Flat quads, one per (N.V, film thickness) row and roughness column, each tilted to its N.V, a
Principled BSDF (Multiscatter GGX, IOR 1.5, film IOR 1.33) of base colour ``--base`` (0: the
specular alone); with ``--metal``, Metallic 1 and each of METALS (base colour, specular tint)
in turn. In a uniform white world a quad reads its directional albedo; at roughness 0 that is
the film's reflectance at N.V, which luts/thin_film.py models. Writes rows (N.V, thickness nm,
roughness, R, G, B), with ``--metal`` (metal index, N.V, ...), and prints how far the model is
from the mirrors.
"""

import argparse

import bpy
import numpy as np
from common import addon_module, quad_albedos


furnace = addon_module("scenes.furnace")
compat = addon_module("nodes.compat")
thin_film = addon_module("luts.thin_film")
shading = addon_module("luts.shading")

NOV = [1.0, 0.85, 0.7, 0.5, 0.3, 0.15]
THICKNESS = [250.0, 500.0, 800.0]
ROUGHNESS = [0.0, 0.2, 0.5, 0.9]
# grey, gold and an edge-tinted copper (base colour, specular tint), the metals under a film
METALS = [((0.8, 0.8, 0.8), (1.0, 1.0, 1.0)), ((1.0, 0.766, 0.336), (1.0, 1.0, 1.0)),
          ((0.955, 0.638, 0.538), (0.9, 0.6, 0.5))]
METAL_ROUGHNESS = [0.0, 0.1, 0.3, 0.6]


def measure(spp, cell_px, inputs, roughness, name="Film"):
    rows = [(f"N.V {NoV:.2f} t {t:.0f}",
             (lambda t: lambda r: furnace.principled_material(
                 f"{name} {t:.0f} {r:.1f}", {**inputs, "Thin Film Thickness": t}, r, "MULTI_GGX"))(t))
            for NoV in NOV for t in THICKNESS]
    albedo = quad_albedos(f"{name} albedo", rows, roughness, spp, cell_px)
    return np.array([(NoV, t, r, *albedo[row, column])
                     for row, (NoV, t) in enumerate((NoV, t) for NoV in NOV for t in THICKNESS)
                     for column, r in enumerate(roughness)])


def measure_metals(spp, cell_px):
    return np.concatenate([np.insert(measure(spp, cell_px, {"Base Color": (*F0, 1.0), "Specular Tint": (*tint, 1.0),
                                                             "Metallic": 1.0}, METAL_ROUGHNESS, f"Metal {i}"), 0, i, axis=1)
                           for i, (F0, tint) in enumerate(METALS)])

def main():
    parser = argparse.ArgumentParser(prog="tools/thin_film_albedo.py")
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--cell", type=int, default=32)
    parser.add_argument("--base", type=float, default=0.0)
    parser.add_argument("--metal", action="store_true", help="the METALS under the film")
    parser.add_argument("--out", required=True, help="write the measured rows here (.npy)")
    args = parser.parse_args()
    if args.metal:
        samples = measure_metals(args.spp, args.cell)
        np.save(args.out, samples)
        mirror = samples[:, 3] == 0.0
        metal = samples[mirror, 0].astype(int)
        F0 = np.array([METALS[i][0] for i in metal])
        F82 = np.array([METALS[i][1] for i in metal]) * (F0 + (1.0 - F0) * shading.F82_SCHLICK)
        model = thin_film.metal_reflectance(samples[mirror, 1], samples[mirror, 2], F0, F82)
        print(f"Blender {bpy.app.version_string}: metal mirrors against the model, max |error| per channel",
              np.abs(model - samples[mirror, 4:]).max(axis=0))
        return
    samples = measure(args.spp, args.cell, {"Base Color": (args.base, args.base, args.base, 1.0)}, ROUGHNESS)
    np.save(args.out, samples)
    mirror = samples[:, 2] == 0.0
    if args.base == 0.0:
        model = thin_film.reflectance(samples[mirror, 0], samples[mirror, 1], model=compat.THIN_FILM_SENSITIVITY)
        print(f"Blender {bpy.app.version_string}: mirrors against the model, max |error| per channel",
              np.abs(model - samples[mirror, 3:]).max(axis=0))


if __name__ == "__main__":
    main()
