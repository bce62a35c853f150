"""How EEVEE lights a white Lambertian sphere from a world, against Cycles and against the best
its diffuse world light could do:
./dev measure diffuse [--worlds city courtyard forest sky] [--cycles-samples N]
    [--sun-thresholds T ...]

One white diffuse sphere that sees only the world (Blender's studio-light HDRIs, or "sky": the
Sky Texture of tools/lighting_parity.py), EEVEE's
lighting matched (Match Cycles Lighting); the sphere's light averaged over its disc:

* exact: the world integrated over each pixel's hemisphere in numpy (lighting/analysis.py),
  which Cycles should land on (the check that normals and image are aligned);
* L1: what the world's first two spherical-harmonic bands give (EEVEE lights diffuse surfaces by
  them), the extracted sun added exactly; and the same bands de-ringed as EEVEE de-rings them,
  on the sphere and on an upward floor;
* EEVEE at world probe resolutions 128, 512 and 2048 (the matched sun kept).

Prints a table per world, per channel (R, G, B).
"""

import argparse

import bpy
import numpy as np
from common import addon_module, studio_world


furnace = addon_module("scenes.furnace")
readout = addon_module("scenes.readout")
lighting = addon_module("lighting.settings")
world_light = addon_module("lighting.analysis")
PROBES = ("128", "512", "2048")


def disc_normals(grid):
    """The disc's pixels (mask) and their normals: the grid's camera looks along +Y, the cell's
    first row is its bottom."""
    mask = readout.disc_mask(grid.cell_px, grid.radius_px)
    centre = (grid.cell_px - 1) / 2.0
    rows, columns = np.nonzero(mask)
    x, z = (columns - centre) / grid.radius_px, (rows - centre) / grid.radius_px
    inside = x * x + z * z < 1.0
    mask[rows[~inside], columns[~inside]] = False
    x, z = x[inside], z[inside]
    return mask, np.stack([x, -np.sqrt(1.0 - x * x - z * z), -z], axis=-1)


def measure(name, cycles_samples, thresholds):
    bpy.ops.wm.read_homefile(use_empty=True)
    rows = [furnace.LAMBERT_ROW]
    scene, grid = furnace.build_scene("Diffuse world light", rows, [0.5], cell_px=96, world=studio_world(name))
    with bpy.context.temp_override(scene=scene):
        bpy.ops.compensated_pbr.match_cycles_lighting()
    mask, normals = disc_normals(grid)

    def disc(engine, samples):
        return grid.cell(furnace.render(scene, engine, samples), 0, 0)[..., :3][mask].mean(axis=0)
    cycles = disc("CYCLES", cycles_samples)
    eevee = {}
    for resolution in PROBES:
        scene.world.probe_resolution = resolution
        eevee[resolution] = disc("EEVEE", 16)
    threshold = scene.world.sun_threshold
    radiance, _ = lighting.world_radiance(scene.world)
    by_threshold = {}
    for other in thresholds:  # at the last probe resolution, 2048, the matched one
        scene.world.sun_threshold = other
        by_threshold[other] = disc("EEVEE", 16)
    furnace.remove_scene(scene)
    radiance = world_light.block_mean(radiance, max(1, radiance.shape[1] // 512))  # integrals over 512 columns
    probe, sun = world_light.probe_and_sun(radiance, threshold)
    exact = world_light.lambert_radiance(radiance, normals).mean(axis=0)
    sun_light = world_light.lambert_radiance(sun, normals)
    l1 = (world_light.lambert_radiance_l1(probe, normals) + sun_light).mean(axis=0)
    deringed = (world_light.lambert_radiance_l1(probe, normals, dering=True) + sun_light).mean(axis=0)
    up = np.array([[0.0, 0.0, 1.0]])  # a floor: where the de-ringing takes the most
    floor = (world_light.lambert_radiance_l1(probe, up, dering=True) + world_light.lambert_radiance(sun, up))[0]
    floor /= world_light.lambert_radiance(radiance, up)[0]
    return threshold, cycles, exact, l1, deringed, floor, eevee, by_threshold


def main():
    parser = argparse.ArgumentParser(prog="tools/diffuse_world_light.py")
    parser.add_argument("--worlds", nargs="+", default=["city", "courtyard", "forest"])
    parser.add_argument("--cycles-samples", type=int, default=256)
    parser.add_argument("--sun-thresholds", nargs="*", type=float, default=[],
                        help="EEVEE also rendered with each of these Sun Thresholds (probe 2048)")
    args = parser.parse_args()

    def pct(values):
        return " ".join(f"{v:+.1%}" for v in values)
    print(f"| world (Blender {bpy.app.version_string}) | sun threshold | Cycles / exact - 1 | L1 / exact - 1 | "
          "L1 de-ringed / exact - 1 | an upward floor: L1 de-ringed / exact - 1 | "
          + " | ".join(f"EEVEE / Cycles - 1, probe {p}" for p in PROBES)
          + "".join(f" | 2048, sun threshold {t:g}" for t in args.sun_thresholds) + " |")
    print("|---|---|---|---|---|---|" + "---|" * (len(PROBES) + len(args.sun_thresholds)))
    for name in args.worlds:
        threshold, cycles, exact, l1, deringed, floor, eevee, by_threshold = measure(
            name, args.cycles_samples, args.sun_thresholds)
        label = "Sky Texture" if name == "sky" else f"{name}.exr"
        print(f"| {label} | {threshold:g} | {pct(cycles / exact - 1)} | {pct(l1 / exact - 1)} | "
              f"{pct(deringed / exact - 1)} | {pct(floor - 1)} | "
              + " | ".join(pct(eevee[p] / cycles - 1) for p in PROBES)
              + "".join(f" | {pct(by_threshold[t] / cycles - 1)}" for t in args.sun_thresholds) + " |", flush=True)


if __name__ == "__main__":
    main()
