"""One GGX lobe's table values at its (N.V, roughness), and Kulla-Conty's compensation: what
every specular lobe (metal, dielectric, coat) computes its albedo from."""

from dataclasses import dataclass

from ... import luts
from ...luts.shading import DIELECTRIC_AVERAGE_FIT, E_MIN, EAVG_POLYNOMIAL, F0_MAX


@dataclass(frozen=True)
class Cell:
    """The texel cell around a lobe's (N.V, roughness): its row j in a block, the texel-centre
    coordinates u of columns i and i + 1, and the weights tx, ty between them."""
    j: object
    tx: object
    ty: object
    u: tuple


@dataclass(frozen=True)
class Lobe:
    """Table values of one GGX lobe at its (N.V, roughness), read from ``cell``: E (floored),
    E_eevee (and floored), Eavg, k = 1/E - 1; a metal's moments A, B (E = A + B) where read."""
    cell: Cell
    E: object
    E_eevee: object
    E_eevee_floored: object
    Eavg: object
    k: object
    A: object = None
    B: object = None


@dataclass(frozen=True, kw_only=True)
class DielectricLobe(Lobe):
    """A lobe with a dielectric's Fresnel: F0, z = F0^(1/4), its place on the table's z slices
    (``slice`` k and ``slice_t`` between k and k + 1), the table's s there and the IOR eta of
    F0 (``dielectric_eta``)."""
    F0: object
    z: object
    slice: object
    slice_t: object
    s: object
    eta: object


def lookup(b, image, table, NoV, roughness, moments=False):
    """The lobe at (N.V, roughness): E and E_eevee from the corner blocks (two texel fetches),
    Eavg computed; with ``moments`` (a metal's F0 A + B) A, B, E_eevee and Eavg from block 0
    instead (four)."""
    cell = _cell(b, table, NoV, roughness)
    A = B = None
    if moments:
        block0, Eavg = _bilinear(b, image, table, cell, "block 0: A, B, E_eevee | Eavg")
        A, B, E_eevee = b.node("ShaderNodeSeparateColor", "A, B, E_eevee", [block0]).outputs
        E = b.math("ADD", A, B, label="E = A + B")
    else:
        E = _corners(b, image, table, cell, table.layout.e_corners, "E")
        E_eevee = _corners(b, image, table, cell, table.layout.e_eevee_corners, "E_eevee")
        Eavg = _average_albedo(b, roughness)
    E = b.math("MAXIMUM", E, E_MIN, label="E floored")
    E_eevee_floored = b.math("MAXIMUM", E_eevee, E_MIN, label="E_eevee floored")
    k = b.math("SUBTRACT", b.math("DIVIDE", 1.0, E, label="1/E"), 1.0, label="1/E - 1")
    return Lobe(cell, E, E_eevee, E_eevee_floored, Eavg, k, A, B)


def albedo(b, image, table, NoV, roughness):
    """E alone at (N.V, roughness), floored: one texel fetch."""
    E = _corners(b, image, table, _cell(b, table, NoV, roughness), table.layout.e_corners, "E")
    return b.math("MAXIMUM", E, E_MIN, label="E floored")


def _average_albedo(b, roughness):
    """Eavg(roughness), the polynomial ``luts.shading.EAVG_POLYNOMIAL`` by Horner's rule: a
    function of one variable is cheaper computed than fetched."""
    first, *rest = EAVG_POLYNOMIAL
    value = first
    for c in rest:
        value = b.math("MULTIPLY_ADD", value, roughness, c)
    return b.math("ADD", value, 0.0, clamp=True, label="Eavg (fit)")


def dielectric_fresnel(b, image, table, lobe, ior, specular_level):
    """``lobe`` with the dielectric's F0 and the table's s(F0) (a DielectricLobe): two more texel fetches.
    F0 = ((ior - 1) / (ior + 1))^2 * 2 level (Cycles' Specular IOR Level); z = F0^(1/4)
    indexes the slices. A texel of block 1 + k holds s at slices k and k + 1 for its row and
    the next (R, G and B, A), so columns i and i + 1 give all eight corners of the cell."""
    q = _ior_ratio(b, ior)
    F0 = b.math("MULTIPLY", b.math("MULTIPLY", q, q), b.math("MULTIPLY", specular_level, 2.0),
                label="F0 (dielectric)")
    F0 = b.math("MINIMUM", F0, F0_MAX, label="F0 <= 0.99")
    z = b.math("POWER", F0, 0.25, label="z")
    slice_k, slice_t = _slice(b, table, z)
    s = _sliced(b, image, table, lobe.cell, slice_k, slice_t, table.layout.dielectric_s(), "s")
    return DielectricLobe(**vars(lobe), F0=F0, z=z, slice=slice_k, slice_t=slice_t, s=s,
                          eta=dielectric_eta(b, b.math("SQRT", F0, label="sqrt F0")))


