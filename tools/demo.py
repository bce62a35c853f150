"""./dev demo [--out DIR]: the white furnace, rendered in EEVEE and Cycles.

Runs the add-on's own furnace operator (the same code an artist runs from the Render
menu): rows are the preset materials as plain GGX, EEVEE's built-in Multiscatter GGX and
the Compensated PBR node, columns roughness 0 to 1. Writes DIR/furnace.png (EEVEE left,
Cycles right, labelled), DIR/furnace.csv and furnace.json (every sphere's band means and
error), DIR/report.md, and prints a summary.
"""

import argparse
import json
import os
import time

import bpy
from common import addon_module

furnace = addon_module("scenes.furnace")
report = addon_module("scenes.report")
luts = addon_module("luts")


def main():
    parser = argparse.ArgumentParser(prog="./dev demo")
    parser.add_argument("--out", default="out/demo")
    parser.add_argument("--cycles-samples", type=int, default=64)
    args = parser.parse_args()
    out = os.path.abspath(args.out)
    start = time.perf_counter()
    table = luts.load()
    print(f"LUT: {table.width}x{table.height} RGBA float32, format {luts.FORMAT_VERSION}, "
          f"{table.metadata['cpbr_samples']} samples per texel ({table.metadata['cpbr_method']})")
    bpy.ops.compensated_pbr.furnace_scene(source="PRESETS", steps=6, world="WHITE", render="BOTH",
                                          cycles_samples=args.cycles_samples, directory=out)
    with open(os.path.join(out, "furnace.json")) as f:
        data = json.load(f)
    summary = report.worst_errors(data["spheres"])
    lines = format_summary(summary)
    seconds = data["meta"]["seconds"]
    timing = (f"renders: EEVEE {seconds['EEVEE']:.1f} s, Cycles {seconds['CYCLES']:.1f} s "
              f"({args.cycles_samples} samples); total {time.perf_counter() - start:.1f} s")
    write_report(os.path.join(out, "report.md"), lines, timing)
    print("EEVEE, max |error| per material and mode over roughness 0-1, centre and N.V~0.6 ring")
    print("(expected: 1 for white materials, Cycles' Multiscatter GGX for coloured ones):")
    for line in lines:
        print("  " + line)
    print(f"{timing} -> {out}")


def format_summary(summary):
    modes = list(furnace.MODES)
    lines = [f"{'material':18s}" + "".join(f"{furnace.MODES[m]:>28s}" for m in modes)]
    for preset in dict.fromkeys(p for p, _ in summary):
        lines.append(f"{preset:18s}" + "".join(f"{100 * summary[(preset, m)]:27.1f}%" for m in modes))
    return lines


def write_report(path, lines, timing):
    with open(path, "w") as f:
        f.write("# White furnace: EEVEE against the expected value\n\n![furnace](furnace.png)\n\n"
                "Left EEVEE, right Cycles. Expected: 1 for white materials, Cycles' Principled "
                "Multiscatter GGX for coloured ones. Largest per-channel relative error over "
                "roughness 0-1, at the sphere centre and where N.V is 0.6.\n\n```\n")
        f.write("\n".join(lines) + "\n```\n\n" + timing + "\n")


if __name__ == "__main__":
    main()
