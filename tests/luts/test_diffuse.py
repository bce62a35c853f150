"""Cycles' rough diffuse (luts/diffuse.py): Fujii's Oren-Nayar with EON's multiple scattering."""

import numpy as np

from luts import diffuse

# Cycles 5.3.0's furnace (512 samples, grey spheres, Specular IOR Level 0) read at the readout's
# bands (N.V 0.985 and 0.6) over rho: {(roughness, rho): (centre, ring)}
CYCLES_5_3 = {(0.5, 0.8): (0.9727, 0.9806), (0.5, 0.5): (0.9341, 0.9530), (0.5, 0.2): (0.8976, 0.9269),
              (1.0, 0.8): (0.9485, 0.9631), (1.0, 0.5): (0.8783, 0.9131), (1.0, 0.2): (0.8154, 0.8683)}


def _integrated_G(NoV, nodes=256):
    """G(mu) = integral (s / t) N.L dL, s = L.V - N.L N.V, t = max(N.L, N.V) where s > 0 (else
    1), by Gauss-Legendre in N.L and the azimuth."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    mu_i, w_mu = 0.5 * (x + 1.0), 0.5 * w
    phi, w_phi = np.pi * 0.5 * (x + 1.0), np.pi * 0.5 * w  # [0, pi], the other half by symmetry
    mu_o = np.asarray(NoV)[:, None, None]
    s = np.sqrt(1 - mu_i[None, :, None] ** 2) * np.sqrt(1 - mu_o ** 2) * np.cos(phi[None, None, :])
    t = np.where(s > 0, np.maximum(mu_i[None, :, None], mu_o), 1.0)
    return 2.0 * np.sum(s / t * mu_i[None, :, None] * w_mu[None, :, None] * w_phi[None, None, :], axis=(1, 2))


def test_the_closed_form_G_is_the_integral():
    NoV = np.array([0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99])
    assert np.allclose(diffuse.G(NoV), _integrated_G(NoV), atol=2e-4)
    assert diffuse.G(1.0) == 0.0 and np.isclose(diffuse.G(0.0), np.pi / 2 - 2 / 3, atol=1e-5)


def test_a_white_rough_diffuse_keeps_its_energy_and_a_colour_loses_some():
    NoV = np.linspace(0.0, 1.0, 21)
    for sigma in (0.0, 0.5, 1.0):
        assert np.allclose(diffuse.albedo_factor(NoV, sigma, 1.0), 1.0)
    assert np.allclose(diffuse.albedo_factor(NoV, 0.0, 0.3), 1.0)  # Lambert
    grey = diffuse.albedo_factor(NoV, 1.0, 0.2)  # at grazing the single lobe reflects all (E_FON(0) = 1)
    assert grey.min() >= 0.8 and grey[NoV >= 0.5].max() < 0.95 and np.isclose(grey[0], 1.0)


def test_the_albedo_is_cycles_furnace():
    """Within 1e-3 of what Cycles 5.3 renders (its noise at 512 samples is about 3e-4)."""
    for (sigma, rho), measured in CYCLES_5_3.items():
        assert np.allclose(diffuse.albedo_factor(np.array([0.985, 0.6]), sigma, rho), measured, atol=1e-3), (sigma, rho)