def _ior_ratio(b, ior):
    """(IOR - 1) / (IOR + 1): sqrt F0 at Specular IOR Level 0.5, its square root the table's z."""
    return b.math("DIVIDE", b.math("SUBTRACT", ior, 1.0), b.math("ADD", ior, 1.0), label="(n-1)/(n+1)")


def _slice(b, table, z):
    """(k, t): ``z`` lies between the table's slices k and k + 1, t of the way."""
    zk = b.math("MULTIPLY", z, table.z_slices - 1, label="slice")
    slice_k = b.math("MINIMUM", b.math("FLOOR", zk), table.z_slices - 2, label="slice k")
    return slice_k, b.math("SUBTRACT", zk, slice_k, label="between k and k+1")


def refraction_albedo(b, image, table, NoV, roughness, ior, distribution="GGX"):
    """A_r, what a solid sphere of Cycles' refraction-only GGX (or BECKMANN) returns at (N.V,
    roughness, IOR), IOR at least 1: two texel fetches from block 2 Z + 2 + k (Beckmann's 3 Z + 1
    + k), z = sqrt((IOR - 1) / (IOR + 1))."""
    ior = b.math("MAXIMUM", ior, 1.0, label="IOR >= 1")
    z = b.math("SQRT", _ior_ratio(b, ior), label="z")
    slice_k, slice_t = _slice(b, table, z)
    return _sliced(b, image, table, _cell(b, table, NoV, roughness), slice_k, slice_t,
                   table.layout.refraction(0, distribution), "A_r")


def glass_albedo(b, image, table, lobe):
    """E_g, the GGX glass's albedo (reflection and refraction) at ``lobe``'s (N.V, roughness)
    and dielectric F0: two texel fetches from block Z + 1 + k (``dielectric_fresnel`` first)."""
    return _sliced(b, image, table, lobe.cell, lobe.slice, lobe.slice_t, table.layout.glass(), "E_g")


def glass_average(b, image, table, lobe):
    """Eavg_g, the glass's average albedo at ``lobe``'s roughness and z: two texel fetches
    from block Z, whose B and A hold it for a row and the next, z along the columns."""
    W = table.width
    column = b.math("MULTIPLY", lobe.z, W - 1, label="column of z")
    i = b.math("MINIMUM", b.math("FLOOR", column), W - 2, label="i (z)")
    u = [b.math("MULTIPLY_ADD", i, 1.0 / W, (0.5 + d) / W, label=f"u (z {d})") for d in (0, 1)]
    v = _texel_row(b, table, lobe.cell, table.layout.f82, "v (block Z)")
    color, alpha = _texel_pair(b, image, u, b.math("SUBTRACT", column, i, label="tz"), v,
                               "block Z: Eavg_g at rows j, j+1")
    row_j = b.node("ShaderNodeSeparateColor", "C j, C j+1, Eavg_g j", [color]).outputs[2]
    return b.mix("FLOAT", lobe.cell.ty, row_j, alpha, label="Eavg_g")


def _sliced(b, image, table, cell, slice_k, slice_t, first_block, name):
    """A quantity tabulated on z slices, linear between slices k = ``slice_k`` and k + 1 (at
    ``slice_t``) and bilinear in (N.V, roughness): a texel of block ``first_block`` + k holds it
    at slices k and k + 1 for its row and the next (R, G and B, A), so columns i and i + 1 give
    all eight corners."""
    layout, H = table.layout, table.height
    # row j of block first + k: k R + j from the block's first row, sampled at its centre
    v = b.math("MULTIPLY_ADD", b.math("MULTIPLY_ADD", slice_k, layout.rows, cell.j), 1.0 / H,
               (layout.row(first_block) + 0.5) / H, label=f"v (block {first_block} + k)")
    along_x, alpha = _texel_pair(b, image, cell.u, cell.tx, v,
                                 f"block {first_block} + k: {name}(k), {name}(k+1) at rows j, j+1")
    rows = b.node("ShaderNodeSeparateColor", f"{name}(k) j, {name}(k+1) j, {name}(k) j+1", [along_x]).outputs
    at_k = b.mix("FLOAT", cell.ty, rows[0], rows[2], label=f"{name}(k)")
    at_k1 = b.mix("FLOAT", cell.ty, rows[1], alpha, label=f"{name}(k+1)")
    return b.mix("FLOAT", slice_t, at_k, at_k1, label=name)


def f82_moment(b, image, table, lobe):
    """C, the F82-tint term's moment, at ``lobe``'s (N.V, roughness): two texel fetches from
    block Z, whose texels hold C for their row and the next (R, G)."""
    cell = lobe.cell
    v = _texel_row(b, table, cell, table.layout.f82, "v (block Z)")
    along_x, _ = _texel_pair(b, image, cell.u, cell.tx, v, "block Z: C at rows j, j+1", alpha=False)
    rows = b.node("ShaderNodeSeparateColor", "C j, C j+1", [along_x]).outputs
    return b.mix("FLOAT", cell.ty, rows[0], rows[1], label="C")


