"""EEVEE against Cycles under real worlds, with EEVEE's defaults and with matched lighting.

    ./dev measure lighting [--worlds city forest courtyard sky sky-side sky-behind ...] [--out DIR]
        [--cycles-samples 256] [--eevee-samples 16] [--cell 64]

Six materials x six roughness values, built-in Multiscatter GGX and Compensated PBR rows,
spheres that see only the world; each sphere's light averaged over its disc. Any of Blender's
studio-light HDRIs by name (city, courtyard, forest, interior, night, studio, sunrise, sunset)
or a Sky Texture. Prints one table per world (mean and max, also without the mirror column)
and writes lighting.json into --out. A mirror sphere reflects a sun into a spot of a few
pixels: the roughness-0 column needs large cells (--cell 128) to be measured
rather than aliased (at 64 px and 128 Cycles samples it read up to 23% off, at 128 px and 512
samples under 2.5%).
"""

import argparse
import json
import os
import sys
import time

import bpy
import numpy as np
from common import SKY_SUN_ROTATION, addon_module, studio_world

PRESETS = ["Gold", "Copper", "White metal", "White dielectric", "Grey dielectric", "Red dielectric"]
ROUGHNESS = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]


def render_eevee(scene, pixels):
    """The first render (world probe and sun extraction, shaders) and a second, timed apart."""
    start = time.perf_counter()
    result = pixels.render_pixels(scene)
    first = time.perf_counter() - start
    start = time.perf_counter()
    pixels.render_pixels(scene)
    return result, first, time.perf_counter() - start


CHECK_SAMPLES = 16  # Cycles before and after the operator, same seed: equal or not at any count


def study(name, cycles_samples, eevee_samples, cell_px=64, presets=PRESETS, roughness=ROUGHNESS):
    furnace = addon_module("scenes.furnace")
    measure = addon_module("scenes.measure")
    lighting = addon_module("lighting.settings")
    pixels = addon_module("pixels")
    readout = addon_module("scenes.readout")
    keys, builders = measure.preset_rows(presets, ["MULTI_GGX", "NODE"])
    world = studio_world(name)
    scene, grid = furnace.build_scene(f"lighting {name}", builders, roughness, world=world, cell_px=cell_px)
    furnace.configure(scene, "CYCLES", cycles_samples)
    start = time.perf_counter()
    cycles = readout.disc_means(pixels.render_pixels(scene), grid)
    cycles_s = time.perf_counter() - start
    furnace.configure(scene, "CYCLES", CHECK_SAMPLES)
    cycles_before = pixels.render_pixels(scene)
    furnace.configure(scene, "EEVEE", eevee_samples)
    default_px, default_first, default_s = render_eevee(scene, pixels)
    changes = lighting.match(scene)
    matched_px, matched_first, matched_s = render_eevee(scene, pixels)
    furnace.configure(scene, "CYCLES", CHECK_SAMPLES)
    cycles_after = pixels.render_pixels(scene)
    reference = cycles[[keys.index((p, "MULTI_GGX")) for p in presets]]

    def errors(px, mode):
        means = readout.disc_means(px, grid)[[keys.index((p, mode)) for p in presets]]
        return means / np.maximum(reference, 1e-6) - 1.0
    result = {"world": name, "changes": [[label, str(old), str(new), why] for label, old, new, why in changes],
              "seconds": {"cycles": cycles_s, "default_first": default_first, "default": default_s,
                          "matched_first": matched_first, "matched": matched_s},
              "cycles_unchanged": float(np.abs(cycles_after - cycles_before).max()), "cell_px": cell_px}
    for label, px in (("default", default_px), ("matched", matched_px)):
        for mode in ("NODE", "MULTI_GGX"):
            e = np.abs(errors(px, mode))
            worst = np.unravel_index(np.argmax(e), e.shape)
            rough = e[:, [i for i, r in enumerate(roughness) if r > 0.0]]  # the mirror column aliases a sun
            result[f"{label} {mode}"] = {"mean": float(e.mean()), "max": float(e.max()),
                                         "rough_mean": float(rough.mean()), "rough_max": float(rough.max()),
                                         "worst": [presets[worst[0]], roughness[worst[1]], "RGB"[worst[2]]],
                                         "signed": errors(px, mode).mean(axis=2).round(4).tolist()}
    furnace.remove_scene(scene)
    bpy.data.worlds.remove(world)
    return result


def main(argv):
    parser = argparse.ArgumentParser(prog="tools/lighting_parity.py")
    parser.add_argument("--worlds", nargs="+", default=["city", "forest", "courtyard", *SKY_SUN_ROTATION])
    parser.add_argument("--out", default="out/lighting")
    parser.add_argument("--cycles-samples", type=int, default=256)
    parser.add_argument("--eevee-samples", type=int, default=16)
    parser.add_argument("--cell", type=int, default=64, help="pixels per sphere cell")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    results = []
    for name in args.worlds:
        r = study(name, args.cycles_samples, args.eevee_samples, args.cell)
        results.append(r)
        print(f"\n{name} (Blender {bpy.app.version_string}, Cycles {args.cycles_samples} spp, EEVEE {args.eevee_samples})")
        for label, old, new, why in r["changes"]:
            print(f"  {label}: {old} -> {new}  ({why})")
        for key in ("default MULTI_GGX", "default NODE", "matched MULTI_GGX", "matched NODE"):
            print(f"  {key:18s} mean {100 * r[key]['mean']:5.2f}%  max {100 * r[key]['max']:6.2f}%  worst {r[key]['worst']}"
                  f"; roughness > 0: mean {100 * r[key]['rough_mean']:5.2f}%  max {100 * r[key]['rough_max']:6.2f}%")
        s = r["seconds"]
        print(f"  EEVEE render s: defaults {s['default']:.2f} (first {s['default_first']:.2f}), matched "
              f"{s['matched']:.2f} (first {s['matched_first']:.2f}), ratio {s['matched'] / s['default']:.2f}; "
              f"Cycles after the operator vs before: max pixel difference {r['cycles_unchanged']:.1e}")
    with open(os.path.join(args.out, "lighting.json"), "w") as f:
        json.dump({"blender": bpy.app.version_string, "results": results}, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:])
