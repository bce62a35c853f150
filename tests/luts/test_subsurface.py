"""The closed form of Cycles' random-walk subsurface albedo (luts/subsurface.py) against Cycles'
furnace, and its behaviour over every input it can be given."""

import os

import numpy as np
import pytest

from luts import subsurface

CYCLES = np.load(os.path.join(os.path.dirname(__file__), "subsurface_cycles_5.3.npy"))  # ./dev fixtures subsurface


def measured(method):
    rows = CYCLES[(CYCLES[:, 0] == subsurface.METHODS.index(method)) & (CYCLES[:, 1] >= 0.05)]
    k = subsurface.ratio(rows[:, 1], rows[:, 2], rows[:, 3], rows[:, 5], method)
    return rows, np.abs(k - rows[:, 6])


def test_the_random_walk_albedo_lands_on_cycles_half_space():
    """Within 2.4% of Cycles' k over roughness 0-1, IOR 1-2.2, anisotropy 0-0.9 (1.6% for base
    colours from 0.2), where EEVEE's closure (k = 1) is up to 50% off."""
    rows, error = measured("RANDOM_WALK")
    assert error.max() <= 0.024 and error[rows[:, 1] >= 0.2].max() <= 0.016
    assert np.abs(1.0 - rows[:, 6]).max() >= 0.45


def test_the_skin_walk_albedo_lands_on_cycles_half_space_but_at_high_anisotropy():
    rows, error = measured("RANDOM_WALK_SKIN")
    assert error[rows[:, 5] == 0.0].max() <= 0.009
    assert error[rows[:, 5] == 0.45].max() <= 0.034 and error.max() <= 0.09


def test_the_albedo_ratio_stays_an_albedo_ratio_for_any_input():
    A, r, ior, g = (v.ravel() for v in np.meshgrid(np.linspace(0, 1, 41), np.linspace(0, 1, 11),
                                                   [0.5, 1.0, 1.3, 1.75, 2.2, 3.8, 10.0], np.linspace(0, 1, 11)))
    for method in subsurface.METHODS:
        k = subsurface.ratio(A, r, ior, g, method)
        assert np.isfinite(k).all() and k.min() >= 0.2 and k.max() <= 1.4  # 0.25: black, g 0.9


# ./dev fixtures subsurface-through
THROUGH = np.load(os.path.join(os.path.dirname(__file__), "subsurface_through_cycles_5.3.npy"))
SPHERE = 1.8  # the furnace sphere's dimensions


def through_errors(method, anisotropy, radii=(0.005, 0.1)):
    """|model / Cycles - 1| and |A / Cycles - 1| (EEVEE's closure) of the walk's albedo on the
    furnace sphere, radius x scale within ``radii`` (0.005-0.1: Subsurface Radius 0.1-2 at the
    default Scale), base colours 0.2-1."""
    rows = THROUGH[(THROUGH[:, 0] == subsurface.METHODS.index(method)) & (THROUGH[:, 5] == anisotropy)
                   & (THROUGH[:, 1] >= 0.2) & (THROUGH[:, 6] >= radii[0]) & (THROUGH[:, 6] <= radii[1])]
    A, roughness, ior, g, radius, kT = (rows[:, i] for i in (1, 2, 3, 5, 6, 7))
    model = subsurface.object_ratio(A, roughness, ior, g, radius, SPHERE, method)
    return np.abs(model / kT - 1.0), np.abs(1.0 / kT - 1.0)


@pytest.mark.parametrize("method, anisotropy, bound", [("RANDOM_WALK", 0.0, 0.016), ("RANDOM_WALK", 0.45, 0.016),
                                                       ("RANDOM_WALK_SKIN", 0.0, 0.01), ("RANDOM_WALK", 0.9, 0.036)])
def test_the_walk_s_albedo_on_an_object_lands_on_cycles_sphere(method, anisotropy, bound):
    """The half-space's k times the light through the object: within 1.6% of Cycles where EEVEE's
    A is 9.5-26% off; at anisotropy 0.9, which stretches rho past RHO_MAX, 3.6% (A: 53%; T held
    there read 44%)."""
    error, eevee = through_errors(method, anisotropy)
    assert len(error) >= 4 * 14 and error.max() <= bound and eevee.max() >= 0.09


@pytest.mark.parametrize("method, bound", [("RANDOM_WALK", 0.075), ("RANDOM_WALK_SKIN", 0.10)])
def test_the_absorbed_tail_follows_the_walk_past_the_cubic_s_end(method, bound):
    """Radii up to 0.8 on the 0.9 sphere past RHO_MAX (a thin, dark object: the OpenPBR ketchup's
    red, 0.48 over its colour 0.16), every anisotropy: within 7.5% (skin 10%) where EEVEE's A is
    46-78% off and T held at RHO_MAX read 27-73%."""
    for anisotropy in (0.0, 0.45, 0.9):
        error, eevee = through_errors(method, anisotropy, (0.0, 0.8))
        rho = THROUGH[(THROUGH[:, 0] == subsurface.METHODS.index(method)) & (THROUGH[:, 5] == anisotropy)
                      & (THROUGH[:, 1] >= 0.2) & (THROUGH[:, 6] <= 0.8)][:, 6] / (SPHERE / 2)
        past = rho * subsurface.stretch(anisotropy, method) > subsurface.RHO_MAX
        assert past.sum() >= 14 and error[past].max() <= bound and eevee[past].max() >= 0.45, anisotropy


def test_light_through_the_object_never_darkens_and_tends_to_all():
    """T is 1 on a half-space (no size) and at least 1; past RHO_MAX the albedo is continuous,
    grows with the radius, stays at most 1 and tends to 1 (an object nearly clear at that scale
    reflects the furnace's light whatever its colour)."""
    A = np.linspace(0.0, 1.0, 101)
    for method in subsurface.METHODS:
        albedo = lambda radius, size, g=0.0: A * subsurface.object_ratio(A, 0.5, 1.5, g, radius, size, method)
        half_space = subsurface.ratio(A, 0.5, 1.5, 0.0, method)
        assert np.array_equal(subsurface.object_ratio(A, 0.5, 1.5, 0.0, 0.1, 0.0, method), half_space)
        rho = np.linspace(0.0, 2 * subsurface.RHO_MAX, 41)[:, None]
        assert (subsurface.through(rho, A, method) >= 1.0).all()
        at_end = 0.9 * subsurface.RHO_MAX
        assert np.abs(albedo(at_end * (1 + 1e-9), 1.8) - albedo(at_end, 1.8)).max() <= 1e-7
        for g in (0.0, 0.45, 0.9):
            end = 0.9 * subsurface.RHO_MAX / subsurface.stretch(g, method)  # the radius at RHO_MAX
            radii = np.concatenate([np.linspace(end, 4.0, 401), np.geomspace(4.0, 1e4, 50)])[:, None]
            albedos = albedo(radii, 1.8, g)
            assert (np.diff(albedos, axis=0) >= -1e-12).all() and albedos.max() <= 1.0 + 1e-12, (method, g)
            assert (albedos[-1][A >= 0.05] >= 0.99).all()
