"""Road variants: a road file with another seed, scale, PSD reading or TOML field."""

from __future__ import annotations

import math

import numpy as np
import pytest

from unsprung.errors import InputError
from unsprung.road import load_road
from unsprung.road.variant import RoadVariant, applicable

ROAD = (
    'name = "rough"\ndescription = "20 m of power-law roughness"\nlength_m = 20.0\n'
    "width_m = 4.0\nseed = 7\nlead_in_m = 10.0\ntaper_m = 2.0\nrun_out_m = 6.0\n"
    "[surface.roughness]\nA_m3 = 3.0e-5\nn = 2.5\nband_cpm = [0.1, 20.0]\n"
)


@pytest.fixture
def rough(tmp_path):
    path = tmp_path / "rough.toml"
    path.write_text(ROAD)
    return str(path)


def test_psd_conventions_rescale_a_by_their_closed_forms(rough):
    a = {c: RoadVariant(rough, psd_convention=c).spec().roughness.A_m3
         for c in ("one-sided-cpm", "two-sided-cpm", "one-sided-radpm")}  # fmt: skip
    assert a["one-sided-cpm"] == 3.0e-5
    assert a["two-sided-cpm"] == pytest.approx(6.0e-5)  # one-sided = 2 × two-sided
    # G_φ(φ) = 2π·G_Ω(2πφ) = A·(2π)^(1-n)·φ^-n: for n = 2.5, (2π)^-1.5 = 0.06349
    assert a["one-sided-radpm"] == pytest.approx(3.0e-5 * 0.0634936359, rel=1e-8)


def test_seed_and_scale_change_the_heights_as_asked(rough):
    plain = RoadVariant(rough).load(use_cache=False)
    other = RoadVariant(rough, seed=8).load(use_cache=False)
    assert not np.allclose(plain.z, other.z)
    assert RoadVariant(rough, seed=7).spec() == RoadVariant(rough).spec()  # the file's own
    half = RoadVariant(rough, scale=0.5).load(use_cache=False)
    np.testing.assert_array_equal(half.z, 0.5 * plain.z)
    assert half.A_spec == pytest.approx(0.25 * plain.A_spec)


def test_overrides_reach_every_matching_list_entry():
    v = RoadVariant("gerotek_potholes", overrides=(("surface.features.*.length_m", 1.6),))
    assert [f["length_m"] for f in v.spec().features] == [1.6, 1.6]
    first = RoadVariant("gerotek_potholes", overrides=(("surface.features.0.length_m", 1.6),))
    assert [f["length_m"] for f in first.spec().features] == [1.6, 0.8]
    with pytest.raises(InputError, match=r"surface.features.5.length_m: '5' is not an entry"):
        RoadVariant("gerotek_potholes", overrides=(("surface.features.5.length_m", 1.0),)).spec()
    with pytest.raises(InputError, match="has no random layer to seed"):
        RoadVariant(str(load_road("flat").source), seed=3).spec()


def test_applicable_keeps_only_the_fields_a_road_has():
    changes = (("surface.features.*.spacing_m", 1.5), ("surface.roughness.band_cpm", [0.2, 20.0]))
    assert applicable("gerotek_parallel_corrugations", changes) == (
        ("surface.features.*.spacing_m", 1.5),
        ("surface.roughness.band_cpm", (0.2, 20.0)),
    )
    assert applicable("gerotek_fatigue", changes) == (("surface.roughness.band_cpm", (0.2, 20.0)),)
    assert math.isclose(
        RoadVariant("gerotek_fatigue", overrides=applicable("gerotek_fatigue", changes))
        .spec()
        .roughness.band_cpm[0],
        0.2,
    )


def test_a_malformed_road_file_is_one_line_through_a_variant_too(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n[surface\n')
    with pytest.raises(InputError, match=r"bad.toml: invalid TOML: .*line 2"):
        RoadVariant(str(bad), seed=3).spec()
    with pytest.raises(InputError, match="invalid TOML"):
        applicable(str(bad), (("surface.roughness.n", 2.0),))


def test_a_scale_and_slope_offset_reshape_the_random_layer_as_the_psd_says(rough):
    from unsprung.road.spectrum import fit_power_law, track_psd

    plain = RoadVariant(rough).load(use_cache=False)
    four = RoadVariant(rough, a_scale=4.0).load(use_cache=False)
    # the same phases with 4 × the PSD: every height twice (and the spec's A 4 ×)
    np.testing.assert_allclose(four.z, 2.0 * plain.z, rtol=1e-9, atol=1e-15)
    assert four.A_spec == pytest.approx(4.0 * 3.0e-5)
    # a tilt of -0.5 pivots at 1 cycle/m: the built track's fitted slope is n - 0.5
    # (5 % : the fit of one 20 m track's periodogram scatters by ±0.1 in n; the plain
    # road's own fitted n is held to the same bound, so a bias of the fit cancels)
    tilted = RoadVariant(rough, n_offset=-0.5).load(use_cache=False)
    row = plain.z.shape[0] // 2
    fits = {}
    for name, road in (("plain", plain), ("tilted", tilted)):
        phi, g = track_psd(road.z[row], road.x[1] - road.x[0])
        fits[name] = fit_power_law(phi, g, (0.5, 10.0))
    assert fits["tilted"][1] - fits["plain"][1] == pytest.approx(-0.5, abs=0.12)
    # at the pivot the PSD is unchanged: the fitted A (G at 1 cycle/m) within the scatter
    assert fits["tilted"][0] / fits["plain"][0] == pytest.approx(1.0, abs=0.3)
    assert tilted.n_spec == pytest.approx(2.0)


def test_tilting_needs_a_random_layer_and_numbers_in_range(rough):
    for a_scale, n_offset, message in ((0.0, 0.0, "a_scale must be in"),
                                       (1.0, 2.5, "n_offset must be in"),
                                       (float("nan"), 0.0, "a_scale must be in")):  # fmt: skip
        with pytest.raises(InputError, match=message):
            RoadVariant(rough, a_scale=a_scale, n_offset=n_offset).spec()
    with pytest.raises(InputError, match="a_scale or n_offset: needs surface.roughness"):
        RoadVariant(str(load_road("flat").source), a_scale=2.0).spec()


def test_one_entry_of_a_list_field_can_be_set(rough):
    upper = RoadVariant(rough, overrides=(("surface.roughness.band_cpm.1", 5.0),)).spec()
    assert tuple(upper.roughness.band_cpm) == (0.1, 5.0)
    with pytest.raises(InputError, match=r"band_cpm.2: '2' is not an entry of the list"):
        RoadVariant(rough, overrides=(("surface.roughness.band_cpm.2", 5.0),)).spec()
