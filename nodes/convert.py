"""Principled BSDF <-> Compensated PBR, losslessly.

Converting replaces each Principled BSDF node with the group, moves every link and value
across, and stores on the group node everything needed to put the Principled node back
exactly (its name, settings, every input value, links into inputs the group lacks). Then
``engine_paths`` gives Cycles its own path through whatever combines the shaders.
"""

import json

import bpy

from . import animation, engine_paths, group, identity, library, lobes, marks, tree_api, user_groups

CONVERTIBLE = {"GGX", "MULTI_GGX"}
# Principled inputs the group's EEVEE side does not model: a material using any of them (on,
# or linked) is left as it is. (Thin Wall, in 5.3 but not 5.0, changes EEVEE's glass and subsurface.)
UNMODELLED = ("Thin Wall",)
NOTHING_TO_CONVERT = "no Principled BSDF"
NODE_SETTINGS = ("name", "label", "width", "hide", "mute", "distribution", "subsurface_method")


class Report:
    def __init__(self):
        self.converted, self.restored, self.skipped, self.notes = [], [], [], []

    def skip(self, material, reason):
        self.skipped.append((material.name, reason))

    def summary(self, verb):
        done = self.converted if verb == "Converted" else self.restored
        text = f"{verb} {len(done)} material(s)"
        if self.skipped:
            text += "; left untouched: " + ", ".join(f"{n} ({why})" for n, why in self.skipped)
        if self.notes:
            text += "; " + "; ".join(self.notes)
        return text


def materials_in_scope(context, scope):
    if scope == "ALL":
        return list(bpy.data.materials)
    if scope == "ACTIVE":
        material = getattr(context, "material", None)
        return [material] if material is not None else []
    objects = context.selected_objects if scope == "SELECTED" else context.scene.objects
    seen = []
    for obj in objects:
        for slot in getattr(obj, "material_slots", ()):
            if slot.material is not None and slot.material not in seen:
                seen.append(slot.material)
    return seen


