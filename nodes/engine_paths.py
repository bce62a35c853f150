"""EEVEE's own path through a converted tree, beside the artist's nodes.

The artist's nodes stay as they are: Cycles, the exporters (glTF, USD, OBJ, FBX) and every
other tool read them as before. EEVEE reads a path of its own. Each BSDF node the group models
(a Principled, Glossy, Metallic, Glass, Refraction or Sheen BSDF: ``bsdfs``) on a shader path to what EEVEE
renders gets a twin (``twins``), and every node between such a BSDF and the output (Mix and Add
Shaders, reroutes, node groups) is copied once, the copies wired as the originals (every factor,
texture and other input kept) but fed from the twins, ending in

- in a material, a Material Output targeted at EEVEE beside the artist's: Blender's renderers
  take the output targeted at them over one targeted at All (``ntreeShaderOutputNode``), and it
  is not the active output, which exporters follow. Where the artist's output EEVEE renders is
  itself targeted at EEVEE, its Surface is fed from the path instead (recorded, put back);
- in a node group, a shader output "<name> (EEVEE)" on the group's interface, and a shader input
  "<name> (EEVEE)" for each shader input on such a path; a material using the group reads EEVEE's
  path from those, so group nodes are sources and sinks like any other node. The artist's
  outputs and sockets are untouched, so every other user of the group renders as before.

What was added is recorded on the tree by ``marks`` (not by names, which the artist may change),
so ``join`` takes exactly that away; the record also holds a ``signature`` of the artist's nodes
and links, which tells ``convert.sync`` when the path must be made again. Each walk visits every
node and link of the graph once, however many paths share them.
"""

import json

from . import bsdfs, identity, marks, tree_api, twins, user_groups

TWIN_SUFFIX = " (EEVEE)"
_NOT_COPIED = {"name", "location", "select", "parent", "label", "width", "height", "dimensions",
               "type", "rna_type", "inputs", "outputs", "internal_links", "show_options",
               "show_preview", "show_texture", "is_active_output", "target", "color",
               "use_custom_color", "width_hidden", "warning_propagation"}
_OUTPUT_SOCKETS = ("Volume", "Displacement", "Thickness")  # beside Surface, the same on both outputs


def is_converted(tree):
    return identity.EEVEE_PATH in tree


def record(tree):
    return json.loads(tree.get(identity.EEVEE_PATH, "{}"))


def interface_twins(tree, key=identity.EEVEE_TWINS):
    """{"inputs"|"outputs": {interface identifier: its twin's identifier}} of a group."""
    return json.loads(tree.get(key, '{"inputs": {}, "outputs": {}}'))


def split(tree, variant):
    """Give what EEVEE renders of ``tree`` a path of its own, each BSDF node the group models
    (``bsdfs.twinned``) drawn by its twin (the group of ``variant``). A tree already split
    is joined first; twins made again keep what the artist set on them."""
    carried = twins.kept(tree)
    join(tree)
    state = {"variant": variant, "added": [], "outputs": [], "interface": []}
    made = {}

    def twin_of(socket):
        """The socket giving EEVEE's version of what output ``socket`` gives, or None."""
        node = socket.node
        if bsdfs.kind(node) is not None:
            if not bsdfs.twinned(tree, node):
                return None
            if node.name not in made:
                made[node.name] = twins.make(tree, node, variant, carried.get(node.name))
                state["added"].append(marks.mark(made[node.name]))
            return made[node.name].outputs["BSDF"]
        if node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None:
            return _socket(node.outputs, interface_twins(node.node_tree)["outputs"].get(socket.identifier))
        if node.bl_idname == "NodeGroupInput":
            return _socket(node.outputs, interface_twins(tree)["inputs"].get(socket.identifier))
        return None

    reached_inputs = set()
    is_group_tree = not tree.is_embedded_data

    def is_source(socket):
        node = socket.node
        if bsdfs.kind(node) is not None:
            return bsdfs.twinned(tree, node)
        if is_group_tree and node.bl_idname == "NodeGroupInput" and socket.type == "SHADER":
            reached_inputs.add(socket.identifier)
            return True
        return twin_of(socket) is not None

    sinks = [(socket, kind) for socket, kind in _sinks(tree) if socket.is_linked]
    links = tree_api.Links(tree)
    paths = _Paths(is_source, links)
    reaches = [paths.reaches(socket.links[0].from_socket) for socket, _ in sinks]
    if any(reached or kind == "group input" for (_, kind), reached in zip(sinks, reaches)):
        _add_input_twins(tree, reached_inputs, state)
        copies = {name: _copy(tree, tree.nodes[name]) for name in paths.order}
        state["added"] += [marks.mark(copy) for copy in copies.values()]
        state["copies"] = [[marks.mark(copy), name] for name, copy in copies.items()]
        for name, copy in copies.items():
            _wire(tree, tree.nodes[name], copy, copies, links, twin_of)
        output_twins = {}
        for (socket, kind), reached in zip(sinks, reaches):
            link = socket.links[0]
            source = _eevee_source(link.from_socket, copies, twin_of)
            if kind == "group input":  # a twin input of a converted group inside this tree
                twin = interface_twins(socket.node.node_tree)["inputs"][socket.identifier]
                tree.links.new(source, _socket(socket.node.inputs, twin))
            elif not reached:
                continue
            elif kind == "material output":
                _output_for_eevee(tree, socket.node, link, source, state)
            else:
                identifier = output_twins.get(socket.identifier) or _add_output_twin(tree, socket, state)
                output_twins[socket.identifier] = identifier
                tree.links.new(source, _socket(socket.node.inputs, identifier))
        if output_twins:
            found = interface_twins(tree)
            found["outputs"].update(output_twins)
            tree[identity.EEVEE_TWINS] = json.dumps(found)
    state["signature"] = signature(tree, state)
    tree[identity.EEVEE_PATH] = json.dumps(state)


