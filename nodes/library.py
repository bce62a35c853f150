"""Finding, creating and upgrading the node groups in a .blend file.

A group built by the add-on carries its version, its compensation variant, the lobes it
holds and a fingerprint of its contents. A group whose contents no longer match its
fingerprint was edited by someone: it is left alone and a fresh group is made beside it.
Each twin uses the group holding exactly the lobes its Principled calls for (``specialise``).
Groups 0.1.0 built (version ``group.LEGACY_VERSION`` and before) are never rebuilt nor reused:
the files they are in render with them as they did (``legacy``).
"""

import hashlib
import json

import bpy

from .. import luts
from . import group, identity, lobes, lut_image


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
    """The Compensated PBR group nodes in ``material``'s node tree (its twins; a 0.1.0 file's
    nodes in place of its Principled BSDFs)."""
    tree = material.node_tree
    return [n for n in tree.nodes if is_group_node(n)] if tree is not None else []


def is_legacy(tree):
    """Whether ``tree`` is a group 0.1.0 built (with a Cycles output, in place of a Principled)."""
    return tree[identity.VERSION] <= group.LEGACY_VERSION


def _ours_of_this_release(tree):
    return identity.is_local(tree) and not is_legacy(tree)


def is_edited(tree):
    return tree.get(identity.FINGERPRINT) != fingerprint(tree)


def carried(tree):
    """The lobes an add-on group holds (groups before version 3 hold them all)."""
    return lobes.parse(tree[identity.LOBES]) if identity.LOBES in tree else lobes.ALL


def ensure_group(variant="KULLA_CONTY", wanted=lobes.ALL):
    """The group for ``variant`` holding the lobes ``wanted``: an unedited current one is
    reused, an unedited older one is rebuilt in place (so every material using it upgrades),
    an edited one is kept. When the file's table is of an older format, every unedited group an
    older add-on built is rebuilt with the current one: its lookups address the old layout. The
    older table is repacked in place, or kept beside the current one where a group that is not
    rebuilt (0.1.0's, an edited one) reads it."""
    found = lut_image.find_image()
    older_table = found is not None and found[identity.LUT_FORMAT] != luts.FORMAT_VERSION
    # found before the older table is renamed, which their fingerprints see
    stale = [t for t in bpy.data.node_groups if _ours_of_this_release(t)
             and t[identity.VERSION] != group.GROUP_VERSION and not is_edited(t)] if older_table else []
    if older_table and _read_as_built(found):
        lut_image.keep(found)
    image = lut_image.ensure_image()
    table = lut_image.shipped_table()
    for tree in stale:
        _build(tree, image, table, tree.get(identity.VARIANT, "KULLA_CONTY"), carried(tree))
    candidates = [tree for tree in bpy.data.node_groups  # the cheap tests first: is_edited hashes the group
                  if _ours_of_this_release(tree) and tree.get(identity.VARIANT) == variant
                  and carried(tree) == wanted and not is_edited(tree)]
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


def specialise(node, wanted):
    """Give ``node`` (a twin) the group of its variant holding exactly the lobes ``wanted``, as
    EEVEE recompiles its Principled when a weight becomes non-zero: every variant has the same
    interface, so links and values stay. A group edited by hand is kept. Returns whether the
    node changed group."""
    current = node.node_tree
    if current[identity.VERSION] == group.GROUP_VERSION and carried(current) == wanted:
        return False
    if is_edited(current):  # after the cheap test: this runs on every edit
        return False
    node.node_tree = ensure_group(current[identity.VARIANT], wanted)
    return True


def _build(tree, image, table, variant, wanted):
    group.build(tree, image, table, variant, wanted)
    tree[identity.FINGERPRINT] = fingerprint(tree)


def _read_as_built(image):
    """Whether a group that is not rebuilt (0.1.0's, one edited by hand) reads ``image``."""
    return any(is_legacy(tree) or is_edited(tree) for tree in bpy.data.node_groups
               if identity.is_local(tree) and any(node.bl_idname == "ShaderNodeTexImage" and node.image == image
                                                  for node in tree.nodes))


def stale_reason(tree, image):
    """Why the add-on's group ``tree`` does not compute what this add-on's would with the
    file's LUT ``image``, or None."""
    if is_legacy(tree):
        return (f"built by 0.1.0 as group version {tree[identity.VERSION]} (converting its materials "
                f"again moves them to version {group.GROUP_VERSION})")
    if tree[identity.VERSION] != group.GROUP_VERSION:
        return (f"built as group version {tree[identity.VERSION]}, this add-on builds version "
                f"{group.GROUP_VERSION} (converting any material upgrades it)")
    if is_edited(tree):
        return "edited by hand since the add-on built it"
    images = {n.image.name if n.image else None for n in tree.nodes if n.bl_idname == "ShaderNodeTexImage"}
    if image is None or images != {image.name}:
        return f"reads {', '.join(repr(name) for name in sorted(images, key=str))}, not the file's LUT"
    return None
