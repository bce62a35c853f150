"""The "Compensated PBR" shader node group.

Two outputs, one per engine (the converter wires them to Material Outputs targeted at
EEVEE and at Cycles):

* ``BSDF`` (EEVEE): a GGX Glossy and a Diffuse closure whose colours carry the whole
  energy-compensated albedo. EEVEE multiplies a glossy closure by its own split-sum albedo
  E_eevee (separable Smith masking, not the height-correlated one Cycles integrates), so
  the glossy colour is ``target / E_eevee``: what EEVEE applies cancels and the pixel is
  what Cycles' Multiscatter GGX computes. ``target`` is, per lobe,
  single-scattering albedo x (1 + Fms (1/E - 1)) (Kulla & Conty 2017, as Cycles'
  ``microfacet_ggx_preserve_energy``), with Fms = Favg Eavg / (1 - Favg (1 - Eavg)).
* ``Cycles BSDF``: Cycles' own Principled BSDF, Multiscatter GGX, on the same inputs.

``Compensation`` blends from plain single scattering (0) to full compensation (1).
"""

from .. import luts
from ..luts.shading import E_MIN, F0_MAX
from . import compat
from .layout import TreeBuilder

GROUP_NAME = "Compensated PBR"
GROUP_VERSION = 2  # 2: an unconnected Coat Normal falls back to the geometry's normal
IOR_MIN = 1e-4

VARIANTS = {
    "KULLA_CONTY": "Kulla-Conty multi-bounce Fresnel (matches Cycles)",
    "ARTICLE": "Fast: 1 + F0 (1/E - 1), over-brightens coloured metals",
}

# (name, socket type, subtype, hide value) in Principled BSDF order; defaults are read
# from a Principled node of the running Blender, so they always match it.
PRINCIPLED_INPUTS = (
    ("Base Color", "NodeSocketColor", None, False),
    ("Metallic", "NodeSocketFloat", "FACTOR", False),
    ("Roughness", "NodeSocketFloat", "FACTOR", False),
    ("IOR", "NodeSocketFloat", None, False),
    ("Alpha", "NodeSocketFloat", "FACTOR", False),
    ("Normal", "NodeSocketVector", None, True),
    ("Specular IOR Level", "NodeSocketFloat", "FACTOR", False),
    ("Specular Tint", "NodeSocketColor", None, False),
    ("Coat Weight", "NodeSocketFloat", "FACTOR", False),
    ("Coat Roughness", "NodeSocketFloat", "FACTOR", False),
    ("Coat IOR", "NodeSocketFloat", None, False),
    ("Coat Tint", "NodeSocketColor", None, False),
    ("Coat Normal", "NodeSocketVector", None, True),
    ("Emission Color", "NodeSocketColor", None, False),
    ("Emission Strength", "NodeSocketFloat", None, False),
)
INPUT_NAMES = tuple(name for name, *_ in PRINCIPLED_INPUTS)


def group_name(variant):
    return GROUP_NAME if variant == "KULLA_CONTY" else f"{GROUP_NAME} (Fast)"


