"""Principled BSDFs inside the user's own node groups (a studio's material library).

A group is converted inside, so every material using it gets the conversion. But a group is
shared: changing it changes every material, world, light and group that uses it. So a group
is changed in place only when every one of its users takes the same change in this run;
otherwise the users that change get a copy ("<group> (Compensated PBR)" when converting,
"<group> (Principled)" when restoring) and the others keep the group exactly as it was. Once
a copy computes what its original computes again (every user restored), the users read the
original again and the copy goes.
"""

import bpy

from . import animation, compat, identity, library

COPY_SUFFIX = {"convert": " (Compensated PBR)", "restore": " (Principled)"}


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


class Plan:
    """One run's changes to the trees of ``changing`` (materials) and the groups they reach
    that ``needs_change(tree, memo)``; ``change(tree)`` does the work on one tree, inner groups
    first."""

    def __init__(self, materials, needs_change, change, verb):
        self.changing = {m.node_tree.as_pointer() for m in materials}
        self.change, self.verb = change, verb
        reached = {g.as_pointer(): g for m in materials for g in reachable(m.node_tree)}
        self.reached = set(reached)
        # decided on the file as it is: changing inner groups first must not change the answer
        memo = {}
        self.to_change = {key for key, g in reached.items() if needs_change(g, memo)}
        self.needs_change = needs_change
        self.users = {}
        for tree in shader_trees():
            for group in used_groups(tree):
                self.users.setdefault(group.as_pointer(), []).append(tree)
        self._in_place, self._resolved, self.copies = {}, {}, []

    def take(self, tree):
        """Change ``tree`` (a material's tree, or a group this plan changes)."""
        for node in tree.nodes:
            group = user_group(node)
            if group is not None and group.as_pointer() in self.to_change:
                node.node_tree = self._resolve(group)
        self.change(tree)

    def finish(self):
        """After a restore: a converted copy that now computes what its original does is
        replaced by the original in every tree, and removed."""
        if self.verb != "restore":
            return
        for copy in [g for g in bpy.data.node_groups if identity.COPY_OF in g]:
            original = bpy.data.node_groups.get(copy[identity.COPY_OF])
            if original is None or self.needs_change(copy, {}) or self.needs_change(original, {}) \
                    or not same(copy, original):
                continue
            for tree in list(shader_trees()):
                for node in tree.nodes:
                    if user_group(node) == copy:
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
        copy.name = copy[identity.COPY_OF] + COPY_SUFFIX[self.verb]
        compat.copy_actions(copy.animation_data)
        self.copies.append((group.name, copy.name))
        return copy

    def notes(self):
        kind = {"convert": "converted", "restore": "restored"}[self.verb]
        return [f"group '{original}' is also used by what this run does not change: {kind} a copy, "
                f"'{copy}'" for original, copy in self.copies]


def same(a, b):
    """Whether groups ``a`` and ``b`` compute the same: nodes, links, interface, and values
    but those animated (they hold whatever frame each was last evaluated at)."""
    def interface(tree):
        return [(i.item_type, i.name, getattr(i, "in_out", None), getattr(i, "socket_type", None))
                for i in tree.interface.items_tree]
    animated = {curve.data_path.removesuffix(".default_value") for tree in (a, b) for curve in animation.curves(tree)}
    return library.fingerprint(a, animated) == library.fingerprint(b, animated) and interface(a) == interface(b)
