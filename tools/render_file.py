"""Open BLEND and render SCENE in EEVEE and in Cycles with the settings saved in it;
write OUT/eevee.npy, OUT/cycles.npy and OUT/contents.json (which materials use a Compensated
PBR group, directly or inside their node groups, whether its LUT is packed). Usage: render_file.py BLEND SCENE OUT

Used to check that a converted file renders the same where the add-on is not installed,
so it asserts that the add-on is absent and loads the renderer helper by path."""

import importlib.util
import json
import os
import sys

import bpy
import numpy as np

blend, scene_name, out = sys.argv[1:4]
assert not any("compensated_pbr" in addon.module for addon in bpy.context.preferences.addons)
spec = importlib.util.spec_from_file_location(
    "pixels", os.path.join(os.path.dirname(__file__), "..", "pixels.py"))
pixels = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pixels)

bpy.ops.wm.open_mainfile(filepath=blend)
scene = bpy.data.scenes[scene_name]


def uses_compensated_pbr(tree):
    """Whether ``tree`` or a node group it uses, however nested, holds a Compensated PBR node."""
    groups = [n.node_tree for n in tree.nodes if n.bl_idname == "ShaderNodeGroup" and n.node_tree]
    return any("cpbr_version" in group or uses_compensated_pbr(group) for group in groups)


converted = sorted(m.name for m in bpy.data.materials if m.node_tree and uses_compensated_pbr(m.node_tree))
packed = [image.name for image in bpy.data.images if "cpbr_lut" in image and image.packed_file]
with open(os.path.join(out, "contents.json"), "w") as f:
    json.dump({"converted": converted, "packed_lut": packed}, f)
for engine, name in ((scene["cpbr_eevee_engine"], "eevee"), ("CYCLES", "cycles")):
    scene.render.engine = engine
    np.save(os.path.join(out, f"{name}.npy"), pixels.render_pixels(scene))
