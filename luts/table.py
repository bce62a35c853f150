"""The Ess table: layout, baking, EXR storage, and lookups exactly as the node does them.

Layout (one RGBA float image, rows listed bottom first as Blender stores them):

    columns  u: x = (sqrt(NoV) - sqrt(NOV_MIN)) / (1 - sqrt(NOV_MIN)), grid nodes on x = 0 and 1
    rows     v: block b occupies rows [b * R, (b + 1) * R), y = sqrt(roughness), nodes on 0 and 1
    block 0           R = A, G = B (Schlick split-sum moments), B = E_eevee, A = Eavg(roughness)
    block 1 + k       R = s(z_k), G = s(z_k+1): dielectric Fresnel of IOR at z_k = k / (Z - 1),
                      z = sqrt((eta - 1) / (eta + 1)) (the axis Cycles uses), with
                      s = (D / E - F0) / (1 - F0), D the albedo of the real dielectric lobe;
                      B, A = R, G of the next row up (the block's top row: its own), so that
                      two texel fetches hold all eight values the trilinear s needs
    block Z           R = C (the F82-tint moment), G = C of the next row up; B = Eavg of the
                      glass, Eavg_g(roughness, z), on columns z = i / (W - 1) (linear between
                      the z slices), A = B of the next row up
    block Z + 1 + k   R = E_g(z_k), G = E_g(z_k+1): the directional albedo of a GGX glass,
                      reflection and refraction (Cycles' ``ggx_glass_E``), on the s blocks'
                      axes; B, A = R, G of the next row up
    block 2 Z         E = A + B at the texel's cell corners: R, G at columns i, i + 1 of its
                      row, B, A of the next row up (the last column and row repeat their own)
    block 2 Z + 1     E_eevee at the cell corners, as block 2 Z
    block 2 Z + 2 + k R = A_r(z_k), G = A_r(z_k+1): what a solid sphere of Cycles' refraction-only
                      GGX (the Refraction BSDF, white) returns at N.V (``refraction.solid_sphere``:
                      in, then out or never), on the s blocks' axes; B, A = R, G of the next row up
    block 3 Z + 1 + k the same A_r of a Beckmann Refraction BSDF (the node's default distribution)

Each texel fetch costs the node about 1% of EEVEE's render time on software OpenGL (measured:
nine fewer fetches took the anisotropic metal from 1.10 to 1.03 of the built-in), so a lobe
that needs E and E_eevee only (a dielectric, the coat, the glass, the anisotropic lobe's
albedos) reads them from the corner blocks, one fetch each; a metal reads block 0 (four).

Grid nodes sit on the edges and the node samples texel centres with
``u = (x (W - 1) + 0.5) / W``, so NoV = 1 and roughness 0 and 1 are reached exactly.
Bilinear interpolation between texels, linear between the two z slices of a block.
"""

import os
import time

import numpy as np

from . import integrals
from . import exr
from . import refraction

FORMAT_VERSION = 7  # 2: blocks 1 + k carry the next row's s in B, A; 3: block Z, the F82 moment;
# 4: the glass's E_g (blocks Z + 1 + k) and Eavg_g (block Z); 5: E and E_eevee at cell corners;
# 6: the refraction-only solid sphere's A_r (blocks 2 Z + 2 + k); 7: its Beckmann A_r (3 Z + 1 + k)
NOV_MIN = 1e-3  # N.V floor: grazing 89.94 deg; back faces and silhouettes clamp here
RESOLUTION = 64
Z_SLICES = 16
SAMPLES = 8192
# the refraction-only sphere nests one lobe integral in another: a bake's samples over this, and
# T_out's cosines (``refraction.solid_sphere``), give A_r within 0.003 of 4096 x 1024
REFRACTION_SAMPLE_SHARE = 8
REFRACTION_COSINES = 128
METHOD = "vndf-hammersley"
SHIPPED_PATH = os.path.join(os.path.dirname(__file__), "ggx_ess.exr")


class LUTError(ValueError):
    """A table file is missing, damaged or of a kind this version cannot use."""

    def __init__(self, path, problem):
        super().__init__(f"LUT '{path}': {problem}")
        self.path, self.problem = path, problem


