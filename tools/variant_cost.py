"""What each group variant costs in EEVEE against the built-in Principled BSDF (or, for the other
BSDF nodes, against EEVEE's own node of that type):

    ./dev measure variants [--variants metal dielectric ...] [--world furnace city]
        [--samples 4] [--out FILE]

Each (variant, world) is measured in a fresh process: a warm-up render of one Lambertian
sphere (EEVEE's own shaders, the world), then 30 spheres (6 colours x 5 roughness values)
with the built-in Principled BSDF (Multiscatter GGX) and the same spheres converted, each
rendered once (material shader compilation included; which side goes first alternates
between two processes), then both by turns, seven times each, so that the machine's drift
reaches both alike. Per side: the first render, and the best and the median of the seven
after it (this machine's render times drift by 10% within a process). Prints a table and writes the rows as JSON to --out.
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np
from common import addon_module, studio_world

ROUNDS = 7  # built-in and node rendered by turns after the first render of each
COLOURS = [(1.0, 0.766, 0.336), (0.955, 0.638, 0.538), (1.0, 1.0, 1.0), (0.5, 0.5, 0.5),
           (0.8, 0.05, 0.05), (0.1, 0.3, 0.8)]
ROUGHNESS = [0.1, 0.3, 0.5, 0.7, 0.9]
VARIANTS = {  # variant: the Principled inputs of one colour's row
    "metal": lambda c: {"Base Color": (*c, 1.0), "Metallic": 1.0},
    "dielectric": lambda c: {"Base Color": (*c, 1.0), "Metallic": 0.0},
    "metal, dielectric": lambda c: {"Base Color": (*c, 1.0), "Metallic": 0.5},
    "metal, anisotropic": lambda c: {"Base Color": (*c, 1.0), "Metallic": 1.0, "Anisotropic": 0.8},
    "metal, edge tint": lambda c: {"Base Color": (*c, 1.0), "Metallic": 1.0, "Specular Tint": (0.9, 0.5, 0.2, 1.0)},
    "dielectric, coat": lambda c: {"Base Color": (*c, 1.0), "Coat Weight": 0.5, "Coat Roughness": 0.1},
    "dielectric, emission": lambda c: {"Base Color": (*c, 1.0), "Emission Color": (*c, 1.0),
                                       "Emission Strength": 0.3},
    "dielectric, alpha": lambda c: {"Base Color": (*c, 1.0), "Alpha": 0.5},
    "sheen, dielectric": lambda c: {"Base Color": (*c, 1.0), "Sheen Weight": 1.0, "Sheen Roughness": 0.3},
    "dielectric, subsurface": lambda c: {"Base Color": (*c, 1.0), "Subsurface Weight": 1.0},
    "transmission": lambda c: {"Base Color": (*c, 1.0), "Transmission Weight": 1.0},
    "dielectric, thin film": lambda c: {"Base Color": (*c, 1.0), "Thin Film Thickness": 500.0},
    "metal, thin film": lambda c: {"Base Color": (*c, 1.0), "Metallic": 1.0, "Thin Film Thickness": 500.0},  # 5.0 on
    "dielectric, rough diffuse": lambda c: {"Base Color": (*c, 1.0), "Diffuse Roughness": 1.0},  # 5.1 on
}
# other BSDF nodes (scenes/bsdf_coverage.py): variant: (node type, its inputs of one colour's row,
# its settings, the lobes its twin holds)
NODES = {
    "Glossy BSDF": ("ShaderNodeBsdfGlossy", lambda c: {"Color": (*c, 1.0)}, {}, "glossy"),
    "Metallic BSDF": ("ShaderNodeBsdfMetallic", lambda c: {"Base Color": (*c, 1.0)}, {"fresnel_type": "F82"},
                      "metal, edge tint"),
    "Physical Conductor": ("ShaderNodeBsdfMetallic", lambda c: {}, {"fresnel_type": "PHYSICAL_CONDUCTOR"},
                           "metal, edge tint"),
    "Refraction BSDF": ("ShaderNodeBsdfRefraction", lambda c: {"Color": (*c, 1.0)}, {"distribution": "GGX"},
                        "refraction"),
    "Refraction BSDF, Beckmann": ("ShaderNodeBsdfRefraction", lambda c: {"Color": (*c, 1.0)},
                                  {"distribution": "BECKMANN"}, "Beckmann refraction"),
}


def _material(variant, name, colour, roughness, mode):
    """A sphere's material: the Principled of ``variant``'s inputs or its node (NODES), built in
    with Multiscatter GGX or converted (``mode`` NODE)."""
    if variant not in NODES:
        return addon_module("scenes.furnace").principled_material(name, VARIANTS[variant](colour), roughness, mode)
    bl_idname, inputs, settings, _ = NODES[variant]
    material = addon_module("scenes.bsdf_coverage").material(name, bl_idname, inputs(colour), settings, roughness)
    if mode == "NODE":
        addon_module("nodes.convert").convert([material])
    return material


def measure_in_this_process(variant, world_name, samples, cell, node_first):
    import bpy
    furnace = addon_module("scenes.furnace")
    library = addon_module("nodes.library")
    pixels = addon_module("pixels")
    bpy.ops.wm.read_homefile(use_empty=True)
    world = 1.0
    if world_name != "furnace":
        world = studio_world(world_name)

    def scene_of(mode):
        rows = [(f"{mode} {i}", (lambda i: lambda r: _material(variant, f"{mode} {i} {r}", COLOURS[i], r, mode))(i))
                for i in range(len(COLOURS))]
        scene, _ = furnace.build_scene(f"cost {mode}", rows, ROUGHNESS, cell, world=world)
        furnace.configure(scene, "EEVEE", samples)
        return scene

    warm, _ = furnace.build_scene("warm-up", [("Lambert", lambda r: furnace.shader_material(
        "Lambert", "ShaderNodeBsdfDiffuse", (1.0, 1.0, 1.0)))], [0.5], world=world)
    furnace.configure(warm, "EEVEE", samples)
    pixels.render_pixels(warm)
    result = {"variant": variant, "world": world_name, "samples": samples, "cell": cell, "node_first": node_first,
              "version": bpy.app.version_string}
    scenes = {mode: scene_of(mode) for mode in (("NODE", "MULTI_GGX") if node_first else ("MULTI_GGX", "NODE"))}
    groups = {n.node_tree for o in scenes["NODE"].objects if o.material_slots
              for n in library.group_nodes(o.material_slots[0].material)}
    lobes = NODES[variant][3] if variant in NODES else variant
    assert [library.carried(g) for g in groups] == [frozenset(lobes.split(", "))], groups
    result["nodes"] = len(next(iter(groups)).nodes)
    times = {mode: [] for mode in scenes}
    for _ in range(1 + ROUNDS):  # the first round compiles each side's shaders
        for mode, scene in scenes.items():
            start = time.perf_counter()
            pixels.render_pixels(scene)
            times[mode].append(time.perf_counter() - start)
    for mode, seconds in times.items():
        best = min(seconds[1:])
        result["node" if mode == "NODE" else "builtin"] = {
            "first": seconds[0], "render": best, "median": float(np.median(seconds[1:])), "all": seconds,
            "compile": seconds[0] - best}
    return result


def in_fresh_process(variant, world, samples, cell, node_first):
    """Run this file for one measurement in a new Blender process; its JSON result."""
    import tempfile

    import bpy
    out = tempfile.mktemp(suffix=".json")
    args = [__file__, "--one", variant, "--world", world, "--samples", str(samples), "--cell", str(cell), "--out", out]
    if node_first:
        args.append("--node-first")
    runner = os.path.join(os.path.dirname(os.path.abspath(__file__)), "blender_run.py")
    if bpy.app.binary_path:
        command = [bpy.app.binary_path, "--background", "--factory-startup", "--python-exit-code", "1",
                   "--python", runner, "--", *args]
    else:
        command = [sys.executable, runner, *args]
    subprocess.run(command, check=True, capture_output=True)
    with open(out) as f:
        return json.load(f)


def study(variants=tuple(VARIANTS), worlds=("furnace", "city"), samples=4, cell=64):
    """Every (variant, world) in two fresh processes (built-in first, then node first); per
    side the lower first render and the lower best-of-three of the two."""
    rows = []
    for world in worlds:
        for variant in variants:
            runs = [in_fresh_process(variant, world, samples, cell, node_first) for node_first in (False, True)]
            row = dict(runs[0])
            for key in ("node", "builtin"):
                row[key] = {k: min(run[key][k] for run in runs) for k in ("first", "render")}
                row[key]["median"] = float(np.median([t for run in runs for t in run[key]["all"][1:]]))
                row[key]["compile"] = row[key]["first"] - row[key]["render"]
            rows.append(row)
            print(table_row(row), flush=True)
    return rows


def table_row(row):
    n, b = row["node"], row["builtin"]
    return (f"| {row['variant']} | {row['world']} | {row['nodes']} | {b['render']:.2f} | {n['render']:.2f} | "
            f"{n['render'] / b['render']:.3f} | {n['median'] / b['median']:.3f} | {b['first']:.1f} | "
            f"{n['first']:.1f} |")


HEADER = ("| variant | world | group nodes | built-in best s | node best s | ratio of bests | ratio of medians | "
          "built-in first render s | node first render s |\n|---|---|---|---|---|---|---|---|---|")


def main():
    parser = argparse.ArgumentParser(prog="tools/variant_cost.py")
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=[*VARIANTS, *NODES])
    parser.add_argument("--world", nargs="+", default=["furnace", "city"])
    parser.add_argument("--samples", type=int, default=4)
    parser.add_argument("--cell", type=int, default=64, help="pixels per sphere cell")
    parser.add_argument("--out")
    parser.add_argument("--one", help=argparse.SUPPRESS)  # one measurement, in this process
    parser.add_argument("--node-first", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        result = measure_in_this_process(args.one, args.world[0], args.samples, args.cell, args.node_first)
    else:
        print(HEADER)
        result = study(args.variants, args.world, args.samples, args.cell)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