def build(tree, image, table, variant="KULLA_CONTY"):
    """Fill ``tree`` (emptied first) with the group's nodes, sampling ``image``. An
    interface that is already right is kept, so that links into existing group nodes stay."""
    tree.nodes.clear()
    if _interface_spec(tree) != _wanted_spec():
        tree.interface.clear()
        _interface(tree)
    b = TreeBuilder(tree)
    b.frame("Inputs")
    inp = b.node("NodeGroupInput", "Inputs").outputs
    shared = _shared_inputs(b, inp, table)
    b.frame("Base layer: table lookups")
    base = _lobe(b, image, table, shared.NoV, shared.roughness, shared.ior, shared.specular_level)
    b.frame("Base layer: compensated metal and dielectric albedo")
    metal = _metal_albedo(b, shared.base_color, base, shared.compensation, variant)
    dielectric = _dielectric_albedo(b, shared.specular_tint, base, shared.compensation, variant)
    b.frame("Coat: table lookups")
    coat = _lobe(b, image, table, shared.coat_NoV, shared.coat_roughness, shared.coat_ior, 0.5)
    b.frame("Coat: albedo and what it lets through")
    coat_albedo = _dielectric_albedo(b, (1.0, 1.0, 1.0), coat, shared.compensation, variant)
    under_coat = _coat_transmittance(b, shared, coat_albedo)
    b.frame("EEVEE closures (colour = target albedo / what EEVEE applies)")
    eevee = _eevee_closures(b, shared, base, coat, metal, dielectric, coat_albedo, under_coat)
    b.frame("Cycles: its own Principled BSDF, Multiscatter GGX")
    cycles = _cycles_principled(b, inp, shared)
    b.frame("Outputs")
    out = b.node("NodeGroupOutput", "Outputs")
    b.links.new(eevee, out.inputs["BSDF"])
    b.links.new(cycles, out.inputs["Cycles BSDF"])
    b.arrange()
    tree["cpbr_version"] = GROUP_VERSION
    tree["cpbr_variant"] = variant
    tree["cpbr_table_format"] = luts.FORMAT_VERSION


def _wanted_spec():
    inputs = [(name, socket_type) for name, socket_type, _, _ in PRINCIPLED_INPUTS]
    inputs.append(("Compensation", "NodeSocketFloat"))
    return inputs, [("BSDF", "NodeSocketShader"), ("Cycles BSDF", "NodeSocketShader")]


def _interface_spec(tree):
    """(inputs, outputs) as (name, socket type) lists, each in interface order."""
    sockets = [item for item in tree.interface.items_tree if item.item_type == "SOCKET"]
    return tuple([(item.name, item.socket_type) for item in sockets if item.in_out == side]
                 for side in ("INPUT", "OUTPUT"))


def _interface(tree):
    probe = tree.nodes.new("ShaderNodeBsdfPrincipled")
    for name, socket_type, subtype, hide_value in PRINCIPLED_INPUTS:
        socket = compat.new_socket(tree, name, "INPUT", socket_type, subtype)
        source = probe.inputs[name]
        socket.hide_value = hide_value
        if not hide_value:
            socket.default_value = source.default_value
            rna = source.bl_rna.properties["default_value"]
            if socket_type == "NodeSocketFloat":
                socket.min_value, socket.max_value = rna.soft_min, rna.soft_max
    tree.nodes.remove(probe)
    compensation = compat.new_socket(tree, "Compensation", "INPUT", "NodeSocketFloat", "FACTOR")
    compensation.default_value, compensation.min_value, compensation.max_value = 1.0, 0.0, 1.0
    compensation.description = "0: plain single-scattering GGX, 1: full energy compensation"
    compat.new_socket(tree, "BSDF", "OUTPUT", "NodeSocketShader")
    compat.new_socket(tree, "Cycles BSDF", "OUTPUT", "NodeSocketShader")


class _Shared:
    """Sanitized inputs: clamped to the ranges where the maths holds, normals resolved."""


