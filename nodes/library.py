"""Finding, creating and upgrading the node groups in a .blend file.

A group built by the add-on carries its version, its compensation variant, the lobes it
holds and a fingerprint of its contents. A group whose contents no longer match its
fingerprint was edited by someone: it is left alone and a fresh group is made beside it.
Each node uses the group holding exactly the lobes its inputs call for (``specialise``).
"""

import hashlib
import json

import bpy

from .. import luts
from . import animation, group, identity, lobes, lut_image


def fingerprint(tree, animated=()):
    """A digest of what the group computes: nodes, their settings and values (but those of the
    sockets whose paths are in ``animated``), links."""
    nodes = []
    for node in sorted(tree.nodes, key=lambda n: n.name):
        settings = {key: str(getattr(node, key)) for key in
                    ("operation", "data_type", "distribution", "blend_type", "use_clamp",
                     "interpolation", "extension") if hasattr(node, key)}
        if getattr(node, "image", None) is not None:
            settings["image"] = node.image.name
        values = [_value(s) for s in node.inputs if not s.is_linked and hasattr(s, "default_value")
                  and (not animated or s.path_from_id() not in animated)]
        nodes.append([node.bl_idname, node.name, settings, values])
    links = sorted([link.from_node.name, link.from_socket.identifier,
                    link.to_node.name, link.to_socket.identifier] for link in tree.links)
    return hashlib.sha256(json.dumps([nodes, links]).encode()).hexdigest()


def _value(socket):
    value = socket.default_value
    try:
        return [round(float(v), 6) for v in value]
    except TypeError:
        return round(float(value), 6)


def is_group_node(node):
    """Whether ``node`` is a Compensated PBR group node."""
    return node.bl_idname == "ShaderNodeGroup" and node.node_tree is not None and identity.is_local(node.node_tree)


def group_nodes(material):
    """The Compensated PBR group nodes in ``material``'s node tree."""
    tree = material.node_tree
    return [n for n in tree.nodes if is_group_node(n)] if tree is not None else []


def is_edited(tree):
    return tree.get(identity.FINGERPRINT) != fingerprint(tree)


def carried(tree):
    """The lobes an add-on group holds (groups before version 3 hold them all)."""
    return lobes.parse(tree[identity.LOBES]) if identity.LOBES in tree else lobes.ALL


def ensure_group(variant="KULLA_CONTY", wanted=lobes.ALL):
    """The group for ``variant`` holding the lobes ``wanted``: an unedited current one is
    reused, an unedited older one is rebuilt in place (so every material using it upgrades),
    an edited one is kept. When the file's table is repacked in a newer format, every unedited
    group an older add-on built is rebuilt too: its lookups address the old layout."""
    older_table = (lut_image.find_image() or {}).get(identity.LUT_FORMAT, luts.FORMAT_VERSION) != luts.FORMAT_VERSION
    image = lut_image.ensure_image()
    table = lut_image.shipped_table()
    if older_table:
        for tree in [t for t in bpy.data.node_groups if identity.is_local(t) and not is_edited(t)
                     and t[identity.VERSION] != group.GROUP_VERSION]:
            _build(tree, image, table, tree.get(identity.VARIANT, "KULLA_CONTY"), carried(tree))
    candidates = [tree for tree in bpy.data.node_groups
                  if identity.is_local(tree) and tree.get(identity.VARIANT) == variant and carried(tree) == wanted
                  and not is_edited(tree)]
    current = [t for t in candidates if t[identity.VERSION] == group.GROUP_VERSION]
    if current:
        tree = current[0]
        if not all(n.image == image for n in tree.nodes if n.bl_idname == "ShaderNodeTexImage"):
            _build(tree, image, table, variant, wanted)
        return tree
    if candidates:
        tree = candidates[0]
        tree.name = group.group_name(variant, wanted)
    else:
        tree = bpy.data.node_groups.new(group.group_name(variant, wanted), "ShaderNodeTree")
    _build(tree, image, table, variant, wanted)
    return tree


