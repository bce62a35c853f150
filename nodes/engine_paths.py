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

What was added is recorded on the tree, by ``marks`` (not by names, which the user may change
before restoring), so ``join`` takes exactly that away. Each walk visits every node and link of
the graph once, however many paths share them.
"""

import json

from . import identity, library, marks, tree_api

TWIN_SUFFIX = " (Cycles)"
_NOT_COPIED = {"name", "location", "select", "parent", "label", "width", "height", "dimensions",
               "type", "rna_type", "inputs", "outputs", "internal_links", "show_options",
               "show_preview", "show_texture", "is_active_output", "target", "color",
               "use_custom_color", "width_hidden", "warning_propagation"}
_OUTPUT_SOCKETS = ("Volume", "Displacement", "Thickness")  # beside Surface, kept on both outputs


def twins(tree):
    """{"inputs"|"outputs": {interface identifier: its Cycles twin's identifier}} of a group."""
    return json.loads(tree.get(identity.CYCLES_TWINS, '{"inputs": {}, "outputs": {}}'))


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
    record = {"added": [], "outputs": [], "interface": []}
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
    links = tree_api.Links(tree)
    paths = _Paths(is_source, links)
    reaches = [paths.reaches(socket.links[0].from_socket) for socket, _ in sinks]
    if not any(reached or kind == "group input" for (_, kind), reached in zip(sinks, reaches)):
        return
    _add_input_twins(tree, reached_inputs, record)
    copies = {name: _copy(tree, tree.nodes[name]) for name in paths.order}
    record["added"] += [marks.mark(copy) for copy in copies.values()]
    for name, copy in copies.items():
        _wire(tree, tree.nodes[name], copy, copies, links)
    output_twins = {}
    for (socket, kind), reached in zip(sinks, reaches):
        link = socket.links[0]
        source = _cycles_source(link.from_socket, copies)
        if kind == "group input":  # a twin input of a converted group inside this tree
            twin = twins(socket.node.node_tree)["inputs"][socket.identifier]
            tree.links.new(source, _socket(socket.node.inputs, twin))
        elif not reached:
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
        tree[identity.CYCLES_TWINS] = json.dumps(found)
    tree[identity.ENGINE_PATHS] = json.dumps(record)


def join(tree):
    """Undo ``split``: the added nodes and interface sockets go, each output gets back its
    target and its link. Returns what could not be put back (the user removed it), in words."""
    state = json.loads(tree.pop(identity.ENGINE_PATHS, "{}"))
    index = marks.Index(tree)
    missing = []
    for node in tree.nodes:  # the links split made into converted groups' Cycles inputs
        if node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None and identity.CYCLES_TWINS in node.node_tree:
            for identifier in twins(node.node_tree)["inputs"].values():
                socket = _socket(node.inputs, identifier)
                for link in list(tree_api.links_into(socket)) if socket is not None else []:
                    tree.links.remove(link)
    for reference in state.get("added", []):
        node = index.find(reference)
        if node is not None:
            tree.nodes.remove(node)
    for item in [i for i in tree.interface.items_tree if getattr(i, "identifier", None) in
                 state.get("interface", [])] if not tree.is_embedded_data else []:
        tree.interface.remove(item)
    tree.pop(identity.CYCLES_TWINS, None)
    for entry in state.get("outputs", []):
        output = index.find(entry["output"])
        if output is None:
            missing.append(f"the Material Output '{_name(entry['output'])}' was removed: its target "
                           f"({entry['target']}) was not put back")
            continue
        output.target = entry["target"]
        if entry["target"] != "CYCLES":
            continue  # split changed only its target
        reference, identifier = entry["surface"]
        source = index.find(reference)
        socket = _socket(source.outputs, identifier) if source is not None else None
        if socket is None:
            missing.append(f"'{_name(reference)}', which fed the Cycles output '{output.name}', was removed")
        else:
            tree.links.new(socket, output.inputs["Surface"])
    return missing


def _name(reference):
    return reference if isinstance(reference, str) else reference[1]


class _Paths:
    """Which shader outputs have a source upstream along shader links, each node asked once;
    ``order``: the names of the nodes between sources and the outputs asked about, each after
    what feeds it (the nodes Cycles' path copies)."""

    def __init__(self, is_source, links):
        self.is_source, self.links, self.order, self._reaches = is_source, links, [], {}

    def reaches(self, socket):
        if self.is_source(socket):
            return True
        node = socket.node
        if node.name not in self._reaches:
            self._reaches[node.name] = False  # a link cycle (Blender draws it red) reaches nothing
            reached = False
            for input_socket in node.inputs:
                for link in self.links.into(input_socket):
                    if link.from_socket.type == "SHADER" and self.reaches(link.from_socket):
                        reached = True
            self._reaches[node.name] = reached
            if reached:
                self.order.append(node.name)
        return self._reaches[node.name]


def _sinks(tree):
    """(input socket, kind) for every input whose Cycles version must come from a path of
    its own: material outputs, group outputs' shaders, twinned inputs of group nodes."""
    found = []
    for node in tree.nodes:
        if node.bl_idname == "ShaderNodeOutputMaterial" and node.target != "EEVEE":
            found.append((node.inputs["Surface"], "material output"))
        elif node.bl_idname == "NodeGroupOutput" and not tree.is_embedded_data:
            found += [(s, "group output") for s in node.inputs if s.type == "SHADER"]
        elif node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None and not identity.is_ours(node.node_tree):
            inputs = twins(node.node_tree)["inputs"]
            found += [(s, "group input") for s in node.inputs if s.identifier in inputs]
    return found


def _copy(tree, node):
    """A copy of ``node`` with every setting and input value."""
    copy = tree.nodes.new(node.bl_idname)
    for prop in node.bl_rna.properties:
        key = prop.identifier
        if key in _NOT_COPIED or key.startswith("bl_") or prop.is_readonly:
            continue
        try:
            tree_api.assign(copy, key, getattr(node, key))
        except (AttributeError, TypeError, RuntimeError):
            pass  # settings a node type offers but will not take from another node
    for source, socket in zip(node.inputs, copy.inputs):
        if hasattr(source, "default_value"):
            tree_api.assign(socket, "default_value", source.default_value)
    tree_api.assign(copy, "parent", node.parent)
    copy.location = (node.location[0], node.location[1] - 400.0)
    copy.label = f"{node.label or node.name}{TWIN_SUFFIX}"
    return copy


def _wire(tree, node, copy, copies, links):
    for index, socket in enumerate(node.inputs):
        for link in links.into(socket):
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
    record["outputs"].append({"output": marks.mark(output), "target": output.target,
                              "surface": [marks.mark(surface.from_node), surface.from_socket.identifier]})
    if output.target == "CYCLES":  # an output that already served only Cycles reads the Cycles path
        tree.links.new(source, output.inputs["Surface"])
        return
    output.target = "EEVEE"
    cycles = tree.nodes.new("ShaderNodeOutputMaterial")
    cycles.target = "CYCLES"
    tree_api.assign(cycles, "parent", output.parent)
    cycles.location = (output.location[0], output.location[1] - 160)
    cycles.label = "Cycles (Compensated PBR)"
    for name in _OUTPUT_SOCKETS:
        if name in output.inputs and name in cycles.inputs:
            for link in tree_api.links_into(output.inputs[name]):
                tree.links.new(link.from_socket, cycles.inputs[name])
            if hasattr(output.inputs[name], "default_value"):
                tree_api.assign(cycles.inputs[name], "default_value", output.inputs[name].default_value)
    tree.links.new(source, cycles.inputs["Surface"])
    record["added"].append(marks.mark(cycles))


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
        tree[identity.CYCLES_TWINS] = json.dumps(found)
