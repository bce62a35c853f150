"""The closed form of Cycles' random-walk subsurface albedo (luts/subsurface.py) against Cycles'
furnace, and its behaviour over every input it can be given."""

import os

import numpy as np

from luts import subsurface

CYCLES = np.load(os.path.join(os.path.dirname(__file__), "subsurface_cycles_5.3.npy"))  # tools/subsurface_albedo.py


def measured(method):
    rows = CYCLES[(CYCLES[:, 0] == subsurface.METHODS.index(method)) & (CYCLES[:, 1] >= 0.05)]
    k = subsurface.ratio(rows[:, 1], rows[:, 2], rows[:, 3], rows[:, 5], method)
    return rows, np.abs(k - rows[:, 6])


def test_the_random_walk_albedo_lands_on_cycles_half_space():
    """Within 2.3% of Cycles' k over roughness 0-1, IOR 1.3-2.2, anisotropy 0-0.9 (1.4% for base
    colours from 0.2), where EEVEE's closure (k = 1) is up to 50% off."""
    rows, error = measured("RANDOM_WALK")
    assert error.max() <= 0.023 and error[rows[:, 1] >= 0.2].max() <= 0.014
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
