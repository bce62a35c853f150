"""A file converted by the installed release, for the tests that open files converted by an
earlier one: every material of ``artist_materials`` kept as built and a copy of each, named
"<name> (<release>)", converted; a scene "Converted" of spheres in a white world showing the
copies, set up for EEVEE and Cycles. Usage: ./dev run tools/converted_fixture.py --out FILE.blend"""

import argparse
import tomllib
import os

import bpy

import artist_materials
from common import addon_module

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--out", required=True, help="the .blend to write")
args = parser.parse_args()

furnace, convert = addon_module("scenes.furnace"), addon_module("nodes.convert")
with open(os.path.join(os.path.dirname(__file__), "..", "blender_manifest.toml"), "rb") as f:
    release = tomllib.load(f)["version"]
bpy.ops.wm.read_homefile(use_empty=True)
originals = artist_materials.build_all()
copies = []
for material in originals:
    copy = material.copy()
    copy.name = f"{material.name} ({release})"
    if copy.node_tree.animation_data:  # its own keyframes, as a material made by hand has
        addon_module("nodes.compat").copy_actions(copy.node_tree.animation_data)
    copies.append(copy)
report = convert.convert(copies)
assert len(report.converted) == len(copies), report.summary("Converted")
scene, _ = furnace.build_scene("Converted", [(m.name, lambda _r, m=m: m) for m in copies], [0.5], cell_px=32)
furnace.configure(scene, "CYCLES", 4)
furnace.configure(scene, "EEVEE", 4)
scene["cpbr_release"] = release
bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.out), compress=True)
print(f"wrote {args.out}: {report.summary('Converted')}")
