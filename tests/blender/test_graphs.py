"""Property-based: random material graphs (Principled BSDFs with random values and links,
Mix and Add Shader chains, diamonds of shared sub-graphs up to 20 deep, reroutes, frames,
keyframes, node groups nested and with shader inputs passed through) convert with Cycles'
path the original graph; then a random sequence of the edits users make (renaming, relabelling,
framing and unframing any node, deleting what convert added, copying the material) and restore
gives back the original graph as the user left each of its nodes.

CI draws ``GRAPH_EXAMPLES`` graphs (default 200; 50 on the older releases); the bench draws
thousands. A graph that ever failed is kept below as a regular test.
"""

import importlib
import json
import os
import re

import bpy
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import ADDON
from test_convert import snapshot
from test_robustness import input_paths

EXAMPLES = int(os.environ.get("GRAPH_EXAMPLES", "200"))
MODELLED = ("Base Color", "Metallic", "Roughness", "IOR", "Alpha", "Specular IOR Level",
            "Specular Tint", "Coat Weight", "Coat Roughness", "Coat IOR", "Coat Tint",
            "Emission Color", "Emission Strength")
COLOURS = {"Base Color", "Specular Tint", "Coat Tint", "Emission Color"}
SHADED = MODELLED + ("Normal", "Coat Normal")  # what a Principled's Cycles render reads here

unit = st.floats(0.0, 1.0, allow_nan=False, width=32)
principled = st.fixed_dictionaries({
    "values": st.dictionaries(st.sampled_from(MODELLED), unit, max_size=6),
    "linked": st.lists(st.sampled_from(MODELLED), max_size=3, unique=True),
    "distribution": st.sampled_from(["GGX", "MULTI_GGX"]),
    "keyframed": st.one_of(st.none(), st.sampled_from(MODELLED)),
    "framed": st.booleans(),
})
shader_tree = st.recursive(
    principled.map(lambda p: ("principled", p)),
    lambda children: st.one_of(
        st.tuples(st.just("mix"), st.one_of(unit, st.just("linked")), children, children),
        st.tuples(st.just("add"), children, children),
        st.tuples(st.just("reroute"), children),
        st.tuples(st.just("group"), children, st.one_of(st.none(), children)),
        st.tuples(st.just("diamond"), st.integers(1, 20), children)),
    max_leaves=4)
EDITS = ("rename", "relabel", "frame", "unframe", "delete added")
edits = st.lists(st.tuples(st.sampled_from(EDITS), st.integers(0, 1 << 16)), max_size=5)


def build(material, spec):
    """Build ``spec`` (a shader_tree draw) into ``material`` and feed its output."""
    tree = material.node_tree
    tree.nodes.clear()
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    tree.links.new(make(tree, spec), output.inputs["Surface"])


def make(tree, spec):
    """The output socket of ``spec`` built into ``tree``."""
    kind = spec[0]
    if kind == "principled":
        return make_principled(tree, spec[1])
    if kind == "reroute":
        node = tree.nodes.new("NodeReroute")
        tree.links.new(make(tree, spec[1]), node.inputs[0])
        return node.outputs[0]
    if kind == "add":
        node = tree.nodes.new("ShaderNodeAddShader")
        tree.links.new(make(tree, spec[1]), node.inputs[0])
        tree.links.new(make(tree, spec[2]), node.inputs[1])
        return node.outputs[0]
    if kind == "group":
        return make_group(tree, spec[1], spec[2])
    if kind == "diamond":  # one shader feeding both inputs of a Mix, that Mix both of the next...
        shader = make(tree, spec[2])
        for _ in range(spec[1]):
            node = tree.nodes.new("ShaderNodeMixShader")
            tree.links.new(shader, node.inputs[1])
            tree.links.new(shader, node.inputs[2])
            shader = node.outputs[0]
        return shader
    node = tree.nodes.new("ShaderNodeMixShader")
    fac = spec[1]
    if fac == "linked":
        texture = tree.nodes.new("ShaderNodeTexNoise")
        tree.links.new(texture.outputs["Fac"], node.inputs["Fac"])
    else:
        node.inputs["Fac"].default_value = fac
    tree.links.new(make(tree, spec[2]), node.inputs[1])
    tree.links.new(make(tree, spec[3]), node.inputs[2])
    return node.outputs[0]


def make_principled(tree, p):
    node = tree.nodes.new("ShaderNodeBsdfPrincipled")
    node.distribution = p["distribution"]
    for name, value in p["values"].items():
        node.inputs[name].default_value = (value, value * 0.5, 1.0 - value, 1.0) \
            if name in COLOURS else value
    for name in p["linked"]:
        source = tree.nodes.new("ShaderNodeRGB" if name in COLOURS else "ShaderNodeValue")
        tree.links.new(source.outputs[0], node.inputs[name])
    if p["keyframed"]:
        socket = node.inputs[p["keyframed"]]
        if not socket.is_linked:
            socket.keyframe_insert("default_value", frame=1)
    if p["framed"]:
        frame = tree.nodes.get("Frame") or tree.nodes.new("NodeFrame")
        node.parent = frame
    return node.outputs[0]