def _texel_pair(b, image, u, t, v, label, alpha=True):
    """The texels at columns ``u`` (two texel-centre coordinates: a cell's i and i + 1) of texel
    row ``v`` of a block whose texels hold their row and the next: two Closest lookups mixed by
    ``t``. Returns (colour, alpha or None when the block's alpha holds nothing)."""
    texels = [b.node("ShaderNodeTexImage", f"{label} ({di}, j)",
                     [b.node("ShaderNodeCombineXYZ", f"texel ({di}, j)", [u[di], v, 0.0]).outputs[0]],
                     image=image, interpolation="Closest", extension="EXTEND") for di in (0, 1)]
    color = b.mix("RGBA", t, texels[0].outputs["Color"], texels[1].outputs["Color"], label=label)
    if not alpha:
        return color, None
    return color, b.mix("FLOAT", t, texels[0].outputs["Alpha"], texels[1].outputs["Alpha"],
                        label=f"{label} alpha")


def _cell(b, table, NoV, roughness):
    """The texel cell around (N.V, roughness)."""
    W, R = table.width, table.rows
    x_min = luts.NOV_MIN ** 0.5
    # texel coordinates: column x (W - 1) with x = (sqrt(NoV) - x_min) / (1 - x_min),
    # row block R + y (R - 1) with y = sqrt(roughness)
    NoV = b.math("MAXIMUM", NoV, luts.NOV_MIN, clamp=True, label="N.V floored")
    column = b.math("MULTIPLY_ADD", b.math("SQRT", NoV, label="sqrt N.V"),
                    (W - 1) / (1 - x_min), -x_min * (W - 1) / (1 - x_min), label="column")
    row = b.math("MULTIPLY", b.math("SQRT", roughness, label="sqrt roughness"), R - 1, label="row")
    i = b.math("FLOOR", column, label="i")
    j = b.math("FLOOR", row, label="j")
    tx = b.math("SUBTRACT", column, i, label="tx")
    ty = b.math("SUBTRACT", row, j, label="ty")
    return Cell(j, tx, ty, tuple(b.math("MULTIPLY_ADD", i, 1.0 / W, (0.5 + d) / W, label=f"u{d}") for d in (0, 1)))


def _texel_row(b, table, cell, block, label, next_row=0):
    """The texture coordinate v of ``cell``'s row j (+ ``next_row``) of ``block``, at the texel's centre."""
    H = table.height
    return b.math("MULTIPLY_ADD", cell.j, 1.0 / H, (table.layout.row(block, next_row) + 0.5) / H, label=label)


def _corners(b, image, table, cell, block, name):
    """Bilinear ``name`` from one texel of a corner block: it holds the value at the cell's
    corners (i, j), (i + 1, j) in R, G and (i, j + 1), (i + 1, j + 1) in B, A."""
    v = _texel_row(b, table, cell, block, f"v (block {block})")
    texel = b.node("ShaderNodeTexImage", f"block {block}: {name} at the cell's corners",
                   [b.node("ShaderNodeCombineXYZ", f"texel (i, j), {name}", [cell.u[0], v, 0.0]).outputs[0]],
                   image=image, interpolation="Closest", extension="EXTEND")
    corners = b.node("ShaderNodeSeparateColor", f"{name} (i, j), (i+1, j), (i, j+1)", [texel.outputs["Color"]]).outputs
    row_j = b.mix("FLOAT", cell.tx, corners[0], corners[1], label=f"{name} row j")
    row_j1 = b.mix("FLOAT", cell.tx, corners[2], texel.outputs["Alpha"], label=f"{name} row j+1")
    return b.mix("FLOAT", cell.ty, row_j, row_j1, label=name)


def _bilinear(b, image, table, cell, label):
    """Bilinear interpolation between the four texels of ``cell`` in block 0, from four
    Closest lookups: GPU filtering of the image would add mipmaps, which at silhouettes
    blend rows of different blocks. Returns (colour, alpha)."""
    v = [_texel_row(b, table, cell, table.layout.lobe, f"v{d}", next_row=d) for d in (0, 1)]
    texels = {}
    for dj in (0, 1):
        for di in (0, 1):
            uv = b.node("ShaderNodeCombineXYZ", f"texel ({di}, {dj})", [cell.u[di], v[dj], 0.0])
            texels[di, dj] = b.node("ShaderNodeTexImage", f"{label} ({di}, {dj})", [uv.outputs[0]],
                                    image=image, interpolation="Closest", extension="EXTEND")
    rows = [b.mix("RGBA", cell.tx, texels[0, dj].outputs["Color"], texels[1, dj].outputs["Color"],
                  label=f"row {dj}") for dj in (0, 1)]
    color = b.mix("RGBA", cell.ty, rows[0], rows[1], label=label)
    alpha = b.mix("FLOAT", cell.ty, texels[0, 0].outputs["Alpha"], texels[0, 1].outputs["Alpha"],
                  label=f"{label} alpha")
    return color, alpha


