"""Converting a material for EEVEE, and back, losslessly.

Converting leaves every node the artist made as it is: the Principled (and Glossy, Metallic,
Glass, Refraction, Sheen) BSDFs, the Material Output and everything between them, which Cycles, the
exporters and every other tool read. It adds EEVEE's own path beside them (``engine_paths``): a
twin Compensated PBR node mirroring each such BSDF (``twins``, ``bsdfs``), copies of the
shader-combining nodes between them and the output, and a Material Output targeted at EEVEE.
Restoring removes exactly what was added. ``sync`` keeps EEVEE's path in step with the artist's
edits: values, links and animation onto the twins, and the path made again when the artist's
nodes or links change. A material converted by 0.1.0 is restored by ``legacy`` first.
"""

import heapq

import bpy

from . import animation, bsdfs, engine_paths, legacy, marks, tree_api, twins, user_groups

NOTHING_TO_CONVERT = f"no {bsdfs.NAMES}"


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
    """The materials ``scope`` names: ACTIVE the material the context shows (the Properties
    editor's), else the active object's active material; SELECTED the selected objects', SCENE
    the scene's objects', ALL every material of the file."""
    if scope == "ALL":
        return list(bpy.data.materials)
    if scope == "ACTIVE":
        material = getattr(context, "material", None)
        if material is None and getattr(context, "object", None) is not None:
            material = context.object.active_material
        return [material] if material is not None else []
    objects = context.selected_objects if scope == "SELECTED" else context.scene.objects
    seen = []
    for obj in objects:
        for slot in getattr(obj, "material_slots", ()):
            if slot.material is not None and slot.material not in seen:
                seen.append(slot.material)
    return seen


def bsdf_nodes(tree):
    """The nodes of ``tree`` a twin could draw (``bsdfs``)."""
    return [n for n in tree.nodes if bsdfs.kind(n) is not None]


def holds_bsdf(tree, memo=None):
    """Whether ``tree`` or a group it uses holds a node a twin could draw (``memo``: user_groups.anywhere)."""
    return user_groups.anywhere(tree, bsdf_nodes, {} if memo is None else memo)


def holds_converted(tree, memo=None):
    """Whether ``tree`` or a group it uses has EEVEE's path (``memo``: user_groups.anywhere)."""
    return user_groups.anywhere(tree, engine_paths.is_converted, {} if memo is None else memo)


def why_not_convertible(material):
    """Why ``material`` (its own BSDF nodes and those in the groups it uses) cannot be
    converted, NOTHING_TO_CONVERT when it holds none a twin draws (a Beckmann Glossy alone is
    EEVEE's to draw), or None."""
    if material.library is not None:
        return "linked from a library"
    if material.node_tree is None:
        return "no node tree"
    trees = [material.node_tree] + user_groups.reachable(material.node_tree)
    if not any(bsdf_nodes(tree) for tree in trees) and not legacy.holds_converted(material.node_tree):
        return NOTHING_TO_CONVERT
    for tree in trees:
        where = "" if tree == material.node_tree else f"in group '{tree.name}': "
        if tree.library is not None and bsdf_nodes(tree):
            return f"group '{tree.name}' is linked from a library"
        for node in bsdf_nodes(tree):
            reason = bsdfs.refusal(node)
            if reason:
                return where + reason
    if not legacy.holds_converted(material.node_tree) and not any(
            bsdfs.twinned(tree, node) for tree in trees for node in bsdf_nodes(tree)):
        return NOTHING_TO_CONVERT
    return None


def convert(materials, variant="KULLA_CONTY"):
    """Give ``materials`` EEVEE's path (the group of ``variant``); a Report of what was done."""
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
    upgraded = legacy.restore(ready, report)
    if upgraded:
        report.notes.append("converted by 0.1.0, restored and converted again: "
                            + ", ".join(m.name for m in upgraded))
    memo = {}
    groups = [group for group in _groups_of(ready) if holds_bsdf(group, memo)]
    materials = [m.node_tree for m in ready]
    sync(groups + materials, remade=materials, variant=variant)
    report.converted += [m.name for m in ready]
    return report