def join(tree, record_key=identity.EEVEE_PATH, twins_key=identity.EEVEE_TWINS):
    """Undo ``split``: the added nodes (twins included, with the curves on them) and interface
    sockets go, each output the path fed gets back its link (and, in a file converted by 0.1.0,
    whose record and twins ``record_key`` and ``twins_key`` name, its target). Returns what could
    not be put back (the artist removed it), in words."""
    state = json.loads(tree.pop(record_key, "{}"))
    index = marks.Index(tree)
    missing = []
    for node in tree.nodes:  # the links split made into converted groups' twin inputs
        if node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None and twins_key in node.node_tree:
            for identifier in interface_twins(node.node_tree, twins_key)["inputs"].values():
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
    tree.pop(twins_key, None)
    for entry in state.get("outputs", []):
        output = index.find(entry["output"])
        if output is None:
            missing.append(f"the Material Output '{_name(entry['output'])}' was removed"
                           + (f": its target ({entry['target']}) was not put back" if "target" in entry else ""))
            continue
        if "target" in entry:  # 0.1.0 retargeted the output and relinked only those targeted at Cycles
            output.target = entry["target"]
            if entry["target"] != "CYCLES":
                continue
        reference, identifier = entry["surface"]
        source = index.find(reference)
        socket = _socket(source.outputs, identifier) if source is not None else None
        if socket is None:
            missing.append(f"'{_name(reference)}', which fed the output '{output.name}', was removed")
        else:
            tree.links.new(socket, output.inputs["Surface"])
    return missing


def added(tree, state=None):
    """The nodes ``split`` added to ``tree`` (twins, copies, the EEVEE output) still in it."""
    state = record(tree) if state is None else state
    index = marks.Index(tree)
    return [node for node in map(index.find, state.get("added", [])) if node is not None]


def signature(tree, state=None):
    """What of the artist's nodes EEVEE's path was made from: the nodes with a shader socket
    (BSDF nodes and other shaders, Mix and Add Shaders, reroutes, groups, outputs), each with
    its name, type and the settings that decide the path (a BSDF's a twin could draw: why the
    group does not model it, or None), and the links into those nodes but such BSDFs' (a twin
    mirrors them, ``twins.sync``). What feeds only values, and what the path added, are left
    out: a texture linked into a Principled's Roughness does not make the path again."""
    ours = {node.as_pointer() for node in added(tree, state)}
    nodes, memo = [], {}
    for node in tree.nodes:
        if node.as_pointer() in ours or not _on_shader_paths(node):
            continue
        entry = [node.name, node.bl_idname, node.mute]
        if node.bl_idname == "ShaderNodeOutputMaterial":
            entry += [node.target, node.is_active_output,
                      [tree_api.plain(s.default_value) for s in node.inputs if hasattr(s, "default_value")]]
        elif node.bl_idname == "ShaderNodeGroup":  # its name, and whether a BSDF a twin draws is in it
            entry += [node.node_tree.name, user_groups.anywhere(node.node_tree, _bsdf_here, memo)] \
                if node.node_tree is not None else [None]
        elif bsdfs.kind(node) is not None:
            entry.append(bsdfs.why_not(tree, node))
        nodes.append(entry)
    links = sorted([link.from_node.name, link.from_socket.identifier, link.to_node.name, link.to_socket.identifier]
                   for link in tree.links
                   if link.from_node.as_pointer() not in ours and link.to_node.as_pointer() not in ours
                   and _on_shader_paths(link.to_node) and bsdfs.kind(link.to_node) is None)
    return json.dumps([nodes, links])


def _on_shader_paths(node):
    return node.bl_idname in ("ShaderNodeGroup", "NodeGroupOutput", "NodeGroupInput") or \
        any(socket.type == "SHADER" for socket in (*node.inputs, *node.outputs))


def sync_copies(tree, state=None):
    """Give each copy on EEVEE's path the input values its original has now (a Mix Shader's
    factor set since); returns whether any changed."""
    state = record(tree) if state is None else state
    index, changed = marks.Index(tree), False
    for reference, name in state.get("copies", []):
        copy, original = index.find(reference), tree.nodes.get(name)
        if copy is None or original is None:
            continue
        for source, socket in zip(original.inputs, copy.inputs):
            if hasattr(source, "default_value") and tree_api.plain(socket.default_value) != tree_api.plain(source.default_value):
                socket.default_value = source.default_value
                changed = True
    return changed