def compensation(b, F_single, Favg, k, Eavg, amount, variant):
    """1 + c Fms k, k = 1/E - 1, Fms = Favg Eavg / (1 - Favg (1 - Eavg)) (Kulla & Conty 2017,
    appendix, one Favg cancelled as in Cycles); the article's fast variant uses F0 for Fms."""
    ck = b.math("MULTIPLY", amount, k, label="c (1/E - 1)")
    if variant == "ARTICLE":
        Fms = F_single
    else:
        # Favg above 1 (an over-range colour) would turn the denominator negative
        Favg = b.vmath("MINIMUM", Favg, (1.0, 1.0, 1.0), label="Favg <= 1")
        one_minus_Eavg = b.math("SUBTRACT", 1.0, Eavg, label="1 - Eavg")
        den = b.vmath("MULTIPLY_ADD", Favg, b.math("MULTIPLY", one_minus_Eavg, -1.0),
                      (1.0, 1.0, 1.0), label="1 - Favg (1 - Eavg)")
        Fms = b.vmath("DIVIDE", b.vmath("MULTIPLY", Favg, Eavg), den, label="Fms")
    return b.vmath("MULTIPLY_ADD", Fms, ck, (1.0, 1.0, 1.0), label="compensation factor")


def dielectric_single(b, tint, lobe):
    """(F0 tint, the single-scattering albedo E (F0 tint (1 - s) + s))."""
    F0_tint = b.scale(tint, lobe.F0, label="F0 tint")
    one_minus_s = b.math("SUBTRACT", 1.0, lobe.s, label="1 - s")
    single = b.scale(b.vmath("MULTIPLY_ADD", F0_tint, one_minus_s, lobe.s, label="F0 tint (1 - s) + s"),
                     lobe.E, label="dielectric albedo 1x")
    return F0_tint, single


def dielectric_albedo(b, tint, lobe, amount, variant):
    """Real dielectric Fresnel, tinted at normal incidence as Cycles' Principled does:
    F = mix(F0 tint, 1, s), so the albedo is E (F0 tint (1 - s) + s)."""
    F0_tint, single = dielectric_single(b, tint, lobe)
    factor = compensation(b, F0_tint, dielectric_average(b, lobe, F0_tint), lobe.k, lobe.Eavg, amount, variant)
    return b.vmath("MULTIPLY", single, factor, label="dielectric albedo")


def dielectric_eta(b, sqrt_F0):
    """The IOR of F0, (1 + sqrt F0) / (1 - sqrt F0) (Cycles' ``ior_from_F0``)."""
    return b.math("DIVIDE", b.math("ADD", 1.0, sqrt_F0), b.math("SUBTRACT", 1.0, sqrt_F0), label="eta")


def dielectric_average(b, lobe, F0_tint):
    """Favg of the tinted dielectric Fresnel: mix(F0 tint, 1, s) at the s of the untinted
    Favg, Kulla & Conty's fit (``luts.shading.dielectric_average``), as Cycles."""
    Fss = b.math("DIVIDE", b.math("SUBTRACT", lobe.eta, 1.0),
                 b.math("MULTIPLY_ADD", lobe.eta, DIELECTRIC_AVERAGE_FIT[1], DIELECTRIC_AVERAGE_FIT[0]),
                 label="Favg (fit)")
    s_avg = b.math("DIVIDE", b.math("SUBTRACT", Fss, lobe.F0),
                   b.math("SUBTRACT", 1.0, lobe.F0), label="s of Favg", clamp=True)
    return b.vmath("MULTIPLY_ADD", F0_tint, b.math("SUBTRACT", 1.0, s_avg), s_avg,
                   label="Favg (dielectric)")


def sqrt_color(b, color, label):
    """Per channel (Vector Math has no Power before 4.3)."""
    rgb = b.node("ShaderNodeSeparateXYZ", "", [color]).outputs
    return b.node("ShaderNodeCombineXYZ", label, [b.math("SQRT", rgb[i]) for i in range(3)]).outputs[0]


def mean_channel(b, color, label):
    return b.vmath("DOT_PRODUCT", color, (1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0), label=f"mean {label}")


def max_channel(b, color, label):
    rgb = b.node("ShaderNodeSeparateXYZ", label, [color])
    return b.math("MAXIMUM", b.math("MAXIMUM", rgb.outputs[0], rgb.outputs[1]), rgb.outputs[2],
                  label=f"max {label}")
