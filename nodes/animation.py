"""Keyframes, NLA strips and drivers on a node's inputs follow the inputs when the node is
replaced by another with other inputs: ``nodes["N"].inputs[i].default_value`` is re-pointed at
the input of the same name on the new node."""

import re

import bpy

from . import compat, identity

_INPUT_PATH = re.compile(r'^nodes\["(?P<node>(?:[^"\\]|\\.)*)"\]\.inputs\[(?P<index>\d+)\]\.default_value$')


def curves(tree):
    """Every F-curve animating ``tree``: its action's, its NLA strips' actions', its drivers."""
    data = tree.animation_data
    if data is None:
        return []
    found = [fcurve for action, slot in compat.animation_actions(data)
             for fcurve in compat.action_fcurves(action, slot)]
    return found + list(data.drivers)


def animated_inputs(tree, node):
    """Names of ``node``'s inputs that keyframes, NLA strips or drivers move."""
    escaped = bpy.utils.escape_identifier(node.name)
    names = set()
    for curve in curves(tree):
        match = _INPUT_PATH.match(curve.data_path)
        if match and match["node"] == escaped and int(match["index"]) < len(node.inputs):
            names.add(node.inputs[int(match["index"])].name)
    return names


def why_not_movable(tree, node, names):
    """Why the animation of ``node`` cannot follow it onto a node whose inputs are ``names``,
    or None (nothing animated counts as movable)."""
    prefix = f'nodes["{bpy.utils.escape_identifier(node.name)}"]'
    paths = [curve.data_path for curve in curves(tree) if curve.data_path.startswith(prefix)]
    if not paths:
        return None
    if any(action.users > 1 for action, _ in compat.animation_actions(tree.animation_data)):
        return f"'{node.name}' is animated by an action that other data share"
    for path in paths:
        match = _INPUT_PATH.match(path)
        if match is None or node.inputs[int(match["index"])].name not in names:
            return f"'{node.name}' animates {path[len(prefix) + 1:]}, which Compensated PBR lacks"
    return None


def own_actions(tree, nodes):
    """Give ``tree`` its own copies of the actions it shares with other data (as a copied
    material shares its original's), where they animate inputs of ``nodes``: re-pointing those
    curves must not move the other users' too. Returns whether it did."""
    data = tree.animation_data
    if data is None or all(action.users == 1 for action, _ in compat.animation_actions(data)):
        return False
    if not any(animated_inputs(tree, node) for node in nodes):
        return False
    compat.copy_actions(data)
    return True


def input_map(old, new):
    """{old input index: new input index} for the inputs ``new`` has by name."""
    by_name = {socket.name: index for index, socket in enumerate(new.inputs)}
    return {index: by_name[socket.name] for index, socket in enumerate(old.inputs) if socket.name in by_name}


def park(tree, node):
    """Point every curve on ``node``'s inputs at a path no socket has, and return them with
    their inputs' names: Blender deletes the curves of the sockets it removes, as a group
    node's when its group changes."""
    escaped = bpy.utils.escape_identifier(node.name)
    parked = []
    for curve in curves(tree):
        match = _INPUT_PATH.match(curve.data_path)
        if match and match["node"] == escaped and int(match["index"]) < len(node.inputs):
            parked.append((curve, node.inputs[int(match["index"])].name))
            curve.data_path = f"{identity.PARKED}[{len(parked)}]"
    return parked


def unpark(node, parked):
    """Point the ``parked`` curves at ``node``'s inputs of their names (those it lacks stay parked)."""
    index = {socket.name: i for i, socket in enumerate(node.inputs)}
    escaped = bpy.utils.escape_identifier(node.name)
    for curve, name in parked:
        if name in index:
            curve.data_path = f'nodes["{escaped}"].inputs[{index[name]}].default_value'


def move(tree, old, new, mapping):
    """Re-point every curve on ``nodes[old].inputs[i]`` to ``nodes[new].inputs[mapping[i]]``.
    Done before ``old`` is removed (Blender deletes a removed node's curves); renaming ``new``
    afterwards carries the paths along."""
    escaped_old, escaped_new = bpy.utils.escape_identifier(old), bpy.utils.escape_identifier(new)
    for curve in curves(tree):
        match = _INPUT_PATH.match(curve.data_path)
        if match and match["node"] == escaped_old and int(match["index"]) in mapping:
            curve.data_path = f'nodes["{escaped_new}"].inputs[{mapping[int(match["index"])]}].default_value'
