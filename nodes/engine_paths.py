"""One path per engine from the Compensated PBR nodes to the Material Output, however the
shaders are combined on the way.

A converted material's shader graph leads from each group node's ``BSDF`` (EEVEE's
network) through Mix Shaders, Add Shaders, reroutes and node groups to a Material Output.
Cycles must render exactly what it rendered before: its own Principled, the group's
``Cycles BSDF``, through the same chain. So every node on a shader path from a group node to
an output is copied once, the copies are wired as the originals (every factor, texture and
other input kept) but fed from ``Cycles BSDF``, and they end in a Material Output targeted at
Cycles; the original output then serves EEVEE. What was added is recorded on the tree, so
restore takes exactly that away.
"""

import json

PATHS_KEY = "cpbr_engine_paths"
_NOT_COPIED = {"name", "location", "select", "parent", "label", "width", "height", "dimensions",
               "type", "rna_type", "inputs", "outputs", "internal_links", "show_options",
               "show_preview", "show_texture", "is_active_output", "target", "color",
               "use_custom_color", "width_hidden", "warning_propagation"}
_OUTPUT_SOCKETS = ("Volume", "Displacement", "Thickness")  # beside Surface, kept on both outputs


def split(tree, is_group_node):
    """Give every output that the group nodes reach a Cycles path of its own."""
    added, outputs = [], []
    for output in [n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"]:
        if output.target == "EEVEE" or not output.inputs["Surface"].is_linked:
            continue
        chain = _chain(output.inputs["Surface"].links[0].from_node, is_group_node)
        if chain is None:
            continue
        copies = {name: _copy(tree, tree.nodes[name]) for name in chain}
        for name, copy in copies.items():
            _wire(tree, tree.nodes[name], copy, copies, is_group_node)
        surface = output.inputs["Surface"].links[0]
        source = _cycles_source(surface.from_node, surface.from_socket, copies, is_group_node)
        record = {"output": output.name, "target": output.target,
                  "surface": [surface.from_node.name, surface.from_socket.identifier]}
        if output.target == "ALL":
            output.target = "EEVEE"
            cycles = _cycles_output(tree, output)
            tree.links.new(source, cycles.inputs["Surface"])
            added.append(cycles.name)
        else:  # an output that already serves only Cycles now reads the Cycles path
            tree.links.new(source, output.inputs["Surface"])
        added += [copy.name for copy in copies.values()]
        outputs.append(record)
    if outputs:
        tree[PATHS_KEY] = json.dumps({"added": added, "outputs": outputs})


def join(tree):
    """Undo ``split``: the added nodes go, each output gets back its target and its link."""
    state = json.loads(tree.pop(PATHS_KEY, "{}"))
    for name in state.get("added", []):
        node = tree.nodes.get(name)
        if node is not None:
            tree.nodes.remove(node)
    for entry in state.get("outputs", []):
        output = tree.nodes.get(entry["output"])
        if output is None:
            continue
        output.target = entry["target"]
        node_name, identifier = entry["surface"]
        source = tree.nodes.get(node_name)
        socket = next((s for s in source.outputs if s.identifier == identifier), None) if source else None
        if socket is not None:
            tree.links.new(socket, output.inputs["Surface"])


def _chain(node, is_group_node):
    """Names of the nodes between group nodes and ``node`` (``node`` included) along shader
    links, in an order where each comes after what feeds it; None when no group node is
    upstream."""
    if is_group_node(node):
        return []
    found, reaches = [], False
    for socket in node.inputs:
        for link in socket.links:
            if link.from_socket.type != "SHADER":
                continue
            upstream = _chain(link.from_node, is_group_node)
            if upstream is not None:
                reaches = True
                found += [name for name in upstream if name not in found]
    return found + [node.name] if reaches else None


def _copy(tree, node):
    copy = tree.nodes.new(node.bl_idname)
    for prop in node.bl_rna.properties:
        key = prop.identifier
        if key in _NOT_COPIED or key.startswith("bl_") or prop.is_readonly:
            continue
        try:
            setattr(copy, key, getattr(node, key))
        except (AttributeError, TypeError, RuntimeError):
            pass  # settings a node type offers but will not take from another node
    for source, socket in zip(node.inputs, copy.inputs):
        if hasattr(source, "default_value"):
            socket.default_value = source.default_value
    copy.parent = node.parent
    copy.location = (node.location[0], node.location[1] - 400.0)
    copy.label = f"{node.label or node.name} (Cycles)"
    return copy


def _wire(tree, node, copy, copies, is_group_node):
    for index, socket in enumerate(node.inputs):
        for link in socket.links:
            source = _cycles_source(link.from_node, link.from_socket, copies, is_group_node)
            tree.links.new(source, copy.inputs[index])


def _cycles_source(node, socket, copies, is_group_node):
    """Where Cycles' path reads what ``socket`` of ``node`` gives EEVEE's."""
    if is_group_node(node) and socket.name == "BSDF":
        return node.outputs["Cycles BSDF"]
    if node.name in copies:
        index = list(node.outputs).index(socket)
        return copies[node.name].outputs[index]
    return socket  # textures, factors, other shaders: the same for both engines


def _cycles_output(tree, output):
    cycles = tree.nodes.new("ShaderNodeOutputMaterial")
    cycles.target = "CYCLES"
    cycles.parent = output.parent
    cycles.location = (output.location[0], output.location[1] - 160)
    cycles.label = "Cycles (Compensated PBR)"
    for name in _OUTPUT_SOCKETS:
        if name in output.inputs and name in cycles.inputs:
            for link in output.inputs[name].links:
                tree.links.new(link.from_socket, cycles.inputs[name])
            if hasattr(output.inputs[name], "default_value"):
                cycles.inputs[name].default_value = output.inputs[name].default_value
    return cycles