def x_of_nov(NoV):
    x_min = np.sqrt(NOV_MIN)
    return (np.sqrt(np.clip(NoV, NOV_MIN, 1.0)) - x_min) / (1.0 - x_min)


def nov_of_x(x):
    x_min = np.sqrt(NOV_MIN)
    return (x_min + np.asarray(x) * (1.0 - x_min)) ** 2


def y_of_roughness(roughness):
    return np.sqrt(np.clip(roughness, 0.0, 1.0))


def z_of_ior(ior):
    """Cycles' IOR axis; IOR below 1 is mirrored (1 / IOR), as Cycles' tables do."""
    ior = np.maximum(np.asarray(ior, dtype=np.float64), 1e-6)
    eta = np.where(ior < 1.0, 1.0 / ior, ior)
    return np.sqrt((eta - 1.0) / (eta + 1.0))


class Layout:
    """Which block holds what (the module docstring's list) in a table of ``rows`` rows a block
    and ``z_slices`` IOR slices, and the texel row each block starts at: the bake, the lookups
    here, the node's lookups and the tests all ask it, so a new format changes this class."""

    lobe = 0  # A, B, E_eevee, Eavg

    def __init__(self, rows, z_slices):
        self.rows, self.z_slices = rows, z_slices
        self.f82 = z_slices  # C, C of the next row | Eavg_g, Eavg_g of the next row
        self.e_corners = 2 * z_slices  # E at the cell's four corners
        self.e_eevee_corners = 2 * z_slices + 1  # E_eevee at the cell's four corners
        self.blocks = 4 * z_slices
        self.height = self.blocks * rows

    def dielectric_s(self, k=0):
        """The block of s at slices k and k + 1."""
        return 1 + k

    def glass(self, k=0):
        """The block of E_g at slices k and k + 1."""
        return self.z_slices + 1 + k

    def refraction(self, k=0, distribution="GGX"):
        """The block of A_r at slices k and k + 1, of a GGX or BECKMANN Refraction BSDF."""
        first = 2 * self.z_slices + 2 if distribution == "GGX" else 3 * self.z_slices + 1
        return first + k

    def beckmann_refraction(self, k=0):
        """The block of a Beckmann Refraction BSDF's A_r at slices k and k + 1."""
        return self.refraction(k, "BECKMANN")

    def sliced(self):
        """The blocks of a quantity on slices k and k + 1 (s, E_g, A_r), k = 0 .. Z - 2: their
        texels hold their row's R, G and the next row's in B, A."""
        last = self.z_slices - 1
        return [block for first in (self.dielectric_s, self.glass, self.refraction, self.beckmann_refraction)
                for block in range(first(0), first(last))]

    def row(self, block, j=0):
        """The texel row of row ``j`` of ``block``, bottom first."""
        return block * self.rows + j

    def rows_of(self, block):
        return slice(self.row(block), self.row(block + 1))


def f0_of_ior(ior):
    z = z_of_ior(ior)
    return z ** 4


