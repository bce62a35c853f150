"""One path per engine from the Compensated PBR nodes to the outputs, however the shaders are
combined on the way.

A converted tree's shader graph leads from each Compensated PBR node's ``BSDF`` (EEVEE's
network) through Mix Shaders, Add Shaders, reroutes and node groups to an output. Cycles must
render exactly what it rendered before: its own Principled, the group's ``Cycles BSDF``,
through the same chain. So every node on a shader path from a *source* (a socket with a Cycles
twin) to an output is copied once, the copies are wired as the originals (every factor,
texture and other input kept) but fed from the twins, and they end in the output's Cycles twin:

- in a material, a Material Output targeted at Cycles (the original then serves EEVEE);
- in a node group, a shader output "<name> (Cycles)" on the group's interface, and a shader
  input "<name> (Cycles)" for each shader input on such a path; a material using the group
  reads Cycles' path from those, so group nodes are sources and sinks like any other node.

What was added is recorded on the tree, so ``join`` takes exactly that away.
"""

import json

from . import library

PATHS_KEY = "cpbr_engine_paths"
TWINS_KEY = "cpbr_cycles_twins"
TWIN_SUFFIX = " (Cycles)"
_NOT_COPIED = {"name", "location", "select", "parent", "label", "width", "height", "dimensions",
               "type", "rna_type", "inputs", "outputs", "internal_links", "show_options",
               "show_preview", "show_texture", "is_active_output", "target", "color",
               "use_custom_color", "width_hidden", "warning_propagation"}
_OUTPUT_SOCKETS = ("Volume", "Displacement", "Thickness")  # beside Surface, kept on both outputs


def twins(tree):
    """{"inputs"|"outputs": {interface identifier: its Cycles twin's identifier}} of a group."""
    return json.loads(tree.get(TWINS_KEY, '{"inputs": {}, "outputs": {}}'))


def twin_of(socket):
    """The output socket giving Cycles' version of what output ``socket`` gives EEVEE, or None
    where both engines read the same."""
    node = socket.node
    if library.is_group_node(node):
        return node.outputs["Cycles BSDF"] if socket.identifier == node.outputs["BSDF"].identifier else None
    if node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None:
        return _socket(node.outputs, twins(node.node_tree)["outputs"].get(socket.identifier))
    if node.bl_idname == "NodeGroupInput":
        return _socket(node.outputs, twins(node.id_data)["inputs"].get(socket.identifier))
    return None


def split(tree):
    """Give every output that a source reaches a Cycles path of its own. Splitting a tree
    already split starts again from the joined tree."""
    join(tree)
    record = {"added": [], "outputs": [], "interface": [], "links": []}
    reached_inputs = set()
    is_group_tree = not tree.is_embedded_data

    def is_source(socket):
        if twin_of(socket) is not None:
            return True
        if is_group_tree and socket.node.bl_idname == "NodeGroupInput" and socket.type == "SHADER":
            reached_inputs.add(socket.identifier)
            return True
        return False

    sinks = [(socket, kind) for socket, kind in _sinks(tree) if socket.is_linked]
    chains = [_chain(socket.links[0].from_socket, is_source) for socket, _ in sinks]
    order = []
    for chain in chains:
        order += [name for name in chain or () if name not in order]
    if all(chain is None and kind != "group input" for (_, kind), chain in zip(sinks, chains)):
        return
    _add_input_twins(tree, reached_inputs, record)
    copies = {name: _copy(tree, tree.nodes[name]) for name in order}
    record["added"] += [copy.name for copy in copies.values()]
    for name, copy in copies.items():
        _wire(tree, tree.nodes[name], copy, copies)
    output_twins = {}
    for (socket, kind), chain in zip(sinks, chains):
        link = socket.links[0]
        source = _cycles_source(link.from_socket, copies)
        if kind == "group input":  # a twin input of a converted group inside this tree
            target = _socket(socket.node.inputs, twins(socket.node.node_tree)["inputs"][socket.identifier])
            tree.links.new(source, target)
            record["links"].append([socket.node.name, target.identifier])
        elif chain is None:
            continue
        elif kind == "material output":
            _split_material_output(tree, socket.node, link, source, record)
        else:
            identifier = output_twins.get(socket.identifier) or _add_output_twin(tree, socket, record)
            output_twins[socket.identifier] = identifier
            tree.links.new(source, _socket(socket.node.inputs, identifier))
    if output_twins:
        found = twins(tree)
        found["outputs"].update(output_twins)
        tree[TWINS_KEY] = json.dumps(found)
    tree[PATHS_KEY] = json.dumps(record)


