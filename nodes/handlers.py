"""Handlers. Before every render: a file whose Compensated PBR groups read a damaged or
missing LUT says so, instead of rendering wrong values silently (render farms included).
After every edit, before every save and on opening a file: EEVEE's path of each converted
material follows the artist's nodes (``convert.sync``): a value, a link, a keyframe or a
Distribution changed on a Principled BSDF reaches its twin, and a node added or relinked makes
the path again; a file saved so renders the same where the add-on is not installed."""

import bpy
from bpy.app.handlers import persistent

from . import convert, identity, lut_image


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
def sync_edited(scene, depsgraph):
    trees = []
    for update in depsgraph.updates:
        data = update.id.original
        tree = data.node_tree if isinstance(data, bpy.types.Material) else data
        if isinstance(tree, bpy.types.ShaderNodeTree) and tree.library is None and not identity.is_ours(tree):
            trees.append(tree)
    if trees:
        convert.sync(trees)


@persistent
def sync_every_tree(*_):
    convert.sync(convert.converted_trees())


HANDLERS = ((bpy.app.handlers.render_pre, check_lut_before_render),
            (bpy.app.handlers.depsgraph_update_post, sync_edited),
            (bpy.app.handlers.save_pre, sync_every_tree),
            (bpy.app.handlers.load_post, sync_every_tree))


def register():
    for handlers, handler in HANDLERS:
        handlers.append(handler)


def unregister():
    for handlers, handler in reversed(HANDLERS):
        handlers.remove(handler)