def _bsdf_here(tree):
    return any(bsdfs.kind(node) is not None for node in tree.nodes)


def _name(reference):
    return reference if isinstance(reference, str) else reference[1]


class _Paths:
    """Which shader outputs have a source upstream along shader links, each node asked once;
    ``order``: the names of the nodes between sources and the outputs asked about, each after
    what feeds it (the nodes EEVEE's path copies)."""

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


def rendered_output(tree, target):
    """The Material Output ``target`` ("EEVEE", "CYCLES") renders, as Blender picks it
    (``ntreeShaderOutputNode``): one targeted at it over one targeted at All, then the active
    one, then the first."""
    found = None
    for node in tree.nodes:
        if node.bl_idname != "ShaderNodeOutputMaterial" or node.target not in ("ALL", target):
            continue
        if found is None or (node.target == target and found.target == "ALL") \
                or (node.target == found.target and node.is_active_output and not found.is_active_output):
            found = node
    return found


def _sinks(tree):
    """(input socket, kind) for every input whose EEVEE version must come from a path of its
    own: the material output EEVEE renders, group outputs' shaders, twinned inputs of group nodes."""
    found = []
    output = rendered_output(tree, "EEVEE") if tree.is_embedded_data else None
    if output is not None:
        found.append((output.inputs["Surface"], "material output"))
    for node in tree.nodes:
        if node.bl_idname == "NodeGroupOutput" and not tree.is_embedded_data:
            found += [(s, "group output") for s in node.inputs if s.type == "SHADER"]
        elif node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None and not identity.is_ours(node.node_tree):
            inputs = interface_twins(node.node_tree)["inputs"]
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
    copy.location = (node.location[0], node.location[1] + twins.ABOVE)
    twins.paint(copy)
    copy.label = f"{node.label or node.name}{TWIN_SUFFIX}"
    return copy


def _wire(tree, node, copy, copies, links, twin_of):
    for index, socket in enumerate(node.inputs):
        for link in links.into(socket):
            tree.links.new(_eevee_source(link.from_socket, copies, twin_of), copy.inputs[index])


def _eevee_source(socket, copies, twin_of):
    """Where EEVEE's path reads what output ``socket`` gives the artist's."""
    twin = twin_of(socket)
    if twin is not None:
        return twin
    if socket.node.name in copies:
        return copies[socket.node.name].outputs[list(socket.node.outputs).index(socket)]
    return socket  # textures, factors, other shaders: the same for both engines


def _socket(sockets, identifier):
    return next((s for s in sockets if s.identifier == identifier), None) if identifier else None


def _output_for_eevee(tree, output, surface, source, state):
    """Feed EEVEE's path to what renders ``output`` (the artist's output EEVEE renders)."""
    if output.target == "EEVEE":  # the artist's own EEVEE output reads the path, and is given it back
        state["outputs"].append({"output": marks.mark(output),
                                 "surface": [marks.mark(surface.from_node), surface.from_socket.identifier]})
        tree.links.new(source, output.inputs["Surface"])
        return
    eevee = tree.nodes.new("ShaderNodeOutputMaterial")
    eevee.target = "EEVEE"
    tree_api.assign(eevee, "parent", output.parent)
    eevee.location = (output.location[0], output.location[1] + twins.ABOVE)
    twins.paint(eevee)
    eevee.label = "EEVEE (Compensated PBR)"
    for name in _OUTPUT_SOCKETS:
        if name in output.inputs and name in eevee.inputs:
            for link in tree_api.links_into(output.inputs[name]):
                tree.links.new(link.from_socket, eevee.inputs[name])
            if hasattr(output.inputs[name], "default_value"):
                tree_api.assign(eevee.inputs[name], "default_value", output.inputs[name].default_value)
    tree.links.new(source, eevee.inputs["Surface"])
    state["added"].append(marks.mark(eevee))


def _interface_item(tree, identifier):
    return next(i for i in tree.interface.items_tree if getattr(i, "identifier", None) == identifier)


def _new_twin(tree, item, state):
    twin = tree.interface.new_socket(item.name + TWIN_SUFFIX, in_out=item.in_out, socket_type="NodeSocketShader")
    twin.description = f"What EEVEE reads in place of '{item.name}' (Compensated PBR)"
    state["interface"].append(twin.identifier)
    return twin.identifier


def _add_output_twin(tree, socket, state):
    return _new_twin(tree, _interface_item(tree, socket.identifier), state)


def _add_input_twins(tree, identifiers, state):
    found = interface_twins(tree)
    for identifier in sorted(identifiers):
        found["inputs"][identifier] = _new_twin(tree, _interface_item(tree, identifier), state)
    if identifiers:
        tree[identity.EEVEE_TWINS] = json.dumps(found)