class Table:
    """A baked table: ``rgba`` is (blocks * R) x W x 4 float32, bottom row first."""

    def __init__(self, rgba, metadata):
        self.rgba = np.ascontiguousarray(rgba)  # float32: validated, or baked as such
        self.metadata = dict(metadata)
        self.width = self.rgba.shape[1]
        self.rows = int(self.metadata["cpbr_resolution"])
        self.z_slices = int(self.metadata["cpbr_z_slices"])
        self.layout = Layout(self.rows, self.z_slices)

    @property
    def height(self):
        return self.rgba.shape[0]

    def _corners(self, block, x, y):
        """Bilinear lookup in a corner block, as the node does it: one texel, at the cell's
        lower corner, holds all four corners."""
        fx, fy = np.asarray(x) * (self.width - 1), np.asarray(y) * (self.rows - 1)
        i, j = np.floor(fx).astype(int), np.floor(fy).astype(int)
        tx, ty = fx - i, fy - j
        c = self.rgba[self.layout.row(block, j), i]
        return ((c[..., 0] * (1 - tx) + c[..., 1] * tx) * (1 - ty)
                + (c[..., 2] * (1 - tx) + c[..., 3] * tx) * ty)

    def ess_from_corners(self, NoV, roughness):
        return self._corners(self.layout.e_corners, x_of_nov(NoV), y_of_roughness(roughness))

    def eevee_albedo_from_corners(self, NoV, roughness):
        return self._corners(self.layout.e_eevee_corners, x_of_nov(NoV), y_of_roughness(roughness))

    def _sample(self, block, x, y):
        """Bilinear texel-centre lookup at ``x``, ``y`` in [0, 1] (x_of_nov and y_of_roughness
        clamp, as EXTEND does at the edges)."""
        fx = np.asarray(x) * (self.width - 1)
        fy = self.layout.row(block) + np.asarray(y) * (self.rows - 1)
        i0 = np.minimum(np.floor(fx).astype(int), self.width - 2)
        j0 = np.minimum(np.floor(fy).astype(int), self.height - 2)
        tx, ty = (fx - i0)[..., None], (fy - j0)[..., None]
        t = self.rgba
        return ((t[j0, i0] * (1 - tx) + t[j0, i0 + 1] * tx) * (1 - ty)
                + (t[j0 + 1, i0] * (1 - tx) + t[j0 + 1, i0 + 1] * tx) * ty)

    def lobe(self, NoV, roughness):
        """Block 0 at (NoV, roughness): channels A, B, E_eevee, Eavg."""
        return self._sample(self.layout.lobe, x_of_nov(NoV), y_of_roughness(roughness))

    def moments(self, NoV, roughness):
        c = self.lobe(NoV, roughness)
        return c[..., 0], c[..., 1]

    def ess(self, NoV, roughness):
        A, B = self.moments(NoV, roughness)
        return A + B

    def eevee_albedo(self, NoV, roughness):
        return self.lobe(NoV, roughness)[..., 2]

    def eavg(self, roughness):
        return self._sample(self.layout.lobe, 1.0, y_of_roughness(roughness))[..., 3]

    def _sliced(self, block_of_slice, NoV, roughness, ior):
        """A quantity on the IOR slices: block ``block_of_slice(k)`` holds slices k and k + 1 in
        R and G; linear between them."""
        zk = z_of_ior(ior) * (self.z_slices - 1)
        k = np.minimum(np.floor(zk), self.z_slices - 2)
        c = self._sample(block_of_slice(k.astype(int)), x_of_nov(NoV), y_of_roughness(roughness))
        t = zk - k
        return c[..., 0] * (1 - t) + c[..., 1] * t

    def dielectric_s(self, NoV, roughness, ior):
        return self._sliced(self.layout.dielectric_s, NoV, roughness, ior)

    def f82_moment(self, NoV, roughness):
        """C at (NoV, roughness): the F82-tint term's moment, block Z."""
        return self._sample(self.layout.f82, x_of_nov(NoV), y_of_roughness(roughness))[..., 0]

    def glass_albedo(self, NoV, roughness, ior):
        """E_g at (NoV, roughness, ior): the GGX glass's reflection and refraction, blocks Z + 1 + k."""
        return self._sliced(self.layout.glass, NoV, roughness, ior)

    def refraction_albedo(self, NoV, roughness, ior, distribution="GGX"):
        """A_r at (NoV, roughness, ior): the refraction-only solid sphere, GGX (blocks 2 Z + 2 + k)
        or BECKMANN (blocks 3 Z + 1 + k)."""
        return self._sliced(lambda k: self.layout.refraction(k, distribution), NoV, roughness, ior)

    def glass_average(self, roughness, ior):
        """Eavg_g at (roughness, ior): block Z's B channel, z along the columns."""
        return self._sample(self.layout.f82, z_of_ior(ior), y_of_roughness(roughness))[..., 2]

    def dielectric_albedo(self, NoV, roughness, ior):
        """D = integral f F_dielectric(ior) N.L, as E (F0 + (1 - F0) s)."""
        F0 = f0_of_ior(ior)
        return self.ess(NoV, roughness) * (F0 + (1.0 - F0) * self.dielectric_s(NoV, roughness, ior))


