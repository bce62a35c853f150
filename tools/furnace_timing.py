"""Render time of the furnace scene with only the effects it needs against Blender's
default render settings, both engines: ./dev measure timing [--steps N]

The same scene (all presets, three modes each) is rendered back to back in one process,
after a warm-up render so that EEVEE's shader compilation is not counted.
"""

import argparse
import time

import bpy
from common import addon_module

furnace = addon_module("scenes.furnace")
furnace_job = addon_module("scenes.furnace_job")
compat = addon_module("nodes.compat")
pixels = addon_module("pixels")


def timed(scene):
    start = time.perf_counter()
    pixels.render_pixels(scene)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(prog="tools/furnace_timing.py")
    parser.add_argument("--steps", type=int, default=6)
    args = parser.parse_args()
    scene, _, keys = furnace_job.build(steps=args.steps)
    defaults = bpy.data.scenes.new("defaults")  # a new scene carries Blender's default settings
    print(f"Blender {bpy.app.version_string}; {len(keys) * args.steps} spheres, "
          f"{scene.render.resolution_x}x{scene.render.resolution_y}")
    for engine, samples in (("EEVEE", 4), ("CYCLES", 64)):
        furnace.configure(scene, engine, samples)
        timed(scene)  # warm-up: shader compilation, scene sync
        needed = timed(scene)
        render = scene.render
        saved = render.engine
        # Blender's defaults for everything the furnace switches off or down
        for settings, default in ((scene.eevee, defaults.eevee), (scene.cycles, defaults.cycles)):
            for prop in settings.bl_rna.properties:
                if not prop.is_readonly and prop.identifier != "rna_type":
                    try:
                        setattr(settings, prop.identifier, getattr(default, prop.identifier))
                    except (AttributeError, TypeError):
                        pass
        for key in ("use_motion_blur", "use_compositing", "use_sequencer"):
            setattr(render, key, getattr(defaults.render, key))
        render.engine = saved
        timed(scene)
        default = timed(scene)
        print(f"{engine}: only the needed effects {needed:.1f} s, Blender defaults {default:.1f} s, "
              f"ratio {default / needed:.1f}x")
    bpy.data.scenes.remove(defaults)


if __name__ == "__main__":
    main()
