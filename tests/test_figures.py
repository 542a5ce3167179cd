"""Datasets and plots behind Figs. 3-7 and the continuum comparison."""

import numpy as np
import pytest
import xarray as xr

from flexarm.studies import figures
from flexarm.studies.io import solve_study, write_netcdf
from flexarm.view import plots

ONES = {k: np.ones(1) for k in ("alpha_m1", "alpha_m2", "alpha_M", "alpha_L", "chi")}


def reopen(ds, path):
    write_netcdf(ds, path)
    with xr.open_dataset(path) as out:
        return out.load()


def test_mode_shapes_dataset_round_trips_and_is_normalised(tmp_path):
    grid = dict(ONES, chi=np.array([0.5, 2.0]), alpha_m1=np.ones(2), alpha_m2=np.ones(2),
                alpha_M=np.ones(2), alpha_L=np.ones(2))
    ds = reopen(figures.mode_shape_dataset(grid, varies=["chi"], n_modes=3, n_points=51),
                tmp_path / "s.nc")
    assert dict(ds.sizes) == {"chi": 2, "mode": 3, "position": 102}
    # indexed by the varied parameter, as a study file: one curve is a .sel away
    assert figures.family_dim(ds) == "chi" and list(ds.chi.values) == [0.5, 2.0]
    assert ds.displacement.sel(chi=2.0, mode=2).dims == ("position",)
    assert ds.alpha_M.dims == () and float(ds.alpha_M) == 1.0   # fixed: a scalar coordinate
    peak = np.abs(ds.displacement).max("position").values   # normalised on a finer grid
    assert np.all(peak <= 1 + 1e-5) and np.all(peak > 0.98)
    # signs continuous across the family: the curve with the largest |tip| has its tip
    # positive, its neighbour overlaps it positively (chi = 2, mode 2 has a near-node tip)
    w = ds.displacement.values
    tips = w[..., -1]
    anchor = np.argmax(np.abs(tips), axis=0)
    assert np.all(tips[anchor, np.arange(3)] > 0)
    assert np.all(np.einsum("mp,mp->m", w[0], w[1]) > 0)
    assert ds.s.values[0, 0] == 0 and ds.s.values[0, -1] == pytest.approx(2.0)
    for v in ds.variables.values():
        assert "units" in v.attrs and "long_name" in v.attrs


def test_mode_shapes_of_a_joint_vary_have_one_dimension(tmp_path):
    """Fig. 5's family (alpha_m1 = alpha_m2): the first parameter names the dimension, the
    second is a coordinate along it."""
    grid = dict(ONES, alpha_m1=np.array([0.5, 1.0, 5.0]), alpha_m2=np.array([0.5, 1.0, 5.0]),
                chi=np.ones(3), alpha_M=np.ones(3), alpha_L=np.ones(3))
    ds = reopen(figures.mode_shape_dataset(grid, varies=["alpha_m1", "alpha_m2"], n_modes=2,
                                           n_points=21), tmp_path / "j.nc")
    assert ds.displacement.dims == ("alpha_m1", "mode", "position")
    assert ds.alpha_m2.dims == ("alpha_m1",) and list(ds.alpha_m2.values) == [0.5, 1.0, 5.0]
    assert ds.beta_bar.sel(alpha_m1=5.0, mode=1) < ds.beta_bar.sel(alpha_m1=0.5, mode=1)


def test_static_dataset_matches_fem_and_paper_beam_numbers(tmp_path):
    beam = {"L1": 0.35, "L2": 0.35, "b": 0.03, "h": 0.003, "rho": 7800.0}
    cases = [{"label": "a", "E1": 2e11, "E2": 1e11}, {"label": "b", "E1": 1e11, "E2": 2e11}]
    ds = reopen(figures.static_dataset(beam=beam, cases=cases), tmp_path / "st.nc")
    assert float(ds.fem_rel_diff.max()) < 1e-8
    # w1(L1) for E1 = 200 GPa is the same in both E2 cases' link 1 (independent of E2)
    assert 1e3 * float(ds.joint[0]) == pytest.approx(-14.353, abs=1e-3)
    assert float(ds.tip[1]) < float(ds.tip[0]) < 0                    # softer link 1 sags more
    assert ds.w.attrs["units"] == "m"


def test_continuum_difference_sign_pattern(tmp_path):
    ds = solve_study({"vary": ["chi"], "values": [1.0]}, models=["published", "continuum"])
    d = figures.continuum_difference(ds)
    rel = d.relative_difference.values[0]
    assert rel[0] > 0.05 and rel[1] < -0.15            # +6.1 % and -18.7 % at all ones
    assert np.isnan(ds.B2.sel(model="continuum")).all()
    assert d.attrs["dims"] == "chi"


def test_plots_are_deterministic_svg(tmp_path):
    grid = {k: np.ones(2) for k in ONES}
    grid["alpha_M"] = np.array([0.5, 2.0])
    ds = figures.mode_shape_dataset(grid, varies=["alpha_M"], n_modes=2)
    cfg = {"title": "Fig. X", "vary": ["alpha_M"]}
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    plots.plot_mode_shapes(ds, cfg, a)
    plots.plot_mode_shapes(ds, cfg, b)
    assert a.read_bytes() == b.read_bytes() and b"<svg" in a.read_bytes()
    assert b"Date" not in a.read_bytes()