def _shared_inputs(b, inp, table):
    s = _Shared()
    geometry = b.node("ShaderNodeNewGeometry", "Geometry")
    s.N = _normal_or(b, inp["Normal"], geometry.outputs["Normal"], "Normal")
    # an unconnected Coat Normal is the surface's own normal, not the Normal input: Cycles'
    # Principled falls back to sd->N (svm_closure.h), EEVEE's to world_normals_get
    s.coat_N = _normal_or(b, inp["Coat Normal"], geometry.outputs["Normal"], "Coat Normal")
    s.incoming = geometry.outputs["Incoming"]
    s.NoV = b.vmath("DOT_PRODUCT", s.N, s.incoming, label="N.V")
    s.coat_NoV = b.vmath("DOT_PRODUCT", s.coat_N, s.incoming, label="N.V (coat)")
    s.roughness = _clamped(b, inp["Roughness"], "roughness in [0, 1]")
    s.coat_roughness = _clamped(b, inp["Coat Roughness"], "coat roughness in [0, 1]")
    s.metallic = _clamped(b, inp["Metallic"], "metallic in [0, 1]")
    s.coat_weight = _clamped(b, inp["Coat Weight"], "coat in [0, 1]")
    s.compensation = _clamped(b, inp["Compensation"], "compensation in [0, 1]")
    s.alpha = _clamped(b, inp["Alpha"], "alpha in [0, 1]")
    s.base_color = b.vmath("MAXIMUM", inp["Base Color"], (0.0, 0.0, 0.0), label="base colour >= 0")
    s.specular_tint = b.vmath("MAXIMUM", inp["Specular Tint"], (0.0, 0.0, 0.0), label="tint >= 0")
    s.specular_level = b.math("MAXIMUM", inp["Specular IOR Level"], 0.0, label="level >= 0")
    s.ior = b.math("MAXIMUM", inp["IOR"], IOR_MIN, label="IOR > 0")
    s.coat_ior = b.math("MAXIMUM", inp["Coat IOR"], 1.0, label="coat IOR >= 1")
    s.coat_tint = b.vmath("MAXIMUM", inp["Coat Tint"], (0.0, 0.0, 0.0), label="coat tint >= 0")
    s.emission = b.scale(inp["Emission Color"], inp["Emission Strength"], label="emission")
    s.inputs = inp
    return s


def _clamped(b, socket, label):
    """``socket`` limited to [0, 1] (a Math node's clamp)."""
    return b.math("ADD", socket, 0.0, clamp=True, label=label)


def _normal_or(b, normal, fallback, label):
    """An unconnected vector input reads (0, 0, 0): use ``fallback`` then, as Principled does."""
    length = b.vmath("LENGTH", normal, label=f"{label} connected?")
    unset = b.math("LESS_THAN", length, 0.5, label=f"{label} unset")
    return b.mix("VECTOR", unset, normal, fallback, label=label)


class _Lobe:
    """Table values of one GGX lobe at its (N.V, roughness): A, B, E = A + B, E_eevee,
    Eavg, the dielectric F0 and the table's s for it, and k = 1/E - 1."""