def bake(resolution=RESOLUTION, z_slices=Z_SLICES, samples=SAMPLES, chunk=1 << 22):
    """Bake the table (see the module docstring for what each texel holds)."""
    if resolution < 2 or z_slices < 2 or samples < 1:
        raise ValueError(f"bake needs resolution >= 2, z_slices >= 2 and samples >= 1, "
                         f"got {resolution}, {z_slices}, {samples}")
    start = time.perf_counter()
    x = np.linspace(0.0, 1.0, resolution)
    X, Y = np.meshgrid(x, x)  # rows: roughness, columns: NoV
    NoV, roughness = nov_of_x(X).ravel(), (Y ** 2).ravel()
    z = np.clip(np.linspace(0.0, 1.0, z_slices), 1e-3, 1.0 - 1e-7)
    eta = (1.0 + z * z) / (1.0 - z * z)
    F0 = z ** 4
    A = np.empty(NoV.size); B = np.empty(NoV.size); Ee = np.empty(NoV.size); C = np.empty(NoV.size)
    s = np.empty((z_slices, NoV.size))
    Eg = np.empty((z_slices, NoV.size))
    step = max(1, chunk // samples)
    for lo in range(0, NoV.size, step):
        part = slice(lo, lo + step)
        lobe = integrals._Lobe(NoV[part], roughness[part], samples)
        A[part], B[part] = integrals.schlick_moments(lobe)
        Ee[part] = integrals.eevee_albedo(lobe)
        C[part] = integrals.f82_moment(lobe)
        E = A[part] + B[part]
        for k in range(z_slices):
            D, T = integrals.glass_albedo(lobe, eta[k])  # D: the dielectric reflection alone
            ratio = np.divide(D, E, out=np.zeros_like(E), where=E > 0.0)
            s[k, part] = np.clip((ratio - F0[k]) / (1.0 - F0[k]), 0.0, 1.0)
            Eg[k, part] = np.clip(D + T, 0.0, 1.0)
    s[-1] = 1.0  # eta -> infinity: F = 1 everywhere
    A_r, A_r_beckmann = (
        np.clip(refraction.solid_sphere(np.tile(NoV, z_slices), np.tile(roughness, z_slices), np.repeat(eta, NoV.size),
                                        max(1, samples // REFRACTION_SAMPLE_SHARE), REFRACTION_COSINES, distribution),
                0.0, 1.0).reshape(z_slices, NoV.size) for distribution in ("GGX", "BECKMANN"))
    Eavg = integrals.average_albedo(x ** 2, samples)
    # Eavg_g at the z slices, linear between them along block Z's columns
    Eavg_slices = integrals.glass_average_albedo(x ** 2, eta, samples)
    Eavg_g = np.stack([np.interp(x, np.linspace(0.0, 1.0, z_slices), row) for row in Eavg_slices])
    shape = (resolution, resolution)
    layout = Layout(resolution, z_slices)
    rgba = np.zeros((layout.height, resolution, 4), dtype=np.float32)
    lobe = rgba[layout.rows_of(layout.lobe)]
    lobe[..., 0], lobe[..., 1], lobe[..., 2] = A.reshape(shape), B.reshape(shape), Ee.reshape(shape)
    lobe[..., 3] = Eavg[:, None]
    for block_of_slice, slices in ((layout.dielectric_s, s), (layout.glass, Eg), (layout.refraction, A_r),
                                   (layout.beckmann_refraction, A_r_beckmann)):
        for k in range(z_slices - 1):
            rows = layout.rows_of(block_of_slice(k))
            rgba[rows, :, 0] = slices[k].reshape(shape)
            rgba[rows, :, 1] = slices[k + 1].reshape(shape)
    f82 = rgba[layout.rows_of(layout.f82)]
    f82[:, :, 0] = C.reshape(shape)
    f82[:, :, 2] = np.clip(Eavg_g, 0.0, 1.0)
    f82[:-1, :, 1::2] = f82[1:, :, 0::2]
    f82[-1, :, 1::2] = f82[-1, :, 0::2]
    pair_rows(rgba, layout)
    corner_blocks(rgba, layout)
    metadata = {
        "cpbr_format": FORMAT_VERSION,
        "cpbr_layout": "block0=A,B,E_eevee,Eavg; block1+k=s(z_k),s(z_k+1) at rows j and j+1; "
                       "blockZ=C at rows j and j+1, Eavg_g(z = column) at rows j and j+1; "
                       "blockZ+1+k=E_g(z_k),E_g(z_k+1) at rows j and j+1; "
                       "block2Z=E=A+B, block2Z+1=E_eevee at (i,j),(i+1,j),(i,j+1),(i+1,j+1); "
                       "block2Z+2+k=A_r(z_k),A_r(z_k+1) at rows j and j+1; "
                       "block3Z+1+k=A_r of Beckmann(z_k),(z_k+1) at rows j and j+1",
        "cpbr_axes": f"u=sqrt(NoV) from sqrt({NOV_MIN}) to 1; v=sqrt(roughness) 0..1 per block; "
                     "z=sqrt((ior-1)/(ior+1))",
        "cpbr_resolution": resolution,
        "cpbr_z_slices": z_slices,
        "cpbr_samples": samples,
        "cpbr_method": METHOD,
        "cpbr_nov_min": NOV_MIN,
    }
    table = Table(rgba, {k: str(v) for k, v in metadata.items()})
    table.bake_seconds = time.perf_counter() - start
    return table


def pair_rows(rgba, layout):
    """Fill B, A of every sliced block (``Layout.sliced``) with R, G of the row above, the block's
    top row with its own."""
    for sliced in layout.sliced():
        block = rgba[layout.rows_of(sliced)]
        block[:-1, :, 2:4] = block[1:, :, 0:2]
        block[-1, :, 2:4] = block[-1, :, 0:2]


def corner_blocks(rgba, layout):
    """Fill blocks 2 Z and 2 Z + 1 with block 0's E = A + B and E_eevee at each texel's cell
    corners (i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1); the last column and row repeat."""
    lobe = rgba[layout.rows_of(layout.lobe)]
    for corners, values in ((layout.e_corners, lobe[..., 0] + lobe[..., 1]), (layout.e_eevee_corners, lobe[..., 2])):
        padded = np.pad(values, ((0, 1), (0, 1)), mode="edge")
        block = rgba[layout.rows_of(corners)]
        block[..., 0], block[..., 1] = padded[:-1, :-1], padded[:-1, 1:]
        block[..., 2], block[..., 3] = padded[1:, :-1], padded[1:, 1:]


def save(table, path):
    exr.write(path, table.rgba[::-1], table.metadata)


def load(path=None):
    """Read (with OpenEXR) and validate a table; without ``path``, the table shipped with
    the add-on. Inside Blender the add-on decodes with Blender instead (nodes/lut_image.py)."""
    path = SHIPPED_PATH if path is None else path
    try:
        top_first, header = exr.read(path)
    except OSError as exc:
        raise LUTError(path, f"cannot be read ({exc.strerror})") from None
    except exr.EXRFormatError as exc:
        raise LUTError(path, str(exc)) from None
    return from_pixels(top_first[::-1], header, path)


def from_pixels(rgba, header, path):
    """A validated Table from its pixels (bottom row first) and its file's header."""
    metadata = {key: value for key, value in header.items() if key.startswith("cpbr_")}
    validate(rgba, metadata, path)
    return Table(rgba, metadata)


def validate(rgba, metadata, path):
    version = metadata.get("cpbr_format")
    if version is None:
        raise LUTError(path, "no 'cpbr_format' metadata: not a Compensated PBR table")
    if version != str(FORMAT_VERSION):
        raise LUTError(path, f"format version {version} is not supported (this add-on reads "
                             f"version {FORMAT_VERSION})")
    try:
        rows, z_slices = int(metadata["cpbr_resolution"]), int(metadata["cpbr_z_slices"])
    except (KeyError, ValueError):
        raise LUTError(path, "resolution metadata missing or not a number") from None
    expected = (Layout(rows, z_slices).height, rows, 4)
    if rgba.dtype != np.float32:
        raise LUTError(path, f"pixels are {rgba.dtype}, expected float32")
    if rgba.shape != expected:
        raise LUTError(path, f"size {rgba.shape[1]}x{rgba.shape[0]} with {rgba.shape[2]} channels "
                             f"does not match its metadata ({expected[1]}x{expected[0]}, RGBA)")
    if not np.all(np.isfinite(rgba)):
        raise LUTError(path, f"{int(np.sum(~np.isfinite(rgba)))} values are NaN or infinite")
    if rgba.min() < 0.0 or rgba.max() > 1.0 + 1e-6:
        raise LUTError(path, f"values outside [0, 1] (min {rgba.min():.4g}, max {rgba.max():.4g})")
