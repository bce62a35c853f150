"""A lookdev comparison on a scene not built for it:

    ./dev measure zoo [--out DIR] [--world gradient|city|forest|...] [--match-lighting] [--split] [--ladder]

A "material zoo": eight textured Principled BSDF materials (noise-driven colour and
roughness, metals and dielectrics, one coated) on spheres and a ground plane, lit by a
sky gradient world (or one of Blender's shipped HDRIs) and one area lamp with shadows, seen
by a perspective camera. The materials are converted with the add-on's operator, then
compared with Cycles, with and without compensation; optionally on matched lighting and with
the difference split into the lamps' and world's light on each surface alone and the light
between objects.
"""

import argparse
import json
import os

import bpy
import numpy as np

ZOO = [  # name, base colour, metallic, roughness range from the noise texture, coat
    ("Brushed gold", (1.0, 0.77, 0.34), 1.0, (0.5, 0.9), 0.0),
    ("Rough copper", (0.95, 0.64, 0.54), 1.0, (0.7, 1.0), 0.0),
    ("Steel", (0.56, 0.57, 0.58), 1.0, (0.3, 0.7), 0.0),
    ("Red plastic", (0.8, 0.05, 0.05), 0.0, (0.2, 0.6), 0.0),
    ("Clay", (0.6, 0.45, 0.35), 0.0, (0.8, 1.0), 0.0),
    ("Car paint", (0.05, 0.2, 0.6), 0.0, (0.4, 0.6), 1.0),
    ("White ceramic", (0.9, 0.9, 0.9), 0.0, (0.05, 0.3), 0.0),
    ("Aluminium", (0.91, 0.92, 0.92), 1.0, (0.6, 1.0), 0.0),
]


def textured(name, color, metallic, roughness, coat):
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    principled = tree.nodes["Principled BSDF"]
    noise = tree.nodes.new("ShaderNodeTexNoise")
    noise.inputs["Scale"].default_value = 6.0
    ramp = tree.nodes.new("ShaderNodeMapRange")
    ramp.inputs["To Min"].default_value, ramp.inputs["To Max"].default_value = roughness
    tree.links.new(noise.outputs["Fac"], ramp.inputs["Value"])
    tree.links.new(ramp.outputs["Result"], principled.inputs["Roughness"])
    tint = tree.nodes.new("ShaderNodeMix")
    tint.data_type = "RGBA"
    tint.inputs["Factor"].default_value = 0.15
    tint.inputs[6].default_value = (*color, 1.0)
    tree.links.new(noise.outputs["Color"], tint.inputs[7])
    tree.links.new(tint.outputs[2], principled.inputs["Base Color"])
    principled.inputs["Metallic"].default_value = metallic
    principled.inputs["Coat Weight"].default_value = coat
    return material


def build_zoo(world_name="gradient"):
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = 480, 270
    world = bpy.data.worlds.new("Sky")
    if world.node_tree is None:
        world.use_nodes = True
    scene.world = world
    tree = world.node_tree
    if world_name != "gradient":
        texture = tree.nodes.new("ShaderNodeTexEnvironment")
        folder = bpy.utils.system_resource("DATAFILES", path="studiolights/world")
        texture.image = bpy.data.images.load(os.path.join(folder, f"{world_name}.exr"))
        tree.links.new(texture.outputs["Color"], tree.nodes["Background"].inputs["Color"])
        return _objects(scene)
    gradient = tree.nodes.new("ShaderNodeTexGradient")
    coords = tree.nodes.new("ShaderNodeTexCoord")
    mapping = tree.nodes.new("ShaderNodeMapping")
    mapping.inputs["Rotation"].default_value = (0.0, -np.pi / 2, 0.0)
    ramp = tree.nodes.new("ShaderNodeValToRGB")
    ramp.color_ramp.elements[0].color = (0.9, 0.85, 0.8, 1.0)
    ramp.color_ramp.elements[1].color = (0.3, 0.5, 0.9, 1.0)
    tree.links.new(coords.outputs["Generated"], mapping.inputs["Vector"])
    tree.links.new(mapping.outputs["Vector"], gradient.inputs["Vector"])
    tree.links.new(gradient.outputs["Fac"], ramp.inputs["Fac"])
    tree.links.new(ramp.outputs["Color"], tree.nodes["Background"].inputs["Color"])
    return _objects(scene)