def join(tree):
    """Undo ``split``: the added nodes and interface sockets go, each output gets back its
    target and its link."""
    state = json.loads(tree.pop(PATHS_KEY, "{}"))
    for node_name, identifier in state.get("links", []):
        node = tree.nodes.get(node_name)
        socket = _socket(node.inputs, identifier) if node is not None else None
        for link in list(socket.links) if socket is not None else []:
            tree.links.remove(link)
    for name in state.get("added", []):
        node = tree.nodes.get(name)
        if node is not None:
            tree.nodes.remove(node)
    for item in [i for i in tree.interface.items_tree if getattr(i, "identifier", None) in
                 state.get("interface", [])] if not tree.is_embedded_data else []:
        tree.interface.remove(item)
    tree.pop(TWINS_KEY, None)
    for entry in state.get("outputs", []):
        output = tree.nodes.get(entry["output"])
        if output is None:
            continue
        output.target = entry["target"]
        if entry["target"] != "CYCLES":
            continue  # split changed only its target
        node_name, identifier = entry["surface"]
        source = tree.nodes.get(node_name)
        socket = _socket(source.outputs, identifier) if source is not None else None
        if socket is not None:
            tree.links.new(socket, output.inputs["Surface"])


def _sinks(tree):
    """(input socket, kind) for every input whose Cycles version must come from a path of
    its own: material outputs, group outputs' shaders, twinned inputs of group nodes."""
    found = []
    for node in tree.nodes:
        if node.bl_idname == "ShaderNodeOutputMaterial" and node.target != "EEVEE":
            found.append((node.inputs["Surface"], "material output"))
        elif node.bl_idname == "NodeGroupOutput" and not tree.is_embedded_data:
            found += [(s, "group output") for s in node.inputs if s.type == "SHADER"]
        elif node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None and not library.is_ours(node.node_tree):
            inputs = twins(node.node_tree)["inputs"]
            found += [(s, "group input") for s in node.inputs if s.identifier in inputs]
    return found


def _chain(socket, is_source):
    """Names of the nodes between sources and ``socket``'s node (itself included) along
    shader links, each after what feeds it; [] when ``socket`` is a source, None when no
    source is upstream."""
    if is_source(socket):
        return []
    node, found, reaches = socket.node, [], False
    for input_socket in node.inputs:
        for link in input_socket.links:
            if link.from_socket.type != "SHADER":
                continue
            upstream = _chain(link.from_socket, is_source)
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
    copy.label = f"{node.label or node.name}{TWIN_SUFFIX}"
    return copy


def _wire(tree, node, copy, copies):
    for index, socket in enumerate(node.inputs):
        for link in socket.links:
            tree.links.new(_cycles_source(link.from_socket, copies), copy.inputs[index])


def _cycles_source(socket, copies):
    """Where Cycles' path reads what output ``socket`` gives EEVEE's."""
    twin = twin_of(socket)
    if twin is not None:
        return twin
    if socket.node.name in copies:
        return copies[socket.node.name].outputs[list(socket.node.outputs).index(socket)]
    return socket  # textures, factors, other shaders: the same for both engines


def _socket(sockets, identifier):
    return next((s for s in sockets if s.identifier == identifier), None) if identifier else None


def _split_material_output(tree, output, surface, source, record):
    record["outputs"].append({"output": output.name, "target": output.target,
                              "surface": [surface.from_node.name, surface.from_socket.identifier]})
    if output.target == "CYCLES":  # an output that already served only Cycles reads the Cycles path
        tree.links.new(source, output.inputs["Surface"])
        return
    output.target = "EEVEE"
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
    tree.links.new(source, cycles.inputs["Surface"])
    record["added"].append(cycles.name)


def _interface_item(tree, identifier):
    return next(i for i in tree.interface.items_tree if getattr(i, "identifier", None) == identifier)


def _new_twin(tree, item, record):
    twin = tree.interface.new_socket(item.name + TWIN_SUFFIX, in_out=item.in_out, socket_type="NodeSocketShader")
    twin.description = f"What Cycles reads in place of '{item.name}' (Compensated PBR)"
    record["interface"].append(twin.identifier)
    return twin.identifier


def _add_output_twin(tree, socket, record):
    return _new_twin(tree, _interface_item(tree, socket.identifier), record)


def _add_input_twins(tree, identifiers, record):
    found = twins(tree)
    for identifier in sorted(identifiers):
        found["inputs"][identifier] = _new_twin(tree, _interface_item(tree, identifier), record)
    if identifiers:
        tree[TWINS_KEY] = json.dumps(found)
