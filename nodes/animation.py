"""Keyframes, NLA strips and drivers on a node's inputs (curves on ``nodes["N"].inputs[i].default_value``):
which inputs they move, copies of them on the twin's inputs mirroring them (``mirror``), and,
for files converted by 0.1.0, re-pointing them at the input of the same name on a node that
replaced another (``move``)."""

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


MIRROR_GROUP = "Compensated PBR (EEVEE)"  # the channel group the copies are kept in (5.0 on)
# what makes two curves play alike: each keyframe's and the curve's own settings
_KEY_VECTORS = ("co", "handle_left", "handle_right")
_KEY_SETTINGS = ("interpolation", "handle_left_type", "handle_right_type", "easing", "back", "amplitude",
                 "period", "type")
_CURVE_SETTINGS = ("extrapolation", "mute")


def mirror(tree, source, target, renames):
    """Make the curves on ``target``'s inputs copies of those on ``source``'s inputs that
    ``renames`` names ({source input: target input}): keyframes in the same actions (the active
    one's and the NLA strips'), drivers among the tree's drivers. A copy that no longer plays as
    its source is made again, one whose source is gone removed. Returns whether anything changed."""
    data = tree.animation_data
    if data is None:
        return False
    paths = _target_paths(source, target, renames)
    changed = False
    for action, slot in compat.animation_actions(data):
        sources, copies = _split(compat.action_fcurves(action, slot), source, target, paths)
        for key, copy in copies.items():
            if key not in sources or not _same(copy, sources[key]):
                compat.remove_fcurve(action, slot, copy)
                changed = True
        for key, curve in sources.items():
            if key not in copies or not _same(copies[key], curve):
                _copy_keyframes(curve, compat.new_fcurve(action, slot, key[0], key[1], MIRROR_GROUP))
                changed = True
    sources, copies = _split(list(data.drivers), source, target, paths)
    for key, copy in copies.items():
        if key not in sources or _driver_state(copy) != _driver_state(sources[key]):
            data.drivers.remove(copy)
            changed = True
    for key, curve in sources.items():
        if key not in copies or _driver_state(copies[key]) != _driver_state(curve):
            data.drivers.from_existing(src_driver=curve).data_path = key[0]
            changed = True
    return changed


def _target_paths(source, target, renames):
    """{source input index: the path of ``target``'s input ``renames`` gives it}."""
    index = {socket.name: i for i, socket in enumerate(target.inputs)}
    escaped = bpy.utils.escape_identifier(target.name)
    named = {i: renames.get(socket.name) for i, socket in enumerate(source.inputs)}
    return {i: f'nodes["{escaped}"].inputs[{index[name]}].default_value'
            for i, name in named.items() if name in index}


def _split(found, source, target, paths):
    """Of the curves ``found``: {(target path, channel): the curve on ``source``'s input} and
    {(path, channel): a curve on ``target``'s}."""
    source_name = bpy.utils.escape_identifier(source.name)
    target_name = bpy.utils.escape_identifier(target.name)
    sources, copies = {}, {}
    for curve in found:
        match = _INPUT_PATH.match(curve.data_path)
        if match is None:
            continue
        if match["node"] == source_name and int(match["index"]) in paths:
            sources[(paths[int(match["index"])], curve.array_index)] = curve
        elif match["node"] == target_name:
            copies[(curve.data_path, curve.array_index)] = curve
    return sources, copies


def _keyframe_state(curve):
    points = curve.keyframe_points
    vectors = []
    for name in _KEY_VECTORS:
        values = [0.0] * (2 * len(points))
        points.foreach_get(name, values)
        vectors.append(tuple(values))
    settings = [tuple(getattr(point, key) for key in _KEY_SETTINGS) for point in points]
    modifiers = [_rna_state(modifier) for modifier in curve.modifiers]
    return vectors, settings, modifiers, tuple(getattr(curve, key) for key in _CURVE_SETTINGS)


def _same(copy, curve):
    return _keyframe_state(copy) == _keyframe_state(curve)


def _copy_keyframes(curve, copy):
    points = curve.keyframe_points
    copy.keyframe_points.add(len(points))
    for name in _KEY_VECTORS:
        values = [0.0] * (2 * len(points))
        points.foreach_get(name, values)
        copy.keyframe_points.foreach_set(name, values)
    for point, new in zip(points, copy.keyframe_points):
        for key in _KEY_SETTINGS:
            setattr(new, key, getattr(point, key))
    for key in _CURVE_SETTINGS:
        setattr(copy, key, getattr(curve, key))
    for modifier in curve.modifiers:
        added = copy.modifiers.new(modifier.type)
        for key, value in _rna_state(modifier):
            setattr(added, key, value)
    copy.update()


def _rna_state(owner):
    """The writable plain settings of ``owner`` (an F-curve modifier), as (name, value) pairs."""
    state = []
    for prop in owner.bl_rna.properties:
        if prop.is_readonly or prop.type in {"POINTER", "COLLECTION"} or prop.identifier in ("rna_type", "active"):
            continue
        value = getattr(owner, prop.identifier)
        state.append((prop.identifier, tuple(value) if hasattr(value, "__len__") and not isinstance(value, str)
                      else value))
    return tuple(state)


def _driver_state(curve):
    """What a driver computes: its type, expression and variables' targets, and its curve."""
    driver = curve.driver
    variables = tuple((v.name, v.type, tuple((t.id_type, t.id, t.data_path, t.bone_target, t.transform_type,
                                              t.transform_space, t.rotation_mode) for t in v.targets))
                      for v in driver.variables)
    return driver.type, driver.expression, driver.use_self, variables, _keyframe_state(curve)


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
