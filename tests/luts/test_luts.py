"""The table maths, numpy only (no Blender needed for any of these)."""

import itertools
import os
import subprocess
import sys

import numpy as np
import pytest

import luts
from luts import conductor, exr, integrals, microfacet, refraction, shading

import reference
from cycles_tables import GGX_E, GGX_EAVG

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TABLE = luts.load()
# What docs/how-it-works.md states, and so what these tests hold: E as the node samples it within 1e-3
# of an independent estimate (measured max 6.8e-4), Eavg within 5e-4 (1.9e-4), Cycles' own
# tables within 3e-4 (1.6e-4) and 2e-4 (1.0e-4).
E_BOUND, EAVG_BOUND, CYCLES_E_BOUND, CYCLES_EAVG_BOUND = 1e-3, 5e-4, 3e-4, 2e-4
ANISOTROPY_BOUND = 0.05  # luts/shading.py: 4.9% at anisotropy 1


def test_importable_without_blender():
    code = "import sys, luts; luts.load(); assert 'bpy' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True)
    for name in os.listdir(os.path.join(ROOT, "luts")):
        if name.endswith(".py"):
            with open(os.path.join(ROOT, "luts", name)) as f:
                assert "import bpy" not in f.read(), name


@pytest.mark.parametrize("roughness", [0.0, 0.1, 0.25, 0.5, 0.75, 1.0])
def test_ess_matches_independent_estimate(roughness):
    NoV = np.array([0.02, 0.05, 0.1, 0.3, 0.6, 0.9, 1.0])
    expected = np.array([reference.albedo(mu, roughness) for mu in NoV])
    error = np.abs(TABLE.ess(NoV, roughness) - expected)
    assert error.max() <= E_BOUND, (roughness, error)


def test_table_matches_cycles_precomputed_tables():
    for (row, column), expected in GGX_E.items():
        assert TABLE.ess(row / 31, column / 31) == pytest.approx(expected, abs=CYCLES_E_BOUND), (row, column)
    for column, expected in GGX_EAVG.items():
        assert TABLE.eavg(column / 31) == pytest.approx(expected, abs=CYCLES_EAVG_BOUND), column


def test_ess_known_values():
    # mirror: all energy kept; white rough metal at normal incidence keeps 30.7% (design notes)
    assert TABLE.ess(np.linspace(0.0, 1.0, 11), 0.0) == pytest.approx(1.0, abs=1e-4)
    assert TABLE.ess(1.0, 1.0) == pytest.approx(0.307, abs=1e-3)
    A, B = TABLE.moments(1.0, 0.0)
    assert (A, B) == pytest.approx((1.0, 0.0), abs=1e-5)  # Fc = 0 at V.H = 1


@pytest.mark.parametrize("roughness", [0.0, 0.3, 0.6, 1.0])
def test_eavg_matches_quadrature_of_independent_estimate(roughness):
    expected = reference.average(lambda mu: reference.albedo(mu, roughness, count=1 << 16))
    assert TABLE.eavg(roughness) == pytest.approx(expected, abs=EAVG_BOUND)


@pytest.mark.parametrize("roughness", [0.2, 0.6, 1.0])
def test_eevee_albedo_is_separable_smith(roughness):
    # E_eevee uses G1(V) G1(L): equal to E at normal incidence, darker towards grazing
    for NoV in (0.1, 0.6, 1.0):
        expected = reference.albedo(NoV, roughness, masking="separable")
        assert TABLE.eevee_albedo(NoV, roughness) == pytest.approx(expected, abs=E_BOUND), NoV


def test_schlick_moments_split_the_albedo():
    # B carries Fc = (1 - V.H)^5, A the rest (Karis 2013); checked at the table's own grid nodes
    for NoV, roughness in ((0.3, 0.5), (0.9, 0.2), (1.0, 1.0)):
        A, B = TABLE.moments(NoV, roughness)
        expected_B = reference.albedo(NoV, roughness, fresnel=lambda VoH: (1.0 - VoH) ** 5)
        assert B == pytest.approx(expected_B, abs=E_BOUND)
        assert A + B == pytest.approx(reference.albedo(NoV, roughness), abs=E_BOUND)


def test_dielectric_albedo_matches_an_independent_integral():
    for ior in (1.33, 1.5, 2.4):
        for NoV, roughness in ((0.3, 0.5), (0.8, 0.2), (1.0, 1.0)):
            expected = reference.albedo(NoV, roughness, fresnel=lambda c: reference.fresnel_exact(c, ior))
            table = TABLE.dielectric_albedo(np.array(NoV), np.array(roughness), ior)
            assert table == pytest.approx(expected, abs=2e-3), (ior, NoV, roughness)  # z slices interpolate


def test_glass_albedo_matches_an_independent_integral():
    for ior in (1.33, 1.5, 2.4):
        for NoV, roughness in ((0.3, 0.5), (0.8, 0.2), (1.0, 1.0), (0.1, 0.9)):
            expected = reference.glass_albedo(NoV, roughness, ior)
            table = TABLE.glass_albedo(np.array(NoV), np.array(roughness), ior)
            assert table == pytest.approx(expected, abs=2e-3), (ior, NoV, roughness)  # z slices interpolate
        for roughness in (0.2, 0.6, 1.0):
            expected = reference.average(lambda mu: reference.glass_albedo(mu, roughness, ior, count=1 << 14))
            assert TABLE.glass_average(np.array(roughness), ior) == pytest.approx(expected, abs=2e-3)


def test_a_glass_of_ior_below_1_reflects_what_total_internal_reflection_keeps():
    """The heuristic bridge (the exact Fresnel at N.V at roughness 0 to the table's inverse IOR
    at 1) against the lobe integral with total internal reflection (reference.fresnel_exact):
    mean error 0.085 at IOR 0.75, 0.34 at most, where the table alone is 0.37 off; a mirror
    is exact."""
    NoV, roughness = (g.ravel() for g in np.meshgrid(np.linspace(0.05, 1.0, 20), [0.0, 0.1, 0.2, 0.35, 0.5, 0.7, 0.9, 1.0]))
    truth = np.array([reference.albedo(mu, r, count=1 << 12, fresnel=lambda c: reference.fresnel_exact(c, 0.75))
                      for mu, r in zip(NoV, roughness)])
    table = TABLE.dielectric_albedo(NoV, roughness, 1.0 / 0.75)[:, None]
    ours = shading.inside_reflection(table, 0.75, NoV, roughness)[:, 0]
    assert np.abs(ours - truth).mean() <= 0.09 and np.abs(ours - truth).max() <= 0.35
    assert np.abs(table[:, 0] - truth).mean() >= 0.3
    assert np.abs(ours - truth)[roughness == 0.0].max() <= 2e-3
    assert np.array_equal(shading.inside_reflection(table, 1.5, NoV, roughness), table)


def test_closed_forms():
    for ior in (1.0, 1.33, 1.5, 2.4, 0.75):
        n = ior if ior >= 1.0 else 1.0 / ior  # Cycles mirrors IOR below 1
        assert luts.f0_of_ior(ior) == pytest.approx(((n - 1.0) / (n + 1.0)) ** 2, abs=1e-12)
    for F0 in (0.0, 0.04, 0.5, 1.0):
        schlick = reference.average(lambda mu: F0 + (1.0 - F0) * (1.0 - mu) ** 5)
        assert shading.schlick_average(F0) == pytest.approx(schlick, abs=1e-9)
        assert shading.schlick_average(F0) == pytest.approx(F0 + (1.0 - F0) / 21.0, abs=1e-12)
    # Kulla-Conty's fit of the dielectric average, as Cycles uses it: 0 at eta = 1 by
    # construction, and within 6e-3 of the exact average (measured: 5.9e-3 at eta 1.1, 2.3e-3 at 1.5)
    assert shading.dielectric_average(1.0) == 0.0
    for eta in (1.1, 1.5, 2.4, 3.0):
        exact = reference.average(lambda mu: reference.fresnel_exact(mu, eta), nodes=64)
        assert shading.dielectric_average(eta) == pytest.approx(exact, abs=6e-3)


def kulla_conty(single, F_avg, E, E_avg, compensation=1.0):
    """single x (1 + c Fms (1/E - 1)), Fms = Favg Eavg / (1 - Favg (1 - Eavg)), written out."""
    F_ms = F_avg * E_avg / (1.0 - F_avg * (1.0 - E_avg))
    return single * (1.0 + compensation * F_ms * (1.0 / E - 1.0))


@pytest.mark.parametrize("F0", [(1.0, 1.0, 1.0), (1.0, 0.766, 0.336), (0.955, 0.638, 0.538)])
def test_metal_albedo_against_cycles_tables(F0):
    """The whole metal path (moments, E, Eavg, Favg, Fms), variants and Compensation, against
    Cycles' E and Eavg and an independent single-scattering Schlick albedo."""
    F0 = np.array(F0)
    for row, column in ((10, 31), (19, 23), (31, 15)):
        NoV, roughness = row / 31, column / 31
        E, E_avg = GGX_E[row, column], GGX_EAVG[column]
        single = np.array([reference.albedo(NoV, roughness, fresnel=lambda c: f + (1 - f) * (1 - c) ** 5)
                           for f in F0])
        F_avg = F0 + (1.0 - F0) / 21.0
        for compensation in (1.0, 0.5, 0.0):
            expected = kulla_conty(single, F_avg, E, E_avg, compensation)
            ours = shading.metal_albedo(TABLE, F0, np.array(NoV), np.array(roughness), compensation)
            assert np.abs(ours - expected).max() <= 1.5e-3, (row, column, compensation)
        article = single * (1.0 + F0 * (1.0 / E - 1.0))  # the source article's 1 + F0 (1/E - 1)
        ours = shading.metal_albedo(TABLE, F0, np.array(NoV), np.array(roughness), variant="ARTICLE")
        assert np.abs(ours - article).max() <= 1.5e-3, (row, column)
    white = shading.metal_albedo(TABLE, np.ones(3), np.array([0.2, 0.7, 1.0]), np.array(0.8))
    assert white == pytest.approx(1.0, abs=1e-6)  # F = 1: compensation restores exactly 1


def test_over_range_metal_colours_stay_positive():
    # Favg is clamped to 1: Kulla-Conty's 1 - Favg (1 - Eavg) would turn negative
    clamped = shading.metal_albedo(TABLE, np.array([4.0, 2.0, 1.0]), np.array(0.6), np.array(1.0))
    A, B = TABLE.moments(0.6, 1.0)
    E = TABLE.ess(0.6, 1.0)
    expected = (np.array([4.0, 2.0, 1.0]) * A + B) / E  # Fms = 1 at Favg = 1
    assert clamped == pytest.approx(expected, rel=1e-6)


