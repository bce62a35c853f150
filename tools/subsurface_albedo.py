"""Measure Cycles' random-walk subsurface albedo and fit the closed form ``luts/subsurface.py``
ships: ./dev run tools/subsurface_albedo.py [--spp N] [--out FILE.npy] [--load FILE.npy]

A sphere whose subsurface radius is far below its size (0.001 on the furnace's 0.9) scatters as
a half-space. In a uniform white world EEVEE's subsurface closure reflects its colour; Cycles'
random walk reflects k times it, k the ratio of its subsurface's light to a diffuse's of the same
base colour under the same specular (a sphere of Subsurface Weight 0 beside each row, its light
linear in the base colour: spec + c W). Each channel of a coloured base is one albedo, so six
colours give 18. Rows: Random Walk over roughness x IOR x anisotropy, Random Walk (Skin) over
subsurface IOR x anisotropy; prints the fits' errors and coefficients, writes the measured
(method, albedo, roughness, IOR, subsurface IOR, anisotropy, k) rows with --out.
"""

import argparse

import numpy as np
from common import addon_module

furnace = addon_module("scenes.furnace")
readout = addon_module("scenes.readout")
subsurface = addon_module("luts.subsurface")

COLOURS = [(0.05, 0.1, 0.2), (0.3, 0.4, 0.5), (0.6, 0.7, 0.8), (0.85, 0.9, 0.95), (1.0, 0.975, 0.925),
           (0.025, 0.25, 0.45)]
HALF_SPACE_RADIUS = 0.001


def grid_rows(method):
    """(roughness, IOR, subsurface IOR, anisotropy or None for the diffuse reference) per row."""
    if method == "RANDOM_WALK":
        return [(r, ior, 1.4, g) for ior in (1.3, 1.6, 2.2) for r in (0.0, 0.25, 0.5, 0.75, 1.0)
                for g in (None, 0.0, 0.45, 0.9)]
    return [(0.5, 1.5, 1.4, None)] + [(0.5, 1.5, sior, g) for sior in (1.2, 1.4, 1.6) for g in (0.0, 0.45, 0.9)]


def material_for(method, row):
    roughness, ior, subsurface_ior, anisotropy = row

    def make(column):
        inputs = {"Base Color": (*COLOURS[int(column)], 1.0), "IOR": ior,
                  "Subsurface Weight": 0.0 if anisotropy is None else 1.0,
                  "Subsurface Radius": (HALF_SPACE_RADIUS,) * 3, "Subsurface Scale": 1.0,
                  "Subsurface Anisotropy": anisotropy or 0.0}
        material = furnace.principled_material(f"Subsurface {row} {column}", inputs, roughness, "MULTI_GGX")
        principled = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
        principled.subsurface_method = method
        if method == "RANDOM_WALK_SKIN":  # the only walk that reads it (5.x shows it only then)
            principled.inputs["Subsurface IOR"].default_value = subsurface_ior
        return material
    return make


def measure(method, spp):
    rows = grid_rows(method)
    scene, grid = furnace.build_scene(f"Subsurface {method}", [(str(row), material_for(method, row)) for row in rows],
                                      list(range(len(COLOURS))), cell_px=48)
    means = readout.disc_means(furnace.render(scene, "CYCLES", spp), grid).reshape(len(rows), -1)
    furnace.remove_scene(scene)
    A = np.array(COLOURS).reshape(-1)
    samples = []
    for row, light in zip(rows, means):
        roughness, ior, subsurface_ior, anisotropy = row
        if anisotropy is None:
            W, spec = np.polyfit(A, light, 1)  # the diffuse's light: spec + A W
            continue
        k = (light - spec) / (W * A)
        samples += [(subsurface.METHODS.index(method), a, roughness, ior, subsurface_ior, anisotropy, kv) for a, kv in zip(A, k)]
    return np.array(samples)


def arguments(rows):
    """``subsurface.ratio``'s (A, roughness, IOR, anisotropy) of measured rows."""
    return rows[:, 1], rows[:, 2], rows[:, 3], rows[:, 5]


def fit(rows, method):
    """Least-squares coefficients of ``subsurface.ratio``'s polynomial, albedos below 0.05 left
    out (their light is within the noise), rounded as shipped."""
    used = rows[rows[:, 1] >= 0.05]
    coefficients = np.linalg.lstsq(subsurface.powers(*arguments(used), method), used[:, 6], rcond=None)[0]
    return np.round(coefficients.reshape(subsurface.A_DEGREE + 1, -1), 5)


def main():
    parser = argparse.ArgumentParser(prog="tools/subsurface_albedo.py")
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--out", default="", help="write the measured rows here (.npy)")
    parser.add_argument("--load", default="", help="fit rows an earlier run wrote instead of rendering")
    args = parser.parse_args()
    samples = np.load(args.load) if args.load else np.concatenate([measure(m, args.spp) for m in subsurface.METHODS])
    if args.out:
        np.save(args.out, samples)
    for index, method in enumerate(subsurface.METHODS):
        rows = samples[(samples[:, 0] == index) & (samples[:, 1] >= 0.05)]
        coefficients = fit(rows, method)
        for name, c in (("fit", coefficients), ("shipped", subsurface.COEFFICIENTS[method])):
            error = subsurface.ratio(*arguments(rows), method, c) - rows[:, 6]
            bright = rows[:, 1] >= 0.2
            print(f"{method} {name}: max |error| {np.abs(error).max():.4f} (albedo >= 0.2: "
                  f"{np.abs(error[bright]).max():.4f}), rms {np.sqrt((error ** 2).mean()):.4f}")
        print(f"{method} =", coefficients.tolist())


if __name__ == "__main__":
    main()
