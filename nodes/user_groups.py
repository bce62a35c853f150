"""The user's own node groups (a studio's material library) that materials reach.

A group holding a Principled BSDF is converted inside: it gains EEVEE's path beside the
artist's nodes (``engine_paths``) and an EEVEE twin of its shader outputs, which converted
materials read. Its own outputs stay as they were, so every other material, world or group
using it renders as before, and a shared group is converted in place for all of them.
"""

import bpy

from . import identity


def user_group(node):
    """The user's node group (not a Compensated PBR one) that ``node`` uses, or None."""
    group = node.node_tree if node.bl_idname == "ShaderNodeGroup" else None
    return group if group is not None and not identity.is_ours(group) else None


def used_groups(tree):
    """The user's node groups that nodes of ``tree`` use, each once."""
    found = {}
    for group in map(user_group, tree.nodes):
        if group is not None:
            found.setdefault(group.as_pointer(), group)
    return list(found.values())


def reachable(tree):
    """Every user group ``tree`` uses, directly or through other groups, inner ones first."""
    order, seen = [], set()

    def visit(current):
        for group in used_groups(current):
            if group.as_pointer() not in seen:
                seen.add(group.as_pointer())
                visit(group)
                order.append(group)
    visit(tree)
    return order


def anywhere(tree, test, memo):
    """Whether ``test(t)`` holds for ``tree`` or for a group it reaches. ``memo`` (a dict kept
    for one question about one state of the file) makes each tree tested once, however many
    trees share it."""
    key = tree.as_pointer()
    if key not in memo:
        memo[key] = bool(test(tree)) or any(anywhere(group, test, memo) for group in used_groups(tree))
    return memo[key]


def shader_trees():
    """Every shader node tree that can use a group: materials', worlds', lights', groups'."""
    for collection in (bpy.data.materials, bpy.data.worlds, bpy.data.lights):
        for owner in collection:
            if getattr(owner, "node_tree", None) is not None:
                yield owner.node_tree
    for group in bpy.data.node_groups:
        if group.bl_idname == "ShaderNodeTree" and not identity.is_ours(group):
            yield group
