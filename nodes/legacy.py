"""Files converted by 0.1.0, which replaced each Principled BSDF by the group node.

Such a file renders as it did: its groups (version 12 and before, with a ``Cycles BSDF`` output
beside EEVEE's ``BSDF``) are never rebuilt, and its Material Outputs stay split into one
targeted at EEVEE and one at Cycles. Restoring puts each Principled back from the record on its
group node (name, settings, values, links, animation) and joins the outputs; converting such a
material again restores it first, then converts it as this release does (``convert.convert``).
A restored Principled is added at the end of the tree's node list: 0.1.0 did not record where
it stood.

Node groups a 0.1.0 conversion shared with materials it did not convert were converted as a copy
("<group> (Compensated PBR)"); restoring one user of a group others still use restores a copy
("<group> (Principled)"), and once a copy computes what its original does again, every user
reads the original and the copy goes.
"""

import json

import bpy

from . import animation, compat, engine_paths, group, identity, library, marks, tree_api, user_groups

NODE_SETTINGS = ("name", "label", "width", "hide", "mute", "distribution", "subsurface_method")
COPY_SUFFIX = " (Principled)"  # a group restored for some of its users only


def holds_converted(tree, memo=None):
    """Whether ``tree`` or a group it uses holds what 0.1.0's convert made (``memo``:
    user_groups.anywhere)."""
    return user_groups.anywhere(tree, _converted_here, {} if memo is None else memo)


def _converted_here(tree):
    return identity.ENGINE_PATHS in tree or any(identity.RESTORE in n for n in tree.nodes)


def restore(materials, report):
    """Put back the Principled BSDFs 0.1.0 replaced in ``materials`` (those converted by it),
    noting in ``report`` what could not be put back."""
    ready, memo = [], {}
    for material in materials:
        if material.node_tree is not None and holds_converted(material.node_tree, memo):
            ready.append(material)
    owners = {m.node_tree.as_pointer(): m.name for m in ready}

    def change(tree):
        where = owners.get(tree.as_pointer(), tree.name)
        missing = engine_paths.join(tree, identity.ENGINE_PATHS, identity.CYCLES_TWINS)
        converted = [n for n in tree.nodes if n.bl_idname == "ShaderNodeGroup" and identity.RESTORE in n]
        if animation.own_actions(tree, converted):
            report.notes.append(f"'{where}' shared its animation with other data: it now has its own copy")
        index = marks.Index(tree)
        for node in converted:
            missing += _restore_node(tree, node, index)
        marks.unmark(tree)
        report.notes += [f"in '{where}': {what}" for what in missing]
    plan = Plan(ready, change)
    for material in ready:
        plan.take(material.node_tree)
    plan.finish()
    report.notes += plan.notes()
    return ready


def _socket_value(socket):
    if not hasattr(socket, "default_value"):
        return None
    value = socket.default_value
    try:
        return list(value)
    except TypeError:
        return value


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
    for entry in state.get("outputs", ()):  # before 0.1.0's engine paths: outputs split per node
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


class Plan:
    """One restore's changes to the trees of ``materials`` and the groups they reach that hold
    what 0.1.0 converted; ``change(tree)`` does the work on one tree, inner groups first."""

    def __init__(self, materials, change):
        self.changing = {m.node_tree.as_pointer() for m in materials}
        self.change = change
        reached = {g.as_pointer(): g for m in materials for g in user_groups.reachable(m.node_tree)}
        self.reached = set(reached)
        # decided on the file as it is: changing inner groups first must not change the answer
        memo = {}
        self.to_change = {key for key, g in reached.items() if holds_converted(g, memo)}
        self.users = {}
        for tree in user_groups.shader_trees():
            for group in user_groups.used_groups(tree):
                self.users.setdefault(group.as_pointer(), []).append(tree)
        self._in_place, self._resolved, self.copies = {}, {}, []

    def take(self, tree):
        """Change ``tree`` (a material's tree, or a group this plan changes)."""
        for node in tree.nodes:
            group = user_groups.user_group(node)
            if group is not None and group.as_pointer() in self.to_change:
                node.node_tree = self._resolve(group)
        self.change(tree)

    def finish(self):
        """A converted copy that now computes what its original does is replaced by the
        original in every tree, and removed."""
        for copy in [g for g in bpy.data.node_groups if identity.COPY_OF in g]:
            original = bpy.data.node_groups.get(copy[identity.COPY_OF])
            if original is None or holds_converted(copy) or holds_converted(original) \
                    or not same(copy, original):
                continue
            for tree in list(user_groups.shader_trees()):
                for node in tree.nodes:
                    if user_groups.user_group(node) == copy:
                        node.node_tree = original
            if copy.users == int(copy.use_fake_user):
                actions = [action for action, _ in compat.animation_actions(copy.animation_data)] \
                    if copy.animation_data else []
                bpy.data.node_groups.remove(copy)
                for action in actions:
                    if action.users == 0:
                        bpy.data.actions.remove(action)

    def in_place(self, group):
        key = group.as_pointer()
        if key not in self._in_place:
            self._in_place[key] = all(
                user.as_pointer() in self.changing or (user.as_pointer() in self.reached and self.in_place(user))
                for user in self.users.get(key, []))
        return self._in_place[key]

    def _resolve(self, group):
        key = group.as_pointer()
        if key not in self._resolved:
            target = group if self.in_place(group) else self._copy(group)
            self._resolved[key] = target
            self.take(target)
        return self._resolved[key]

    def _copy(self, group):
        copy = group.copy()
        copy[identity.COPY_OF] = group.get(identity.COPY_OF, group.name)
        copy.name = copy[identity.COPY_OF] + COPY_SUFFIX
        compat.copy_actions(copy.animation_data)
        self.copies.append((group.name, copy.name))
        return copy

    def notes(self):
        return [f"group '{original}' is also used by what this run does not change: restored a copy, "
                f"'{copy}'" for original, copy in self.copies]


def same(a, b):
    """Whether groups ``a`` and ``b`` compute the same: nodes, links, interface, and values
    but those animated (they hold whatever frame each was last evaluated at)."""
    def interface(tree):
        return [(i.item_type, i.name, getattr(i, "in_out", None), getattr(i, "socket_type", None))
                for i in tree.interface.items_tree]
    animated = {curve.data_path.removesuffix(".default_value") for tree in (a, b) for curve in animation.curves(tree)}
    return library.fingerprint(a, animated) == library.fingerprint(b, animated) and interface(a) == interface(b)
