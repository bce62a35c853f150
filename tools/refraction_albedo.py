"""Measure Cycles' Refraction BSDF as a solid sphere in a white furnace, the rows tests/luts holds:
./dev run tools/refraction_albedo.py [--spp N] [--cell PX] [--distribution BECKMANN] --out FILE.npy

Spheres of a white Refraction BSDF (GGX, or Beckmann), one row per IOR and a column per roughness, each
rendered by Cycles as the solid it is (``scenes/measure.solid_cycles``: in, then out; the
refraction-only closure reflects nothing, so a path that meets total internal reflection ends),
read in bands of N.V: rows (IOR, roughness, N.V, R, G, B), against luts/refraction.solid_sphere.
"""

import argparse

import bpy
import numpy as np
from common import addon_module

furnace = addon_module("scenes.furnace")
coverage = addon_module("scenes.bsdf_coverage")
refraction = addon_module("luts.refraction")

IORS = [1.1, 1.33, 1.5, 2.0, 2.42]
ROUGHNESS = [0.0, 0.1, 0.2, 0.35, 0.5, 0.7, 0.9, 1.0]
NOV_BANDS = [(0.95, 1.0), (0.8, 0.9), (0.55, 0.65), (0.3, 0.4), (0.1, 0.2)]


def measure(spp, cell_px, distribution):
    measure, readout = addon_module("scenes.measure"), addon_module("scenes.readout")

    def material(ior):
        return lambda r: coverage.material(f"Refraction {ior} {r:.2f}", "ShaderNodeBsdfRefraction",
                                           {"Color": (1.0, 1.0, 1.0, 1.0), "IOR": ior}, {"distribution": distribution}, r)

    scene, grid = furnace.build_scene("Refraction", [(f"IOR {ior}", material(ior)) for ior in IORS],
                                      ROUGHNESS, cell_px=cell_px)
    solid = measure.solid_cycles(scene, grid, range(len(IORS)), spp, np.zeros((grid.height, grid.width, 4)))
    furnace.remove_scene(scene)
    NoV, disc = readout.nov_map(grid.cell_px, grid.radius_px), readout.disc_mask(grid.cell_px, grid.radius_px)
    rows = []
    for row, ior in enumerate(IORS):
        for column, r in enumerate(ROUGHNESS):
            cell = grid.cell(solid, row, column)[..., :3]
            for low, high in NOV_BANDS:
                band = disc & (NoV >= low) & (NoV <= high)
                if band.any():  # a small cell has no pixel in the grazing band
                    rows.append((ior, r, NoV[band].mean(), *cell[band].mean(axis=0)))
            rows.append((ior, r, -1.0, *cell[disc].mean(axis=0)))  # N.V -1: the whole disc
    return np.array(rows)


def main():
    parser = argparse.ArgumentParser(prog="tools/refraction_albedo.py")
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--cell", type=int, default=64)
    parser.add_argument("--distribution", default="GGX", choices=("GGX", "BECKMANN"))
    parser.add_argument("--out", required=True, help="write the measured rows here (.npy)")
    args = parser.parse_args()
    samples = measure(args.spp, args.cell, args.distribution)
    np.save(args.out, samples)
    bands = samples[:, 2] >= 0.0
    model = refraction.solid_sphere(samples[bands, 2], samples[bands, 1], samples[bands, 0],
                                    distribution=args.distribution)
    print(f"Blender {bpy.app.version_string}: the model against Cycles' bands, max |error| "
          f"{np.abs(model - samples[bands, 3]).max():.4f}")


if __name__ == "__main__":
    main()
