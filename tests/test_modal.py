"""The modal solver: reference values, accuracy, no missed or spurious roots, limits, errors."""

import numpy as np
import pytest
from scipy.optimize import brentq

from flexarm.physics import modal

# the compiled kernels (what a large batch or a warm process runs); the numpy solvers
# are checked against them in tests/test_compiled_solvers.py
pytestmark = pytest.mark.usefixtures("compiled_solvers")

# SPEC.md section 3, computed and checked against the printed tables (all parameters 1).
REFERENCE_ALL_ONES = [0.740816, 1.410130, 3.481278, 4.556089, 6.596234, 7.650352]


def random_points(n, seed):
    rng = np.random.default_rng(seed)
    return {"alpha_m1": rng.uniform(0, 20, n), "alpha_m2": rng.uniform(0, 20, n),
                "alpha_M": rng.uniform(0.25, 4, n), "alpha_L": rng.uniform(0.25, 4, n),
                "chi": rng.uniform(0.25, 4, n)}


def unscaled_f(bb, model, **p):
    """det K / (cosh bb cosh delta bb) from the *unscaled* printed-form matrix."""
    mu = (p["alpha_M"] / p["chi"]) ** 0.25
    d = mu * p["alpha_L"]
    det = np.linalg.det(modal.frequency_matrix(bb, **p, model=model))
    return det / np.cosh(bb) / np.cosh(d * bb)


def test_reference_values_all_ones():
    np.testing.assert_allclose(modal.eigenvalues(), REFERENCE_ALL_ONES, atol=6e-7)


def test_variants_coincide_when_chi_is_one_and_differ_otherwise():
    p = {"alpha_m2": [0, 2, 20], "alpha_M": [0.5, 1, 2]}
    np.testing.assert_allclose(modal.eigenvalues(**p, model="published"),
                               modal.eigenvalues(**p, model="consistent"), atol=1e-12)
    assert np.abs(modal.eigenvalues(chi=0.5, model="published")
                  - modal.eigenvalues(chi=0.5, model="consistent")).max() > 1e-2


def test_scaled_determinant_is_det_over_cosh_product():
    p = {"alpha_m1": 0.3, "alpha_m2": 2.0, "alpha_M": 1.7, "alpha_L": 0.6, "chi": 0.8}
    bb = np.linspace(0.05, 6, 200)
    for model in modal.MODELS:
        np.testing.assert_allclose(modal.frequency_function(bb, **p, model=model),
                                   unscaled_f(bb, model, **p), rtol=1e-8, atol=1e-10)


@pytest.mark.parametrize("model", modal.MODELS)
def test_roots_accurate_to_1e_10(model):
    P = random_points(40, seed=7)
    roots = modal.eigenvalues(**P, model=model)
    for i in range(40):
        p = {k: v[i] for k, v in P.items()}

        def f(b, p=p):
            return float(modal.frequency_function(b, **p, model=model))

        for x in roots[i]:
            ref = brentq(f, x - 1e-6, x + 1e-6, xtol=1e-15, rtol=8.9e-16)
            assert abs(ref - x) < 1e-10


@pytest.mark.parametrize("model", modal.MODELS)
def test_no_missed_or_spurious_roots_against_dense_scan(model):
    """500 random points: every sign change of the unscaled determinant on a scan 30 times
    finer than the solver's is one of the solver's roots, and vice versa."""
    P = random_points(500, seed=2024 if model == "published" else 2025)
    roots = modal.eigenvalues(**P, model=model)
    assert np.all(np.isfinite(roots))
    assert np.all(np.diff(roots, axis=1) > 0)
    for i in range(500):
        p = {k: v[i] for k, v in P.items()}
        d = (p["alpha_M"] / p["chi"]) ** 0.25 * p["alpha_L"]
        h = 0.002 / max(1.0, d)
        g = np.arange(1e-3, roots[i, -1] + 0.3, h)
        f = unscaled_f(g, model, **p)
        idx = np.nonzero(np.signbit(f[:-1]) != np.signbit(f[1:]))[0]
        scan = g[idx][g[idx] < roots[i, -1] + h / 2]
        assert len(scan) == roots.shape[1], (p, roots[i], scan)
        np.testing.assert_array_less(np.abs(scan + h / 2 - roots[i]), h)


@pytest.mark.parametrize("name, lo, hi", [("alpha_m2", 0, 20), ("alpha_m1", 0, 20),
                                          ("alpha_M", 0.25, 4), ("alpha_L", 0.25, 4),
                                          ("chi", 0.25, 4)])
