"""The table maths, numpy only (no Blender needed for any of these)."""

import os
import subprocess
import sys

import numpy as np
import pytest

import luts
from luts import exr
from luts.integrals import _Lobe, ndf_sampled_albedo

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TABLE = luts.load()


def independent_ess(NoV, roughness, count=1 << 18, seed=1):
    """E by NDF (not visible-normal) importance sampling with jittered random strata:
    neither the table's sampling scheme nor its point set."""
    rng = np.random.default_rng(seed)
    side = int(np.sqrt(count))
    i, j = np.meshgrid(np.arange(side), np.arange(side))
    u1 = ((i + rng.random(i.shape)) / side).ravel()
    u2 = ((j + rng.random(j.shape)) / side).ravel()
    return ndf_sampled_albedo(NoV, max(roughness * roughness, 1e-8), u1, u2)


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
    reference = np.array([independent_ess(mu, roughness) for mu in NoV])
    error = np.abs(TABLE.ess(NoV, roughness) - reference)
    assert error.max() <= 2e-3, (roughness, error)


def test_ess_known_values():
    # mirror: all energy kept; white rough metal at normal incidence keeps 30.7% (design notes)
    assert TABLE.ess(np.linspace(0.0, 1.0, 11), 0.0) == pytest.approx(1.0, abs=1e-4)
    assert TABLE.ess(1.0, 1.0) == pytest.approx(0.307, abs=1e-3)
    A, B = TABLE.moments(1.0, 0.0)
    assert (A, B) == pytest.approx((1.0, 0.0), abs=1e-5)  # Fc = 0 at V.H = 1


@pytest.mark.parametrize("roughness", [0.0, 0.3, 0.6, 1.0])
def test_eavg_matches_quadrature_of_independent_estimate(roughness):
    x, w = np.polynomial.legendre.leggauss(24)
    mu, w = 0.5 * (x + 1.0), 0.5 * w
    E = np.array([independent_ess(m, roughness, count=1 << 16) for m in mu])
    assert TABLE.eavg(roughness) == pytest.approx(2.0 * np.sum(E * mu * w), abs=2e-3)


def test_eevee_albedo_is_separable_smith():
    # E_eevee uses G1(V) G1(L): equal to E at normal incidence, darker towards grazing
    assert TABLE.eevee_albedo(1.0, 1.0) == pytest.approx(TABLE.ess(1.0, 1.0), abs=2e-3)
    assert TABLE.eevee_albedo(0.6, 1.0) / TABLE.ess(0.6, 1.0) == pytest.approx(0.932, abs=5e-3)


def test_dielectric_albedo_matches_direct_integral():
    lobe = _Lobe([0.3, 0.8, 1.0], [0.5, 0.2, 1.0], 1 << 16)
    from luts.integrals import dielectric_albedo
    for ior in (1.33, 1.5, 2.4):
        direct = dielectric_albedo(lobe, ior)
        table = TABLE.dielectric_albedo(np.array([0.3, 0.8, 1.0]), np.array([0.5, 0.2, 1.0]), ior)
        assert np.abs(table - direct).max() <= 2e-3, ior  # the E target; z slices interpolate linearly


def test_lookups_beyond_the_domain_clamp():
    NoV = np.array([-1.0, -1e-3, 0.0, 1e-6, 1.0, 1.5])
    for roughness in (-1.0, 0.0, 1e-6, 1.0, 2.0):
        for value in (TABLE.ess(NoV, roughness), TABLE.eevee_albedo(NoV, roughness),
                      TABLE.dielectric_albedo(NoV, roughness, np.array([0.5, 1.0, 1.5, 100.0, -1.0, 1e9]))):
            assert np.all(np.isfinite(value)) and np.all(value >= 0.0) and np.all(value <= 1.0 + 1e-6)
    assert TABLE.ess(-1.0, 0.5) == TABLE.ess(luts.NOV_MIN, 0.5)
    assert TABLE.ess(0.5, 2.0) == TABLE.ess(0.5, 1.0)


def test_shipped_table_is_reproducible():
    rebaked = luts.bake()
    assert rebaked.metadata == TABLE.metadata
    assert np.abs(rebaked.rgba - TABLE.rgba).max() <= 1e-6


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
    with pytest.raises(exr.EXRFormatError, match="only uncompressed files"):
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
