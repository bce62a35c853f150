"""Measure Cycles' thin-film dielectric in a white furnace, the rows tests/luts holds:
./dev run tools/thin_film_albedo.py [--spp N] [--cell PX] [--base V] --out FILE.npy

Flat quads, one per (N.V, film thickness) row and roughness column, each tilted to its N.V, a
Principled BSDF (Multiscatter GGX, IOR 1.5, film IOR 1.33) of base colour ``--base`` (0: the
specular alone). In a uniform white world a quad reads its directional albedo; at roughness 0
that is the film's reflectance at N.V, which luts/thin_film.py models. Writes rows
(N.V, thickness nm, roughness, R, G, B) and prints how far the model is from the mirrors.
"""

import argparse

import bpy
import numpy as np
from common import addon_module, quad_albedos


furnace = addon_module("scenes.furnace")
compat = addon_module("nodes.compat")
thin_film = addon_module("luts.thin_film")

NOV = [1.0, 0.85, 0.7, 0.5, 0.3, 0.15]
THICKNESS = [250.0, 500.0, 800.0]
ROUGHNESS = [0.0, 0.2, 0.5, 0.9]


def measure(spp, cell_px, base):
    rows = [(f"N.V {NoV:.2f} t {t:.0f}",
             (lambda t: lambda r: furnace.principled_material(
                 f"Film {t:.0f} {r:.1f}", {"Base Color": (base, base, base, 1.0), "Thin Film Thickness": t},
                 r, "MULTI_GGX"))(t))
            for NoV in NOV for t in THICKNESS]
    albedo = quad_albedos("Thin film albedo", rows, ROUGHNESS, spp, cell_px)
    return np.array([(NoV, t, r, *albedo[row, column])
                     for row, (NoV, t) in enumerate((NoV, t) for NoV in NOV for t in THICKNESS)
                     for column, r in enumerate(ROUGHNESS)])

def main():
    parser = argparse.ArgumentParser(prog="tools/thin_film_albedo.py")
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--cell", type=int, default=32)
    parser.add_argument("--base", type=float, default=0.0)
    parser.add_argument("--out", required=True, help="write the measured rows here (.npy)")
    args = parser.parse_args()
    samples = measure(args.spp, args.cell, args.base)
    np.save(args.out, samples)
    mirror = samples[:, 2] == 0.0
    if args.base == 0.0:
        model = thin_film.reflectance(samples[mirror, 0], samples[mirror, 1], model=compat.THIN_FILM_SENSITIVITY)
        print(f"Blender {bpy.app.version_string}: mirrors against the model, max |error| per channel",
              np.abs(model - samples[mirror, 3:]).max(axis=0))


if __name__ == "__main__":
    main()
