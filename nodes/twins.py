"""A Compensated PBR node beside each BSDF node that EEVEE's path reaches: its twin.

A twin stands for a Principled BSDF, or a Glossy, Metallic, Glass, Refraction or Sheen BSDF as the
Principled inputs and lobes it amounts to (``bsdfs``). Its inputs mirror the node's: linked from
the same sources, holding the same values, and animated by copies of the node's keyframes and
drivers (so a render farm without the add-on plays them); the inputs the node type holds fixed
hold their values. Its group holds the lobes the node uses (as EEVEE recompiles its Principled
when a weight becomes non-zero), its Compensation follows the node's Distribution (1 for
Multiscatter GGX, 0 for GGX, which Cycles renders without compensation) until the artist sets it
on the twin, and it is muted with the node. The add-on keeps the mirror in step after every edit
and before every save (``convert.sync``); nothing is written on the artist's node.
"""

from . import animation, bsdfs, identity, library, tree_api

SUFFIX = " (EEVEE)"
# {twin's address: its node's} in this session: a node renamed since is still found
_mirrors = {}
ABOVE = 60.0  # how far over its node a twin is placed (drawn collapsed, in EEVEE's colour)
COLOUR = (0.2, 0.42, 0.45)  # what EEVEE's path is drawn in, apart from the artist's nodes


def paint(node):
    """Draw ``node`` (one EEVEE's path added) collapsed and in EEVEE's colour."""
    node.hide = True
    node.use_custom_color = True
    node.color = COLOUR


def make(tree, bsdf, variant, carried=None):
    """The twin of ``bsdf`` (a BSDF node ``bsdfs`` models, in ``tree``), holding the lobes
    it uses, placed over it; ``carried``: what an earlier twin of it held that the artist sets
    (``kept``)."""
    twin = tree.nodes.new("ShaderNodeGroup")
    twin.node_tree = library.ensure_group(variant, bsdfs.used(tree, bsdf))
    tree_api.assign(twin, "parent", bsdf.parent)  # first: parenting moves a node to keep where it is drawn
    twin.location = (bsdf.location[0], bsdf.location[1] + ABOVE)
    twin.width = 240
    paint(twin)
    twin.name = bsdf.name + SUFFIX
    twin.label = (bsdf.label or bsdf.name) + SUFFIX
    twin[identity.TWIN_OF] = bsdf.name
    _mirrors[twin.as_pointer()] = bsdf.as_pointer()
    if carried is not None:
        twin.inputs["Compensation"].default_value, twin[identity.MIRRORED] = carried
    sync(tree, bsdf, twin, tree_api.Links(tree))
    return twin


def kept(tree):
    """{node name: what its twin holds that the artist sets (Compensation, and the Distribution
    it was set for)}, to give a twin made again (also to a node renamed since)."""
    addresses = {node.as_pointer(): node for node in tree.nodes if bsdfs.kind(node) is not None}
    found = {}
    for twin in (node for node in tree.nodes if identity.TWIN_OF in node):
        bsdf = addresses.get(_mirrors.get(twin.as_pointer())) or tree.nodes.get(twin[identity.TWIN_OF])
        if bsdf is not None:
            found[bsdf.name] = (twin.inputs["Compensation"].default_value, twin.get(identity.MIRRORED))
    return found


def of(tree):
    """[(BSDF node, twin)] of ``tree``'s twins (a twin whose node is gone is left out)."""
    pairs = []
    for node in tree.nodes:
        if node.bl_idname == "ShaderNodeGroup" and identity.TWIN_OF in node:
            bsdf = tree.nodes.get(node[identity.TWIN_OF])
            if bsdf is not None and bsdfs.kind(bsdf) is not None:
                pairs.append((bsdf, node))
    return pairs


def sync(tree, bsdf, twin, links):
    """Bring ``twin`` in step with ``bsdf`` (its BSDF node): its group's lobes,
    Compensation, mute, every mirrored input's links and value and the curves animating them,
    the values its node type holds fixed. ``links``: tree_api.Links of ``tree`` (kept valid: the
    links this changes are into the twin only). Returns whether it changed."""
    kind = bsdfs.kind(bsdf)
    changed = library.specialise(twin, bsdfs.used(tree, bsdf))
    if changed:  # the twin's sockets may be new
        links = tree_api.Links(tree)
    distribution = getattr(bsdf, "distribution", "MULTI_GGX")
    if twin.get(identity.MIRRORED) != distribution:
        twin.inputs["Compensation"].default_value = 1.0 if kind.compensated(bsdf) else 0.0
        twin[identity.MIRRORED] = distribution
        changed = True
    if twin.mute != bsdf.mute:
        twin.mute = bsdf.mute
        changed = True
    targets = {socket.name: socket for socket in twin.inputs}
    renames = bsdfs.renames(bsdf)
    for source in bsdf.inputs:  # every input, those the subsurface method hides too
        target = targets.get(renames.get(source.name))
        if target is None:
            continue
        changed |= _mirror_links(tree, links, source, target)
        if hasattr(source, "default_value") and not target.hide_value:
            changed |= _hold(target, source.default_value)
    for name, value in bsdfs.fixed(tree, bsdf).items():
        changed |= _mirror_links(tree, links, None, targets[name]) | _hold(targets[name], value)
    changed |= animation.mirror(tree, bsdf, twin, renames)
    return changed


def _hold(target, value):
    """Give ``target`` ``value`` (a colour to a colour socket, its first three to a vector's);
    returns whether it changed."""
    value = tuple(value)[:len(target.default_value)] if hasattr(value, "__len__") else value
    if tree_api.plain(target.default_value) == tree_api.plain(value):
        return False
    target.default_value = value
    return True


def _mirror_links(tree, links, source, target):
    """Link into ``target`` what links into ``source`` (None: nothing)."""
    sources = [link.from_socket for link in links.into(source)] if source is not None else []
    current = [link.from_socket for link in links.into(target)]
    if [s.as_pointer() for s in sources] == [s.as_pointer() for s in current]:
        return False
    for link in list(links.into(target)):
        tree.links.remove(link)
    for socket in sources:
        tree.links.new(socket, target)
    return True
