"""Which node is which between convert and restore, whatever the user does in between.

What convert records (the nodes it added, the outputs it retargeted, the nodes feeding a
Principled input the group lacks) must be found again at restore, after the user has renamed
nodes, moved them into frames, copied the material or appended it into another file. A name
does not survive that; a custom property on the node does. So each node a record refers to
carries a token (``identity.MARK``), and the record keeps a *reference*, [token, name at the time].

A node duplicated by hand carries its original's token too: among several nodes with one
token, the one still bearing the recorded name is meant, and when none does the reference is
ambiguous and nothing is taken for it (restore then says so rather than delete the user's node).
A reference that is a bare name is from a file an earlier build converted.
"""

import uuid

from . import identity


def mark(node):
    """A reference to ``node``: its token (given it now if it has none) and its name."""
    if identity.MARK not in node:
        node[identity.MARK] = uuid.uuid4().hex[:16]
    return [node[identity.MARK], node.name]


def unmark(tree):
    """Take the tokens off every node of ``tree`` (once nothing in it refers to them)."""
    for node in tree.nodes:
        if identity.MARK in node:
            del node[identity.MARK]


class Index:
    """``tree``'s nodes by token and by name, built once, so finding every reference of a
    record costs one pass over the tree."""

    def __init__(self, tree):
        self.by_token, self.by_name = {}, {}
        for node in tree.nodes:
            self.by_name[node.name] = node
            if identity.MARK in node:
                self.by_token.setdefault(node[identity.MARK], []).append(node)

    def find(self, reference):
        """The node ``reference`` means, or None (removed, or duplicated and renamed both)."""
        if isinstance(reference, str):
            return self.by_name.get(reference)
        token, name = reference
        carriers = self.by_token.get(token, [])
        if len(carriers) == 1:
            return carriers[0]
        return next((node for node in carriers if node.name == name), None)
