"""Building node trees in code, laid out so that an artist can read them.

Nodes are created through ``TreeBuilder``, each inside a labelled frame. ``arrange``
then places them left to right by data-flow depth, each frame in its own horizontal
band, so no two frames overlap and every link runs left to right.
"""

from contextlib import contextmanager

COLUMN_WIDTH = 220
ROW_GAP = 24
SOCKET_HEIGHT = 22
HEADER_HEIGHT = 40


class TreeBuilder:
    def __init__(self, tree):
        self.tree = tree
        self.nodes, self.links = tree.nodes, tree.links
        self._frame = None
        self._order = []  # (node, frame) in creation order

    def frame(self, label):
        self._frame = self.nodes.new("NodeFrame")
        self._frame.label = label
        self._frame.label_size = 16
        self._frame.shrink = True
        return self._frame

    @contextmanager
    def in_frame(self, frame):
        """Nodes created inside the ``with`` go into ``frame``; then the current frame again."""
        current, self._frame = self._frame, frame
        try:
            yield
        finally:
            self._frame = current

    @contextmanager
    def new_frame(self, label):
        """Nodes created inside the ``with`` go into a new frame ``label`` (what it yields); then
        the current frame again."""
        current = self._frame
        frame = self.frame(label)
        try:
            yield frame
        finally:
            self._frame = current

    @property
    def made(self):
        """The nodes made so far, in order (frames apart)."""
        return [node for node, _ in self._order]

    def node(self, bl_idname, label="", inputs=(), **props):
        node = self.nodes.new(bl_idname)
        if label:
            node.label = label
        for key, value in props.items():
            setattr(node, key, value)
        self.feed(node, inputs)
        self._order.append((node, self._frame))
        return node

    def feed(self, node, inputs):
        """Connect or set ``inputs`` (socket or value, by index or name) on ``node``."""
        items = inputs.items() if isinstance(inputs, dict) else enumerate(inputs)
        for key, value in items:
            if value is None:
                continue
            _connect(self.links, value, node.inputs[key])

    def math(self, operation, *inputs, label="", clamp=False):
        node = self.node("ShaderNodeMath", label, inputs, operation=operation, use_clamp=clamp)
        return node.outputs[0]

    def vmath(self, operation, *inputs, label=""):
        node = self.node("ShaderNodeVectorMath", label, inputs, operation=operation)
        return node.outputs["Value" if operation in {"DOT_PRODUCT", "LENGTH", "DISTANCE"} else "Vector"]

    def scale(self, vector, scalar, label=""):
        """Vector Math Scale: ``vector`` times ``scalar`` (a socket or a number)."""
        out = self.vmath("SCALE", vector, label=label)
        self.feed(out.node, {"Scale": scalar})
        return out

    def mix(self, data_type, factor, a, b, label="", blend="MIX"):
        node = self.node("ShaderNodeMix", label, data_type=data_type, blend_type=blend)
        sockets = [s for s in node.inputs if s.enabled]
        self.feed(node, {0: factor})
        for socket, value in zip(sockets[1:], (a, b)):
            _connect(self.links, value, socket)
        return next(s for s in node.outputs if s.enabled)

    def arrange(self):
        feeding = {}  # node name: the names of the nodes linked into it (one pass over the links)
        for link in self.links:
            feeding.setdefault(link.to_node.name, []).append(link.from_node.name)
        depth = {}
        for node, _ in self._order:
            depth[node.name] = 1 + max((depth.get(name, 0) for name in feeding.get(node.name, ())), default=0)
        bands, band_of = [], {}
        for node, frame in self._order:
            key = frame.name if frame else ""
            if key not in band_of:
                band_of[key] = len(bands)
                bands.append({})
            bands[band_of[key]].setdefault(depth[node.name], []).append(node)
        top = 0.0
        for columns in bands:
            band_height = 0.0
            for column, members in columns.items():
                y = top
                for node in members:
                    node.location = (column * COLUMN_WIDTH, y)
                    y -= _height(node) + ROW_GAP
                band_height = max(band_height, top - y)
            top -= band_height + 3 * ROW_GAP
        for node, frame in self._order:
            node.parent = frame


def _connect(links, value, socket):
    """Link an output socket into ``socket``, or set its value (a number fills a vector)."""
    if hasattr(value, "is_output"):
        links.new(value, socket)
    elif isinstance(value, (int, float)) and socket.type in {"VECTOR", "RGBA"}:
        socket.default_value = (value,) * len(socket.default_value)
    else:
        socket.default_value = value


def _height(node):
    sockets = sum(1 for s in node.inputs if s.enabled and not s.hide and not s.is_linked)
    sockets += sum(1 for s in node.outputs if s.enabled)
    extra = 140 if node.bl_idname == "ShaderNodeTexImage" else 0
    return HEADER_HEIGHT + SOCKET_HEIGHT * (sockets + 1) + extra
