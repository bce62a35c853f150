"""Converting and restoring graphs at artists' scale (``./dev bench --graphs``, and in the whole
bench): how the time grows with the graph and the file. Writes docs/graph-scale.md.

- diamonds: one Principled feeding both inputs of a Mix Shader, that Mix both inputs of the
  next, depth 8..30 (2^depth paths through depth + 2 nodes);
- one material of about 2000 nodes: textured Principled layers chained by Mix Shaders;
- 5000 materials in one file, each a textured Principled, converted in one call;
- 200 materials sharing one library-style group (two Principled inside);
- the depsgraph handler after one edit of one input of one converted node, in the file of
  5000 converted materials: the handler's own time, measured around it.
"""

import os
import platform
import sys
import time

import bpy

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests", "blender"))

from test_convert import snapshot, textured_material  # noqa: E402
from test_edits import diamond  # noqa: E402
from test_groups import group_material  # noqa: E402
from common import addon_module  # noqa: E402 (bench/run.py puts tools/ on the path)


def layered(name, layers):
    """``layers`` textured Principled BSDFs (noise colour, ramp roughness, bump normal), each
    mixed over the ones before by its own Mix Shader and factor: 7 nodes a layer."""
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    tree.nodes.remove(tree.nodes["Principled BSDF"])
    shader = None
    for i in range(layers):
        principled = tree.nodes.new("ShaderNodeBsdfPrincipled")
        noise, ramp, bump = (tree.nodes.new(kind) for kind in
                             ("ShaderNodeTexNoise", "ShaderNodeValToRGB", "ShaderNodeBump"))
        tree.links.new(noise.outputs["Color"], principled.inputs["Base Color"])
        tree.links.new(noise.outputs["Fac"], ramp.inputs["Fac"])
        tree.links.new(ramp.outputs["Color"], principled.inputs["Roughness"])
        tree.links.new(noise.outputs["Fac"], bump.inputs["Height"])
        tree.links.new(bump.outputs["Normal"], principled.inputs["Normal"])
        principled.inputs["Metallic"].default_value = (i % 3) / 2
        if shader is None:
            shader = principled.outputs[0]
            continue
        mix, factor = tree.nodes.new("ShaderNodeMixShader"), tree.nodes.new("ShaderNodeValue")
        factor.outputs[0].default_value = 1.0 / (i + 1)
        tree.links.new(factor.outputs[0], mix.inputs["Fac"])
        tree.links.new(shader, mix.inputs[1])
        tree.links.new(principled.outputs[0], mix.inputs[2])
        shader = mix.outputs[0]
    tree.links.new(shader, tree.nodes["Material Output"].inputs["Surface"])
    return material


def timed(convert, name, materials, converted_file=lambda: None):
    """Convert then restore ``materials``: a row of seconds, sizes, and whether every tree came
    back. ``converted_file()`` is called between the two."""
    before = [snapshot(m.node_tree) for m in materials]
    nodes = sum(len(m.node_tree.nodes) for m in materials)
    links = sum(len(m.node_tree.links) for m in materials)
    start = time.perf_counter()
    report = convert.convert(materials)
    converted = time.perf_counter() - start
    converted_file()
    start = time.perf_counter()
    convert.restore(materials)
    restored = time.perf_counter() - start
    return {"case": name, "materials": len(materials), "nodes": nodes, "links": links,
            "converted": len(report.converted), "convert": converted, "restore": restored,
            "identical": all(snapshot(m.node_tree) == b for m, b in zip(materials, before)),
            "one_link": one_link_seconds(materials[0].node_tree)}


def one_link_seconds(tree, count=10):
    """What Blender's ``tree.links.new`` costs in ``tree`` (each change of a tree through the
    API updates the whole tree): the mean of ``count`` links made and removed."""
    value, math = tree.nodes.new("ShaderNodeValue"), tree.nodes.new("ShaderNodeMath")
    start = time.perf_counter()
    for _ in range(count):
        tree.links.remove(tree.links.new(value.outputs[0], math.inputs[0]))
    seconds = (time.perf_counter() - start) / count
    tree.nodes.remove(value)
    tree.nodes.remove(math)
    return seconds


