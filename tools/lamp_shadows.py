"""The product shot lit by its lamps alone: EEVEE's lamp shadows, unjittered and jittered,
against Cycles.

    ./dev measure shadows [--lamps area point-0.1 sun-2 ...] [--cycles-samples N] [--eevee-samples N]

The product shot of ``./dev measure scenes``, converted, its world black and direct light only
in both engines (Cycles at 0 bounces; EEVEE without ray tracing or a probe volume), so what
differs is each lamp's light and the shadows objects cast with it. Its two lamps as built (a
2 m key and a 1 m rim area lamp: ``area``), as point lamps of a radius in metres
(``point-0.1``), or as sun lamps of an angle in degrees (``sun-2``), at the same places and
aims. Each set of lamps: Cycles once (its two halves give the noise floor), EEVEE unjittered
(EEVEE's default) and jittered (what Match Cycles Lighting sets for a lamp with a size, and for
a sun from ``lighting.settings.SOFT_SUN_DEG``); for the area lamps also EEVEE's other shadow
settings unjittered (more shadow rays and steps, no filtering, finer shadow maps) and both
engines with no object casting shadows, which leaves EEVEE's lamp light alone. Per 8 x 8 block against Cycles,
the image's and each material's mean (signed in brackets); EEVEE's render seconds after a
warm-up render.
"""

import argparse
import tempfile
import time

import bpy
import numpy as np

import common
import lookdev_scenes


def lamps_as(scene, kind):
    """The scene's lamps made ``kind`` ("area" as built, "point-R", "sun-DEG"); their lights."""
    lamps = [obj for obj in scene.objects if obj.type == "LIGHT"]
    if kind != "area":
        shape, size = kind.split("-")
        for lamp in lamps:
            lamp.data.type = shape.upper()
            light = lamp.data  # read again: its type decides which settings it has
            if shape == "sun":
                light.angle, light.energy = np.radians(float(size)), 3.0
            else:
                light.shadow_soft_size = float(size)
    return [lamp.data for lamp in lamps]


def main():
    parser = argparse.ArgumentParser(prog="tools/lamp_shadows.py")
    parser.add_argument("--lamps", nargs="+", default=["area", "point-0.1", "point-0.5", "sun-0.5", "sun-1",
                                                       "sun-2", "sun-5"])
    parser.add_argument("--cycles-samples", type=int, default=128)
    parser.add_argument("--eevee-samples", type=int, default=16)
    args = parser.parse_args()
    lookdev, jobs = common.addon_module("scenes.lookdev"), common.addon_module("jobs")
    print(f"Blender {bpy.app.version_string}; per 8 x 8 block against Cycles ({args.cycles_samples} samples), "
          f"signed in brackets; EEVEE {args.eevee_samples} samples")
    for kind in args.lamps:
        with tempfile.TemporaryDirectory() as folder:
            scene = lookdev_scenes.build("product", folder)
        bpy.ops.compensated_pbr.convert_materials(scope="ALL")
        next(n for n in scene.world.node_tree.nodes if n.bl_idname == "ShaderNodeBackground") \
            .inputs["Strength"].default_value = 0.0
        scene.cycles.max_bounces, scene.eevee.use_raytracing = 0, False
        lights = lamps_as(scene, kind)
        ids, names = lookdev.material_index(scene)
        order, drawn = sorted(names), ids > 0

        def cycles():
            rendered = jobs.run(lookdev._cycles_halves(scene, args.cycles_samples, "cycles", jobs.Counter(2)))
            noise = lookdev.noise_floor(rendered["cycles_a"][0], rendered["cycles_b"][0], drawn)["block_noise"]
            return rendered["cycles"][0], noise

        def row(label, reference):
            start = time.perf_counter()
            image, _ = lookdev.render_engine(scene, "EEVEE", args.eevee_samples)
            seconds = time.perf_counter() - start
            cells = [lookdev.block_statistics(image, reference, mask) for mask in [drawn] + [ids == i for i in order]]
            print(f"  {label:40s}{seconds:6.1f} s" + "".join(
                f"{100 * c['block_mean']:7.1f}% ({100 * c['block_signed']:+5.1f}%)" for c in cells), flush=True)

        reference, noise = cycles()
        print(f"{kind}: Cycles noise floor {100 * noise:.2f}% per block")
        print(f"  {'':48s}" + "".join(f"{name[:17]:>18s}" for name in ["image"] + [names[i] for i in order]))
        lookdev.render_engine(scene, "EEVEE", 1)  # shaders compiled before the timed renders
        row("unjittered (EEVEE's default)", reference)
        for light in lights:
            light.use_shadow_jitter = True
        row("jittered", reference)
        if kind == "area":
            for light in lights:
                light.use_shadow_jitter = False
            for label, changes in (
                    ("unjittered, 4 shadow rays of 16 steps", [(scene.eevee, "shadow_ray_count", 4),
                                                                (scene.eevee, "shadow_step_count", 16)]),
                    ("unjittered, filter radius 0", [(light, "shadow_filter_radius", 0.0) for light in lights]),
                    ("unjittered, shadow pixels 0.2 mm", [(light, "shadow_maximum_resolution", 0.0002)
                                                          for light in lights])):
                saved = [(owner, name, getattr(owner, name)) for owner, name, _ in changes]
                for owner, name, value in changes:
                    setattr(owner, name, value)
                row(label, reference)
                for owner, name, value in saved:
                    setattr(owner, name, value)
            for obj in scene.objects:
                obj.visible_shadow = False
            row("no object casting shadows, in both", cycles()[0])


if __name__ == "__main__":
    main()