def principled_nodes(tree):
    return [n for n in tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"]


def holds_principled(tree, memo=None):
    """Whether ``tree`` or a group it uses holds a Principled BSDF (``memo``: user_groups.anywhere)."""
    return user_groups.anywhere(tree, principled_nodes, {} if memo is None else memo)


def holds_converted(tree, memo=None):
    """Whether ``tree`` or a group it uses holds what convert made (``memo``: user_groups.anywhere)."""
    return user_groups.anywhere(tree, _converted_here, {} if memo is None else memo)


def _converted_here(tree):
    return identity.ENGINE_PATHS in tree or any(identity.RESTORE in n for n in tree.nodes)


def why_not_convertible(material):
    """Why ``material`` (its own Principled BSDFs and those in the groups it uses) cannot be
    converted, NOTHING_TO_CONVERT when it holds no Principled, or None."""
    if material.library is not None:
        return "linked from a library"
    if material.node_tree is None:
        return "no node tree"
    trees = [material.node_tree] + user_groups.reachable(material.node_tree)
    if not any(principled_nodes(tree) for tree in trees):
        return NOTHING_TO_CONVERT
    for tree in trees:
        where = "" if tree == material.node_tree else f"in group '{tree.name}': "
        if tree.library is not None and principled_nodes(tree):
            return f"group '{tree.name}' is linked from a library"
        for node in principled_nodes(tree):
            reason = _why_not_node(tree, node)
            if reason:
                return where + reason
    return None


def _why_not_node(tree, node):
    if node.distribution not in CONVERTIBLE:
        return f"'{node.name}' uses {node.distribution}"
    for name in UNMODELLED:
        socket = node.inputs.get(name)
        if socket is not None and (socket.is_linked or socket.default_value != 0.0):
            return f"'{node.name}' uses {name}"
    return animation.why_not_movable(tree, node, group.exposed_inputs(node))


def convert(materials, variant="KULLA_CONTY"):
    report = Report()
    ready = []
    for material in materials:
        reason = why_not_convertible(material)
        if reason not in (None, NOTHING_TO_CONVERT):
            report.skip(material, reason)
        elif reason is None:
            ready.append(material)
    if not ready:
        return report

    groups = {}  # lobes: group, found or built once per run

    def change(tree):
        for node in principled_nodes(tree):
            wanted = lobes.used(tree, node)
            if wanted not in groups:
                groups[wanted] = library.ensure_group(variant, wanted)
            _replace(tree, node, groups[wanted])
        engine_paths.split(tree)
    plan = user_groups.Plan(ready, holds_principled, change, "convert")
    for material in ready:
        plan.take(material.node_tree)
        report.converted.append(material.name)
    library.upgrade_older(user_groups.shader_trees())
    report.notes += plan.notes()
    return report


def _socket_value(socket):
    if not hasattr(socket, "default_value"):
        return None
    value = socket.default_value
    try:
        return list(value)
    except TypeError:
        return value


def _replace(tree, principled, group_tree):
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group_tree
    tree_api.assign(node, "parent", principled.parent)  # first: parenting moves a node to keep where it is drawn
    node.location = principled.location
    node.width = 240
    tree_api.assign(node, "label", principled.label)
    state = {key: getattr(principled, key) for key in NODE_SETTINGS}
    state["inputs"] = {s.identifier: _socket_value(s) for s in principled.inputs}
    state["extra_links"] = []
    state["on_node"] = {}  # the values as the group node took them (its sockets may clamp)
    exposed = set(group.exposed_inputs(principled))
    for socket in principled.inputs:
        target = node.inputs.get(socket.name) if socket.name in exposed else None
        if target is None:
            state["extra_links"] += [[marks.mark(l.from_node), l.from_socket.identifier, socket.identifier]
                                     for l in tree_api.links_into(socket)]
            continue
        if not target.hide_value:
            tree_api.assign(target, "default_value", socket.default_value)
            state["on_node"][target.name] = _socket_value(target)
        for link in tree_api.links_into(socket):
            tree.links.new(link.from_socket, target)
    for link in list(principled.outputs[0].links):
        tree.links.new(node.outputs["BSDF"], link.to_socket)
    animation.move(tree, principled.name, node.name, animation.input_map(principled, node))
    tree.nodes.remove(principled)
    node.name = state["name"]
    node[identity.RESTORE] = json.dumps(state)


def restore(materials):
    report = Report()
    ready, memo = [], {}
    for material in materials:
        if material.library is not None:
            report.skip(material, "linked from a library")
        elif material.node_tree is not None and holds_converted(material.node_tree, memo):
            ready.append(material)

    owners = {m.node_tree.as_pointer(): m.name for m in ready}

    def change(tree):
        where = owners.get(tree.as_pointer(), tree.name)
        missing = engine_paths.join(tree)
        converted = [n for n in tree.nodes if n.bl_idname == "ShaderNodeGroup" and identity.RESTORE in n]
        if animation.own_actions(tree, converted):
            report.notes.append(f"'{where}' shared its animation with other data: it now has its own copy")
        index = marks.Index(tree)
        for node in converted:
            missing += _restore_node(tree, node, index)
        marks.unmark(tree)
        report.notes += [f"in '{where}': {what}" for what in missing]
    plan = user_groups.Plan(ready, holds_converted, change, "restore")
    for material in ready:
        plan.take(material.node_tree)
        report.restored.append(material.name)
    plan.finish()
    report.notes += plan.notes()
    return report


def _restore_node(tree, node, index):
    """Put back the Principled BSDF that ``node`` stands for, as the user has left the node
    since (its name, label, place, values and links); returns what could not be put back."""
    state = json.loads(node[identity.RESTORE])
    missing = []
    principled = tree.nodes.new("ShaderNodeBsdfPrincipled")
    tree_api.assign(principled, "parent", node.parent)
    principled.location = node.location
    for key in NODE_SETTINGS:
        if key not in ("name", "label"):  # those as the user left the node
            tree_api.assign(principled, key, state[key])
    tree_api.assign(principled, "label", node.label)
    by_id = {s.identifier: s for s in principled.inputs}
    for identifier, value in state["inputs"].items():
        if identifier in by_id and value is not None:
            tree_api.assign(by_id[identifier], "default_value", value)
    by_name = {s.name: s for s in principled.inputs}  # inputs[name] skips unavailable ones
    for name, value in state.get("on_node", {}).items():  # values the user changed since
        if name in node.inputs and _socket_value(node.inputs[name]) != value:
            by_name[name].default_value = node.inputs[name].default_value
    for name in group.exposed_inputs(principled):
        for link in tree_api.links_into(node.inputs[name]) if name in node.inputs else ():
            tree.links.new(link.from_socket, by_name[name])
    for reference, from_socket, to_socket in state["extra_links"]:
        source = index.find(reference)
        out = next((s for s in source.outputs if s.identifier == from_socket), None) if source else None
        if out is None:
            missing.append(f"the link into '{node.name}'s {by_id[to_socket].name} from a removed node")
        else:
            tree.links.new(out, by_id[to_socket])
    for link in node.outputs["BSDF"].links:
        tree.links.new(principled.outputs[0], link.to_socket)
    for entry in state.get("outputs", ()):  # 0.1.0 split outputs per node
        added = tree.nodes.get(entry["added"])
        if added is not None:
            tree.nodes.remove(added)
        output = tree.nodes.get(entry["output"])
        if output is not None:
            output.target = "ALL"
    name = node.name
    animation.move(tree, name, principled.name, animation.input_map(node, principled))
    tree.nodes.remove(node)
    principled.name = name
    return missing
