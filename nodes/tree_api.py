"""Changing and reading node trees through Blender's API at the least cost.

Two costs of the API decide how convert and restore scale (docs/graph-scale.md): every change
(a value, a setting, a link, a node added, removed or renamed) is followed by an update of the
whole tree that also looks through every node tree of the file, and ``socket.links`` (written in
Python by Blender) searches every link of the tree on each call. So nothing is set to the value
it already has, and links are read from an index made in one pass.
"""


def plain(value):
    """``value`` comparable with ``==`` (a Blender array as a tuple)."""
    return tuple(value) if hasattr(value, "__len__") and not isinstance(value, str) else value


def assign(owner, key, value):
    """``setattr(owner, key, value)`` where that changes something."""
    if plain(getattr(owner, key)) != plain(value):
        setattr(owner, key, value)


def links_into(socket):
    """``socket.links``, asked of Blender only for a linked socket."""
    return socket.links if socket.is_linked else ()


class Links:
    """The links into each input socket of ``tree``, read in one pass. Valid while the links
    into the sockets asked about stay as they were."""

    def __init__(self, tree):
        self._into = {}
        for link in tree.links:
            self._into.setdefault(link.to_socket.as_pointer(), []).append(link)

    def into(self, socket):
        return self._into.get(socket.as_pointer(), ())
