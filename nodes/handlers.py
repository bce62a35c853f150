"""Handlers. Before every render: a file whose Compensated PBR groups read a damaged or
missing LUT says so, instead of rendering wrong values silently (render farms included).
After every edit: a Compensated PBR node whose inputs now call for other lobes (a Coat Weight
set above 0, a Metallic linked) moves to the group holding them, as EEVEE recompiles its
Principled."""

import bpy
from bpy.app.handlers import persistent

from . import identity, library, lut_image


@persistent
def check_lut_before_render(scene, *_):
    uses_group = any(identity.is_ours(tree) and tree.users for tree in bpy.data.node_groups)
    if not uses_group:
        return
    problem = lut_image.cached_problem(lut_image.find_image())
    if problem:
        print(f"Compensated PBR WARNING: {problem}; this render uses a wrong table. "
              "Material Properties > Compensated PBR > Repair LUT fixes it.")


@persistent
def specialise_edited(scene, depsgraph):
    trees = []
    for update in depsgraph.updates:
        data = update.id.original
        tree = data.node_tree if isinstance(data, bpy.types.Material) else data
        if isinstance(tree, bpy.types.ShaderNodeTree) and tree.library is None and not identity.is_ours(tree):
            trees.append(tree)
    library.specialise_all(trees)


def register():
    bpy.app.handlers.render_pre.append(check_lut_before_render)
    bpy.app.handlers.depsgraph_update_post.append(specialise_edited)


def unregister():
    bpy.app.handlers.depsgraph_update_post.remove(specialise_edited)
    bpy.app.handlers.render_pre.remove(check_lut_before_render)
