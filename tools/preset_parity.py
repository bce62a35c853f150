"""Published material presets (scenes/presets.py) as authored and 0.3 rougher, EEVEE (built-in
Principled, then converted) against Cycles, each sphere's light averaged over its disc:

    ./dev measure presets [--worlds white forest city] [--cell 100] [--cycles-samples 256]
        [--out FILE]

A glass (a preset with transmission) is compared with Cycles rendering its sphere as the solid
it is (``measure.solid_cycles``: in and out, as EEVEE's refraction closure draws it), where the
furnace's Cycles, whose spheres only the camera sees, would refract it once. In the white world
EEVEE's lighting floor (what a white Lambertian sphere receives) is divided out, as in the
coverage scene; under an HDRI nothing is. Error: the largest over the channels
of |EEVEE / Cycles - 1|. Prints a table per world (node and built-in, as authored / rougher),
the spheres where the node is further from Cycles than the built-in by more than 0.5%, and
writes every sphere's figures as JSON to --out.
"""

import argparse
import json

import bpy
import numpy as np
from common import addon_module, studio_world

presets = addon_module("scenes.presets")
measure = addon_module("scenes.measure")
readout = addon_module("scenes.readout")
furnace = addon_module("scenes.furnace")
convert = addon_module("nodes.convert")


def measure_world(world_name, cell_px, cycles_samples):
    bpy.ops.wm.read_homefile(use_empty=True)
    world = 1.0 if world_name == "white" else studio_world(world_name)
    scene, grid = presets.build_scene(world, cell_px, lambert=world_name == "white")
    keys = [(name, "ANY") for name in grid.rows]
    before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, cycles_samples)
    solid = measure.solid_cycles(scene, grid, presets.transmissive(), cycles_samples, before.pixels["CYCLES"])
    materials = {slot.material for obj in scene.objects for slot in obj.material_slots
                 if obj.type == "MESH" and not obj.name.startswith("Lambert")}
    report = convert.convert(sorted(materials, key=lambda m: m.name))
    after = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, cycles_samples)
    node, builtin = measure.disc_errors(before, after, grid, lambert=world_name == "white", cycles=solid)
    cycles = readout.disc_means(solid, grid)
    rows = {name: {"cycles": cycles[row].tolist(), "node": node[row].tolist(), "built-in": builtin[row].tolist()}
            for row, name in enumerate(presets.PRESETS)}
    furnace.remove_scene(scene)
    return {"converted": len(report.converted), "skipped": len(report.skipped),
            "cycles unchanged": bool(np.array_equal(before.pixels["CYCLES"], after.pixels["CYCLES"])),
            "rows": rows}


def worst(errors):
    return max(abs(e) for e in errors)


def main():
    parser = argparse.ArgumentParser(prog="tools/preset_parity.py")
    parser.add_argument("--worlds", nargs="+", default=["white", "forest", "city"])
    parser.add_argument("--cell", type=int, default=100)
    parser.add_argument("--cycles-samples", type=int, default=256)
    parser.add_argument("--out")
    args = parser.parse_args()
    found = {}
    for world in args.worlds:
        result = found[world] = measure_world(world, args.cell, args.cycles_samples)
        print(f"\n{world} (Blender {bpy.app.version_string}, {args.cell}-pixel spheres, Cycles {args.cycles_samples}): "
              f"{result['converted']} materials converted, {result['skipped']} skipped, Cycles unchanged: "
              f"{result['cycles unchanged']}")
        print("| preset | node (as authored / +0.3) | built-in | node - built-in, worst |\n|---|---|---|---|")
        node_all, builtin_all, over = [], [], []
        for name, row in result["rows"].items():
            node = [worst(e) for e in row["node"]]
            builtin = [worst(e) for e in row["built-in"]]
            node_all += node
            builtin_all += builtin
            over += [(name, c, n - b) for c, (n, b) in enumerate(zip(node, builtin)) if n - b > 0.005]
            print(f"| {name} | {node[0]:.1%} / {node[1]:.1%} | {builtin[0]:.1%} / {builtin[1]:.1%} | "
                  f"{max(n - b for n, b in zip(node, builtin)):+.1%} |")
        print(f"mean: node {np.mean(node_all):.2%}, built-in {np.mean(builtin_all):.2%}; "
              f"{len(over)} of {len(node_all)} spheres further than the built-in by more than 0.5%: "
              + ", ".join(f"{name} ({'+0.3' if c else 'as authored'}, {d:+.1%})" for name, c, d in over))
    if args.out:
        with open(args.out, "w") as f:
            json.dump(found, f, indent=1)


main()