def _lobe(b, image, table, NoV, roughness, ior, specular_level):
    lobe = _Lobe()
    W, R, Z = table.width, table.rows, table.z_slices
    x_min = luts.NOV_MIN ** 0.5
    # texel coordinates: column x (W - 1) with x = (sqrt(NoV) - x_min) / (1 - x_min),
    # row block R + y (R - 1) with y = sqrt(roughness)
    NoV = b.math("MAXIMUM", NoV, luts.NOV_MIN, clamp=True, label="N.V floored")
    column = b.math("MULTIPLY_ADD", b.math("SQRT", NoV, label="sqrt N.V"),
                    (W - 1) / (1 - x_min), -x_min * (W - 1) / (1 - x_min), label="column")
    row = b.math("MULTIPLY", b.math("SQRT", roughness, label="sqrt roughness"), R - 1, label="row")
    moments, lobe.Eavg = _bilinear(b, image, table, column, row, "block 0: A, B, E_eevee | Eavg")
    split = b.node("ShaderNodeSeparateColor", "A, B, E_eevee", [moments])
    lobe.A, lobe.B, lobe.E_eevee = split.outputs
    E = b.math("ADD", lobe.A, lobe.B, label="E = A + B")
    lobe.E = b.math("MAXIMUM", E, E_MIN, label="E floored")
    lobe.E_eevee_floored = b.math("MAXIMUM", lobe.E_eevee, E_MIN, label="E_eevee floored")
    lobe.k = b.math("SUBTRACT", b.math("DIVIDE", 1.0, lobe.E, label="1/E"), 1.0, label="1/E - 1")
    # Dielectric: F0 = ((ior - 1) / (ior + 1))^2 * 2 level (Cycles' Specular IOR Level),
    # z = F0^(1/4) indexes the slices; block 1 + k holds s at slices k and k + 1.
    q = b.math("DIVIDE", b.math("SUBTRACT", ior, 1.0), b.math("ADD", ior, 1.0), label="(n-1)/(n+1)")
    F0 = b.math("MULTIPLY", b.math("MULTIPLY", q, q), b.math("MULTIPLY", specular_level, 2.0),
                label="F0 (dielectric)")
    lobe.F0 = b.math("MINIMUM", F0, F0_MAX, label="F0 <= 0.99")
    zk = b.math("MULTIPLY", b.math("POWER", lobe.F0, 0.25, label="z"), Z - 1, label="slice")
    k = b.math("MINIMUM", b.math("FLOOR", zk), Z - 2, label="slice k")
    t = b.math("SUBTRACT", zk, k, label="between k and k+1")
    block_row = b.math("MULTIPLY_ADD", k, R, row, label="row in block 1 + k")
    block_row = b.math("ADD", block_row, R, label="row (block 1 + k)")
    slices, _ = _bilinear(b, image, table, column, block_row, "block 1 + k: s(k), s(k+1)")
    pair = b.node("ShaderNodeSeparateColor", "s(k), s(k+1)", [slices])
    lobe.s = b.mix("FLOAT", t, pair.outputs[0], pair.outputs[1], label="s")
    lobe.z2 = b.math("SQRT", lobe.F0, label="sqrt F0")
    return lobe


def _bilinear(b, image, table, column, row, label):
    """Bilinear interpolation between the four texels around (column, row), from four
    Closest lookups: GPU filtering of the image would add mipmaps, which at silhouettes
    blend rows of different blocks. Returns (colour, alpha)."""
    W, H = table.width, table.height
    i0 = b.math("FLOOR", column, label="i")
    j0 = b.math("FLOOR", row, label="j")
    tx = b.math("SUBTRACT", column, i0, label="tx")
    ty = b.math("SUBTRACT", row, j0, label="ty")
    u = [b.math("MULTIPLY_ADD", i0, 1.0 / W, (0.5 + d) / W, label=f"u{d}") for d in (0, 1)]
    v = [b.math("MULTIPLY_ADD", j0, 1.0 / H, (0.5 + d) / H, label=f"v{d}") for d in (0, 1)]
    texels = {}
    for dj in (0, 1):
        for di in (0, 1):
            uv = b.node("ShaderNodeCombineXYZ", f"texel ({di}, {dj})", [u[di], v[dj], 0.0])
            texels[di, dj] = b.node("ShaderNodeTexImage", f"{label} ({di}, {dj})", [uv.outputs[0]],
                                    image=image, interpolation="Closest", extension="EXTEND")
    rows = [b.mix("RGBA", tx, texels[0, dj].outputs["Color"], texels[1, dj].outputs["Color"],
                  label=f"row {dj}") for dj in (0, 1)]
    color = b.mix("RGBA", ty, rows[0], rows[1], label=label)
    alpha = b.mix("FLOAT", ty, texels[0, 0].outputs["Alpha"], texels[0, 1].outputs["Alpha"],
                  label=f"{label} alpha")
    return color, alpha


