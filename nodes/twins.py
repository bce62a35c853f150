"""A Compensated PBR node beside each Principled BSDF that EEVEE's path reaches: its twin.

The twin's inputs mirror the Principled's: linked from the same sources, holding the same
values, and animated by copies of the Principled's keyframes and drivers (so a render farm
without the add-on plays them). Its group holds the lobes the Principled uses (as EEVEE
recompiles its Principled when a weight becomes non-zero), its Compensation follows the
Principled's Distribution (1 for Multiscatter GGX, 0 for GGX, which Cycles renders without
compensation) until the artist sets it on the twin, and it is muted with the Principled. The
add-on keeps the mirror in step after every edit and before every save (``convert.sync``);
nothing is written on the Principled.
"""

from . import animation, identity, library, lobes, tree_api

SUFFIX = " (EEVEE)"
# {twin's address: its Principled's} in this session: a Principled renamed since is still found
_mirrors = {}
# Principled inputs the group does not model: a Principled using one (on, or linked) has no twin,
# EEVEE draws it itself. (Thin Wall, in 5.3 but not 5.0, changes EEVEE's glass and subsurface.)
UNMODELLED = ("Thin Wall",)
ABOVE = 60.0  # how far over its Principled a twin is placed (drawn collapsed, in EEVEE's colour)
COLOUR = (0.2, 0.42, 0.45)  # what EEVEE's path is drawn in, apart from the artist's nodes


def paint(node):
    """Draw ``node`` (one EEVEE's path added) collapsed and in EEVEE's colour."""
    node.hide = True
    node.use_custom_color = True
    node.color = COLOUR


def why_not(principled):
    """Why the group does not model ``principled`` (in words), or None."""
    for name in UNMODELLED:
        socket = principled.inputs.get(name)
        if socket is not None and (socket.is_linked or socket.default_value != 0.0):
            return f"'{principled.name}' uses {name}"
    return None


def make(tree, principled, variant, carried=None):
    """The twin of ``principled`` (in ``tree``), holding the lobes it uses, placed under it;
    ``carried``: what an earlier twin of it held that the artist sets (``kept``)."""
    twin = tree.nodes.new("ShaderNodeGroup")
    twin.node_tree = library.ensure_group(variant, lobes.used(tree, principled))
    tree_api.assign(twin, "parent", principled.parent)  # first: parenting moves a node to keep where it is drawn
    twin.location = (principled.location[0], principled.location[1] + ABOVE)
    twin.width = 240
    paint(twin)
    twin.name = principled.name + SUFFIX
    twin.label = (principled.label or principled.name) + SUFFIX
    twin[identity.TWIN_OF] = principled.name
    _mirrors[twin.as_pointer()] = principled.as_pointer()
    if carried is not None:
        twin.inputs["Compensation"].default_value, twin[identity.MIRRORED] = carried
    sync(tree, principled, twin, tree_api.Links(tree))
    return twin


def kept(tree):
    """{Principled name: what its twin holds that the artist sets (Compensation, and the
    Distribution it was set for)}, to give a twin made again (also to a Principled renamed since)."""
    addresses = {node.as_pointer(): node for node in tree.nodes if node.bl_idname == "ShaderNodeBsdfPrincipled"}
    found = {}
    for twin in (node for node in tree.nodes if identity.TWIN_OF in node):
        principled = addresses.get(_mirrors.get(twin.as_pointer())) or tree.nodes.get(twin[identity.TWIN_OF])
        if principled is not None:
            found[principled.name] = (twin.inputs["Compensation"].default_value, twin.get(identity.MIRRORED))
    return found


def of(tree):
    """[(Principled, twin)] of ``tree``'s twins (a twin whose Principled is gone is left out)."""
    pairs = []
    for node in tree.nodes:
        if node.bl_idname == "ShaderNodeGroup" and identity.TWIN_OF in node:
            principled = tree.nodes.get(node[identity.TWIN_OF])
            if principled is not None and principled.bl_idname == "ShaderNodeBsdfPrincipled":
                pairs.append((principled, node))
    return pairs


def sync(tree, principled, twin, links):
    """Bring ``twin`` in step with ``principled``: its group's lobes, Compensation, mute, every
    input's links and value, the curves animating them. ``links``: tree_api.Links of ``tree``
    (kept valid: the links this changes are into the twin only). Returns whether it changed."""
    changed = library.specialise(twin, lobes.used(tree, principled))
    if changed:  # the twin's sockets may be new
        links = tree_api.Links(tree)
    distribution = principled.distribution
    if twin.get(identity.MIRRORED) != distribution:
        twin.inputs["Compensation"].default_value = 1.0 if distribution == "MULTI_GGX" else 0.0
        twin[identity.MIRRORED] = distribution
        changed = True
    if twin.mute != principled.mute:
        twin.mute = principled.mute
        changed = True
    targets = {socket.name: socket for socket in twin.inputs}
    for source in principled.inputs:  # every input, those the subsurface method hides too
        target = targets.get(source.name)
        if target is None:
            continue
        changed |= _mirror_links(tree, links, source, target)
        if hasattr(source, "default_value") and not target.hide_value \
                and tree_api.plain(target.default_value) != tree_api.plain(source.default_value):
            target.default_value = source.default_value
            changed = True
    changed |= animation.mirror(tree, principled, twin)
    return changed


def _mirror_links(tree, links, source, target):
    sources = [link.from_socket for link in links.into(source)]
    current = [link.from_socket for link in links.into(target)]
    if [s.as_pointer() for s in sources] == [s.as_pointer() for s in current]:
        return False
    for link in list(links.into(target)):
        tree.links.remove(link)
    for socket in sources:
        tree.links.new(socket, target)
    return True