def handler_seconds(materials, edits=20):
    """The depsgraph handler's time on the first update after converting ``materials`` (every
    one of them changed), then after each of ``edits`` edits of one converted Principled's
    Roughness (median and worst); the materials are on an object in the scene."""
    handlers = addon_module("nodes.handlers")
    post = bpy.app.handlers.depsgraph_update_post
    index = next(i for i, h in enumerate(post) if h.__name__ == "sync_edited")
    original, times = post[index], []

    def measured(scene, depsgraph):
        start = time.perf_counter()
        original(scene, depsgraph)
        times.append(time.perf_counter() - start)
    post[index] = measured
    try:
        bpy.context.view_layer.update()
        first = times.pop() if times else 0.0
        node = next(n for n in materials[len(materials) // 2].node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
        roughness = node.inputs["Roughness"].default_value
        for i in range(edits):
            node.inputs["Roughness"].default_value = 0.1 + 0.8 * i / edits
            bpy.context.view_layer.update()
        node.inputs["Roughness"].default_value = roughness
        bpy.context.view_layer.update()
        times.pop()
    finally:
        post[index] = original
    assert handlers.sync_edited is original
    times.sort()
    return {"first": first, "calls": len(times), "median": times[len(times) // 2], "max": times[-1]}


def study(quick):
    convert = addon_module("nodes.convert")
    bpy.ops.wm.read_homefile(use_empty=True)
    convert.convert([diamond("Warm-up", 1)])  # the group is built once, not in the first row
    rows = [timed(convert, f"diamond, depth {depth}", [diamond(f"Diamond {depth}", depth)])
            for depth in (8, 14, 20, 30)]
    for layers in (36, 72) if quick else (36, 167, 334):  # about 215, 430 / 1000, 2000 nodes
        rows.append(timed(convert, "one layered material", [layered(f"Layered {layers}", layers)]))
    count = 500 if quick else 5000
    many = [textured_material(f"Textured {i}") for i in range(count)]
    mesh = bpy.data.meshes.new("Holder")  # in use, as a file's materials are
    for material in many:
        mesh.materials.append(material)
    bpy.context.collection.objects.link(bpy.data.objects.new("Holder", mesh))
    handler = {}
    rows.append(timed(convert, "textured materials on an object", many,
                      lambda: handler.update(handler_seconds(many))))
    handler["materials"] = count
    shared = [group_material(f"Library {i}", 0.1 + 0.8 * i / 200) for i in range(200)]
    rows.append(timed(convert, "materials sharing one group", shared))
    return {"version": bpy.app.version_string, "rows": rows, "handler": handler}


def report_lines(result, quick):
    lines = ["# Converting at artists' scale", "",
             f"`./dev bench --graphs{' --quick' if quick else ''}` on {platform.processor() or platform.machine()}, "
             f"{os.cpu_count()} cores, Blender {result['version']}: convert then restore in one call each "
             "(bench/graphs.py). Per node: seconds over the nodes before converting. Blender's link: "
             "one `links.new` and `links.remove` in the (first) material's tree, which Blender follows "
             "with an update of the whole tree.", "",
             "| case | materials | nodes | links | convert s | restore s | convert per material | per node | "
             "Blender's link | trees back |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in result["rows"]:
        lines.append(f"| {r['case']} | {r['materials']} | {r['nodes']} | {r['links']} | {r['convert']:.3f} | "
                     f"{r['restore']:.3f} | {1000 * r['convert'] / r['materials']:.1f} ms | "
                     f"{1e6 * r['convert'] / r['nodes']:.0f} us | "
                     f"{1000 * r['one_link']:.2f} ms | "
                     f"{'identical' if r['identical'] else 'DIFFERENT'} |")
    lines += ["", "Walking the graph is linear: a diamond's 2^30 paths are visited as its 32 nodes. What grows "
              "faster is Blender's own cost of each change made through its API (a link, a value, a node "
              "added, removed or renamed): the tree is updated whole after each, and every node tree of the "
              "file is looked through, so the cost of one change grows with the tree (the layered rows) and "
              "with the file (the textured materials), as the 'Blender's link' column shows. Converting "
              "makes a fixed number of such changes per Principled (its links, the values that differ from "
              "the defaults, one node in, one out) and per node copied for Cycles."]
    h = result["handler"]
    lines += ["", f"The depsgraph handler in the file of {h['materials']} converted materials (all on one "
              f"object in the scene): after one edit of one converted node's Roughness, median "
              f"{1000 * h['median']:.2f} ms, worst {1000 * h['max']:.2f} ms over {h['calls']} edits; on the "
              f"first update after converting them all (every material changed) {1000 * h['first']:.0f} ms."]
    return lines


def write(path, result, quick):
    with open(path, "w") as f:
        f.write("\n".join(report_lines(result, quick)) + "\n")