def restore(materials):
    """Take EEVEE's path out of ``materials``, leaving each tree exactly as the artist has it;
    a Report of what was done."""
    report = Report()
    ready, memo = [], {}
    for material in materials:
        if material.library is not None:
            report.skip(material, "linked from a library")
        elif material.node_tree is not None and (holds_converted(material.node_tree, memo)
                                                 or legacy.holds_converted(material.node_tree)):
            ready.append(material)
    legacy.restore(ready, report)
    for material in ready:
        tree = material.node_tree
        if animation.own_actions(tree, [twin for _, twin in twins.of(tree)]):  # its twins' curves are shared too
            report.notes.append(f"'{material.name}' shared its animation with other data: it now has its own copy")
        report.notes += [f"in '{material.name}': {what}" for what in _join(tree)]
        report.restored.append(material.name)
    still = {g.as_pointer() for m in bpy.data.materials if m.node_tree is not None
             and engine_paths.is_converted(m.node_tree) for g in user_groups.reachable(m.node_tree)}
    for group in _groups_of(ready):
        if engine_paths.is_converted(group) and group.as_pointer() not in still:
            report.notes += [f"in group '{group.name}': {what}" for what in _join(group)]
    return report


def add_principled(material, location, variant="KULLA_CONTY"):
    """A Principled BSDF in ``material``'s tree at ``location``, the only node selected and the
    active one (the Add menu's entry), and the material converted: the Principled gets its twin
    once it feeds what EEVEE renders."""
    tree = material.node_tree
    for node in tree.nodes:
        node.select = False
    node = tree.nodes.new("ShaderNodeBsdfPrincipled")
    node.location = location
    node.select = True
    tree.nodes.active = node
    convert([material], variant)
    return node


def sync(trees, remade=(), variant=None):
    """Bring EEVEE's path of every converted tree among ``trees`` in step with the artist's
    nodes: made again where the artist's nodes or links changed (and in every converted tree
    using a group whose path was made again), else each twin brought in step with its
    Principled. ``remade``: trees whose path must be made again whatever their nodes say;
    ``variant``: convert ``trees`` (converted or not) to that variant. Groups go before the trees
    using them, so each tree is made again at most once. Returns the number of trees changed."""
    pending, forced, seen, changed = [], {t.as_pointer() for t in remade}, set(), 0
    given = {t.as_pointer() for t in trees}

    def add(tree):
        if tree.as_pointer() not in seen and tree.library is None and (
                engine_paths.is_converted(tree) or (tree.as_pointer() in given and variant is not None)):
            seen.add(tree.as_pointer())
            heapq.heappush(pending, (_depth(tree), len(seen), tree.as_pointer(), tree))
    for tree in trees:
        add(tree)
    while pending:
        *_, tree = heapq.heappop(pending)
        key = tree.as_pointer()
        if _update(tree, variant if key in given else None, force=key in forced):
            changed += 1
            for user in _converted_users([tree]):  # they read its EEVEE sockets, made anew
                forced.add(user.as_pointer())
                add(user)
        elif _sync_values(tree):
            changed += 1
    return changed


def _depth(tree, memo=None):
    """How deep groups nest inside ``tree``: 0 for a tree using none."""
    memo = {} if memo is None else memo
    key = tree.as_pointer()
    if key not in memo:
        memo[key] = 0
        memo[key] = 1 + max((_depth(group, memo) for group in user_groups.used_groups(tree)), default=-1)
    return memo[key]


def converted_trees():
    """Every tree of the file that has EEVEE's path."""
    return [tree for tree in user_groups.shader_trees() if engine_paths.is_converted(tree)]


def _update(tree, variant=None, force=False):
    """Make ``tree``'s path again if ``force``, the artist's nodes changed since, a node of the
    path is gone, or another ``variant`` is asked for; returns whether it did."""
    state = engine_paths.record(tree)
    if not force and state and state["signature"] == engine_paths.signature(tree, state) \
            and len(engine_paths.added(tree, state)) == len(state["added"]) and variant in (None, state["variant"]):
        return False
    engine_paths.split(tree, variant or state.get("variant", "KULLA_CONTY"))
    return True


def _sync_values(tree):
    """Bring every twin and copy of ``tree``'s path in step with the artist's node it mirrors."""
    links = tree_api.Links(tree)
    changed = sum(twins.sync(tree, principled, twin, links) for principled, twin in twins.of(tree)) > 0
    return engine_paths.sync_copies(tree) or changed


def _join(tree):
    missing = engine_paths.join(tree)
    marks.unmark(tree)
    return missing


def _groups_of(materials):
    """The user groups ``materials`` reach, each once, inner ones first."""
    found = {}
    for material in materials:
        for group in user_groups.reachable(material.node_tree):
            found.setdefault(group.as_pointer(), group)
    return list(found.values())


def _converted_users(groups):
    """The converted trees that use one of ``groups`` directly."""
    keys = {group.as_pointer() for group in groups}
    return [tree for tree in converted_trees()
            if any(group.as_pointer() in keys for group in user_groups.used_groups(tree))]

