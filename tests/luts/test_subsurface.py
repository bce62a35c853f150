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


def through_errors(method, anisotropy):
    """|model / Cycles - 1| and |A / Cycles - 1| (EEVEE's closure) of the walk's albedo on the
    furnace sphere, radius x scale 0.005-0.1 (Subsurface Radius 0.1-2 at the default Scale), base
    colours 0.2-1."""
    rows = THROUGH[(THROUGH[:, 0] == subsurface.METHODS.index(method)) & (THROUGH[:, 5] == anisotropy)
                   & (THROUGH[:, 1] >= 0.2) & (THROUGH[:, 6] >= 0.005) & (THROUGH[:, 6] <= 0.1)]
    A, roughness, ior, g, radius, kT = (rows[:, i] for i in (1, 2, 3, 5, 6, 7))
    model = subsurface.object_ratio(A, roughness, ior, g, radius, SPHERE, method)
    return np.abs(model / kT - 1.0), np.abs(1.0 / kT - 1.0)


@pytest.mark.parametrize("method, anisotropy, bound", [("RANDOM_WALK", 0.0, 0.016), ("RANDOM_WALK", 0.45, 0.016),
                                                       ("RANDOM_WALK_SKIN", 0.0, 0.01)])
def test_the_walk_s_albedo_on_an_object_lands_on_cycles_sphere(method, anisotropy, bound):
    """The half-space's k times the light through the object, T: within 1.6% of Cycles where
    EEVEE's A is 9.5-26% off."""
    error, eevee = through_errors(method, anisotropy)
    assert len(error) >= 4 * 14 and error.max() <= bound and eevee.max() >= 0.09


def test_light_through_the_object_stops_at_the_fit_s_end_and_never_darkens():
    """T is 1 on a half-space (no size), at least 1 everywhere, held beyond RHO_MAX, and the
    walk's albedo never above 1."""
    A = np.linspace(0.0, 1.0, 101)
    for method in subsurface.METHODS:
        ratio = lambda radius, size, g=0.0: subsurface.object_ratio(A, 0.5, 1.5, g, radius, size, method)
        half_space = subsurface.ratio(A, 0.5, 1.5, 0.0, method)
        assert np.array_equal(ratio(0.1, 0.0), half_space)
        rho = np.linspace(0.0, 2 * subsurface.RHO_MAX, 41)[:, None]
        assert (subsurface.through(rho, A, method) >= 1.0).all()
        assert np.array_equal(ratio(0.9 * subsurface.RHO_MAX, 1.8), ratio(4.0, 1.8))
        assert (ratio(0.9 * subsurface.RHO_MAX, 1.8, 0.9) * A <= 1.0 + 1e-12).all()
