"""Property-based: random material graphs (Principled BSDFs with random values and links,
Mix and Add Shader chains, reroutes, frames, keyframes, node groups nested and with shader
inputs passed through) convert and restore as the identity, and the converted graph's Cycles
path is the original graph.

CI draws ``GRAPH_EXAMPLES`` graphs (default 200); the bench draws thousands. A graph that ever
failed is kept below as a regular test.
"""

import importlib
import json
import os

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
        st.tuples(st.just("group"), children, st.one_of(st.none(), children))),
    max_leaves=4)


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


def expression(socket, principled_of, outside=()):
    """What feeds ``socket``, as a nested tuple: node types, settings that shade, values and
    what feeds each input, through reroutes and into node groups (``outside``: the group nodes
    around ``socket``'s tree, innermost last). ``principled_of(node, socket)`` names the
    Principled BSDF a Compensated PBR node stands for on that output, or None."""
    if not socket.is_linked:
        value = getattr(socket, "default_value", None)
        return ("value", tuple(round(v, 5) for v in value) if hasattr(value, "__len__") else
                (round(value, 5) if isinstance(value, float) else value))
    link = socket.links[0]
    node = link.from_node
    if node.bl_idname == "NodeReroute":
        return expression(node.inputs[0], principled_of, outside)
    if node.bl_idname == "NodeGroupInput":
        around = outside[-1]
        return expression(by_identifier(around.inputs, link.from_socket.identifier), principled_of, outside[:-1])
    stands_for = principled_of(node, link.from_socket)
    if stands_for is not None:
        return ("principled",) + tuple((name, expression(node.inputs[name], principled_of, outside))
                                       for name in stands_for)
    if node.bl_idname == "ShaderNodeBsdfPrincipled":
        return ("principled",) + tuple((name, expression(node.inputs[name], principled_of, outside))
                                       for name in SHADED)
    if node.bl_idname == "ShaderNodeGroup" and "cpbr_version" not in node.node_tree:
        inside = next(n for n in node.node_tree.nodes if n.bl_idname == "NodeGroupOutput" and n.is_active_output)
        return ("group", link.from_socket.name.removesuffix(" (Cycles)"), expression(
            by_identifier(inside.inputs, link.from_socket.identifier), principled_of, outside + (node,)))
    return (node.bl_idname, link.from_socket.identifier) + tuple(
        expression(s, principled_of, outside) for s in node.inputs if s.enabled)


def by_identifier(sockets, identifier):
    return next(s for s in sockets if s.identifier == identifier)


def group_snapshots():
    """snapshot() of every user node group, with its interface and animation paths."""
    return {group.name: (snapshot(group), [(i.item_type, i.name, getattr(i, "in_out", None))
                                           for i in group.interface.items_tree],
                         input_paths(group) if group.animation_data else [])
            for group in bpy.data.node_groups if "cpbr_version" not in group}


def cycles_surface(tree):
    outputs = {n.target: n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"}
    return (outputs.get("CYCLES") or outputs["ALL"]).inputs["Surface"]


@pytest.fixture(scope="module")
def convert(addon):
    bpy.ops.wm.read_homefile(use_empty=True)
    return importlib.import_module(ADDON + ".nodes.convert")


def check(convert, spec):
    material = bpy.data.materials.new("Random graph")
    if material.node_tree is None:
        material.use_nodes = True
    try:
        build(material, spec)
        tree = material.node_tree
        before, paths = snapshot(tree), input_paths(tree) if tree.animation_data else []
        groups = group_snapshots()
        original = expression(cycles_surface(tree), lambda node, socket: None)
        report = convert.convert([material])
        assert report.converted == ["Random graph"], report.summary("Converted")

        def group_stands_for(node, socket):
            if node.bl_idname == "ShaderNodeGroup" and convert.RESTORE_KEY in node:
                assert socket.name == "Cycles BSDF", "Cycles reads the EEVEE network"
                state = json.loads(node[convert.RESTORE_KEY])
                assert state["name"] == node.name
                return SHADED
            return None
        assert expression(cycles_surface(tree), group_stands_for) == original
        convert.restore([material])
        assert snapshot(tree) == before
        assert (input_paths(tree) if tree.animation_data else []) == paths
        assert group_snapshots() == groups
    finally:
        bpy.data.materials.remove(material)
        for group in [g for g in bpy.data.node_groups if "cpbr_version" not in g]:
            bpy.data.node_groups.remove(group)


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow],
          database=None)
@given(shader_tree)
def test_random_graphs_convert_restore_and_keep_cycles(convert, spec):
    check(convert, spec)