def test_lookups_beyond_the_domain_clamp():
    NoV = np.array([-1.0, -1e-3, 0.0, 1e-6, 1.0, 1.5])
    for roughness in (-1.0, 0.0, 1e-6, 1.0, 2.0):
        for value in (TABLE.ess(NoV, roughness), TABLE.eevee_albedo(NoV, roughness),
                      TABLE.dielectric_albedo(NoV, roughness, np.array([0.5, 1.0, 1.5, 100.0, -1.0, 1e9]))):
            assert np.all(np.isfinite(value)) and np.all(value >= 0.0) and np.all(value <= 1.0 + 1e-6)
    assert TABLE.ess(-1.0, 0.5) == TABLE.ess(luts.NOV_MIN, 0.5)
    assert TABLE.ess(0.5, 2.0) == TABLE.ess(0.5, 1.0)


def test_the_corner_blocks_interpolate_as_block_0():
    """E and E_eevee read from one texel of the corner blocks, as the node reads them for a
    dielectric, the coat, the glass and the anisotropic lobe, equal block 0's bilinear lookups."""
    NoV, roughness = np.meshgrid(np.linspace(-0.1, 1.1, 57), np.linspace(-0.1, 1.1, 53))
    assert np.abs(TABLE.ess_from_corners(NoV, roughness) - TABLE.ess(NoV, roughness)).max() <= 1e-6
    assert np.abs(TABLE.eevee_albedo_from_corners(NoV, roughness) - TABLE.eevee_albedo(NoV, roughness)).max() <= 1e-6


def test_the_average_albedo_fit_is_what_its_constants_say():
    """EAVG_POLYNOMIAL, which the node evaluates for Eavg: refitted from the table, within 1e-4 of
    its rows, and between them of the table's linear interpolation."""
    fitted, roughness, Eavg = shading.fit_average_albedo(TABLE)
    assert np.abs(fitted - np.array(shading.EAVG_POLYNOMIAL)).max() <= 1e-4 * np.abs(fitted).max()
    assert np.abs(shading.average_albedo(roughness) - Eavg).max() <= 1e-4
    between = np.linspace(0.0, 1.0, 1001)
    assert np.abs(shading.average_albedo(between) - TABLE.eavg(between)).max() <= 5e-4
    assert shading.average_albedo(-1.0) == shading.average_albedo(0.0) <= 1.0


@pytest.mark.slow  # a full bake, half a minute; ./dev mutate leaves it out
def test_shipped_table_is_reproducible():
    rebaked = luts.bake()
    assert rebaked.metadata == TABLE.metadata
    assert np.abs(rebaked.rgba - TABLE.rgba).max() <= 1e-6


def test_a_small_bake_holds_every_integral_at_its_grid_nodes():
    """Each channel of each block at the nodes, against the independent references: what
    the shipped-table comparison above holds too, in a second instead of half a minute."""
    small = luts.bake(resolution=5, z_slices=3, samples=4096, chunk=4096 * 3)  # 3 texels a chunk
    assert small.rgba.shape == (60, 5, 4) and small.metadata["cpbr_samples"] == "4096"
    layout = small.layout
    f82, s_block, glass = (lambda j: layout.row(layout.f82, min(j, 4)), lambda k, j: layout.row(layout.dielectric_s(k), j),
                           lambda k, j: layout.row(layout.glass(k), min(j, 4)))
    refraction_block = lambda k, j, d: layout.row(layout.refraction(k, d), min(j, 4))  # noqa: E731
    nodes = np.linspace(0.0, 1.0, 5)
    z = np.clip(np.linspace(0.0, 1.0, 3), 1e-3, 1.0 - 1e-7)
    etas = (1.0 + z * z) / (1.0 - z * z)
    assert small.rgba[0, :, :2].sum(axis=-1) == pytest.approx(1.0, abs=1e-6)  # a mirror, grazing too
    for j, y in enumerate(nodes):
        roughness = y * y
        assert np.abs(small.rgba[j, :, 3] - TABLE.eavg(roughness)).max() <= EAVG_BOUND
        # the refraction-only sphere's A_r at this row's columns, per slice and distribution
        A_r_model = {(k, d): refraction.solid_sphere(luts.table.nov_of_x(nodes), roughness, eta, count=4096, distribution=d)
                     for (k, eta), d in itertools.product(enumerate(etas[:-1]), ("GGX", "BECKMANN"))}
        for i, NoV in enumerate(luts.table.nov_of_x(nodes)):
            if NoV < 0.05:  # the grazing column: 4096 samples are not enough there
                continue
            A, B, E_eevee, _ = small.rgba[j, i]
            E = reference.albedo(NoV, roughness, count=1 << 16)
            assert A + B == pytest.approx(E, abs=2e-3), (i, j)
            assert B == pytest.approx(reference.albedo(NoV, roughness, count=1 << 16,
                                                       fresnel=lambda c: (1 - c) ** 5), abs=2e-3)
            assert E_eevee == pytest.approx(reference.albedo(NoV, roughness, count=1 << 16,
                                                             masking="separable"), abs=2e-3)
            C, C_next = small.rgba[f82(j), i, :2]  # block Z: the F82 moment, this row and the next
            assert C == pytest.approx(reference.albedo(NoV, roughness, count=1 << 16,
                                                       fresnel=lambda c: c * (1 - c) ** 6), abs=5e-4)
            assert C_next == small.rgba[f82(j + 1), i, 0]
            for k, eta in enumerate(etas[:-1]):
                F0 = z[k] ** 4
                D = reference.albedo(NoV, roughness, count=1 << 16,
                                     fresnel=lambda c: reference.fresnel_exact(c, eta))
                s_k, s_next = small.rgba[s_block(k, j), i, :2]
                assert s_k == pytest.approx((D / E - F0) / (1.0 - F0), abs=5e-3), (i, j, k)
                if k + 1 < len(etas) - 1:
                    assert s_next == small.rgba[s_block(k + 1, j), i, 0]
            assert small.rgba[s_block(1, j), i, 1] == 1.0  # the last slice: F = 1 everywhere
            for k, eta in enumerate(etas[:-1]):  # blocks Z + 1 + k: the glass's E_g at slices k, k + 1
                E_g, E_g_next = small.rgba[glass(k, j), i, :2]
                assert E_g == pytest.approx(reference.glass_albedo(NoV, roughness, eta, count=1 << 16), abs=2e-3)
                assert E_g_next == small.rgba[glass(k + 1, j), i, 0] if k + 1 < len(etas) - 1 else True
                assert small.rgba[glass(k, j), i, 2] == small.rgba[glass(k, j + 1), i, 0]
            # blocks 2 Z + 2 + k and 3 Z + 1 + k: the refraction-only sphere's A_r, GGX and Beckmann
            for (k, distribution), A_r in A_r_model.items():
                assert small.rgba[refraction_block(k, j, distribution), i, 0] == pytest.approx(A_r[i], abs=5e-3), (i, j, k)
        # block Z, B: the glass's Eavg_g on columns z = i / 4, the slices at columns 0, 2, 4
        for column, eta in zip((0, 2, 4), etas):
            expected = reference.average(lambda mu: reference.glass_albedo(mu, roughness, eta, count=1 << 14))
            assert small.rgba[f82(j), column, 2] == pytest.approx(expected, abs=2e-3), (j, column)
            assert small.rgba[f82(j), column, 3] == small.rgba[f82(j + 1), column, 2]
        assert small.rgba[f82(j), 1, 2] == pytest.approx(small.rgba[f82(j), [0, 2], 2].mean(), abs=1e-6)


def test_bake_rejects_degenerate_sizes():
    with pytest.raises(ValueError, match="resolution >= 2"):
        luts.bake(resolution=1)
    with pytest.raises(ValueError, match="samples >= 1"):
        luts.bake(resolution=4, z_slices=2, samples=0)
    tiny = luts.bake(resolution=2, z_slices=2, samples=1)
    assert np.all(np.isfinite(tiny.rgba))


def test_exr_round_trip(tmp_path):
    path = str(tmp_path / "t.exr")
    luts.save(TABLE, path)
    again = luts.load(path)
    assert np.array_equal(again.rgba, TABLE.rgba) and again.metadata == TABLE.metadata


def test_header_reader_agrees_with_openexr():
    import OpenEXR
    with OpenEXR.File(luts.SHIPPED_PATH, header_only=True) as f:
        expected = {k: v for k, v in f.header().items() if k.startswith("cpbr_")}
    with open(luts.SHIPPED_PATH, "rb") as f:
        ours = exr.header(f.read())
    assert len(expected) == 8 and {k: ours[k] for k in expected} == expected
    assert ours["type"] == "scanlineimage" and ours["cpbr_format"] == str(luts.FORMAT_VERSION)


@pytest.mark.parametrize("parts", [1, 2])
def test_uncompressed_reader_agrees_with_openexr(tmp_path, parts):
    import OpenEXR
    rng = np.random.default_rng(1)
    planes = [{"ViewLayer.Combined.R": rng.random((5, 7), dtype=np.float32),
               "ViewLayer.Material Index.X": rng.random((5, 7)).astype(np.float16)}
              for _ in range(parts)]
    if parts == 2:
        planes[1] = {"Other." + name: value for name, value in planes[1].items()}
    expected = {name: value for channels in planes for name, value in channels.items()}
    header = {"compression": OpenEXR.NO_COMPRESSION, "type": OpenEXR.scanlineimage}
    path = str(tmp_path / "passes.exr")
    with OpenEXR.File([OpenEXR.Part(dict(header, name=f"part{i}"), dict(channels))
                       for i, channels in enumerate(planes)]) as f:
        f.write(path)
    with open(path, "rb") as f:
        ours = exr.read_uncompressed(f.read())
    assert sorted(ours) == sorted(expected)
    for name, value in expected.items():
        assert ours[name].dtype == value.dtype and np.array_equal(ours[name], value)


def test_uncompressed_reader_refuses_compressed_files():
    with open(luts.SHIPPED_PATH, "rb") as f:
        data = f.read()
    with pytest.raises(exr.EXRFormatError, match="^only uncompressed files are read here$"):
        exr.read_uncompressed(data)


def _write(tmp_path, rgba, **metadata):
    path = str(tmp_path / "bad.exr")
    base = dict(TABLE.metadata)
    base.update(metadata)
    exr.write(path, rgba, base)
    return path


