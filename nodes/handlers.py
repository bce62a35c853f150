"""Before every render: a file whose Compensated PBR groups read a damaged or missing LUT
says so, instead of rendering wrong values silently (render farms included)."""

import bpy
from bpy.app.handlers import persistent

from . import lut_image


@persistent
def check_lut_before_render(scene, *_):
    uses_group = any("cpbr_version" in tree and tree.users for tree in bpy.data.node_groups)
    if not uses_group:
        return
    problem = lut_image.cached_problem(lut_image.find_image())
    if problem:
        print(f"Compensated PBR WARNING: {problem}; this render uses a wrong table. "
              "Material Properties > Compensated PBR > Repair LUT fixes it.")


def register():
    bpy.app.handlers.render_pre.append(check_lut_before_render)


def unregister():
    bpy.app.handlers.render_pre.remove(check_lut_before_render)
