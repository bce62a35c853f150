"""A closed white room lit only through one window by a uniform white world: how much of the
light between walls EEVEE's baked probe volume carries, against Cycles at each number of
diffuse bounces.

    ./dev measure room [--cycles-samples N] [--eevee-samples N]

The room (4 x 4 x 2.8 m inside, built as the interior scene's walls and ceiling, a 1.2 x 1.2 m
window at +x, a sphere on the floor) is lit by nothing but the world seen through the window,
so every surface's light has bounced off the others at least once past its first: the case
where a room lives on its bounces. Cycles renders it at 0, 1, 2, 4 (its default) and 16 diffuse bounces; EEVEE with Match
Cycles Lighting's volume, baked at EEVEE's default surfel density and at the one the match
sets, and at four times the bake samples. Mean luminance per material, render and bake
seconds.
"""

import argparse
import time

import bpy

import common
import lookdev_scenes
from lookdev_scenes import WALL, box, camera, new_scene, principled

INSIDE = (4.0, 4.0, 2.8)
WINDOW = (1.2, 1.2, 0.8)  # width (along y), height, sill height


def room():
    plaster, _ = principled("White walls", **{"Base Color": (0.8, 0.8, 0.8), "Roughness": 1.0})
    floor, _ = principled("Grey floor", **{"Base Color": (0.5, 0.5, 0.5), "Roughness": 1.0})
    lookdev_scenes.room(plaster, plaster, size=INSIDE, window=WINDOW)
    width, depth, _ = INSIDE
    box("Floor", floor, (width + 2 * WALL, depth + 2 * WALL, WALL), (0.0, 0.0, -WALL / 2))
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.4, location=(0.0, 0.0, 0.4))
    bpy.ops.object.shade_smooth()
    bpy.context.active_object.data.materials.append(plaster)


def build():
    scene = new_scene("Window room")
    scene.render.resolution_x, scene.render.resolution_y = 240, 135
    room()
    world = common.addon_module("nodes.compat").new_world("White world")
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    scene.world = world
    camera(scene, (-1.8, -1.8, 1.5), (1.5, 1.0, 0.9), 16.0)
    return scene


def main():
    parser = argparse.ArgumentParser(prog="tools/window_room.py")
    parser.add_argument("--cycles-samples", type=int, default=128)
    parser.add_argument("--eevee-samples", type=int, default=8)
    args = parser.parse_args()
    lookdev = common.addon_module("scenes.lookdev")
    settings = common.addon_module("lighting.settings")
    volume = common.addon_module("lighting.volume")
    scene = build()
    bpy.ops.compensated_pbr.convert_materials(scope="ALL")
    ids, names = lookdev.material_index(scene)

    def row(label, engine, samples, extra=""):
        start = time.perf_counter()
        image, _ = lookdev.render_engine(scene, engine, samples)
        seconds = time.perf_counter() - start
        lum = lookdev.luminance(image)
        means = "".join(f"{float(lum[ids == i].mean()):9.4f}" for i in sorted(names))
        print(f"{label:54s}{means}{seconds:9.1f} s  {extra}", flush=True)

    print(f"Blender {bpy.app.version_string}; mean luminance per material, render seconds")
    print(f"{'':54s}" + "".join(f"{names[i][:8]:>9s}" for i in sorted(names)))
    for bounces in (0, 1, 2, 4, 16):
        scene.cycles.diffuse_bounces, scene.cycles.max_bounces = bounces, max(12, bounces)
        row(f"Cycles, {bounces} diffuse bounces" + (" (default)" if bounces == 4 else ""), "CYCLES",
            args.cycles_samples)
    scene.cycles.diffuse_bounces, scene.cycles.max_bounces = 4, 12
    settings.match(scene)
    probe = volume.find(settings._record(scene)["volume"])
    matched_density = probe.data.surfel_density

    def baked(label, density, samples=volume.BAKE_SAMPLES):
        probe.data.surfel_density, probe.data.bake_samples = density, samples
        seconds = volume.bake(scene, probe)
        row(label, "EEVEE", args.eevee_samples, f"bake {seconds:.0f} s")

    fit = volume.fit_of(probe)
    per_spacing = fit.spacing / max(fit.half)  # surfels per probe spacing for each unit of density
    baked(f"EEVEE, volume, surfel density {volume.DEFAULT_SURFEL_DENSITY} ({volume.DEFAULT_SURFEL_DENSITY * per_spacing:.1f}"
          " per spacing)", volume.DEFAULT_SURFEL_DENSITY)
    baked(f"EEVEE, volume as matched ({matched_density}, {matched_density * per_spacing:.1f})", matched_density)
    baked(f"EEVEE, as matched, {4 * volume.BAKE_SAMPLES} bake samples", matched_density, 4 * volume.BAKE_SAMPLES)


if __name__ == "__main__":
    main()
