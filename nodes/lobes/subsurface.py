"""Subsurface, under the dielectric's specular with the diffuse, as EEVEE's Principled renders
it: of what the specular lets through, the subsurface weight goes to EEVEE's subsurface closure
(base colour clamped to 1, radius x scale, the Principled's method) and the rest to the diffuse.
Both come from one Principled BSDF holding only them (Specular IOR Level 0, so no reflection),
its base colour carrying what reaches it: EEVEE 4.2 renders a subsurface closure beside a
separate diffuse closure 1% off its Principled's (measured), later versions the same.

EEVEE's closure reflects its colour A; Cycles' random walks reflect their albedo on the object
(``luts/subsurface.object_ratio``: k A on a half-space, more where light gets through the
object). The half-space's share, k A, scales the colour both closures share by 1 + weight (k -
1): their sum is Cycles' half-space, the split between them EEVEE's Principled's. The rest, the
light that crossed the object, leaves it lit from the far side, which EEVEE's screen-space
scattering does not carry: it is drawn as a diffuse closure facing away (normal -N), lit by the
world behind the surface (in a uniform world the same light; under an HDRI what the far side
sees). The object's size is half its smallest dimension (an Attribute node reading the object's
``dimensions``: EEVEE gives a shader no thickness). Burley and the legacy walk keep EEVEE's A,
and so does Random Walk before Blender 5.2, whose Cycles walks otherwise
(``compat.CYCLES_RANDOM_WALK_AS_FITTED``)."""

from ...luts import subsurface as walk
from .. import compat
from . import subsurface_method_of

# the walks whose albedo luts/subsurface.py holds for this Blender's Cycles
FITTED = ("RANDOM_WALK_SKIN",) + (("RANDOM_WALK",) if compat.CYCLES_RANDOM_WALK_AS_FITTED else ())


def diffuse_and_subsurface(b, s, albedo):
    """The diffuse and subsurface closures beneath the dielectric, of colour ``albedo`` (what
    of the base colour reaches them)."""
    method = subsurface_method_of(s.lobes)
    crossed = None
    if method in FITTED:
        b.frame("Subsurface: Cycles' random walk's albedo (luts/subsurface.py)")
        ratio, k = _object_ratio(b, s, method)
        half_space = b.vmath("MINIMUM", k, ratio, label="the half-space's ratio")
        crossed = b.vmath("MULTIPLY", b.vmath("SUBTRACT", ratio, half_space),
                          b.scale(albedo, s.subsurface_weight), label="colour that crossed the object")
        share = b.mix("VECTOR", s.subsurface_weight, (1.0, 1.0, 1.0), half_space, label="1 + weight (k - 1)")
        albedo = b.vmath("MULTIPLY", albedo, share, label="colour, the half-space's albedo")
    b.frame("Diffuse and subsurface: EEVEE's Principled, its share")
    inputs = {"Base Color": albedo, "Subsurface Weight": s.subsurface_weight, "Subsurface Radius": s.subsurface_radius,
              "Subsurface Scale": 1.0, "Specular IOR Level": 0.0, "Normal": s.N}
    principled = b.node("ShaderNodeBsdfPrincipled", "Diffuse and subsurface (EEVEE's Principled)", inputs,
                        subsurface_method=method)
    if crossed is None:
        return principled.outputs[0]
    b.frame("Light through the object: a diffuse facing away, lit from the far side")
    away = b.node("ShaderNodeBsdfDiffuse", "Through the object (normal -N)",
                  {"Color": crossed, "Normal": b.scale(s.N, -1.0, label="-N")})
    return b.node("ShaderNodeAddShader", "subsurface + through", [principled.outputs[0], away.outputs[0]]).outputs[0]


def _object_ratio(b, s, method):
    """(tail min(k T, 1 / A) + (1 - tail) / A, k) per channel: the walk's albedo on this object
    over its base colour A, and the half-space's."""
    A = s.clamped_base_color
    rho = _rho(b, s, method)
    k = _half_space_ratio(b, s, method, A)
    kT = b.vmath("MULTIPLY", k, _through(b, method, A, rho), label="k T")
    inverse = b.vmath("DIVIDE", (1.0, 1.0, 1.0), A, label="1 / A")
    held = b.vmath("SUBTRACT", b.vmath("MINIMUM", kT, inverse, label="min(k T, 1 / A)"), inverse)
    return b.vmath("MULTIPLY_ADD", _absorbed_tail(b, method, A, rho), held, inverse, label="walk albedo / A"), k


