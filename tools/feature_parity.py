"""The coverage scene (scenes/coverage.py) under one of Blender's studio-light HDRIs: EEVEE
(built-in Principled, then converted) against Cycles, each sphere's light averaged over its disc:
./dev measure features [--world forest.exr] [--matched] [--metals | --diamond]
    [--cycles-samples N] [--cell PIXELS]

With --matched, EEVEE's lighting is set up by Match Cycles Lighting first (both EEVEE renders);
with --metals the rows are plain gold, the edge-tinted gold and a white metal instead, with
--diamond dielectrics and grey glasses of IOR 2.42 (Specular IOR Level 0.125 to 1). The rows
with transmission are compared with Cycles rendering each such sphere as the solid it is
(``measure.solid_cycles``: in and out, as EEVEE's refraction closure draws it), their signed
errors printed per roughness. Prints, per feature, the mean and max per-channel relative error
over roughness 0.2 / 0.5 / 0.9 and the worst sphere against the built-in.
"""

import argparse
import os

import bpy
import numpy as np
from common import addon_module

coverage = addon_module("scenes.coverage")
furnace = addon_module("scenes.furnace")
measure = addon_module("scenes.measure")
readout = addon_module("scenes.readout")
compat = addon_module("nodes.compat")
convert = addon_module("nodes.convert")


METALS = {"Gold": ({"Base Color": (1.0, 0.766, 0.336, 1.0), "Metallic": 1.0}, {}),
          "Edge-tinted gold": coverage.FEATURES["Edge-tinted gold"],
          "White metal": ({"Base Color": (0.9, 0.9, 0.9, 1.0), "Metallic": 1.0}, {})}
DIAMOND = {"Black dielectric, IOR 2.42, level 1": ({"Base Color": (0.0, 0.0, 0.0, 1.0), "IOR": 2.42,
                                                    "Specular IOR Level": 1.0}, {}),
           "White dielectric, IOR 2.42": ({"Base Color": (0.8, 0.8, 0.8, 1.0), "IOR": 2.42}, {}),
           "Grey glass (0.8), IOR 2.42": ({"Transmission Weight": 1.0, "IOR": 2.42}, {}),
           "Grey glass (0.8), IOR 2.42, level 0.125": ({"Transmission Weight": 1.0, "IOR": 2.42,
                                                        "Specular IOR Level": 0.125}, {})}


def hdri_world(name):
    world = compat.new_world(name)
    env = world.node_tree.nodes.new("ShaderNodeTexEnvironment")
    env.image = bpy.data.images.load(os.path.join(bpy.utils.system_resource("DATAFILES", path="studiolights/world"), name))
    background = next(n for n in world.node_tree.nodes if n.bl_idname == "ShaderNodeBackground")
    world.node_tree.links.new(env.outputs[0], background.inputs[0])
    return world


def main():
    parser = argparse.ArgumentParser(prog="tools/feature_parity.py")
    parser.add_argument("--world", default="forest.exr")
    parser.add_argument("--matched", action="store_true")
    parser.add_argument("--metals", action="store_true")
    parser.add_argument("--diamond", action="store_true")
    parser.add_argument("--cycles-samples", type=int, default=256)
    parser.add_argument("--cell", type=int, default=64, help="sphere cell size in pixels")
    args = parser.parse_args()
    features = METALS if args.metals else DIAMOND if args.diamond else coverage.available()
    rows = [(n, (lambda n, i, s: lambda r: coverage.material(f"{n} {r:.1f}", i, s, r))(n, *spec))
            for n, spec in features.items()]
    scene, grid = furnace.build_scene("Feature parity", rows, coverage.ROUGHNESS, cell_px=args.cell,
                                      world=hdri_world(args.world))
    if args.matched:
        with bpy.context.temp_override(scene=scene):
            bpy.ops.compensated_pbr.match_cycles_lighting()
    keys = [(name, "ANY") for name in features]
    before = measure.render_all(scene, grid, keys, ("EEVEE", "CYCLES"), 16, args.cycles_samples)
    convert.convert(sorted({s.material for o in scene.objects for s in o.material_slots if s.material},
                           key=lambda m: m.name))
    after = measure.render_all(scene, grid, keys, ("EEVEE",), 16, args.cycles_samples)
    transmissive = [row for row, spec in enumerate(features.values()) if spec[0].get("Transmission Weight", 0.0) > 0.0]
    cycles = readout.disc_means(measure.solid_cycles(scene, grid, transmissive, args.cycles_samples,
                                                     before.pixels["CYCLES"]), grid)
    lighting = "matched lighting" if args.matched else "EEVEE's defaults"
    print(f"| feature ({args.world}, {lighting}, Blender {bpy.app.version_string}) | node mean / max | "
          "built-in mean / max | worst sphere against the built-in |\n|---|---|---|---|")
    means = {side: readout.disc_means(image, grid)
             for side, image in (("node", after.pixels["EEVEE"]), ("built-in", before.pixels["EEVEE"]))}
    for row, name in enumerate(features):
        signed = {side: m[row] / cycles[row] - 1 for side, m in means.items()}
        ours, builtin = np.abs(signed["node"]), np.abs(signed["built-in"])
        print(f"| {name} | {ours.mean():.2%} / {ours.max():.2%} | {builtin.mean():.2%} / {builtin.max():.2%} | "
              f"{(ours - builtin).max():+.2%} |")
        if row in transmissive:
            for side, errors in signed.items():
                print(f"|   {side}, per roughness (R, G, B) | " + " / ".join(
                    " ".join(f"{e:+.1%}" for e in column) for column in errors) + " | | |")
    furnace.remove_scene(scene)


main()