def make_group(tree, inner, passed):
    """A node group holding ``inner``; with ``passed``, the group also takes a shader input
    (fed by ``passed`` built outside) and mixes it with ``inner`` inside."""
    group = bpy.data.node_groups.new("Random group", "ShaderNodeTree")
    group.interface.new_socket("Shader", in_out="OUTPUT", socket_type="NodeSocketShader")
    shader = make(group, inner)
    if passed is not None:
        group.interface.new_socket("Layer", in_out="INPUT", socket_type="NodeSocketShader")
        mix = group.nodes.new("ShaderNodeMixShader")
        mix.inputs["Fac"].default_value = 0.3
        group.links.new(shader, mix.inputs[1])
        group.links.new(group.nodes.new("NodeGroupInput").outputs[0], mix.inputs[2])
        shader = mix.outputs[0]
    group.links.new(shader, group.nodes.new("NodeGroupOutput").inputs[0])
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    if passed is not None:
        tree.links.new(make(tree, passed), node.inputs[0])
    return node.outputs[0]


class Expressions:
    """What feeds a socket, as a nested tuple: node types, settings that shade, values and what
    feeds each input, through reroutes and into node groups. Each socket is read once per
    expression and equal sub-expressions are one object (interned across every expression this
    instance makes), so graphs sharing sub-graphs (a diamond of depth 20 has 2^20 paths) are
    built and compared in time linear in their size."""

    def __init__(self):
        self._interned = {}

    def make(self, *parts):
        key = tuple(("expression", id(p)) if isinstance(p, tuple) else p for p in parts)
        return self._interned.setdefault(key, parts)

    def of(self, socket, principled_of):
        """The expression feeding ``socket``. ``principled_of(node, socket)`` names the inputs
        of the Principled BSDF a Compensated PBR node stands for on that output, or None."""
        memo = {}

        def visit(socket, outside):  # outside: the group nodes around socket's tree, innermost last
            key = (socket.as_pointer(), tuple(node.as_pointer() for node in outside))
            if key not in memo:
                memo[key] = read(socket, outside)
            return memo[key]

        def read(socket, outside):
            if not socket.is_linked:
                value = getattr(socket, "default_value", None)
                return self.make("value", self.make(*(round(v, 5) for v in value)) if hasattr(value, "__len__")
                                 else (round(value, 5) if isinstance(value, float) else value))
            link = socket.links[0]
            node = link.from_node
            if node.bl_idname == "NodeReroute":
                return visit(node.inputs[0], outside)
            if node.bl_idname == "NodeGroupInput":
                return visit(by_identifier(outside[-1].inputs, link.from_socket.identifier), outside[:-1])
            stands_for = principled_of(node, link.from_socket)
            if stands_for is None and node.bl_idname == "ShaderNodeBsdfPrincipled":
                stands_for = SHADED
            if stands_for is not None:
                return self.make("principled", *(self.make(name, visit(node.inputs[name], outside))
                                                 for name in stands_for))
            if node.bl_idname == "ShaderNodeGroup" and "cpbr_version" not in node.node_tree:
                inside = next(n for n in node.node_tree.nodes
                              if n.bl_idname == "NodeGroupOutput" and n.is_active_output)
                return self.make("group", link.from_socket.name.removesuffix(" (Cycles)"), visit(
                    by_identifier(inside.inputs, link.from_socket.identifier), outside + (node,)))
            return self.make(node.bl_idname, link.from_socket.identifier,
                             *(visit(s, outside) for s in node.inputs if s.enabled))

        return visit(socket, ())


def expression(socket, principled_of):
    """``Expressions().of``: one expression, compared with another as nested tuples."""
    return Expressions().of(socket, principled_of)


def by_identifier(sockets, identifier):
    return next(s for s in sockets if s.identifier == identifier)


def group_snapshots():
    """snapshot() of every user node group, with its interface and animation paths."""
    return {group.name: (snapshot(group), interface(group), input_paths(group) if group.animation_data else [])
            for group in bpy.data.node_groups if "cpbr_version" not in group}


def interface(tree):
    return [(i.item_type, i.name, getattr(i, "in_out", None)) for i in tree.interface.items_tree]