def _objects(scene):
    for i, entry in enumerate(ZOO):
        bpy.ops.mesh.primitive_uv_sphere_add(segments=64, ring_count=32, radius=0.9,
                                             location=((i % 4) * 2.1 - 3.15, (i // 4) * 2.1, 0.9))
        bpy.ops.object.shade_smooth()
        bpy.context.active_object.data.materials.append(textured(*entry))
    bpy.ops.mesh.primitive_plane_add(size=30, location=(0, 0, 0))
    bpy.context.active_object.data.materials.append(textured("Floor", (0.5, 0.5, 0.5), 0.0, (0.6, 0.9), 0.0))
    bpy.ops.object.light_add(type="AREA", location=(3, -4, 6))
    lamp = bpy.context.active_object
    lamp.data.energy, lamp.data.size = 800.0, 4.0
    lamp.rotation_euler = (0.6, 0.3, 0.0)
    bpy.ops.object.camera_add(location=(0, -9, 4.5), rotation=(1.15, 0, 0))
    scene.camera = bpy.context.active_object
    return scene


def main():
    parser = argparse.ArgumentParser(prog="tools/lookdev_zoo.py")
    parser.add_argument("--out", default="out/lookdev_zoo")
    parser.add_argument("--cycles-samples", type=int, default=256)
    parser.add_argument("--world", default="gradient")
    parser.add_argument("--match-lighting", action="store_true")
    parser.add_argument("--split", action="store_true")
    parser.add_argument("--ladder", action="store_true")
    args = parser.parse_args()
    build_zoo(args.world)
    print(bpy.ops.compensated_pbr.convert_materials(scope="ALL"))
    bpy.ops.compensated_pbr.lookdev_compare(eevee_samples=16, cycles_samples=args.cycles_samples,
                                            with_uncompensated=True, match_lighting=args.match_lighting,
                                            split=args.split, ladder=args.ladder, directory=args.out)
    with open(f"{args.out}/lookdev.json") as f:
        stats = json.load(f)["renders"]
    print(f"Blender {bpy.app.version_string}, Cycles {args.cycles_samples} samples, EEVEE 16")
    print(f"{'':22s}{'compensated mean':>18s}{'p95':>8s}{'signed':>8s}{'block':>8s}{'b. signed':>10s}"
          f"{'noise':>8s}{'b. noise':>9s}{'uncompensated mean':>20s}{'p95':>8s}")
    rows = [("overall", stats["eevee"]["overall"], stats["eevee_uncompensated"]["overall"])]
    rows += [(name, value, stats["eevee_uncompensated"]["materials"][name])
             for name, value in stats["eevee"]["materials"].items()]
    for name, ours, plain in rows:
        print(f"{name:22s}{100 * ours['mean']:17.1f}%{100 * ours['p95']:7.1f}%{100 * ours['signed']:+7.1f}%"
              f"{100 * ours['block_mean']:7.1f}%{100 * ours['block_signed']:+9.1f}%{100 * ours['noise']:7.2f}%"
              f"{100 * ours['block_noise']:8.2f}%{100 * plain['mean']:19.1f}%{100 * plain['p95']:7.1f}%")
        print(f"{'':22s}{ours.get('paths_words', '')}")
    if "ladder" in stats:
        ladder = stats["ladder"]
        print(f"ladder (Cycles {ladder['cycles_samples']} samples: {ladder['cycles_seconds']:.1f} s): " + "; ".join(
            f"{row['setup']} {row['seconds']:.1f} s, {100 * row['block_mean']:.1f}% per block" for row in ladder["rungs"]))
        print(f"bounce volume: {ladder['bounce_volume'] or ladder['note']}")
    for share, value in stats.get("split", {}).items():
        print(f"{share.replace('_', ' ')} share: overall {100 * value['overall']['mean']:.1f}%; " + ", ".join(
            f"{name} {100 * v['mean']:.1f}%" for name, v in value["materials"].items()))


if __name__ == "__main__":
    main()