def specialise(tree, node):
    """Give ``node`` (a Compensated PBR node in ``tree``) the group holding exactly the lobes
    its inputs use, as EEVEE recompiles its Principled when a weight becomes non-zero; links
    and values stay, every variant having the same interface. A group edited by hand is kept.
    Returns whether the node changed group."""
    current = node.node_tree
    wanted = lobes.used(tree, node)
    if current[identity.VERSION] == group.GROUP_VERSION and carried(current) == wanted:
        return False
    if is_edited(current):  # after the cheap test: this handler runs on every edit
        return False
    _switch(tree, node, ensure_group(current[identity.VARIANT], wanted))
    return True


def _switch(tree, node, group_tree):
    """``node.node_tree = group_tree``, keeping links, values and animation by socket name:
    a group from an older add-on or Blender orders (and identifies) its sockets otherwise."""
    inputs = {s.name: ([l.from_socket for l in s.links], _default(s)) for s in node.inputs}
    outputs = {s.name: [l.to_socket for l in s.links] for s in node.outputs}
    parked = animation.park(tree, node)
    node.node_tree = group_tree
    animation.unpark(node, parked)
    for link in [l for s in (*node.inputs, *node.outputs) for l in s.links]:
        tree.links.remove(link)  # links Blender kept by identifier may now reach other names
    for socket in node.inputs:
        sources, value = inputs.get(socket.name, ((), None))
        if value is not None:
            socket.default_value = value
        for source in sources:
            tree.links.new(source, socket)
    for socket in node.outputs:
        for target in outputs.get(socket.name, ()):
            tree.links.new(socket, target)


def _default(socket):
    if socket.is_linked or not hasattr(socket, "default_value") or socket.hide_value:
        return None
    value = socket.default_value
    return tuple(value) if hasattr(value, "__len__") else value


def _group_nodes(trees):
    return [(tree, node) for tree in trees for node in list(tree.nodes) if is_group_node(node)]


def specialise_all(trees):
    """``specialise`` every Compensated PBR node in ``trees``; the number that changed."""
    return sum(specialise(tree, node) for tree, node in _group_nodes(trees))


def upgrade_older(trees):
    """Move every node of ``trees`` still on a group an older add-on built to the current
    group for its lobes, as rebuilding that group in place would."""
    return sum(specialise(tree, node) for tree, node in _group_nodes(trees)
               if node.node_tree[identity.VERSION] != group.GROUP_VERSION)


def add_node(tree, location, variant="KULLA_CONTY"):
    """A Compensated PBR node in ``tree`` at ``location``, the only one selected and active
    (the Add menu's entry; the first one in a file packs the LUT into it). It holds the lobes
    a new Principled BSDF uses."""
    for node in tree.nodes:
        node.select = False
    probe = tree.nodes.new("ShaderNodeBsdfPrincipled")
    wanted = lobes.used(tree, probe)
    tree.nodes.remove(probe)
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = ensure_group(variant, wanted)
    node.width = 240
    node.location = location
    node.select = True
    tree.nodes.active = node
    return node


def _build(tree, image, table, variant, wanted):
    group.build(tree, image, table, variant, wanted)
    tree[identity.FINGERPRINT] = fingerprint(tree)


def stale_reason(tree, image):
    """Why the add-on's group ``tree`` does not compute what this add-on's would with the
    file's LUT ``image``, or None."""
    if tree[identity.VERSION] != group.GROUP_VERSION:
        return (f"built as group version {tree[identity.VERSION]}, this add-on builds version "
                f"{group.GROUP_VERSION} (converting any material upgrades it)")
    if is_edited(tree):
        return "edited by hand since the add-on built it"
    images = {n.image.name if n.image else None for n in tree.nodes if n.bl_idname == "ShaderNodeTexImage"}
    if image is None or images != {image.name}:
        return f"reads {', '.join(repr(name) for name in sorted(images, key=str))}, not the file's LUT"
    return None