@pytest.mark.parametrize("model", modal.MODELS)
def test_roots_continuous_along_fine_sweeps(name, lo, hi, model):
    """A missed or spurious root would shift the numbering: a jump of the order of the
    root spacing. Along 2001 points no root moves more than a fifth of its distance to the
    neighbouring roots between neighbours, and no step is more than 5x the larger of its
    two neighbouring steps (plus a floor)."""
    base = {"alpha_m1": 1.5, "alpha_m2": 0.7, "alpha_M": 1.3, "alpha_L": 0.9, "chi": 1.7}
    base[name] = np.linspace(lo, hi, 2001)
    r = modal.eigenvalues(**base, model=model)
    step = np.abs(np.diff(r, axis=0))
    gaps = np.diff(r, axis=1)
    nearest = np.minimum(np.concatenate([r[:, :1], gaps], axis=1),
                         np.concatenate([gaps, np.full((len(r), 1), np.inf)], axis=1))
    assert np.all(step < 0.2 * nearest[:-1]), (step / nearest[:-1]).max()
    inner = step[1:-1]
    neighbours = np.maximum(step[:-2], step[2:])
    assert np.all(inner <= 5 * neighbours + 2e-4)


def clamped_tip_mass_roots(ratio, n):
    """Roots of 1 + cos cosh + r x (cos sinh - sin cosh) = 0 (textbook; solved here)."""
    def g(x):  # the left-hand side divided by cosh x
        return (1 + np.cos(x) * np.cosh(x)
                + ratio * x * (np.cos(x) * np.sinh(x) - np.sin(x) * np.cosh(x))) / np.cosh(x)

    grid = np.arange(0.01, 20, 0.001)
    v = g(grid)
    idx = np.nonzero(np.sign(v[:-1]) != np.sign(v[1:]))[0][:n]
    return np.array([brentq(g, grid[i], grid[i + 1], xtol=1e-14) for i in idx])


def test_textbook_clamped_beam_with_tip_mass():
    # Tabulated: bL = 1.8751, 4.6941 (r = 0); 1.4200 (r = 0.5); 1.2479 (r = 1).
    np.testing.assert_allclose(clamped_tip_mass_roots(0.0, 2), [1.8751, 4.6941], atol=1e-4)
    assert clamped_tip_mass_roots(0.5, 1)[0] == pytest.approx(1.4200, abs=1e-4)
    assert clamped_tip_mass_roots(1.0, 1)[0] == pytest.approx(1.2479, abs=1e-4)


@pytest.mark.parametrize("alpha_m1, alpha_m2", [(0, 0), (0.25, 0.25), (0.5, 0.5), (0, 1)])
@pytest.mark.parametrize("model", modal.MODELS)
def test_short_link_2_limit_is_clamped_beam_with_tip_mass(alpha_m1, alpha_m2, model):
    """alpha_L -> 0: link 2 vanishes and its payload sits at the joint; the first two roots
    converge (at first order in alpha_L) to the clamped beam with tip mass ratio
    alpha_m1 + alpha_m2."""
    ref = clamped_tip_mass_roots(alpha_m1 + alpha_m2, 2)
    eps = np.array([0.1, 0.03, 0.01, 0.003, 0.001, 1e-4])
    r = modal.eigenvalues(alpha_m1=alpha_m1, alpha_m2=alpha_m2, alpha_L=eps, chi=1.3,
                          model=model, n_modes=2)
    err = np.abs(r - ref)
    assert np.all(np.diff(err, axis=0) < 0), err           # monotone convergence
    assert err[-1].max() < 2e-3                            # at alpha_L = 1e-4
    # first order: error / alpha_L roughly constant over the last decades
    ratio = err[-3:, 0] / eps[-3:]
    assert ratio.max() / ratio.min() < 1.5


def test_broadcasting_and_shape():
    r = modal.eigenvalues(alpha_m2=np.array([[0.0], [1.0]]), chi=np.array([0.5, 1, 2]), n_modes=4)
    assert r.shape == (2, 3, 4)
    np.testing.assert_allclose(r[1, 1], REFERENCE_ALL_ONES[:4], atol=6e-7)
    assert modal.eigenvalues(n_modes=3).shape == (3,)
    assert modal.eigenvalues(alpha_m2=np.array([])).shape == (0, 6)


@pytest.mark.parametrize("name, value", [("alpha_m1", -0.1), ("alpha_m2", -1), ("alpha_M", 0),
                                         ("alpha_L", -1), ("chi", 0.0), ("chi", np.nan),
                                         ("alpha_M", np.inf)])
def test_invalid_parameters_named(name, value):
    with pytest.raises(ValueError, match=name):
        modal.eigenvalues(**{name: value})


def test_invalid_model_and_modes():
    with pytest.raises(ValueError, match="model"):
        modal.eigenvalues(model="nope")
    with pytest.raises(ValueError, match="n_modes"):
        modal.eigenvalues(n_modes=0)


@pytest.mark.parametrize("model", modal.MODELS)
def test_mode_constants_solve_the_printed_system(model):
    P = random_points(30, seed=3)
    beta = modal.eigenvalues(**P, model=model)
    c = modal.mode_constants(beta, *(P[k][:, None] for k in modal.PARAMETERS), model=model)
    v = np.concatenate([np.ones(beta.shape + (1,)), c], axis=-1)
    K = modal.frequency_matrix(beta, *(P[k][:, None] for k in modal.PARAMETERS), model=model)
    residual = np.abs(np.einsum("...ij,...j->...i", K, v))
    scale = np.abs(K).max(axis=-1) * np.abs(v).max(axis=-1)[..., None]
    assert (residual / scale).max() < 1e-9
