"""The albedo of Cycles' microfibre sheen, in closed form.

Cycles (``bsdf_sheen.h``; Zeltner, Burley & Chiang 2022, "Practical Multiple-Scattering Sheen
Using Linearly Transformed Cosines") scales its sheen lobe by a tabulated albedo a(N.V, r) and
layers what lies beneath by 1 - weight tint a. EEVEE has no sheen closure: its Principled puts
weight tint a_fit into the diffuse closure, a_fit a quadratic-over-quadratic in N.V and r
(``openpbr_fuzz``, EEVEE_P and EEVEE_Q below) that is 30% under Cycles' albedo at N.V = 1.
The node does the same with a cubic-over-cubic fitted to Cycles' albedo as Cycles renders it
in a white furnace (``tools/sheen_albedo.py``):

    a(N.V, r) = clamp(P(r, N.V) / Q(r, N.V), 0, 1),  P = sum over i + j <= 3 of p_ij r^i N.V^j
"""

import numpy as np

# {(i, j): coefficient of r^i N.V^j}
EEVEE_P = {(2, 0): 35.6694, (1, 1): -24.4269, (0, 2): -0.1405, (1, 0): 6.1211, (0, 1): 0.28105, (0, 0): -0.1405}
EEVEE_Q = {(2, 0): 58.5299, (1, 1): -85.0941, (0, 2): 9.8955, (1, 0): 1.9250, (0, 1): 74.2268, (0, 0): -0.2246}
DEGREE = 3
MONOMIALS = tuple((i, j) for i in range(DEGREE + 1) for j in range(DEGREE + 1 - i))
# fitted to Cycles 5.3's albedo at 21 x 21 (N.V, roughness), 1024 samples (tests/luts/sheen_cycles.npy):
# max error 0.016 (grazing, roughness <= 0.15), rms 0.0022 (EEVEE's fit: 0.085, 0.018); Q > 0.76
P = {(0, 0): 0.011767, (0, 1): -2.241685, (0, 2): 7.698039, (0, 3): -6.578739, (1, 0): 2.107294,
     (1, 1): -17.935327, (1, 2): 24.606158, (2, 0): 18.692676, (2, 1): -46.560362, (3, 0): 33.206605}
Q = {(0, 0): 1.0, (0, 1): 4.127091, (0, 2): 46.267984, (0, 3): -12.112995, (1, 0): -7.478191,
     (1, 1): -2.036527, (1, 2): -32.719525, (2, 0): 58.960038, (2, 1): -37.739269, (3, 0): 19.366269}


def polynomial(coefficients, NoV, r):
    NoV, r = np.broadcast_arrays(np.asarray(NoV, float), np.asarray(r, float))
    return sum(c * r ** i * NoV ** j for (i, j), c in coefficients.items())


def albedo(NoV, r, p=None, q=None):
    """a(N.V, r) from ``p`` / ``q`` (the shipped fit by default)."""
    p, q = P if p is None else p, Q if q is None else q
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.clip(np.nan_to_num(polynomial(p, NoV, r) / polynomial(q, NoV, r)), 0.0, 1.0)