@pytest.mark.parametrize("damage, message", [
    (lambda data: data[:len(data) // 2], "truncated"),
    (lambda data: b"not an exr at all" + data, "not an EXR file"),
    (lambda data: b"", "truncated"),
    (lambda data: data[:8] + bytes([data[8] ^ 0xFF]) + data[9:], "truncated or damaged"),
])
def test_damaged_files_raise_clear_errors(tmp_path, damage, message):
    with open(luts.SHIPPED_PATH, "rb") as f:
        data = damage(f.read())
    path = tmp_path / "damaged.exr"
    path.write_bytes(data)
    with pytest.raises(luts.LUTError, match=message) as info:
        luts.load(str(path))
    assert str(path) in str(info.value)


def test_invalid_tables_raise_clear_errors(tmp_path):
    rgba = TABLE.rgba[::-1].copy()
    with pytest.raises(luts.LUTError, match="does not match its metadata"):
        luts.load(_write(tmp_path, rgba[:-1]))
    rgba_nan = rgba.copy()
    rgba_nan[3, 3, 0] = np.nan
    with pytest.raises(luts.LUTError, match="1 values are NaN"):
        luts.load(_write(tmp_path, rgba_nan))
    with pytest.raises(luts.LUTError, match="format version 99 is not supported"):
        luts.load(_write(tmp_path, rgba, cpbr_format=99))
    with pytest.raises(luts.LUTError, match="cannot be read"):
        luts.load(str(tmp_path / "missing.exr"))


def test_node_maths_stays_finite_and_non_negative_for_extreme_inputs():
    from luts import shading
    NoV = np.array([-1.0, 0.0, 1e-6, 0.5, 1.0, 2.0])
    for roughness in (-1.0, 0.0, 1e-6, 1.0, 5.0):
        for base, metallic, ior in (((0, 0, 0), 0.0, 1.0), ((4, 2, -1), 0.5, 1.0001),
                                    ((1, 1, 1), 2.0, 100.0), ((1, 1, 1), -1.0, -3.0), ((1, 1, 1), 1.0, 0.0)):
            for part in shading.principled(TABLE, NoV, np.array(base, float), np.array(metallic), roughness, ior):
                assert np.all(np.isfinite(part)) and np.all(part >= 0.0)


def test_hammersley_points_are_the_radical_inverse():
    from luts.integrals import hammersley
    u1, u2 = hammersley(8)
    assert u1.tolist() == [(i + 0.5) / 8 for i in range(8)]
    assert u2.tolist() == [0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875]
    _, u2 = hammersley(1 << 20)
    assert u2[(1 << 20) - 1] == 1.0 - 2.0 ** -32 * (1 << 12)  # 0b111...1 (20 ones) reversed over 32 bits


def test_axes_map_the_domain_onto_the_grid():
    x_min = np.sqrt(luts.NOV_MIN)
    assert luts.table.x_of_nov(np.array([luts.NOV_MIN, 1.0, 0.0, 2.0])).tolist() == [0.0, 1.0, 0.0, 1.0]
    assert luts.table.x_of_nov(0.25) == pytest.approx((0.5 - x_min) / (1.0 - x_min))
    assert luts.table.nov_of_x(np.array([0.0, 1.0])) == pytest.approx([luts.NOV_MIN, 1.0])
    x = np.linspace(0.0, 1.0, 7)
    assert luts.table.x_of_nov(luts.table.nov_of_x(x)) == pytest.approx(x)
    assert luts.table.y_of_roughness(np.array([-1.0, 0.25, 4.0])).tolist() == [0.0, 0.5, 1.0]


def linear_table(width=5, rows=4, z_slices=3):
    """A table whose every channel is a known linear function of x, y and the block, which
    bilinear lookups must reproduce exactly."""
    x = np.linspace(0.0, 1.0, width)[None, :, None]
    y = np.tile(np.linspace(0.0, 1.0, rows), z_slices)[:, None, None]
    block = np.repeat(np.arange(z_slices), rows)[:, None, None]
    rgba = (0.1 * x + 0.2 * y + 0.05 * block + np.array([0.0, 0.01, 0.02, 0.03])).astype(np.float32)
    return luts.Table(rgba, {"cpbr_resolution": rows, "cpbr_z_slices": z_slices})


def test_lookups_interpolate_bilinearly_between_texels():
    table = linear_table()
    for x, y in ((0.3, 0.7), (0.0, 1.0), (0.55, 0.1), (1.0, 0.0)):
        NoV, roughness = luts.table.nov_of_x(x), y * y
        expected = 0.1 * x + 0.2 * y + np.array([0.0, 0.01, 0.02, 0.03])
        assert table.lobe(NoV, roughness) == pytest.approx(expected, abs=1e-6)
        assert table.eavg(roughness) == pytest.approx(0.1 + 0.2 * y + 0.03, abs=1e-6)
    # beyond the domain: EXTEND
    assert table.lobe(-1.0, 9.0) == pytest.approx(table.lobe(luts.NOV_MIN, 1.0))


def test_dielectric_slices_interpolate_linearly_in_z():
    table = linear_table()
    x, y = 0.4, 0.6
    NoV, roughness = luts.table.nov_of_x(x), y * y
    for z in (0.0, 0.25, 0.5, 0.9, 1.0):
        eta = (1.0 + z * z) / (1.0 - z * z) if z < 1.0 else 1e9
        k = min(int(np.floor(z * 2)), 1)  # 3 slices -> blocks 1 and 2 hold slices (k, k+1)
        t = z * 2 - k
        channels = 0.1 * x + 0.2 * y + 0.05 * table.layout.dielectric_s(k) + np.array([0.0, 0.01])
        assert table.dielectric_s(NoV, roughness, eta) == pytest.approx(
            channels[0] * (1 - t) + channels[1] * t, abs=1e-5), z


def test_z_axis_and_f0_of_ior():
    assert luts.z_of_ior(np.array([1.0, 3.0, 1.0 / 3.0])) == pytest.approx([0.0, np.sqrt(0.5), np.sqrt(0.5)])
    assert np.isfinite(luts.z_of_ior(-2.0)) and luts.z_of_ior(0.0) == pytest.approx(1.0, abs=1e-5)


def test_principled_layers_specular_diffuse_and_metal():
    NoV, roughness = np.array([0.2, 0.6, 1.0]), 0.5
    white = np.ones(3)
    # a white dielectric keeps all its energy: the diffuse receives what the specular leaves
    total, glossy, diffuse = shading.principled(TABLE, NoV, white, np.array(0.0), roughness)
    assert total == pytest.approx(1.0, abs=1e-6)
    dielectric = shading.dielectric_albedo(TABLE, 1.5, NoV, roughness)
    assert diffuse == pytest.approx(1.0 - dielectric, abs=1e-6)
    E_eevee = TABLE.eevee_albedo(NoV, roughness)[:, None]
    assert glossy * E_eevee == pytest.approx(dielectric, abs=1e-6)
    gold = np.array([1.0, 0.766, 0.336])
    metal = shading.metal_albedo(TABLE, gold, NoV, roughness)
    total, glossy, diffuse = shading.principled(TABLE, NoV, gold, np.array(1.0), roughness)
    assert total == pytest.approx(metal) and diffuse == pytest.approx(0.0)
    half, _, _ = shading.principled(TABLE, NoV, gold, np.array(0.5), roughness)
    dielectric = shading.dielectric_albedo(TABLE, 1.5, NoV, roughness)
    base = gold * (1.0 - dielectric.max(axis=-1, keepdims=True))
    assert half == pytest.approx(0.5 * metal + 0.5 * (dielectric + base), abs=1e-6)
    # inputs are clamped as the node clamps them
    clamped = shading.principled(TABLE, NoV, gold, np.array(3.0), 7.0)
    assert clamped[0] == pytest.approx(shading.principled(TABLE, NoV, gold, np.array(1.0), 1.0)[0])
    below = shading.principled(TABLE, np.array([-0.5]), -gold, np.array(-1.0), -1.0)[0]
    assert below == pytest.approx(shading.principled(TABLE, np.array([luts.NOV_MIN]), 0 * gold,
                                                      np.array(0.0), 0.0)[0])
    ior = shading.principled(TABLE, NoV, 0 * gold, np.array(0.0), roughness, ior=1.33,
                             specular_level=0.25, specular_tint=np.array([0.2, 0.5, 1.0]))
    assert ior[0] == pytest.approx(shading.dielectric_albedo(TABLE, 1.33, NoV, roughness,
                                                             np.array([0.2, 0.5, 1.0]), 0.25))


@pytest.mark.parametrize("ior, level, tint", [(1.5, 0.5, (1.0, 1.0, 1.0)), (1.33, 0.25, (0.2, 0.5, 1.0)),
                                              (2.4, 0.8, (1.0, 0.7, 0.3))])
def test_dielectric_albedo_against_independent_integrals(ior, level, tint):
    """F = mix(F0 tint, 1, s), s = (F(eta) - F0) / (1 - F0), with F0 = F0(ior) x 2 level and
    eta the IOR of that F0 (Cycles' Specular IOR Level): single = F0 tint (E - S) + S with
    S = integral f s, then Kulla-Conty with Cycles' E, Eavg and the dielectric Favg."""
    tint = np.array(tint)
    F0 = min(luts.f0_of_ior(ior) * 2.0 * level, shading.F0_MAX)
    eta = (1.0 + np.sqrt(F0)) / (1.0 - np.sqrt(F0))
    assert shading.dielectric_f0(ior, level) == pytest.approx(F0)
    for row, column in ((10, 15), (19, 23), (31, 31)):
        NoV, roughness = row / 31, column / 31
        E = reference.albedo(NoV, roughness)
        D = reference.albedo(NoV, roughness, fresnel=lambda c: reference.fresnel_exact(c, eta))
        S = (D - F0 * E) / (1.0 - F0)
        single = F0 * tint * (E - S) + S
        s_avg = (shading.dielectric_average(eta) - F0) / (1.0 - F0)
        F_avg = F0 * tint * (1.0 - s_avg) + s_avg
        for compensation in (0.0, 1.0):
            expected = kulla_conty(single, F_avg, GGX_E[row, column], GGX_EAVG[column], compensation)
            ours = shading.dielectric_albedo(TABLE, ior, np.array(NoV), np.array(roughness), tint, level,
                                             compensation)
            assert np.abs(ours - expected).max() <= 2.5e-3, (row, column, compensation)
        article = single * (1.0 + F0 * tint * (1.0 / GGX_E[row, column] - 1.0))
        ours = shading.dielectric_albedo(TABLE, ior, np.array(NoV), np.array(roughness), tint, level,
                                         variant="ARTICLE")
        assert np.abs(ours - article).max() <= 2.5e-3, (row, column)
    assert shading.dielectric_f0(100.0, 1.0) == shading.F0_MAX  # capped, as Cycles' ior_from_F0
    assert shading.dielectric_f0(1.5, -1.0) == 0.0


def test_albedos_below_the_floor_divide_by_the_floor():
    # E is floored at E_MIN before 1/E: a table whose E is 0 compensates by 1/E_MIN at most
    rgba = np.zeros((4, 2, 4), np.float32)
    rgba[..., 3] = 1.0  # Eavg 1, so that Fms = 1 for a white metal
    zero = luts.Table(rgba, {"cpbr_resolution": 2, "cpbr_z_slices": 2})
    factor = shading.compensation_factor(zero, np.ones(3), np.array(0.5), np.array(0.5))
    assert factor == pytest.approx(1.0 / shading.E_MIN)


def test_validate_names_each_problem():
    rgba, meta = TABLE.rgba, dict(TABLE.metadata)
    luts.validate(rgba, meta, "t.exr")  # the shipped table is valid
    cases = [
        (rgba, {k: v for k, v in meta.items() if k != "cpbr_format"}, "no 'cpbr_format' metadata: not a Compensated PBR table"),
        (rgba, dict(meta, cpbr_format="2"), "format version 2 is not supported (this add-on reads version 7)"),
        (rgba, {k: v for k, v in meta.items() if k != "cpbr_z_slices"}, "resolution metadata missing or not a number"),
        (rgba, dict(meta, cpbr_resolution="sixty-four"), "resolution metadata missing or not a number"),
        (rgba.astype(np.float64), meta, "pixels are float64, expected float32"),
        (rgba[:, :, :3], meta, "size 64x4096 with 3 channels does not match its metadata (64x4096, RGBA)"),
        (rgba - 0.5, meta, "values outside [0, 1] (min -0.5, max 0.5)"),
        (rgba + 0.01, meta, "values outside [0, 1] (min 0.01, max 1.01)"),
    ]
    for pixels, metadata, message in cases:
        with pytest.raises(luts.LUTError) as info:
            luts.validate(pixels, metadata, "t.exr")
        assert str(info.value) == f"LUT 't.exr': {message}"
        assert info.value.path == "t.exr" and info.value.problem == message
    edge = rgba.copy()
    edge[0, 0, 0], edge[0, 0, 1] = 0.0, 1.0 + 1e-7  # the bounds themselves are fine
    luts.validate(edge, meta, "t.exr")


def test_exr_files_are_zip_compressed_and_written_atomically(tmp_path):
    import OpenEXR
    path = str(tmp_path / "t.exr")
    luts.save(TABLE, path)
    with OpenEXR.File(path, header_only=True) as f:
        assert f.header()["compression"] == OpenEXR.ZIP_COMPRESSION
    assert os.path.getsize(path) < TABLE.rgba.nbytes / 2
    before = open(path, "rb").read()
    with pytest.raises(Exception):
        exr.write(path, np.zeros((4, 4, 3, 2), np.float32), {})  # not an image: nothing replaced
    assert open(path, "rb").read() == before and os.listdir(tmp_path) == ["t.exr"]


def test_exr_reading_refuses_what_it_cannot_read():
    with open(luts.SHIPPED_PATH, "rb") as f:
        data = bytearray(f.read())
    with pytest.raises(exr.EXRFormatError, match=r"^truncated \(5 bytes\)$"):
        exr.header(bytes(data[:5]))
    tiled = bytearray(data)
    tiled[5] |= 0x02  # the version field's "tiled" bit (0x200)
    with pytest.raises(exr.EXRFormatError, match="^only scanline EXR files are read here$"):
        exr.header(bytes(tiled))
    with pytest.raises(exr.EXRFormatError, match="^truncated header$"):
        exr.header(bytes(data[:40]))
    with pytest.raises(exr.EXRFormatError, match=r"^truncated or damaged header \("):
        exr.header(bytes(data[:8]))  # magic and version only
    unreadable = bytearray(data)
    at = unreadable.index(b"vndf-hammersley")
    unreadable[at] = 0xFF  # not UTF-8: shown, not refused
    assert exr.header(bytes(unreadable))["cpbr_method"] == "\ufffdndf-hammersley"
    assert exr.header(bytes(data))["cpbr_resolution"] == "64"


def test_principled_per_pixel_metallic_and_variants():
    NoV = np.array([0.3, 0.6, 0.9])
    gold = np.array([1.0, 0.766, 0.336])
    metallic = np.array([-1.0, 0.5, 3.0])  # per pixel, clamped to [0, 1] as the node does
    per_pixel = shading.principled(TABLE, NoV, gold, metallic, 0.4, compensation=0.5, variant="ARTICLE")
    for i, m in enumerate((0.0, 0.5, 1.0)):
        alone = shading.principled(TABLE, NoV[i:i + 1], gold, np.array(m), 0.4, compensation=0.5,
                                   variant="ARTICLE")
        for part, expected in zip(per_pixel, alone):
            assert part[i] == pytest.approx(expected[0]), (i, m)
    article = shading.principled(TABLE, NoV, gold, np.array(1.0), 0.4, variant="ARTICLE")[0]
    assert article == pytest.approx(shading.metal_albedo(TABLE, gold, NoV, 0.4, variant="ARTICLE"))
    dielectric = shading.principled(TABLE, NoV, 0 * gold, np.array(0.0), 0.4, variant="ARTICLE")[0]
    assert dielectric == pytest.approx(shading.dielectric_albedo(TABLE, 1.5, NoV, 0.4, variant="ARTICLE"))
    assert not np.allclose(article, shading.principled(TABLE, NoV, gold, np.array(1.0), 0.4)[0])
    # one N.V (no pixel axis) works too
    total = shading.principled(TABLE, np.array(0.5), gold, np.array(0.0), 0.4)[0]
    assert total.shape == (3,)
    # a specular brighter than 1 (an over-range tint) leaves the diffuse nothing, never less
    bright = shading.principled(TABLE, NoV, gold, np.array(0.0), 1.0, specular_level=1.0,
                                specular_tint=np.array([40.0, 40.0, 40.0]))
    assert np.all(bright[2] == 0.0)


def test_dielectric_slices_at_the_ends_of_the_ior_axis():
    table = linear_table()
    # the last slice at roughness 1 reads the table's last row, with no extrapolation
    last = 0.1 * 0.3 + 0.2 * 1.0 + 0.05 * table.layout.dielectric_s(1) + 0.01
    assert table.dielectric_s(luts.table.nov_of_x(0.3), 1.0, 1e17) == pytest.approx(last, abs=1e-6)
    step = np.zeros((12, 5, 4), np.float32)
    step[-1] = 1.0  # only the very last row: a lookup there must not extrapolate from the rows above
    table = luts.Table(step, {"cpbr_resolution": 4, "cpbr_z_slices": 3})
    assert table.dielectric_s(0.5, 1.0, 1e17) == pytest.approx(1.0)


def test_a_small_bake_is_complete_and_chunked_the_same():
    small = luts.bake(resolution=5, z_slices=3, samples=64)
    chunked = luts.bake(resolution=5, z_slices=3, samples=64, chunk=64 * 3)  # texels 3 at a time
    assert np.array_equal(small.rgba, chunked.rgba)
    assert small.metadata == {
        "cpbr_format": "7",
        "cpbr_layout": "block0=A,B,E_eevee,Eavg; block1+k=s(z_k),s(z_k+1) at rows j and j+1; "
                       "blockZ=C at rows j and j+1, Eavg_g(z = column) at rows j and j+1; "
                       "blockZ+1+k=E_g(z_k),E_g(z_k+1) at rows j and j+1; "
                       "block2Z=E=A+B, block2Z+1=E_eevee at (i,j),(i+1,j),(i,j+1),(i+1,j+1); "
                       "block2Z+2+k=A_r(z_k),A_r(z_k+1) at rows j and j+1; "
                       "block3Z+1+k=A_r of Beckmann(z_k),(z_k+1) at rows j and j+1",
        "cpbr_axes": "u=sqrt(NoV) from sqrt(0.001) to 1; v=sqrt(roughness) 0..1 per block; "
                     "z=sqrt((ior-1)/(ior+1))",
        "cpbr_resolution": "5", "cpbr_z_slices": "3", "cpbr_samples": "64",
        "cpbr_method": "vndf-hammersley", "cpbr_nov_min": "0.001"}
    luts.validate(small.rgba, small.metadata, "small")
    layout = small.layout
    assert (layout.f82, layout.sliced(), layout.e_corners, layout.e_eevee_corners, layout.blocks) == (
        3, [1, 2, 4, 5, 8, 9, 10, 11], 6, 7, 12)
    block_Z = small.rgba[layout.rows_of(layout.f82)]  # G, A: R, B one row up
    assert np.array_equal(block_Z[:-1, :, 1::2], block_Z[1:, :, 0::2])
    assert np.array_equal(block_Z[-1, :, 1::2], block_Z[-1, :, 0::2])
    # IOR blocks (s, E_g, A_r of GGX and Beckmann): B, A = R, G one row up
    for block in (small.rgba[layout.rows_of(k)] for k in layout.sliced()):
        assert np.array_equal(block[:-1, :, 2:], block[1:, :, :2])
        assert np.array_equal(block[-1, :, 2:], block[-1, :, :2])
    # corner blocks (2 Z, 2 Z + 1): block 0's E = A + B and E_eevee at (i, j), (i + 1, j),
    # (i, j + 1), (i + 1, j + 1), the last column and row repeating their own
    lobe = small.rgba[layout.rows_of(layout.lobe)]
    for block, values in ((small.rgba[layout.rows_of(layout.e_corners)], lobe[..., 0] + lobe[..., 1]),
                          (small.rgba[layout.rows_of(layout.e_eevee_corners)], lobe[..., 2])):
        for j in range(5):
            for i in range(5):
                i1, j1 = min(i + 1, 4), min(j + 1, 4)
                assert block[j, i].tolist() == [values[j, i], values[j, i1], values[j1, i], values[j1, i1]]
    assert 0.0 < small.bake_seconds < 60.0


def test_load_errors_name_the_file(tmp_path):
    missing = str(tmp_path / "missing.exr")
    with pytest.raises(luts.LUTError) as info:
        luts.load(missing)
    assert info.value.path == missing and info.value.problem.startswith("cannot be read (")
    rgba = TABLE.rgba[::-1].copy()
    rgba[1, 2, 3] = np.inf
    path = _write(tmp_path, rgba)
    with pytest.raises(luts.LUTError) as info:
        luts.load(path)
    assert info.value.path == path and info.value.problem == "1 values are NaN or infinite"


def test_reading_refuses_other_kinds_of_exr(tmp_path):
    import OpenEXR
    for name, channels, message in (
            ("half", {"RGBA": TABLE.rgba[:4, :4].astype(np.float16)}, "expected float channels R, G, B, A"),
            ("rgb", {"RGB": TABLE.rgba[:4, :4, :3]}, "expected float channels R, G, B, A, found ['RGB']")):
        path = str(tmp_path / f"{name}.exr")
        with OpenEXR.File({}, channels) as f:
            f.write(path)
        with pytest.raises(exr.EXRFormatError) as info:
            exr.read(path)
        assert str(info.value).startswith(message)


def uncompressed(tmp_path, channels, parts=1):
    import OpenEXR
    path = str(tmp_path / "passes.exr")
    header = {"compression": OpenEXR.NO_COMPRESSION}
    with OpenEXR.File([OpenEXR.Part(dict(header, name=f"p{i}"), {f"{i}.{k}": v for k, v in channels.items()})
                       for i in range(parts)]) as f:
        f.write(path)
    return bytearray(open(path, "rb").read())


def test_uncompressed_reader_names_damage(tmp_path):
    plane = np.arange(12, dtype=np.float32).reshape(3, 4)
    data = uncompressed(tmp_path, {"X": plane}, parts=2)
    good = exr.read_uncompressed(bytes(data))
    assert np.array_equal(good["0.X"], plane) and np.array_equal(good["1.X"], plane)
    # a chunk: part number, line y, byte count, the line; part 0's first line is 0, 1, 2, 3
    first_chunk = data.index(plane[0].tobytes()) - 12
    wrong_part = bytearray(data)
    wrong_part[first_chunk:first_chunk + 4] = (1).to_bytes(4, "little")
    with pytest.raises(exr.EXRFormatError, match="^chunk of another part in this part's offset table$"):
        exr.read_uncompressed(bytes(wrong_part))
    wrong_size = bytearray(data)
    wrong_size[first_chunk + 8:first_chunk + 12] = (15).to_bytes(4, "little")
    with pytest.raises(exr.EXRFormatError, match="^pixel data of the wrong size$"):
        exr.read_uncompressed(bytes(wrong_size))
    with pytest.raises(exr.EXRFormatError, match=r"^truncated or damaged \("):
        exr.read_uncompressed(bytes(data[:len(data) - 20]))
    with pytest.raises(exr.EXRFormatError, match="^only half and float channels are read here$"):
        exr.read_uncompressed(bytes(uncompressed(tmp_path, {"I": plane.astype(np.uint32)})))
    with pytest.raises(exr.EXRFormatError, match="^not an EXR file \\(bad magic number\\)$"):
        exr.read_uncompressed(b"x" + bytes(data))
    import OpenEXR
    window = (np.array([-2, -5], dtype=np.int32), np.array([1, -3], dtype=np.int32))
    header = {"compression": OpenEXR.NO_COMPRESSION, "dataWindow": window,
              "displayWindow": (np.zeros(2, np.int32), np.array([9, 9], np.int32))}
    with OpenEXR.File(header, {"X": plane}) as f:  # a data window that does not start at (0, 0)
        f.write(str(tmp_path / "window.exr"))
    lines = exr.read_uncompressed((tmp_path / "window.exr").read_bytes())["X"]
    assert np.array_equal(lines, plane)  # y = -5..-3 stored as rows 0..2


@pytest.mark.parametrize("ior", [1.5, 10.0])
def test_dielectric_compensation_on_a_constant_table(ior):
    """Every term of the dielectric's Kulla-Conty factor, on a table of known values where 1/E
    is large enough to show the dielectric Favg (Cycles: mix(F0 tint, 1, s) averaged, with s
    of Favg = (Fss - F0) / (1 - F0) clamped at 0, which IOR 10's fit below F0 needs)."""
    rgba = np.zeros((3 * 4, 4, 4), np.float32)
    rgba[:4] = [0.06, 0.04, 0.08, 0.5]  # A, B, E_eevee, Eavg
    rgba[4:, :, :2] = 0.3               # s in every IOR slice
    rgba[4:, :, 3] = 1.0
    table = luts.Table(rgba, {"cpbr_resolution": 4, "cpbr_z_slices": 3})
    tint = np.array([1.0, 0.5, 0.2])
    F0 = ((ior - 1.0) / (ior + 1.0)) ** 2
    single = 0.1 * (F0 * tint * 0.7 + 0.3)
    Fss = (ior - 1.0) / (4.08567 + 1.00071 * ior)
    s_avg = max((Fss - F0) / (1.0 - F0), 0.0)
    assert (s_avg == 0.0) == (ior == 10.0)
    F_avg = F0 * tint * (1.0 - s_avg) + s_avg
    expected = kulla_conty(single, F_avg, 0.1, 0.5)
    ours = shading.dielectric_albedo(table, ior, np.array(0.5), np.array(0.5), tint, 0.5)
    assert ours == pytest.approx(expected, rel=1e-6)


def test_complete_files_are_told_from_truncated_ones():
    with open(luts.SHIPPED_PATH, "rb") as f:
        data = f.read()
    exr.check_complete(data)  # 4096 lines, ZIP: 256 chunks of 16, all inside
    with pytest.raises(exr.EXRFormatError, match=r"^truncated \(pixel chunk 255 of 256 ends past the file\)$"):
        exr.check_complete(data[:-1])
    with pytest.raises(exr.EXRFormatError, match=r"^truncated \(pixel chunk [1-9]\d* of 256 ends past the file\)$"):
        exr.check_complete(data[:len(data) // 2])  # a cut through the pixels, past the first chunk
    offsets = data.index(b"\0", data.index(b"cpbr_z_slices")) + 1  # inside the last attribute
    with pytest.raises(exr.EXRFormatError, match=r"^truncated or damaged \("):
        exr.check_complete(data[:offsets + 100])  # the header or its offset table cut short


def test_completeness_check_refuses_what_is_no_table(tmp_path):
    plane = np.zeros((3, 4), np.float32)
    with pytest.raises(exr.EXRFormatError, match="^only single-part EXR files are tables$"):
        exr.check_complete(bytes(uncompressed(tmp_path, {"X": plane}, parts=2)))
    with open(luts.SHIPPED_PATH, "rb") as f:
        data = bytearray(f.read())
    at = data.index(b"compression\0compression\0") + len("compression\0compression\0") + 4
    data[at] = 10  # a compression OpenEXR does not have
    with pytest.raises(exr.EXRFormatError, match="^unknown compression 10$"):
        exr.check_complete(bytes(data))


def f82_fresnel(mu, F0, tint):
    """Cycles' fresnel_f82tint written out: Schlick minus b mu (1 - mu)^6."""
    f = 6.0 / 7.0
    b = (F0 + (1.0 - F0) * f ** 5) * (1.0 - tint) * 7.0 / f ** 6
    return F0 + (1.0 - F0) * (1.0 - mu) ** 5 - b * mu * (1.0 - mu) ** 6


@pytest.mark.parametrize("F0, tint", [(0.9, 0.5), (0.3, 0.0), (0.95, 1.0)])
def test_f82_tint_terms_follow_their_definition(F0, tint):
    b = shading.f82_factor(F0, tint)
    # at 82 deg (cos 1/7) the tinted Fresnel is Schlick's value there times the tint
    mu = 1.0 / 7.0
    schlick = F0 + (1.0 - F0) * (1.0 - mu) ** 5
    assert schlick - b * mu * (1.0 - mu) ** 6 == pytest.approx(schlick * tint, abs=1e-7)
    assert shading.F82_SCHLICK == pytest.approx(0.46266436, abs=1e-8)  # Cycles' constants
    assert shading.F82_SCALE == pytest.approx(17.6513846, abs=1e-6)
    # Favg closed form against 2 integral F mu dmu by quadrature
    assert shading.f82_average(F0, b) == pytest.approx(reference.average(lambda m: f82_fresnel(m, F0, tint)), abs=1e-9)


def test_a_tinted_metal_albedo_is_the_f82_fresnel_integrated():
    """F0 A + B - b C from the table against the F82 Fresnel integrated by the reference
    (compensation 0: single scattering only)."""
    F0, tint = np.array([0.95, 0.64, 0.54]), np.array([0.9, 0.5, 0.2])
    for NoV, roughness in ((0.9, 0.3), (0.5, 0.6), (0.2, 0.9)):
        got = shading.metal_albedo(TABLE, F0, NoV, roughness, compensation=0.0, tint=tint)
        for c in range(3):
            want = reference.albedo(NoV, roughness, count=1 << 16,
                                    fresnel=lambda m: f82_fresnel(m, F0[c], tint[c]))
            assert got[c] == pytest.approx(want, abs=3e-3), (NoV, roughness, c)
    untinted = shading.metal_albedo(TABLE, F0, 0.5, 0.5, compensation=1.0)
    A, B = TABLE.moments(0.5, 0.5)
    assert np.allclose(untinted, (F0 * A + B) * shading.compensation_factor(
        TABLE, shading.schlick_average(F0), 0.5, 0.5))


SHEEN_CYCLES = np.load(os.path.join(os.path.dirname(__file__), "sheen_cycles.npy"))  # tools/sheen_albedo.py


def test_the_sheen_albedo_fit_lands_on_cycles_furnace_measurement():
    from luts import sheen
    NoV, r, measured = SHEEN_CYCLES.T
    error = np.abs(sheen.albedo(NoV, r) - measured)
    assert error.max() <= 0.016 and np.sqrt((error ** 2).mean()) <= 0.0025
    assert np.abs(sheen.albedo(NoV, r, sheen.EEVEE_P, sheen.EEVEE_Q) - measured).max() >= 0.08  # EEVEE's fit


def test_the_sheen_albedo_fit_has_no_pole_and_stays_an_albedo():
    from luts import sheen
    NoV, r = np.meshgrid(np.linspace(0.0, 1.0, 201), np.linspace(0.0, 1.0, 201))
    assert sheen.polynomial(sheen.Q, NoV, r).min() > 0.5
    a = sheen.albedo(NoV, r)
    assert a.min() >= 0.0 and a.max() <= 0.8


def test_the_anisotropic_factor_follows_the_stretched_lobe_s_albedo():
    """E(r_eff) / E(r') against the azimuth-averaged albedo of Cycles' stretched lobe over its
    compensated isotropic albedo, integrated (integrals.anisotropic_albedo)."""
    R, A, NoV = (v.ravel() for v in np.meshgrid([0.2, 0.5, 0.8, 1.0], [0.3, 0.8, 1.0], [0.1, 0.5, 0.9, 1.0],
                                               indexing="ij"))
    alpha_x, alpha_y = shading.anisotropic_alphas(R, A)
    r_prime = (alpha_x * alpha_y) ** 0.25
    truth = integrals.anisotropic_albedo(NoV, alpha_x, alpha_y, count=1024, azimuths=8) / \
        np.maximum(TABLE.ess(NoV, r_prime), shading.E_MIN)
    error = np.abs(shading.anisotropic_factor(TABLE, NoV, R, A) / truth - 1)
    assert error.max() <= ANISOTROPY_BOUND
    assert np.abs(truth - 1).max() >= 0.2  # what there is to follow


def sphere_pixels(n=32):
    """N.V and the view's azimuth phi against Cycles' radial tangent (around Z) of each pixel
    of an orthographic sphere seen along +Y."""
    x, z = np.meshgrid((np.arange(n) + 0.5) / n * 2 - 1, (np.arange(n) + 0.5) / n * 2 - 1)
    inside = x ** 2 + z ** 2 < 0.98
    x, z = x[inside], z[inside]
    y = -np.sqrt(1 - x ** 2 - z ** 2)
    N, V = np.stack([x, y, z]), np.array([0.0, -1.0, 0.0])[:, None]
    T = np.stack([-y, x, 0 * x]) / np.hypot(x, y)
    NoV = (N * V).sum(axis=0)
    V_perp = (V - NoV * N) / np.linalg.norm(V - NoV * N, axis=0)
    return NoV, np.arccos(np.abs((V_perp * T).sum(axis=0)))


def test_the_anisotropic_factor_follows_the_view_azimuth_over_a_sphere():
    """Each pixel at its N.V and azimuth against the tangent: E(r_eff(N.V, phi)) over a sphere's
    disc within 1.5% of the stretched lobe's integrated albedo at roughness 0.3-1, anisotropy
    0.3-1, where the azimuth average reads up to 2.7% dark."""
    NoV, phi = sphere_pixels()
    found, averaged = [], []
    for R in (0.3, 0.6, 0.9, 1.0):
        for A in (0.3, 0.8, 1.0):
            alpha_x, alpha_y = shading.anisotropic_alphas(R, A)
            truth = integrals.anisotropic_albedo_at(NoV, alpha_x, alpha_y, phi, count=512).mean()
            for cos_2phi, out in ((np.cos(2 * phi), found), (0.0, averaged)):
                r_eff, _ = shading.anisotropic_roughness(R, A, NoV=NoV, cos_2phi=cos_2phi)
                out.append(np.maximum(TABLE.ess(NoV, r_eff), shading.E_MIN).mean() / truth - 1)
    assert np.abs(found).max() <= 0.015 and np.abs(averaged).max() >= 0.025


def test_an_isotropic_lobe_integrates_as_the_table():
    NoV, r = np.array([0.2, 0.6, 1.0]), np.array([0.3, 0.6, 0.9])
    assert np.allclose(integrals.anisotropic_albedo(NoV, r * r, r * r, count=4096, azimuths=2),
                       TABLE.ess(NoV, r), atol=2e-3)
    assert np.allclose(shading.anisotropic_factor(TABLE, NoV, r, 0.0), 1.0)


# Cycles' furnace albedo of a thin-film dielectric (black base, IOR 1.5, film IOR 1.33) on flat
# quads: rows (N.V, thickness nm, roughness, R, G, B), 256 samples (tools/thin_film_albedo.py);
# 4.5 and 4.2 read the same, 5.0 as 5.3
THIN_FILM_CYCLES = {name: np.load(os.path.join(os.path.dirname(__file__), f"thin_film_cycles_{version}.npy"))
                    for name, version in (("XYZ_FIT", "4.5"), ("REC709_FIT", "5.3"))}
CIE_1931 = np.load(os.path.join(os.path.dirname(__file__), "cie1931.npy"))  # nm, x, y, z (CIE 1931 2 deg)


def test_a_film_too_thin_to_interfere_is_the_bare_interface():
    from luts import microfacet, thin_film
    mu = np.linspace(0.02, 1.0, 50)
    bare = microfacet.fresnel_dielectric(mu, 1.5)[:, None]
    for model in (thin_film.XYZ_FIT, thin_film.REC709_FIT):
        assert np.abs(thin_film.reflectance(mu, 0.0, model=model) - bare).max() <= 1e-6
        assert np.abs(thin_film.reflectance(mu, 500.0, film_ior=1.0, model=model) - bare).max() <= 1e-6
        assert np.abs(thin_film.albedo_ratio(mu, 0.5, 0.0, model=model) - 1.0).max() <= 1e-6


def test_the_rec709_fit_follows_the_cie_curves_cycles_tabulates():
    """S(OPD) of the CIE 1931 curves through XYZ -> Rec.709, each normalised at OPD 0, integrated
    here: the fit within 0.04 (R), Belcour & Barla's XYZ fit 0.31 away."""
    from luts import thin_film
    wavelength, rgb = CIE_1931[:, 0], CIE_1931[:, 1:] @ thin_film.XYZ_TO_REC709.T
    OPD = np.linspace(0.0, 12000.0, 601)
    curves = (rgb * np.cos(2.0 * np.pi * OPD[:, None, None] / wavelength[:, None])).sum(axis=1) / rgb.sum(axis=0)
    assert np.abs(thin_film.sensitivity(OPD) - curves).max() <= 0.04
    assert np.abs(thin_film.sensitivity(OPD, model=thin_film.XYZ_FIT) - curves).max() >= 0.3


@pytest.mark.parametrize("model", ["XYZ_FIT", "REC709_FIT"])
def test_the_film_lands_on_cycles_mirror_reflectance(model):
    """At roughness 0 the quad reflects the film's reflectance at N.V (4.5: 2e-6, 5.3: 4e-4)."""
    from luts import microfacet, thin_film
    (NoV, thickness, r), measured = THIN_FILM_CYCLES[model][:, :3].T, THIN_FILM_CYCLES[model][:, 3:]
    mirror = r == 0.0
    film = thin_film.reflectance(NoV[mirror], thickness[mirror], model=getattr(thin_film, model))
    assert np.abs(film - measured[mirror]).max() <= 5e-4
    bare = microfacet.fresnel_dielectric(NoV[mirror], 1.5)[:, None]
    assert np.abs(bare - measured[mirror]).max() >= 0.03  # what the film changes


@pytest.mark.parametrize("model", ["XYZ_FIT", "REC709_FIT"])
def test_the_film_ratio_follows_the_lobe_integral_and_cycles(model):
    """albedo_ratio x the dielectric albedo against the filmed Fresnel integrated over the lobe
    (error of the mean albedo, worst channel): 3.2% (3.6%) on average, at most 14% (17%; N.V 0.15), where
    the ratio at N.V alone is 14% off; against Cycles (compensated) 3.4% (5.3) and 3.8% (4.5) on
    average, where the bare dielectric is 68% and 70% away."""
    from luts import integrals, microfacet, thin_film
    sensitivity = getattr(thin_film, model)
    (NoV, thickness, r), measured = THIN_FILM_CYCLES[model][:, :3].T, THIN_FILM_CYCLES[model][:, 3:]
    lobe = integrals._Lobe(NoV, r, 4096)
    filmed = (lobe.weight[..., None] * thin_film.reflectance(lobe.VoH, thickness[:, None], model=sensitivity)).mean(axis=1)
    bare = lobe.mean(lobe.weight * microfacet.fresnel_dielectric(lobe.VoH, 1.5))[:, None]

    def error(albedo, truth):
        return np.abs(albedo - truth).max(axis=1) / truth.mean(axis=1)
    ours = error(bare * thin_film.albedo_ratio(NoV, r, thickness, model=sensitivity), filmed)
    at_NoV = thin_film.reflectance(NoV, thickness, model=sensitivity) / microfacet.fresnel_dielectric(NoV, 1.5)[:, None]
    assert ours.mean() <= 0.04 and ours.max() <= 0.18
    assert error(bare * at_NoV, filmed).mean() >= 0.12
    compensated = shading.dielectric_albedo(TABLE, 1.5, NoV, r)
    assert error(compensated * thin_film.albedo_ratio(NoV, r, thickness, model=sensitivity), measured).mean() <= 0.042
    assert error(compensated, measured).mean() >= 0.6


def test_the_lobe_view_fit_is_what_its_constants_say():
    from luts import thin_film
    mean_c, spread_c, NoV, r, mean, spread = thin_film.fit_lobe_view()
    assert np.abs(mean_c - np.array(thin_film.VOH_MEAN)).max() <= 2e-3
    assert np.abs(spread_c - np.array(thin_film.VOH_SPREAD)).max() <= 2e-3
    fitted_mean, fitted_spread = thin_film.lobe_view(NoV, r)
    assert np.abs(fitted_mean - mean).max() <= 0.015 and np.abs(fitted_spread - spread).max() <= 0.01


@pytest.mark.parametrize("thickness, film_ior, ior", [(1e5, 1.33, 1.5), (500.0, 1.0, 1.5), (500.0, 2.0, 1.2),
                                                      (500.0, 1.33, 1e-4), (30.0, 3.0, 1.5), (0.0, 1.33, 1.0)])
def test_the_film_stays_a_reflectance_in_hard_cases(thickness, film_ior, ior):
    from luts import thin_film
    mu = np.linspace(0.0, 1.0, 41)
    for model in (thin_film.XYZ_FIT, thin_film.REC709_FIT):
        film = thin_film.reflectance(mu, thickness, film_ior, ior, model=model)
        ratio = thin_film.albedo_ratio(mu, 0.7, thickness, film_ior, ior, model=model)
        assert np.isfinite(film).all() and film.min() >= 0.0 and film.max() <= 1.0
        assert np.isfinite(ratio).all() and ratio.min() >= 0.0
    for F0 in (0.0, 0.5, 1.0):  # a black, a grey and a white metal, whose n runs to infinity
        metal = thin_film.metal_reflectance(mu, thickness, np.full(3, F0), np.full(3, F0 + (1 - F0) * shading.F82_SCHLICK),
                                            film_ior)
        assert np.isfinite(metal).all() and metal.min() >= 0.0 and metal.max() <= 1.0, F0


# Cycles' furnace albedo of its Principled glass (Multiscatter GGX, Transmission Weight 1) on flat
# quads seen only by the camera: rows (N.V, IOR, base, specular tinted, roughness, R, G, B), 256
# samples (tools/glass_albedo.py, TINT (1, 0.5, 0.25) where tinted), Blender 5.3.0
GLASS_CYCLES = np.load(os.path.join(os.path.dirname(__file__), "glass_cycles_5.3.npy"))


def test_the_glass_lands_on_cycles_glass():
    """Reflection and refraction, compensated by the glass's E_g and Eavg_g with Favg the
    transmission tint: within 0.0025 of Cycles (a grazing mirror of IOR 2), where the glass's
    single scattering is 0.30 away and the white lobe's E and Eavg in place of the glass's 2.0."""
    NoV, ior, base, tinted, roughness = GLASS_CYCLES[:, :5].T
    tint = np.where(tinted[:, None] > 0, np.array((1.0, 0.5, 0.25)), 1.0)
    reflection, refraction = shading.glass(TABLE, ior, NoV, roughness, base[:, None] * np.ones(3), tint)
    cycles = GLASS_CYCLES[:, 5:]
    assert np.abs(reflection + refraction - cycles).max() <= 0.003
    white = (base == 1.0) & (tinted == 0.0)
    assert np.abs(cycles[white] - 1.0).max() <= 0.003  # what a white glass is: invisible
    # a Specular Tint lowers the reflection and Cycles refracts the rest: a white rough glass gains
    assert cycles[(tinted > 0) & (base == 1.0)].max() >= 1.01


def test_the_glass_interior_fits_hold_their_integrals():
    """GLASS_INSIDE_LOSS and GLASS_OUTSIDE_TRANSMISSION, which the node evaluates: refitted, what
    the constants say; within 0.009 (Ebar_in) and 0.006 (Tbar_in eta^2) of the integrals over IOR
    1.01-3. The integral keeps reciprocity: seen from inside, Tbar_in eta^2 is the outside's Tbar."""
    loss, transmission, roughness, x, E, T = shading.fit_glass_inside()
    assert np.abs(loss - np.array(shading.GLASS_INSIDE_LOSS)).max() <= 1e-4 * np.abs(loss).max()
    assert np.abs(transmission - np.array(shading.GLASS_OUTSIDE_TRANSMISSION)).max() <= 1e-4 * np.abs(transmission).max()
    E_fit, T_fit = shading.glass_inside_average(roughness, 1.0 / x)
    assert np.abs(E_fit - E).max() <= 0.009 and np.abs((T_fit - T) / x ** 2).max() <= 0.006
    assert np.abs(E[:, 0] - 1.0).max() <= 1e-3  # a smooth interface loses nothing, reflecting or not
    for eta in (1.2, 2.0):
        _, T_in = integrals.glass_inside_average([0.3, 0.8], eta, 2048)
        mu, w = np.polynomial.legendre.leggauss(32)
        mu, w = 0.5 * (mu + 1.0), 0.5 * w
        lobe = integrals._Lobe(np.tile(mu, 2), np.repeat([0.3, 0.8], 32), 2048)
        T_out = 2.0 * np.sum(integrals.glass_albedo(lobe, eta)[1].reshape(2, 32) * mu * w, axis=-1)
        assert np.abs(T_in * eta ** 2 - T_out).max() <= 0.003


def test_the_first_meeting_inside_fits_hold_their_integrals():
    """GLASS_FIRST_TRANSMITTED and GLASS_FIRST_LOSS, which the node evaluates: refitted, what the
    constants say; the interior's M from them within 5% of M from the integrals at IOR 1.09-3,
    roughness 0.2-1, N.V 0.1-1 and c = 0.3 (measured 4.4%; 12% at IOR 1.01, where a grazing
    first meeting's loss bends sharply), 1.1% on average. A smooth sphere's first meeting is at
    the angle the light entered at: it lets out 1 - F(N.V) and keeps all."""
    transmitted, loss, NoV, roughness, x, E1, t1 = shading.fit_glass_first()
    for fitted, constants in ((transmitted, shading.GLASS_FIRST_TRANSMITTED), (loss, shading.GLASS_FIRST_LOSS)):
        assert np.abs(fitted - np.array(constants)).max() <= 1e-4 * np.abs(fitted).max()
    E, T = shading.glass_inside_average(roughness, 1.0 / x)
    E1_fit, t1_fit = shading.glass_first_meeting(NoV, roughness, 1.0 / x)

    def interior(E1, t1):
        M_avg, e1 = shading._spread_interior(E, T, E1, 0.3, 1.0)
        return e1 * (t1 + (1.0 - t1) * M_avg)
    error = np.abs(interior(E1_fit, t1_fit) / interior(E1, t1) - 1.0)
    held = (x < 0.95) & (roughness >= 0.2) & (NoV >= 0.1)
    assert error[held].max() <= 0.05 and error.mean() <= 0.011
    smooth = roughness == 0.0
    assert np.abs(t1[smooth] - (1.0 - microfacet.fresnel_dielectric(NoV[smooth], 1.0 / x[smooth]))).max() <= 0.05
    assert np.abs(E1[smooth] - 1.0).max() <= 1e-9


# Cycles' Principled glass spheres rendered as the solids they are (scenes/measure.solid_cycles:
# 64 bounces, Filter Glossy off), read in bands of N.V: rows (IOR, base R, G, B, roughness, N.V,
# R, G, B), 256 samples (tools/glass_albedo.py --solid), Blender 5.3.0
GLASS_SOLID_CYCLES = np.load(os.path.join(os.path.dirname(__file__), "glass_solid_cycles_5.3.npy"))


def test_a_rough_tinted_solid_glass_lands_on_cycles_solid():
    """The surface's reflection and its refraction tinted c once more and by the interior's M(c):
    tinted, within 6% of Cycles' solid (measured 5.3%, the rim at roughness 0.6; 5.9% with Cycles'
    loss inside, ``glass_cycles_kept``), 1.5% on average over every sphere (1.0%, 0.87% with the
    loss), where the two interfaces' c^2 alone read up to 103% over it, 14% on average, and the
    interior with its first meeting spread as the later ones 11.7% and 3.1%. A white glass is
    M = 1 (Cycles' white solids of IOR 1.2 and 1.5 within 1.4% of 1; of IOR 2, 0.92 at roughness
    1, 8.4% from M = 1, 3.4% with the loss)."""
    ior, base, roughness, NoV = GLASS_SOLID_CYCLES[:, 0], GLASS_SOLID_CYCLES[:, 1:4], GLASS_SOLID_CYCLES[:, 4], \
        GLASS_SOLID_CYCLES[:, 5]
    cycles = GLASS_SOLID_CYCLES[:, 6:]
    reflection, refraction = shading.glass(TABLE, ior, NoV, roughness, base)
    interior = shading.glass_interior(NoV, roughness, ior, base)
    error = np.abs(shading.solid_glass(TABLE, ior, NoV, roughness, base) / cycles - 1.0)
    lost = np.abs(shading.solid_glass(TABLE, ior, NoV, roughness, base, shading.GLASS_CYCLES_LOSS["5.3"]) / cycles - 1.0)
    squared_only = np.abs((reflection + refraction * np.sqrt(base)) / cycles - 1.0)
    white = base[:, 0] == 1.0
    assert error[~white].max() <= 0.06 and error.max() <= 0.09 and error.mean() <= 0.015
    assert lost[~white].max() <= 0.065 and lost[white].max() <= 0.04 and lost.mean() <= 0.01
    assert squared_only.max() >= 0.9 and squared_only.mean() >= 0.1
    assert np.abs(interior[white] - 1.0).max() <= 1e-6
    assert np.abs(cycles[white & (ior < 2.0)] - 1.0).max() <= 0.015
    smooth = shading.glass_interior(np.linspace(0.0, 1.0, 5), 0.0, 1.5, np.array([0.8, 0.3, 0.1]))
    assert np.abs(smooth - 1.0).max() <= 1e-3


# (0.1, 3.0, 0.1): where the spread fit's Ebar_in would read 1.0008 uncapped (M 1.004)
@pytest.mark.parametrize("roughness, ior, base", [(1.0, 1.0001, 0.0), (1.0, 1e6, 0.5), (1.0, 3.0, 1e-9),
                                                  (2.0, 1.5, 0.5), (-1.0, 1.5, 0.5), (0.1, 3.0, 0.1)])
def test_the_glass_interior_stays_a_fraction_in_hard_cases(roughness, ior, base):
    interior = shading.glass_interior(np.linspace(-1.0, 2.0, 13)[:, None], roughness, ior, np.full(3, base))
    assert np.isfinite(interior).all() and interior.min() >= 0.0 and interior.max() <= 1.0 + 1e-6


def test_a_bubble_has_no_interior_to_lose_light_in():
    assert np.array_equal(shading.glass_interior(0.5, 0.9, 0.75, np.array([0.8, 0.3, 0.1])), np.ones(3))


# n, k per channel (550 / 650, 550, 450 nm; refraction indices from published optical constants)
CONDUCTORS = {"gold": ((0.18299, 0.42108, 1.3734), (3.4242, 2.3459, 1.7704)),
              "copper": ((0.27105, 0.67693, 1.3164), (3.6092, 2.6248, 2.2921)),
              "aluminium": ((1.3456, 0.96521, 0.61722), (7.4746, 6.3995, 5.3031)),
              "silver": ((0.155, 0.117, 0.138), (4.83, 3.12, 2.15)),
              "iron": ((2.91, 2.95, 2.59), (3.08, 2.93, 2.77))}


def test_the_conductor_fresnel_is_the_dielectric_one_without_extinction_and_known_at_normal_incidence():
    mu = np.linspace(0.01, 1.0, 50)
    assert np.allclose(microfacet.fresnel_conductor(1.5, 0.0, mu), microfacet.fresnel_dielectric(mu, 1.5), atol=1e-9)
    n, k = np.array(CONDUCTORS["gold"])
    assert np.allclose(microfacet.fresnel_conductor(n, k, 1.0), ((n - 1) ** 2 + k ** 2) / ((n + 1) ** 2 + k ** 2))


@pytest.mark.parametrize("metal", CONDUCTORS)
def test_the_fitted_f82_metal_reflects_what_the_conductor_reflects_over_a_sphere(metal):
    """Over a sphere's disc (N.V weighted) the F82 metal's albedo F0 A + B - b C is within 0.6%
    of the conductor's exact one at every roughness, each channel (the F82 curve through F(0)
    and F(82 deg) reads 2.2% off on gold's blue)."""
    n, k = CONDUCTORS[metal]
    F0, tint = conductor.f82_metal(n, k)
    NoV = (np.arange(48) + 0.5) / 48
    for roughness in (0.05, 0.3, 0.7, 1.0):
        lobe = integrals._Lobe(NoV, np.full_like(NoV, roughness), 4096)
        A, B = integrals.schlick_moments(lobe)
        C = integrals.f82_moment(lobe)
        for channel in range(3):
            exact = integrals.conductor_albedo(lobe, n[channel], k[channel])
            b = shading.f82_factor(F0[channel], tint[channel])
            fitted = F0[channel] * A + B - b * C
            assert np.sum(fitted * NoV) / np.sum(exact * NoV) == pytest.approx(1.0, abs=0.006), (roughness, channel)


# Cycles' furnace albedo of metals under a film (film IOR 1.33) on flat quads: rows (metal, N.V,
# thickness nm, roughness, R, G, B), metal an index of tools/thin_film_albedo.METALS (base colour,
# specular tint), 256 samples (``./dev fixtures thin-film-metal``, 5.3.0)
THIN_FILM_METAL_CYCLES = np.load(os.path.join(os.path.dirname(__file__), "thin_film_metal_cycles_5.3.npy"))
FILMED_METALS = [((0.8, 0.8, 0.8), (1.0, 1.0, 1.0)), ((1.0, 0.766, 0.336), (1.0, 1.0, 1.0)),
                 ((0.955, 0.638, 0.538), (0.9, 0.6, 0.5))]


def filmed_metal_rows():
    """(N.V, thickness, roughness, F0, tint, F82 in air, Cycles' albedo) of the fixture's rows."""
    rows = THIN_FILM_METAL_CYCLES
    F0 = np.array([FILMED_METALS[int(i)][0] for i in rows[:, 0]])
    tint = np.array([FILMED_METALS[int(i)][1] for i in rows[:, 0]])
    return rows[:, 1], rows[:, 2], rows[:, 3], F0, tint, tint * (F0 + (1.0 - F0) * shading.F82_SCHLICK), rows[:, 4:]


def test_the_sensitivity_s_imaginary_part_follows_the_cie_curves():
    """Im S(OPD), the colour of sin(2 pi OPD / lambda), which a conductor's complex phases read:
    the REC709 fit's sines within 0.04 of the curves, as its cosines."""
    from luts import thin_film
    wavelength, rgb = CIE_1931[:, 0], CIE_1931[:, 1:] @ thin_film.XYZ_TO_REC709.T
    OPD = np.linspace(0.0, 12000.0, 601)
    phase = 2.0 * np.pi * OPD[:, None, None] / wavelength[:, None]
    sines = (rgb * np.sin(phase)).sum(axis=1) / rgb.sum(axis=0)
    assert np.abs(thin_film.sensitivity_phasor(OPD)[1] - sines).max() <= 0.04


def test_a_metal_film_lands_on_cycles_mirror_reflectance():
    """At roughness 0 the quad reflects the filmed metal at N.V: within 2e-3 (measured 1.5e-3;
    the sines' sign flipped: 0.23), where the bare metal is up to 0.28 away."""
    from luts import thin_film
    NoV, thickness, r, F0, tint, F82, measured = filmed_metal_rows()
    mirror = r == 0.0
    film = thin_film.metal_reflectance(NoV[mirror], thickness[mirror], F0[mirror], F82[mirror])
    assert np.abs(film - measured[mirror]).max() <= 2e-3
    assert np.abs(f82_fresnel(NoV[mirror, None], F0[mirror], tint[mirror]) - measured[mirror]).max() >= 0.2


def test_the_metal_film_difference_follows_the_lobe_integral_and_cycles():
    """The bare metal's single scattering plus E x the film's difference at the lobe's mean V.H,
    compensated as the bare metal, against Cycles: worst channel's relative error per quad, mean
    over N.V and thicknesses (measured 1.0% / 2.0% / 4.0% at roughness 0.1 / 0.3 / 0.6, the bare
    metal 23-28%); the filmed Fresnel integrated over the lobe instead, within 0.6% of Cycles at
    every quad (measured 0.5%)."""
    from luts import thin_film
    NoV, thickness, r, F0, tint, F82, measured = filmed_metal_rows()
    bare = np.stack([shading.metal_albedo(TABLE, F0[i], NoV[i], r[i], tint=tint[i]) for i in range(len(r))])
    single = np.stack([shading.metal_albedo(TABLE, F0[i], NoV[i], r[i], compensation=0.0, tint=tint[i])
                       for i in range(len(r))])
    ours = bare * (1.0 + TABLE.ess(NoV, r)[:, None] * thin_film.metal_difference(NoV, r, thickness, F0, tint) / single)
    lobe = integrals._Lobe(NoV, r, 2048)
    weight = lobe.weight[..., None]  # (quad, sample, channel)
    filmed = (weight * thin_film.metal_reflectance(lobe.VoH, thickness[:, None], F0[:, None], F82[:, None])).mean(axis=1)
    single_bare = (weight * f82_fresnel(lobe.VoH[..., None], F0[:, None], tint[:, None])).mean(axis=1)

    def error(albedo):
        return np.abs(albedo / measured - 1.0).max(axis=1)
    for roughness, bound in ((0.1, 0.013), (0.3, 0.025), (0.6, 0.05)):
        rows = r == roughness
        assert error(ours)[rows].mean() <= bound and error(bare)[rows].mean() >= 0.2, roughness
    assert error(bare * filmed / single_bare).max() <= 0.006


def test_the_gulbrandsen_metal_gives_the_film_the_conductor_s_own_n_and_k():
    from luts import thin_film
    for n, k in CONDUCTORS.values():
        F0, tint = np.array(conductor.gulbrandsen_metal(n, k))
        assert np.allclose(thin_film.gulbrandsen_nk(F0, tint * (F0 + (1.0 - F0) * shading.F82_SCHLICK)), (n, k),
                           atol=1e-9)
        assert np.allclose(F0, microfacet.fresnel_conductor(np.array(n), np.array(k), 1.0))


# Cycles' Refraction BSDF (white, GGX) rendered as solid spheres in a white furnace: rows (IOR,
# roughness, N.V, R, G, B), N.V the mean of a band of the disc or -1 for the whole disc, 256
# samples (``./dev fixtures refraction``, 5.3.0)
REFRACTION_CYCLES = {distribution: np.load(os.path.join(os.path.dirname(__file__), name)) for distribution, name in
                     (("GGX", "refraction_solid_cycles_5.3.npy"), ("BECKMANN", "refraction_beckmann_solid_cycles_5.3.npy"))}
OTHER_DISTRIBUTION = {"GGX": "BECKMANN", "BECKMANN": "GGX"}


@pytest.mark.parametrize("distribution", REFRACTION_CYCLES)
def test_a_refraction_only_sphere_lands_on_cycles_solid(distribution):
    """In, then out or never (no Fresnel, total internal reflection ends the path): the model
    within 0.017 of Cycles' bands of N.V (measured GGX 0.015, Beckmann 0.0166, where A falls
    fastest across a band; 0.0013 / 0.0014 on average; the bands read from 1 down to 0.17 of the
    world), the other distribution's model 0.08 off on average; a smooth sphere returns all its
    light, to the rim."""
    ior, r, NoV, measured = (REFRACTION_CYCLES[distribution][:, column] for column in range(4))
    bands = NoV >= 0.0  # the rows of whole discs hold N.V -1
    model = refraction.solid_sphere(NoV[bands], r[bands], ior[bands], distribution=distribution)
    other = refraction.solid_sphere(NoV[bands], r[bands], ior[bands], 512, 64, OTHER_DISTRIBUTION[distribution])
    assert np.abs(model - measured[bands]).max() <= 0.017 and np.abs(model - measured[bands]).mean() <= 0.002
    assert np.abs(other - measured[bands]).mean() >= 0.05
    assert measured[bands].min() <= 0.35
    assert np.allclose(refraction.solid_sphere(np.linspace(1e-3, 1.0, 21), 0.0, np.array([[1.5], [2.42]]),
                                               distribution=distribution), 1.0, atol=2e-3)


@pytest.mark.parametrize("distribution", REFRACTION_CYCLES)
def test_the_table_s_refraction_only_sphere_lands_on_cycles_solid(distribution):
    """A_r as the node reads it (GGX blocks 2 Z + 2 + k, Beckmann 3 Z + 1 + k, linear between IOR
    slices): within 0.017 of Cycles' bands (measured GGX 0.0138, Beckmann 0.0137) and 0.002 on
    average (0.0016, 0.0017); within 0.006 of the model (GGX 0.0046), Beckmann's 0.012 (0.0111, at
    IOR 2.42, roughness 0.5, N.V 0.975, between the table's nodes, where Cycles reads the model's);
    a smooth sphere whole, to the rim."""
    ior, r, NoV, measured = (REFRACTION_CYCLES[distribution][:, column] for column in range(4))
    bands = NoV >= 0.0
    looked_up = TABLE.refraction_albedo(NoV[bands], r[bands], ior[bands], distribution)
    error = np.abs(looked_up - measured[bands])
    assert error.max() <= 0.017 and error.mean() <= 0.002
    assert np.abs(looked_up - refraction.solid_sphere(NoV[bands], r[bands], ior[bands], distribution=distribution)
                  ).max() <= {"GGX": 0.006, "BECKMANN": 0.012}[distribution]
    assert np.allclose(TABLE.refraction_albedo(np.linspace(0.0, 1.0, 11), 0.0, 1.5, distribution), 1.0, atol=2e-3)


# Cycles' white solid glass (Principled, Transmission Weight 1) at IOR 1.1 to 3, rows as
# GLASS_SOLID_CYCLES's, 128 samples (tools/glass_albedo.py --white), per release fitted
GLASS_WHITE_CYCLES = {version: np.load(os.path.join(os.path.dirname(__file__), f"glass_white_cycles_{version}.npy"))
                      for version in ("4.2", "5.3")}


@pytest.mark.parametrize("version", GLASS_WHITE_CYCLES)
def test_cycles_loss_inside_a_rough_high_ior_glass_is_what_its_fit_says(version):
    """Cycles' white solid reads 0.6-1.0 of the world (IOR 3 at roughness 1 the darkest), where
    the model keeps 1: with the fitted w spread over the meetings inside within 0.075 of each band
    (measured 0.068, IOR 3 at roughness 0.2 near grazing, which w does not follow in N.V) and
    0.012 on average (0.008 on 5.3, 0.010 on 4.2; 0.053 and 0.065 without w); the shipped
    coefficients are the fit's."""
    samples = GLASS_WHITE_CYCLES[version]
    loss, fitted = shading.fit_glass_cycles_loss(samples, TABLE)
    assert np.abs(loss - np.array(shading.GLASS_CYCLES_LOSS[version])).max() <= 1e-4
    error = np.abs(fitted - samples[:, 6])
    assert error.max() <= 0.075 and error.mean() <= 0.012
    reflection, refraction = shading.glass(TABLE, samples[:, 0], samples[:, 5], samples[:, 4], np.ones((len(samples), 3)))
    assert np.abs(reflection[:, 0] + refraction[:, 0] - samples[:, 6]).mean() >= 0.05
    assert samples[:, 6].min() <= 0.65
    r = np.linspace(0.0, 1.0, 11)
    for ior in (1.0001, 1.5, 2.42, 10.0):  # w in [0, 1], 1 on a smooth glass
        kept = shading.glass_cycles_kept(r, ior, shading.GLASS_CYCLES_LOSS[version])
        assert kept.min() >= 0.0 and kept.max() <= 1.0 and kept[0] == 1.0
