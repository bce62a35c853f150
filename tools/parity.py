"""Parity with Cycles: ./dev measure parity [--samples N] [--out FILE]

Spheres of gold, copper, white metal and white, grey and red dielectric, roughness 0 to 1,
lit only by a uniform white world (and again by one large area lamp, shadows off, black world).
EEVEE with the Compensated PBR node and EEVEE's built-in Multiscatter GGX are compared
with Cycles' Principled Multiscatter GGX, per channel, at the sphere centre and where
N.V is about 0.6. Writes a Markdown report (default docs/parity.md).
"""

import argparse
import os

import bpy
import numpy as np
from common import addon_module

measure = addon_module("scenes.measure")
PRESETS = ["Gold", "Copper", "White metal", "White dielectric", "Grey dielectric", "Red dielectric"]
ROUGHNESS = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
BANDS = ("centre", "ring")


def errors(result, mode):
    """|EEVEE(mode) / Cycles(Multiscatter GGX) - 1|: (presets, bands, roughness, 3).

    The reference is the Cycles render of the same row: for a NODE row that is Cycles'
    Principled Multiscatter GGX (the node's Cycles output), and under a lamp each row sees
    the lamp from its own place, so rows must not be compared with one another."""
    out = []
    for preset in PRESETS:
        per_band = []
        for band in BANDS:
            eevee = result.means["EEVEE"][band][result.row(preset, mode)]
            cycles = result.means["CYCLES"][band][result.row(preset, mode)]
            per_band.append(np.abs(eevee / np.maximum(cycles, 1e-6) - 1.0))
        out.append(per_band)
    return np.array(out)


def section(title, result, skip_mirror):
    ours, builtin = errors(result, "NODE"), errors(result, "MULTI_GGX")
    columns = slice(1, None) if skip_mirror else slice(None)
    ours, builtin = ours[:, :, columns], builtin[:, :, columns]
    roughness = ROUGHNESS[columns]
    lines = [f"## {title}", "",
             f"Max per-channel relative error: Compensated PBR / built-in. Cycles {result.samples} "
             f"samples; EEVEE {result.seconds['EEVEE']:.1f} s, Cycles {result.seconds['CYCLES']:.1f} s.", ""]
    for b, band in enumerate(BANDS):
        lines += [f"{'Sphere centre (N.V > 0.97)' if band == 'centre' else 'Ring, N.V 0.55-0.65'}:", "",
                  "| material | " + " | ".join(f"r {r:.1f}" for r in roughness) + " |",
                  "|---|" + "---|" * len(roughness)]
        for p, preset in enumerate(PRESETS):
            cells = [f"{100 * ours[p, b, c].max():.1f}% / {100 * builtin[p, b, c].max():.1f}%"
                     for c in range(len(roughness))]
            lines.append(f"| {preset} | " + " | ".join(cells) + " |")
        lines += ["", f"**{band}: Compensated PBR max {100 * ours[:, b].max():.2f}%, mean "
                  f"{100 * ours[:, b].mean():.2f}%; built-in max {100 * builtin[:, b].max():.2f}%, "
                  f"mean {100 * builtin[:, b].mean():.2f}%.**", ""]
        print(f"{title}, {band}: ours max {100 * ours[:, b].max():.2f}% mean {100 * ours[:, b].mean():.2f}%; "
              f"built-in max {100 * builtin[:, b].max():.2f}% mean {100 * builtin[:, b].mean():.2f}%")
    lines += [f"**Both bands: Compensated PBR max {100 * ours.max():.2f}%, mean {100 * ours.mean():.2f}%; "
              f"built-in max {100 * builtin.max():.2f}%, mean {100 * builtin.mean():.2f}%.**", ""]
    return lines


def main():
    parser = argparse.ArgumentParser(prog="tools/parity.py")
    parser.add_argument("--samples", type=int, default=256)
    parser.add_argument("--out", default=os.path.join("docs", "parity.md"))
    args = parser.parse_args()
    report = ["# Parity with Cycles' Multiscatter GGX", "",
              f"Measured with `./dev measure parity --samples {args.samples}` on Blender "
              f"{bpy.app.version_string} (bpy module; EEVEE through Mesa's software OpenGL, Cycles on CPU).", ""]
    for title, lamp in (("Uniform white world", False), ("Area lamp, shadows off, black world", True)):
        result = measure.measure(PRESETS, ["NODE", "MULTI_GGX"], ROUGHNESS, eevee_samples=4,
                                 cycles_samples=args.samples, lambert=not lamp, lamp=lamp)
        result.samples = args.samples
        lines = section(title, result, skip_mirror=lamp)
        report += lines
        if not lamp:
            floor = {band: result.means["EEVEE"][band][result.row("Lambert", "DIFFUSE")].mean(axis=0)
                     for band in BANDS}
            report += ["What EEVEE's world lighting delivers to a white Lambertian sphere (RGB), "
                       "the floor under every non-mirror surface: " + "; ".join(
                           f"{band} {np.round(value, 4).tolist()}" for band, value in floor.items()), ""]
        else:
            report += ["Roughness 0 is left out under the lamp: a mirror shows the lamp itself, not a lit surface.", ""]
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(report))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
