"""./dev demo [--out DIR]: the white furnace, rendered in EEVEE and Cycles.

Rows: each preset material as plain GGX, EEVEE's built-in Multiscatter GGX and the
Compensated PBR node; columns: roughness 0 to 1. Writes DIR/furnace.png (EEVEE left,
Cycles right, labelled), DIR/furnace.csv (every sphere's band means and error) and
DIR/report.md, and prints a summary.
"""

import argparse
import importlib
import os
import time

import numpy as np

ADDON = "bl_ext.user_default.compensated_pbr"
measure = importlib.import_module(ADDON + ".scenes.measure")
furnace = importlib.import_module(ADDON + ".scenes.furnace")
picture = importlib.import_module(ADDON + ".scenes.picture")
report = importlib.import_module(ADDON + ".scenes.report")
luts = importlib.import_module(ADDON + ".luts")

ROUGHNESS = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
MODES = ["GGX", "MULTI_GGX", "NODE"]
WHITE = {"White metal", "White dielectric"}


def expected(result, preset, band):
    """A white material must reflect all the white world; others are judged against
    Cycles' Multiscatter GGX, the reference."""
    if preset in WHITE:
        return np.ones((len(ROUGHNESS), 3))
    return result.means["CYCLES"][band][result.row(preset, "MULTI_GGX")]


def main():
    parser = argparse.ArgumentParser(prog="./dev demo")
    parser.add_argument("--out", default="out/demo")
    parser.add_argument("--cycles-samples", type=int, default=64)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    start = time.perf_counter()
    table = luts.load()
    print(f"LUT: {table.width}x{table.height} RGBA float32, format {luts.FORMAT_VERSION}, "
          f"{table.metadata['cpbr_samples']} samples per texel ({table.metadata['cpbr_method']})")
    result = measure.measure(list(furnace.PRESETS), MODES, ROUGHNESS, eevee_samples=4,
                             cycles_samples=args.cycles_samples, cell_px=64, labelled=True,
                             name="Compensated PBR demo")
    sheet = picture.side_by_side([picture.to_srgb8(result.pixels["EEVEE"]),
                                  picture.to_srgb8(result.pixels["CYCLES"])], gap=16)
    picture.write_png(os.path.join(args.out, "furnace.png"), sheet)
    rows = report.readout_rows(result, lambda preset, band: expected(result, preset, band))
    report.write_csv(os.path.join(args.out, "furnace.csv"), rows)
    summary = report.worst_errors(rows)
    write_report(result, summary, os.path.join(args.out, "report.md"))
    print("EEVEE max |error| per material and mode (centre and N.V~0.6 ring, all roughness):")
    for line in format_summary(summary):
        print("  " + line)
    print(f"renders: EEVEE {result.seconds['EEVEE']:.1f} s, Cycles {result.seconds['CYCLES']:.1f} s; "
          f"total {time.perf_counter() - start:.1f} s -> {args.out}")


def format_summary(summary):
    presets = list(dict.fromkeys(p for p, _ in summary))
    lines = [f"{'material':18s}" + "".join(f"{furnace.MODES[m]:>28s}" for m in MODES)]
    for preset in presets:
        lines.append(f"{preset:18s}" + "".join(f"{100 * summary[(preset, m)]:27.1f}%" for m in MODES))
    return lines


def write_report(result, summary, path):
    with open(path, "w") as f:
        f.write("# White furnace: EEVEE against the expected value\n\n")
        f.write("![furnace](furnace.png)\n\n")
        f.write("Left EEVEE, right Cycles. Expected value: 1 for white materials, Cycles' "
                "Principled Multiscatter GGX for coloured ones. Figures: the largest per-channel "
                "relative error over roughness 0-1, at the sphere centre and where N.V is 0.6.\n\n")
        f.write("| material | " + " | ".join(furnace.MODES[m] for m in MODES) + " |\n")
        f.write("|---|" + "---|" * len(MODES) + "\n")
        for preset in dict.fromkeys(p for p, _ in summary):
            f.write(f"| {preset} | " + " | ".join(f"{100 * summary[(preset, m)]:.1f}%" for m in MODES) + " |\n")
        f.write(f"\nRender time: EEVEE {result.seconds['EEVEE']:.1f} s, Cycles "
                f"{result.seconds['CYCLES']:.1f} s.\n")


if __name__ == "__main__":
    main()