def cycles_surface(tree):
    outputs = {n.target: n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"}
    return (outputs.get("CYCLES") or outputs["ALL"]).inputs["Surface"]


@pytest.fixture(scope="module")
def convert(addon):
    bpy.ops.wm.read_homefile(use_empty=True)
    return importlib.import_module(ADDON + ".nodes.convert")


class UserEdits:
    """Edits a user makes to converted trees before restoring them, and what restore must then
    give back: each tree as it was before convert, with each of its nodes as the user has left
    it (name, label, frame, place), the frames the user added, and the animation following the
    renamed nodes. ``trees``: the trees about to be converted."""

    def __init__(self, trees):
        self.trees = list(trees)
        self.before = [restored_state(t) for t in self.trees]

    def converted(self):
        """Call after convert: the nodes of the original trees (a converted node bears its
        Principled's name), and none made by an edit yet."""
        self.nodes = [{name: tree.nodes[name] for name in nodes} for tree, ((nodes, _), _, _) in zip(self.trees, self.before)]
        self.made = [[] for _ in self.trees]

    def _candidates(self, which, frames=True):
        found = []
        for i, tree in enumerate(self.trees):
            ours = {n.as_pointer() for n in [*self.nodes[i].values(), *self.made[i]]}
            found += [(i, node) for node in sorted(tree.nodes, key=lambda n: n.name)
                      if (which == "any" or (node.as_pointer() in ours) == (which == "user"))
                      and (frames or node.bl_idname != "NodeFrame")]
        return found

    def apply(self, kind, k):
        if kind == "delete added":
            candidates = self._candidates("added")
            if candidates:
                i, node = candidates[k % len(candidates)]
                self.trees[i].nodes.remove(node)
            return
        candidates = self._candidates("any", frames=kind not in ("frame", "unframe"))
        if not candidates:
            return
        i, node = candidates[k % len(candidates)]
        if kind == "rename":
            node.name = f"Edited {k}"
        elif kind == "relabel":
            node.label = f"Label {k}"
        elif kind == "frame":
            frame = self.trees[i].nodes.new("NodeFrame")
            frame.name = f"Edit frame {k}"
            self.made[i].append(frame)
            node.parent = frame
        else:
            node.parent = None

    def expected(self):
        """[restored_state()] restore must give, tree by tree."""
        found = []
        for tree, before, now, made in zip(self.trees, self.before, self.nodes, self.made):
            (nodes, _), _, _ = before
            (_, links), items, paths = renamed(before, {old: node.name for old, node in now.items()})
            expected = {}
            for old, (kind, _, _, node_settings, values) in nodes.items():
                node = now[old]
                expected[node.name] = (kind, tuple(round(v, 3) for v in node.location),
                                       node.parent.name if node.parent else None,
                                       dict(node_settings, label=node.label), values)
            current = snapshot(tree)[0]
            expected.update({frame.name: current[frame.name] for frame in made})
            found.append(((expected, links), items, paths))
        return found


def renamed(state, names):
    """``state`` (restored_state) with nodes renamed by ``names``, as a user's rename leaves it."""
    (nodes, links), items, paths = state
    name = lambda n: names.get(n, n)  # noqa: E731
    nodes = {name(n): (kind, location, parent and name(parent), settings, values)
             for n, (kind, location, parent, settings, values) in nodes.items()}
    links = sorted((name(a), x, name(b), y) for a, x, b, y in links)
    paths = sorted(re.sub(r'nodes\["([^"]*)"\]', lambda m: f'nodes["{name(m[1])}"]', p) for p in paths)
    return (nodes, links), items, paths


def user_trees(material):
    return [material.node_tree] + [g for g in bpy.data.node_groups if "cpbr_version" not in g]


def restored_state(tree):
    """snapshot(), interface and animation paths of ``tree``."""
    return snapshot(tree), interface(tree), input_paths(tree) if tree.animation_data else []


def check(convert, spec, changes=(), copy=False):
    material = bpy.data.materials.new("Random graph")
    if material.node_tree is None:
        material.use_nodes = True
    try:
        build(material, spec)
        tree = material.node_tree
        user = UserEdits(user_trees(material))
        expressions = Expressions()
        original = expressions.of(cycles_surface(tree), lambda node, socket: None)
        report = convert.convert([material])
        assert report.converted == ["Random graph"], report.summary("Converted")

        def group_stands_for(node, socket):
            if node.bl_idname == "ShaderNodeGroup" and "cpbr_restore" in node:
                assert socket.name == "Cycles BSDF", "Cycles reads the EEVEE network"
                state = json.loads(node["cpbr_restore"])
                assert state["name"] == node.name
                return SHADED
            return None
        assert expressions.of(cycles_surface(tree), group_stands_for) == original
        user.converted()
        for kind, k in changes:
            user.apply(kind, k)
        expected = user.expected()
        materials = [material, material.copy()] if copy else [material]
        report = convert.restore(materials)
        assert report.restored == [m.name for m in materials], report.summary("Restored")
        assert [restored_state(t) for t in user.trees] == expected
        if copy:
            assert restored_state(materials[1].node_tree) == expected[0]
    finally:
        for material in [m for m in bpy.data.materials]:
            bpy.data.materials.remove(material)
        for group in [g for g in bpy.data.node_groups if "cpbr_version" not in g]:
            bpy.data.node_groups.remove(group)
        for action in [a for a in bpy.data.actions if a.users == 0]:
            bpy.data.actions.remove(action)


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow],
          database=None)
@given(shader_tree, edits, st.booleans())
def test_random_graphs_convert_keep_cycles_and_restore_after_edits(convert, spec, changes, copy):
    check(convert, spec, changes, copy)
