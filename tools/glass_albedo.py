"""Measure Cycles' Multiscatter GGX glass in a white furnace, the rows tests/luts holds:
./dev run tools/glass_albedo.py [--spp N] [--cell PX] --out FILE.npy

Flat quads, one per (N.V, IOR, base colour, specular tint) row and roughness column, each tilted
to its N.V, a Principled BSDF with Transmission Weight 1. The quads are seen only by the camera,
so what a quad refracts reaches the world at once: it reads its directional albedo, reflection
and refraction, which luts/shading.glass models (a black base: the reflection alone). Writes
rows (N.V, IOR, base, tinted, roughness, R, G, B), tinted meaning Specular Tint
``TINT``, and prints how far the model is from them.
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

def model(samples, table):
    """shading.glass for each row: reflection + refraction, R G B."""
    NoV, ior, base, tinted, roughness = samples[:, :5].T
    tint = np.where(tinted[:, None] > 0, np.array(TINT), 1.0)
    reflection, refraction = shading.glass(table, ior, NoV, roughness, base[:, None] * np.ones(3), tint)
    return reflection + refraction


def main():
    parser = argparse.ArgumentParser(prog="tools/glass_albedo.py")
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--cell", type=int, default=32)
    parser.add_argument("--out", required=True, help="write the measured rows here (.npy)")
    args = parser.parse_args()
    samples = measure(args.spp, args.cell)
    np.save(args.out, samples)
    error = model(samples, luts.load()) - samples[:, 5:]
    print(f"Blender {bpy.app.version_string}: the model against Cycles, max |error| {np.abs(error).max():.4f}, "
          f"relative {np.abs(error / samples[:, 5:]).max():.4f}")


if __name__ == "__main__":
    main()
