"""Mass-weighted orthogonality: the continuum arm's modes are orthogonal, the paper's are not."""

import numpy as np
import pytest

from flexarm.physics import orthogonality as orth
from flexarm.studies.assumptions import orthogonality_dataset

POINTS = [
    {},
    {"alpha_m2": 5.0, "chi": 2.0},
    {"alpha_M": 0.5, "alpha_L": 1.5, "alpha_m1": 0.2},
    {"alpha_m1": 0.0, "alpha_m2": 0.0},
]


@pytest.mark.parametrize("params", POINTS)
def test_continuum_modes_are_orthogonal_in_their_kinetic_energy(params):
    _, M = orth.mass_matrix(model="continuum", n_modes=6, **params)
    C = orth.cosine_matrix(M)
    assert np.allclose(np.diag(C), 1.0)
    assert orth.max_off_diagonal(C) < 1e-10
    np.testing.assert_allclose(M, M.T, atol=1e-14 * np.abs(M).max())


def test_continuum_shape_satisfies_its_conditions():
    # the null vector really is one: the 8 x 8 conditions vanish to rounding
    from flexarm.physics import continuum

    bb = continuum.eigenvalues(alpha_m2=2.0, n_modes=3)
    coef = orth.continuum_shape_coefficients(bb, alpha_m2=2.0)
    for b, v in zip(bb, coef, strict=True):
        A = orth._continuum_matrix(float(b), 1.0, 2.0, 1.0, 1.0, 1.0)
        assert np.abs(A @ v).max() < 1e-9 * np.abs(A).max()
    # a value that is not a root leaves a residual
    A = orth._continuum_matrix(float(bb[0]) * 1.01, 1.0, 2.0, 1.0, 1.0, 1.0)
    assert np.linalg.svd(A, compute_uv=False)[-1] > 1e-6


def test_paper_modes_are_not_orthogonal_in_either_operator():
    worst = {}
    for op in orth.MASS_OPERATORS:
        bb, M = orth.mass_matrix(model="published", operator=op, n_modes=4)
        np.testing.assert_allclose(bb, [0.740816, 1.410130, 3.481278, 4.556089], atol=1e-6)
        worst[op] = orth.max_off_diagonal(orth.cosine_matrix(M))
    # measured: about 0.60 (physical) and 0.24 (the paper's operator)
    assert worst["physical"] == pytest.approx(0.6046, abs=2e-3)
    assert worst["paper"] == pytest.approx(0.2352, abs=2e-3)


def test_operators_differ_only_where_the_paper_lumps_mass():
    # with little link-2 mass (alpha_M at the solver's lower bound 1e-3) and no payload the
    # two operators nearly coincide: they differ only in where link 2's mass sits
    args = dict(n_modes=3, alpha_M=1e-3, alpha_m2=0.0)
    _, Mp = orth.mass_matrix(model="published", operator="physical", **args)
    _, Mq = orth.mass_matrix(model="published", operator="paper", **args)
    assert np.abs(Mp - Mq).max() < 0.01 * np.abs(Mp).max()
    _, Mr = orth.mass_matrix(model="published", operator="paper", n_modes=3)
    assert np.abs(Mr - orth.mass_matrix(model="published", n_modes=3)[1]).max() > 0.1


def test_bad_arguments():
    with pytest.raises(ValueError, match="operator"):
        orth.mass_matrix(operator="fancy")
    with pytest.raises(ValueError, match="model"):
        orth.mass_matrix(model="fancy")
    with pytest.raises(ValueError, match="one mass operator"):
        orth.mass_matrix(model="continuum", operator="paper")


def test_dataset():
    ds = orthogonality_dataset(n_modes=3)
    assert ds.cosine.dims == ("case", "mode_i", "mode_j")
    assert list(ds.model.values) == ["published", "published", "continuum"]
    assert ds.max_off_diagonal.values[2] < 1e-10 < 0.2 < ds.max_off_diagonal.values[1]
    for v in ds.variables.values():
        assert "long_name" in v.attrs
