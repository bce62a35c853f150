"""Reflections of other objects in EEVEE, tried on two of tools/lookdev_scenes.py's scenes:

    ./dev measure reflections [--scene product|interior|both] [--cycles-samples N] [--eevee-samples N]

Each scene is converted and matched (Match Cycles Lighting with its bounce volume), rendered once
in Cycles, then in EEVEE as matched and with one change on top at a time: a Light Probe Sphere
at each glossy object (its metal or coated objects, each hidden from sphere probes so that its
probe sees what surrounds it), one sphere probe over all of them, ray tracing at full resolution,
ray tracing up to roughness 1 (no fast GI). Prints, per set-up, the render time and the 8 x 8
block error against Cycles of the image and of each material (signed mean in brackets).
"""

import argparse
import importlib
import tempfile
import time

import bpy
import numpy as np

import common
import lookdev_scenes

lookdev = importlib.import_module(common.ADDON + ".scenes.lookdev")
settings = importlib.import_module(common.ADDON + ".lighting.settings")
volume = importlib.import_module(common.ADDON + ".lighting.volume")

GLOSSY = {"product": ("Thermos cap", "Mug"), "interior": ("Floor lamp",)}  # the metal and coated objects
PROBE_REACH = 1.5  # a probe's influence radius in half-diagonals of its object's bounds


def sphere_probe(scene, objects, name):
    boxes = volume.boxes(objects)  # each object's bounds in world space
    lo, hi = np.min([b.world_lo for b in boxes], axis=0), np.max([b.world_hi for b in boxes], axis=0)
    data = bpy.data.lightprobes.new(name, "SPHERE")
    data.influence_distance = float(PROBE_REACH * np.linalg.norm(hi - lo) / 2)
    data.clip_start = 0.01
    probe = bpy.data.objects.new(name, data)
    probe.location = tuple((lo + hi) / 2)
    scene.collection.objects.link(probe)
    return probe


def each_object(scene, glossy):
    for obj in glossy:
        obj.hide_probe_sphere = True
    return [sphere_probe(scene, [obj], f"Probe {obj.name}") for obj in glossy]


def one_over_all(scene, glossy):
    return [sphere_probe(scene, glossy, "Probe over the glossy objects")]


def tracing(resolution, max_roughness):
    def apply(scene, glossy):
        options = scene.eevee.ray_tracing_options
        options.resolution_scale, options.trace_max_roughness = resolution, max_roughness
        return []
    return apply


SETUPS = [("as matched", None),
          ("a sphere probe at each glossy object", each_object),
          ("one sphere probe over the glossy objects", one_over_all),
          ("ray tracing at full resolution", tracing("1", 0.5)),
          ("ray tracing up to roughness 1", tracing("2", 1.0))]


def measure(name, cycles_samples, eevee_samples):
    with tempfile.TemporaryDirectory() as folder:
        scene = lookdev_scenes.build(name, folder)
    bpy.ops.compensated_pbr.convert_materials(scope="ALL")
    settings.match(scene)
    ids, names = lookdev.material_index(scene)
    reference, _ = lookdev.render_engine(scene, "CYCLES", cycles_samples)
    glossy = [o for o in scene.objects if o.type == "MESH" and o.name in GLOSSY[name]]
    lookdev.render_engine(scene, "EEVEE", 1)  # compiles the shaders, untimed
    print(f"{name}: Blender {bpy.app.version_string}, Cycles {cycles_samples} samples, EEVEE {eevee_samples}")
    options = scene.eevee.ray_tracing_options
    for label, change in SETUPS:
        saved = (options.resolution_scale, options.trace_max_roughness)
        probes = change(scene, glossy) if change else []
        start = time.perf_counter()
        image, _ = lookdev.render_engine(scene, "EEVEE", eevee_samples)
        seconds = time.perf_counter() - start
        for probe in probes:
            volume.remove(probe.name)  # any light probe object and its data
        for obj in glossy:
            obj.hide_probe_sphere = False
        options.resolution_scale, options.trace_max_roughness = saved
        rows = [("image", ids > 0)] + [(material, ids == number) for number, material in sorted(names.items())]
        figures = []
        for material, mask in rows:
            stats = lookdev.block_statistics(image, reference, mask)
            if stats["block_mean"] is not None:
                figures.append(f"{material} {100 * stats['block_mean']:.1f}% ({100 * stats['block_signed']:+.1f}%)")
        print(f"  {label} ({seconds:.1f} s): " + ", ".join(figures))


def main():
    parser = argparse.ArgumentParser(prog="tools/reflection_setups.py")
    parser.add_argument("--scene", choices=tuple(GLOSSY) + ("both",), default="both")
    parser.add_argument("--cycles-samples", type=int, default=128)
    parser.add_argument("--eevee-samples", type=int, default=16)
    args = parser.parse_args()
    for name in GLOSSY if args.scene == "both" else (args.scene,):
        measure(name, args.cycles_samples, args.eevee_samples)


if __name__ == "__main__":
    main()
