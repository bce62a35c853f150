"""Principled BSDF <-> Compensated PBR, losslessly.

Converting replaces each Principled BSDF node with the group, moves every link and value
across, and stores on the group node everything needed to put the Principled node back
exactly (its name, settings, every input value, links into inputs the group lacks). Then
``engine_paths`` gives Cycles its own path through whatever combines the shaders.
"""

import json

import bpy

from . import animation, engine_paths, group, library

RESTORE_KEY = "cpbr_restore"
CONVERTIBLE = {"GGX", "MULTI_GGX"}
# Principled inputs the group does not model: a material using any of them (a non-zero
# value or a link) is left as it is.
UNMODELLED = ("Subsurface Weight", "Transmission Weight", "Sheen Weight", "Anisotropic",
              "Thin Film Thickness", "Diffuse Roughness")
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


def principled_nodes(material):
    tree = material.node_tree
    return [n for n in tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"] if tree else []


def why_not_convertible(material, nodes):
    if material.library is not None:
        return "linked from a library"
    if material.node_tree is None:
        return "no node tree"
    if not nodes:
        return "no Principled BSDF"
    for node in nodes:
        if node.distribution not in CONVERTIBLE:
            return f"'{node.name}' uses {node.distribution}"
        for name in UNMODELLED:
            socket = node.inputs.get(name)
            if socket is not None and (socket.is_linked or socket.default_value != 0.0):
                return f"'{node.name}' uses {name}"
        tint = node.inputs["Specular Tint"]
        metallic = node.inputs["Metallic"]
        if (metallic.is_linked or metallic.default_value > 0.0) and (
                tint.is_linked or tuple(tint.default_value)[:3] != (1.0, 1.0, 1.0)):
            return f"'{node.name}' tints a metal (F82 edge tint is not modelled)"
        reason = animation.why_not_movable(material.node_tree, node, group.INPUT_NAMES)
        if reason:
            return reason
    return None


def _groups_with_principled(tree):
    names, seen = [], set()
    stack = [n.node_tree for n in tree.nodes if n.bl_idname == "ShaderNodeGroup" and n.node_tree]
    while stack:
        group = stack.pop()
        if group.name in seen or "cpbr_version" in group:
            continue
        seen.add(group.name)
        if any(n.bl_idname == "ShaderNodeBsdfPrincipled" for n in group.nodes):
            names.append(group.name)
        stack += [n.node_tree for n in group.nodes if n.bl_idname == "ShaderNodeGroup" and n.node_tree]
    return sorted(names)


def convert(materials, variant="KULLA_CONTY"):
    report = Report()
    tree_group = None
    for material in materials:
        nodes = principled_nodes(material)
        reason = why_not_convertible(material, nodes)
        if reason == "no Principled BSDF" and material.node_tree is not None:
            inside = _groups_with_principled(material.node_tree)
            if inside:
                report.skip(material, "Principled BSDF inside node group " +
                            ", ".join(f"'{name}'" for name in inside) + " (not converted)")
            continue
        if reason:
            report.skip(material, reason)
            continue
        tree_group = tree_group or library.ensure_group(variant)
        for node in nodes:
            _replace(material.node_tree, node, tree_group)
        engine_paths.split(material.node_tree, library.is_group_node)
        report.converted.append(material.name)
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
    node.location, node.parent = principled.location, principled.parent
    node.width = 240
    node.label = principled.label
    state = {key: getattr(principled, key) for key in NODE_SETTINGS}
    state["inputs"] = {s.identifier: _socket_value(s) for s in principled.inputs}
    state["extra_links"] = []
    for socket in principled.inputs:
        target = node.inputs.get(socket.name) if socket.name in group.INPUT_NAMES else None
        if target is None:
            state["extra_links"] += [[l.from_node.name, l.from_socket.identifier, socket.identifier]
                                     for l in socket.links]
            continue
        if not target.hide_value:
            target.default_value = socket.default_value
        for link in socket.links:
            tree.links.new(link.from_socket, target)
    for link in list(principled.outputs[0].links):
        tree.links.new(node.outputs["BSDF"], link.to_socket)
    animation.move(tree, principled.name, node.name, animation.input_map(principled, node))
    tree.nodes.remove(principled)
    node.name = state["name"]
    node[RESTORE_KEY] = json.dumps(state)


def restore(materials):
    report = Report()
    for material in materials:
        tree = material.node_tree
        if material.library is not None:
            report.skip(material, "linked from a library")
            continue
        if tree is None:
            continue
        nodes = [n for n in tree.nodes if n.bl_idname == "ShaderNodeGroup" and RESTORE_KEY in n]
        engine_paths.join(tree)
        for node in nodes:
            _restore_node(tree, node)
        if nodes:
            report.restored.append(material.name)
    return report


def _restore_node(tree, node):
    state = json.loads(node[RESTORE_KEY])
    principled = tree.nodes.new("ShaderNodeBsdfPrincipled")
    principled.location, principled.parent = node.location, node.parent
    for key in NODE_SETTINGS:
        if key != "name":
            setattr(principled, key, state[key])
    by_id = {s.identifier: s for s in principled.inputs}
    for identifier, value in state["inputs"].items():
        if identifier in by_id and value is not None:
            by_id[identifier].default_value = value
    for name in group.INPUT_NAMES:
        for link in node.inputs[name].links:
            tree.links.new(link.from_socket, principled.inputs[name])
    for from_node, from_socket, to_socket in state["extra_links"]:
        source = tree.nodes.get(from_node)
        if source is not None:
            out = next((s for s in source.outputs if s.identifier == from_socket), None)
            if out is not None:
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
    animation.move(tree, node.name, principled.name, animation.input_map(node, principled))
    tree.nodes.remove(node)
    principled.name = state["name"]