def _half_space_ratio(b, s, method, A):
    """k = sum_i A^i c_i(alpha, g, z): each c_i a sum over the fit's monomials, then Horner's
    rule in A."""
    used = {i for exponents in walk.MONOMIALS[method] for i, e in enumerate(exponents) if e}
    alpha = b.math("MULTIPLY", s.roughness, s.roughness, label="alpha") if 0 in used else None
    # the walk's interface is the dielectric's, Specular IOR Level included: z = F0^(1/4)
    z = b.math("MINIMUM", b.math("MAXIMUM", s.dielectric_lobe.z, walk.Z_RANGE[0]), walk.Z_RANGE[1],
               label="z in the fit's range") if 2 in used else None
    variables, powers = (alpha, s.subsurface_anisotropy, z), {}  # the skin walk's k reads g alone

    def monomial(exponents):  # alpha^j g^m z^l, each product built once
        if exponents not in powers:
            last = max(i for i, e in enumerate(exponents) if e)
            lowered = tuple(e - (i == last) for i, e in enumerate(exponents))
            powers[exponents] = variables[last] if not any(lowered) else b.math(
                "MULTIPLY", monomial(lowered), variables[last], label="alpha^%d g^%d z^%d" % exponents)
        return powers[exponents]

    k = None
    for i, row in reversed(list(enumerate(walk.COEFFICIENTS[method]))):
        c = None
        for exponents, value in zip(walk.MONOMIALS[method], row):
            c = value if c is None and not any(exponents) else b.math(
                "MULTIPLY_ADD", monomial(exponents), value, c if c is not None else 0.0)
        c.node.label = f"c{i}"
        k = c if k is None else b.vmath("MULTIPLY_ADD", k, A, c, label=f"k to A^{i}")
    k.node.label = "k (half-space)"
    return k


def _rho(b, s, method):
    """rho = radius / (half the object's smallest dimension) x s(g); 0 (a half-space) where the
    object has no size."""
    size = b.node("ShaderNodeSeparateXYZ", "object dimensions", [
        b.node("ShaderNodeAttribute", "Object dimensions", attribute_type="OBJECT",
               attribute_name="dimensions").outputs["Vector"]]).outputs
    half = b.math("MULTIPLY", b.math("MINIMUM", b.math("MINIMUM", size[0], size[1]), size[2]), 0.5,
                  label="R = smallest dimension / 2")
    rho = b.vmath("DIVIDE", s.subsurface_radius, half, label="radius / R")
    return b.scale(rho, _stretch(b, s, method), label="rho, stretched by g")


def _through(b, method, A, rho):
    """T = max(1 + rho (t_1(A) + rho (t_2(A) + rho t_3(A))), 1), rho held at RHO_MAX."""
    rho = b.vmath("MINIMUM", rho, (walk.RHO_MAX,) * 3, label="rho <= RHO_MAX")
    T = None
    for i, row in reversed(list(enumerate(walk.THROUGH[method], start=1))):
        t = _in_A(b, row, A, f"t{i}(A)")
        T = t if T is None else b.vmath("MULTIPLY_ADD", T, rho, t)
    T = b.vmath("MULTIPLY_ADD", T, rho, (1.0, 1.0, 1.0), label="1 + rho (...)")
    return b.vmath("MAXIMUM", T, (1.0, 1.0, 1.0), label="T")


def _absorbed_tail(b, method, A, rho):
    """(1 + x(RHO_MAX, A)) / (1 + x(rho, A)), x = rho max(u_0(A) + w u_1(A), 0), w = rho / (1 +
    rho), rho from RHO_MAX on (``luts/subsurface.absorbed_tail``)."""
    u0, u1 = walk.TAIL[method]
    rho = b.vmath("MAXIMUM", rho, (walk.RHO_MAX,) * 3, label="rho >= RHO_MAX")
    w = b.vmath("DIVIDE", rho, b.vmath("ADD", rho, (1.0, 1.0, 1.0)), label="w = rho / (1 + rho)")
    P = b.vmath("MULTIPLY_ADD", _in_A(b, u1, A, "u1(A)"), w, _in_A(b, u0, A, "u0(A)"))
    one_plus_x = b.vmath("MULTIPLY_ADD", rho, b.vmath("MAXIMUM", P, (0.0, 0.0, 0.0)), (1.0, 1.0, 1.0),
                         label="1 + x")
    w_end = walk.RHO_MAX / (1.0 + walk.RHO_MAX)
    P_end = _in_A(b, [a + w_end * c for a, c in zip(u0, u1)], A, "u0(A) + w u1(A) at RHO_MAX")
    one_plus_x_end = b.vmath("MULTIPLY_ADD", b.vmath("MAXIMUM", P_end, (0.0, 0.0, 0.0)), (walk.RHO_MAX,) * 3,
                             (1.0, 1.0, 1.0), label="1 + x at RHO_MAX")
    return b.vmath("DIVIDE", one_plus_x_end, one_plus_x, label="absorbed tail")


def _in_A(b, coefficients, A, label):
    """sum_j c_j A^j per channel, by Horner's rule."""
    p = None
    for value in reversed(coefficients):
        p = (value,) * 3 if p is None else b.vmath("MULTIPLY_ADD", p, A, (value,) * 3)
    p.node.label = label
    return p


def _stretch(b, s, method):
    """s(g) (``luts/subsurface.stretch``)."""
    g = s.subsurface_anisotropy
    if method == "RANDOM_WALK":
        return b.math("DIVIDE", 1.0, b.math("MULTIPLY_ADD", g, -walk.STRETCH[method][0], 1.0), label="s(g)")
    first, second = walk.STRETCH[method]
    return b.math("MULTIPLY_ADD", g, b.math("MULTIPLY_ADD", g, second, first), 1.0, label="s(g)")