def _compensation(b, F_single, Favg, lobe, compensation, variant):
    """1 + c Fms (1/E - 1), Fms = Favg Eavg / (1 - Favg (1 - Eavg)) (Kulla & Conty 2017,
    appendix, one Favg cancelled as in Cycles); the article's fast variant uses F0 for Fms."""
    ck = b.math("MULTIPLY", compensation, lobe.k, label="c (1/E - 1)")
    if variant == "ARTICLE":
        Fms = F_single
    else:
        # Favg above 1 (an over-range colour) would turn the denominator negative
        Favg = b.vmath("MINIMUM", Favg, (1.0, 1.0, 1.0), label="Favg <= 1")
        one_minus_Eavg = b.math("SUBTRACT", 1.0, lobe.Eavg, label="1 - Eavg")
        den = b.vmath("MULTIPLY_ADD", Favg, b.math("MULTIPLY", one_minus_Eavg, -1.0),
                      (1.0, 1.0, 1.0), label="1 - Favg (1 - Eavg)")
        Fms = b.vmath("DIVIDE", b.vmath("MULTIPLY", Favg, lobe.Eavg), den, label="Fms")
    return b.vmath("MULTIPLY_ADD", Fms, ck, (1.0, 1.0, 1.0), label="compensation factor")


def _metal_albedo(b, base_color, lobe, compensation, variant):
    """Schlick metal, F0 = base colour, F90 = 1: albedo F0 A + B, Favg = F0 + (1 - F0)/21."""
    single = b.vmath("MULTIPLY_ADD", base_color, lobe.A, lobe.B, label="F0 A + B")
    Favg = b.vmath("MULTIPLY_ADD", base_color, 20.0 / 21.0, 1.0 / 21.0, label="Favg (metal)")
    factor = _compensation(b, base_color, Favg, lobe, compensation, variant)
    return b.vmath("MULTIPLY", single, factor, label="metal albedo")


def _dielectric_albedo(b, tint, lobe, compensation, variant):
    """Real dielectric Fresnel, tinted at normal incidence as Cycles' Principled does:
    F = mix(F0 tint, 1, s), so the albedo is E (F0 tint (1 - s) + s).
    Favg from Kulla & Conty's fit (eta - 1) / (4.08567 + 1.00071 eta), as Cycles."""
    F0_tint = b.scale(tint, lobe.F0, label="F0 tint")
    one_minus_s = b.math("SUBTRACT", 1.0, lobe.s, label="1 - s")
    single = b.scale(b.vmath("MULTIPLY_ADD", F0_tint, one_minus_s, lobe.s, label="F0 tint (1 - s) + s"),
                     lobe.E, label="dielectric albedo 1x")
    eta = b.math("DIVIDE", b.math("ADD", 1.0, lobe.z2), b.math("SUBTRACT", 1.0, lobe.z2),
                 label="eta")
    Fss = b.math("DIVIDE", b.math("SUBTRACT", eta, 1.0),
                 b.math("MULTIPLY_ADD", eta, 1.00071, 4.08567), label="Favg (fit)")
    s_avg = b.math("DIVIDE", b.math("SUBTRACT", Fss, lobe.F0),
                   b.math("SUBTRACT", 1.0, lobe.F0), label="s of Favg", clamp=True)
    Favg = b.vmath("MULTIPLY_ADD", F0_tint, b.math("SUBTRACT", 1.0, s_avg), s_avg,
                   label="Favg (dielectric)")
    factor = _compensation(b, F0_tint, Favg, lobe, compensation, variant)
    return b.vmath("MULTIPLY", single, factor, label="dielectric albedo")


def _max_channel(b, color, label):
    rgb = b.node("ShaderNodeSeparateXYZ", label, [color])
    return b.math("MAXIMUM", b.math("MAXIMUM", rgb.outputs[0], rgb.outputs[1]), rgb.outputs[2],
                  label=f"max {label}")


