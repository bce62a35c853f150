"""Property-based: random material graphs (Principled BSDFs with random values and links,
Mix and Add Shader chains, diamonds of shared sub-graphs up to 20 deep, reroutes, frames,
keyframes, node groups nested and with shader inputs passed through) convert leaving every node
of the artist's as it was, Cycles reading the original graph and EEVEE the same graph with each
Principled drawn by its twin; then a random sequence of the edits artists make (renaming,
relabelling, framing and unframing any node, deleting what convert added, changing or linking a
Principled's input or a Mix Shader's factor, copying the material), after which EEVEE still reads the artist's graph, and
restore gives back every tree exactly as the artist left it.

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
from test_convert import added, snapshot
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
EDITS = ("rename", "relabel", "frame", "unframe", "delete added", "change value", "link value", "change factor")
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
        of the Principled BSDF a node stands for on that output (a twin's), or None."""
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
                return self.make("group", link.from_socket.name.removesuffix(" (EEVEE)"), visit(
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
    return {group.name: restored_state(group) for group in bpy.data.node_groups if "cpbr_version" not in group}


def interface(tree, leave_out=()):
    return [(i.item_type, i.name, getattr(i, "in_out", None)) for i in tree.interface.items_tree
            if getattr(i, "identifier", None) not in leave_out]


def rendered_surface(tree, engine):
    """The Surface input ``engine`` ("EEVEE", "CYCLES") renders, as Blender picks its output: one
    targeted at it over one targeted at All, then the active one, then the first (measured)."""
    found = None
    for node in (n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial" and n.target in ("ALL", engine)):
        if found is None or (node.target == engine and found.target == "ALL") \
                or (node.target == found.target and node.is_active_output and not found.is_active_output):
            found = node
    return found.inputs["Surface"]


def twin_stands_for(node, socket):
    """A twin's BSDF stands for its Principled's inputs, read from the twin's own."""
    if node.bl_idname == "ShaderNodeGroup" and "cpbr_twin_of" in node:
        assert socket.name == "BSDF"
        return SHADED
    return None


@pytest.fixture(scope="module")
def convert(addon):
    bpy.ops.wm.read_homefile(use_empty=True)
    return importlib.import_module(ADDON + ".nodes.convert")


class ArtistEdits:
    """Edits an artist makes to converted trees before restoring them: to any node (their own
    and those convert added), and to the Principled BSDFs' inputs. ``trees``: the trees."""

    def __init__(self, trees):
        self.trees = list(trees)

    def apply(self, kind, k):
        if kind == "delete added":
            candidates = [(tree, tree.nodes[name]) for tree in self.trees for name in sorted(added(tree))]
            if candidates:
                tree, node = candidates[k % len(candidates)]
                tree.nodes.remove(node)
            return
        if kind == "change factor":
            found = [node for tree in self.trees for node in sorted(tree.nodes, key=lambda n: n.name)
                     if node.bl_idname == "ShaderNodeMixShader" and not node.inputs["Fac"].is_linked]
            if found:
                found[k % len(found)].inputs["Fac"].default_value = (k % 97) / 96.0
            return
        if kind in ("change value", "link value"):
            found = [(tree, node) for tree in self.trees for node in sorted(tree.nodes, key=lambda n: n.name)
                     if node.bl_idname == "ShaderNodeBsdfPrincipled"]
            if not found:
                return
            tree, node = found[k % len(found)]
            name = MODELLED[(k >> 4) % len(MODELLED)]
            if kind == "link value":
                source = tree.nodes.new("ShaderNodeRGB" if name in COLOURS else "ShaderNodeValue")
                tree.links.new(source.outputs[0], node.inputs[name])
            elif not node.inputs[name].is_linked:
                node.inputs[name].default_value = (0.25, 0.5, 0.75, 1.0) if name in COLOURS else 0.625
            return
        candidates = [(tree, node) for tree in self.trees for node in sorted(tree.nodes, key=lambda n: n.name)
                      if kind not in ("frame", "unframe") or node.bl_idname != "NodeFrame"]
        if not candidates:
            return
        tree, node = candidates[k % len(candidates)]
        if kind == "rename":
            node.name = f"Edited {k}"
        elif kind == "relabel":
            node.label = f"Label {k}"
        elif kind == "frame":
            frame = tree.nodes.new("NodeFrame")
            frame.name = f"Edit frame {k}"
            node.parent = frame
        else:
            node.parent = None


def renamed(state, names):
    """``state`` (restored_state) with nodes renamed by ``names``, as an artist's rename leaves it."""
    (nodes, links), items, paths = state
    name = lambda n: names.get(n, n)  # noqa: E731
    nodes = [(name(n), kind, location, parent and name(parent), settings, values, keys)
             for n, kind, location, parent, settings, values, keys in nodes]
    links = sorted((name(a), x, name(b), y) for a, x, b, y in links)
    paths = sorted(re.sub(r'nodes\["([^"]*)"\]', lambda m: f'nodes["{name(m[1])}"]', p) for p in paths)
    return (nodes, links), items, paths


def user_trees(material):
    return [material.node_tree] + [g for g in bpy.data.node_groups if "cpbr_version" not in g]


def restored_state(tree, leave_out=()):
    """snapshot(), interface and animation paths of ``tree``, but for the nodes ``leave_out`` and
    the interface sockets convert added (and the links into and out of them and of the groups'
    it uses)."""
    ours = set(json.loads(tree.get("cpbr_eevee_path", "{}")).get("interface", []))
    sockets = {(node.name, identifier) for node in tree.nodes if node.bl_idname in ("NodeGroupInput", "NodeGroupOutput")
               for identifier in ours}
    for node in tree.nodes:
        if node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None:
            twins = json.loads(node.node_tree.get("cpbr_eevee_twins", '{"inputs": {}, "outputs": {}}'))
            sockets |= {(node.name, identifier) for kind in twins.values() for identifier in kind.values()}
    animated = {re.match(r'nodes\["([^"]*)"\]', p)[1] for p in input_paths(tree)} if tree.animation_data else set()
    paths = [p for p in input_paths(tree) if re.match(r'nodes\["([^"]*)"\]', p)[1] not in leave_out] \
        if tree.animation_data else []
    return snapshot(tree, leave_out, animated, sockets), interface(tree, ours), paths


def artist_states(material):
    return [restored_state(tree, added(tree)) for tree in user_trees(material)]


def check(convert, spec, changes=(), copy=False):
    material = bpy.data.materials.new("Random graph")
    if material.node_tree is None:
        material.use_nodes = True
    try:
        build(material, spec)
        tree = material.node_tree
        before = artist_states(material)
        expressions = Expressions()
        original = expressions.of(rendered_surface(tree, "CYCLES"), lambda node, socket: None)
        report = convert.convert([material])
        assert report.converted == ["Random graph"], report.summary("Converted")
        assert artist_states(material) == before  # the artist's nodes, links, interfaces and animation
        assert expressions.of(rendered_surface(tree, "CYCLES"), twin_stands_for) == original
        assert expressions.of(rendered_surface(tree, "EEVEE"), twin_stands_for) == original
        for twin in (n for t in user_trees(material) for n in t.nodes if "cpbr_twin_of" in n):
            distribution = twin.id_data.nodes[twin["cpbr_twin_of"]].distribution
            assert twin.inputs["Compensation"].default_value == (distribution == "MULTI_GGX")
        edits = ArtistEdits(user_trees(material))
        for kind, k in changes:
            edits.apply(kind, k)
        convert.sync(user_trees(material))  # as the add-on does after every edit
        now = Expressions()
        assert now.of(rendered_surface(tree, "EEVEE"), twin_stands_for) == \
            now.of(rendered_surface(tree, "CYCLES"), lambda node, socket: None)
        expected = artist_states(material)
        materials = [material, material.copy()] if copy else [material]
        report = convert.restore(materials)
        assert report.restored == [m.name for m in materials], report.summary("Restored")
        assert [restored_state(t) for t in user_trees(material)] == expected
        assert not any(node.keys() for t in user_trees(material) for node in t.nodes)  # no marks, no records
        assert not any(key.startswith("cpbr_") for t in user_trees(material) for key in t.keys())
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
