"""Which objects light one another, and the box and probe spacing a Light Probe Volume needs
to hold that light (numpy only). Objects are their bounding boxes: local corners and the
object-to-world matrix."""

import numpy as np

# An object is lit by other objects where they fill at least this share of its view (directions
# from its bounding box's centre, to the others' bounding boxes, which overestimate round objects):
# a sphere resting on a floor 48%, two unit spheres 0.2 apart 13% (the spheres themselves 5.5%),
# two a diameter apart 3%.
LIT_BY_OTHERS = 0.10
DIRECTIONS = 2048
# A flat object (thinnest side under this share of its longest) larger than everything it lights
# is a ground, a wall or a backdrop: the volume reaches it but does not span it.
FLAT = 0.01
# Probes per side of the smallest object the volume holds: EEVEE reads a probe volume's light
# between its probes, and a probe inside an object is invalid; one probe across a sphere
# resting on a floor left it 17% dark, four 11% (64 bake samples, 5.3.0).
PROBES_PER_OBJECT = 4
MAX_PROBES_PER_SIDE = 32


class Box:
    def __init__(self, name, matrix, lo, hi):
        self.name = name
        self.matrix = np.asarray(matrix, dtype=float)
        self.lo, self.hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        local = np.array([[x, y, z, 1.0] for x in (self.lo[0], self.hi[0]) for y in (self.lo[1], self.hi[1])
                          for z in (self.lo[2], self.hi[2])])
        self.corners = (local @ self.matrix.T)[:, :3]
        self.world_lo, self.world_hi = self.corners.min(axis=0), self.corners.max(axis=0)
        self.centre = (self.world_lo + self.world_hi) / 2
        self.extent = self.world_hi - self.world_lo

    @property
    def flat(self):
        return self.extent.min() < FLAT * self.extent.max()

    def hit(self, origin, directions):
        """Whether rays from ``origin`` along each of ``directions`` meet the box (slab test in
        the object's own space, so rotated and scaled boxes are exact)."""
        inverse = np.linalg.inv(self.matrix)
        o = inverse[:3, :3] @ origin + inverse[:3, 3]
        d = directions @ inverse[:3, :3].T
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = (self.lo - o) / d, (self.hi - o) / d
        near = np.nan_to_num(np.minimum(t1, t2), nan=-np.inf).max(axis=1)
        far = np.nan_to_num(np.maximum(t1, t2), nan=np.inf).min(axis=1)
        return (far >= np.maximum(near, 0.0)) & (far > 0.0)


def fibonacci_directions(count=DIRECTIONS):
    """``count`` directions spread evenly over the sphere (the golden-angle spiral)."""
    i = np.arange(count) + 0.5
    z = 1.0 - 2.0 * i / count
    phi = np.pi * (1.0 + 5.0 ** 0.5) * i
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def view_share(box, others, directions=None):
    """The share of directions from ``box``'s centre that meet one of ``others``."""
    directions = fibonacci_directions() if directions is None else directions
    seen = np.zeros(len(directions), dtype=bool)
    for other in others:
        seen |= other.hit(box.centre, directions)
    return float(seen.mean())


def lit_by_others(boxes, share=LIT_BY_OTHERS):
    """[(box, its view share of the others)] for every box the others fill ``share`` or more of."""
    directions = fibonacci_directions()
    shares = [(box, view_share(box, [b for b in boxes if b is not box], directions)) for box in boxes]
    return [(box, s) for box, s in shares if s >= share]


class Fit:
    """An axis-aligned volume: centre, half sizes (a probe volume object's location and scale)
    and probes per axis."""

    def __init__(self, centre, half, resolution):
        self.centre, self.half, self.resolution = centre, half, resolution

    @property
    def spacing(self):
        """The smallest distance between neighbouring probes."""
        return min(2.0 * h / (r - 1) for h, r in zip(self.half, self.resolution))

    def __eq__(self, other):
        return (isinstance(other, Fit) and np.allclose(self.centre, other.centre, atol=1e-5)
                and np.allclose(self.half, other.half, atol=1e-5) and tuple(self.resolution) == tuple(other.resolution))


def volume_fit(receivers):
    """The volume over ``receivers`` (the boxes lit by others), or None where every one of them
    is a ground (flat and larger than the rest). The volume holds the other objects, one probe
    spacing beyond them on every side but a ground's: it stops at a ground they stand on (probes
    under a floor darkened the floor around a sphere resting on it, -15% against -27% with the
    volume reaching 0.5 under the floor, 5.3.0) and does not span the ground."""
    def is_ground(box, rest):
        return box.flat and bool(rest) and all(box.extent.max() > 2.0 * r.extent.max() for r in rest)
    grounds = [b for b in receivers if is_ground(b, [r for r in receivers if not r.flat])]
    held = [b for b in receivers if b not in grounds]
    if not held:
        return None
    lo = np.min([b.world_lo for b in held], axis=0)
    hi = np.max([b.world_hi for b in held], axis=0)
    spacing = min(b.extent.max() for b in held) / PROBES_PER_OBJECT
    spacing = max(spacing, (hi - lo + 2.0 * spacing).max() / (MAX_PROBES_PER_SIDE - 1))
    lo, hi = lo - spacing, hi + spacing
    for ground in grounds:
        axis = int(np.argmin(ground.extent))
        if ground.world_hi[axis] <= (lo[axis] + hi[axis]) / 2:
            lo[axis] = max(lo[axis], ground.world_hi[axis])
        else:
            hi[axis] = min(hi[axis], ground.world_lo[axis])
    resolution = tuple(int(v) for v in np.clip(np.ceil((hi - lo) / spacing) + 1, 2, MAX_PROBES_PER_SIDE))
    return Fit(tuple(float(v) for v in (lo + hi) / 2), tuple(float(v) for v in (hi - lo) / 2), resolution)
