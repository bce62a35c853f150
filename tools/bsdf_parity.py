"""The BSDF coverage scene (scenes/bsdf_coverage.py: Glossy, Metallic, Glass, Sheen and Refraction
BSDFs) in a white world or under one of Blender's studio-light HDRIs: EEVEE before and after
converting against Cycles, each sphere's disc mean, the white Lambert row's floor divided out in
the white world. ./dev measure bsdfs [--world forest.exr] [--matched] [--cycles-samples N] [--rows TEXT] [--forward]

Glass and Refraction spheres are compared with Cycles rendering each as the solid it is
(``measure.solid_cycles``).
Prints per row the worst channel of EEVEE / Cycles - 1 per roughness, before and after, and per
node type the mean error before and after; with --forward, after converting, also EEVEE with every
material Blended (forward: no deferred colour store between the closure and the light)."""

import argparse

import bpy
import numpy as np
from common import addon_module, studio_world

coverage = addon_module("scenes.bsdf_coverage")
furnace = addon_module("scenes.furnace")
measure = addon_module("scenes.measure")
convert = addon_module("nodes.convert")


def main():
    parser = argparse.ArgumentParser(prog="tools/bsdf_parity.py")
    parser.add_argument("--world", default=None, help="a studio-light HDRI (default: a white world)")
    parser.add_argument("--matched", action="store_true")
    parser.add_argument("--cycles-samples", type=int, default=128)
    parser.add_argument("--rows", default="", help="only the rows whose label holds this text")
    parser.add_argument("--forward", action="store_true", help="also render the converted spheres Blended")
    args = parser.parse_args()
    rows = {label: spec for label, spec in coverage.available().items() if args.rows in label}
    scene, grid = coverage.build_scene(rows)
    if args.world:
        scene.world = studio_world(args.world)
    if args.matched:
        with bpy.context.temp_override(scene=scene):
            bpy.ops.compensated_pbr.match_cycles_lighting()
    keys = [(label, "ANY") for label in rows] + [("Lambert", "ANY")]
    before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, args.cycles_samples)
    report = convert.convert(sorted({s.material for o in scene.objects for s in o.material_slots if s.material},
                                    key=lambda m: m.name))
    after = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, args.cycles_samples)
    assert np.array_equal(after.pixels["CYCLES"], before.pixels["CYCLES"]), "Cycles changed"
    solid = measure.solid_cycles(scene, grid, coverage.transmissive_rows(rows), args.cycles_samples,
                                 before.pixels["CYCLES"])
    node, builtin = measure.disc_errors(before, after, grid, lambert=args.world is None, cycles=solid)
    forward = None
    if args.forward:
        for material in bpy.data.materials:
            material.surface_render_method = "BLENDED"
        blended = measure.render_all(scene, grid, keys, ("EEVEE",), 16, args.cycles_samples)
        forward, _ = measure.disc_errors(before, blended, grid, lambert=args.world is None, cycles=solid)
    if args.world:  # no floor row to divide out: leave the Lambert row out
        node, builtin = node[:-1], builtin[:-1]
        forward = forward if forward is None else forward[:-1]
    world = args.world or "white world"
    print(f"{report.summary('Converted')}\n\n| sphere ({world}, Blender {bpy.app.version_string}; roughness "
          f"{' / '.join(map(str, grid.roughness))}) | EEVEE before | after |"
          + (" after, Blended |\n|---|---|---|---|" if args.forward else "\n|---|---|---|"))
    worst = lambda errors: max(errors, key=abs)  # noqa: E731
    by_type = {}
    for row, label in enumerate(rows):
        print(f"| {label} | " + " | ".join(" / ".join(f"{worst(e):+.1%}" for e in errors[row])
                                            for errors in (builtin, node, forward) if errors is not None) + " |")
        kind = rows[label][0].removeprefix("ShaderNodeBsdf") + (
            " conductor" if "PHYSICAL_CONDUCTOR" in rows[label][2].values() else "")
        by_type.setdefault(kind, []).append(row)
    print("\n| node type | mean error before | after | worst sphere after |\n|---|---|---|---|")
    for kind, indices in by_type.items():
        b, n = np.abs(builtin[indices]).max(axis=-1), np.abs(node[indices]).max(axis=-1)
        print(f"| {kind} | {b.mean():.2%} | {n.mean():.2%} | {n.max():.2%} |")
    furnace.remove_scene(scene)


main()