def _coat_transmittance(b, s, coat_albedo):
    """What reaches the layers under the coat: (1 - w max(coat albedo)), as Cycles'
    closure_layering_weight, times mix(1, tint^(1/cos_t), w), the tint's absorption
    along the refracted path."""
    reflected = b.math("MULTIPLY", s.coat_weight, _max_channel(b, coat_albedo, "coat albedo"))
    kept = b.math("SUBTRACT", 1.0, reflected, clamp=True, label="1 - coat reflection")
    NoV2 = b.math("MULTIPLY", s.coat_NoV, s.coat_NoV)
    inv_ior2 = b.math("DIVIDE", 1.0, b.math("MULTIPLY", s.coat_ior, s.coat_ior))
    cos_t = b.math("SQRT", b.math("SUBTRACT", 1.0, b.math("MULTIPLY", inv_ior2,
                                                          b.math("SUBTRACT", 1.0, NoV2))),
                   label="cos refracted")
    depth = b.math("DIVIDE", 1.0, b.math("MAXIMUM", cos_t, 1e-3), label="optical depth")
    absorbed = b.node("ShaderNodeGamma", "tint ^ depth", [s.coat_tint, depth]).outputs[0]
    tint = b.mix("RGBA", s.coat_weight, (1.0, 1.0, 1.0, 1.0), absorbed, label="coat absorption")
    return b.scale(tint, kept, "under the coat")


def _eevee_closures(b, s, base, coat, metal, dielectric, coat_albedo, under_coat):
    specular = b.mix("VECTOR", s.metallic, dielectric, metal, label="specular albedo")
    diffuse_kept = b.math("SUBTRACT", 1.0, _max_channel(b, dielectric, "dielectric albedo"),
                          clamp=True, label="1 - specular")
    diffuse = b.scale(s.base_color, b.math("MULTIPLY", diffuse_kept,
                                             b.math("SUBTRACT", 1.0, s.metallic)), "diffuse albedo")
    glossy_color = b.vmath("MULTIPLY", b.vmath("DIVIDE", specular, base.E_eevee_floored,
                                               label="/ E_eevee"), under_coat, label="glossy colour")
    diffuse_color = b.vmath("MULTIPLY", diffuse, under_coat, label="diffuse colour")
    coat_color = b.scale(b.vmath("DIVIDE", coat_albedo, coat.E_eevee_floored, label="/ E_eevee"),
                        s.coat_weight, "coat colour")
    emission_color = b.vmath("MULTIPLY", s.emission, under_coat, label="emission colour")
    glossy = b.node("ShaderNodeBsdfGlossy", "Specular (metal + dielectric)",
                    {"Color": glossy_color, "Roughness": s.roughness, "Normal": s.N},
                    distribution="GGX")
    diffuse_bsdf = b.node("ShaderNodeBsdfDiffuse", "Diffuse",
                          {"Color": diffuse_color, "Normal": s.N})
    coat_bsdf = b.node("ShaderNodeBsdfGlossy", "Coat",
                       {"Color": coat_color, "Roughness": s.coat_roughness, "Normal": s.coat_N},
                       distribution="GGX")
    emission = b.node("ShaderNodeEmission", "Emission", {"Color": emission_color, "Strength": 1.0})
    total = glossy.outputs[0]
    for shader in (diffuse_bsdf, coat_bsdf, emission):
        total = b.node("ShaderNodeAddShader", "", [total, shader.outputs[0]]).outputs[0]
    transparent = b.node("ShaderNodeBsdfTransparent", "Transparent")
    return b.node("ShaderNodeMixShader", "Alpha",
                  [s.alpha, transparent.outputs[0], total]).outputs[0]


def _cycles_principled(b, inp, s):
    resolved = {"Normal": s.N, "Coat Normal": s.coat_N}

    def principled(distribution, label):
        node = b.node("ShaderNodeBsdfPrincipled", label, distribution=distribution)
        for name in INPUT_NAMES:
            b.links.new(resolved.get(name, inp[name]), node.inputs[name])
        return node.outputs[0]

    single = principled("GGX", "Principled, GGX (no compensation)")
    multi = principled("MULTI_GGX", "Principled, Multiscatter GGX")
    return b.node("ShaderNodeMixShader", "Compensation", [s.compensation, single, multi]).outputs[0]
