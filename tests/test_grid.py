"""Study grids: product axes and joint vary, C-order chunks and the blocks that write them."""

import numpy as np
import pytest

from flexarm.studies.grid import (
    AUTO_JOBS_PER_MODEL,
    AUTO_MIN_POINTS,
    _slabs,
    axis_values,
    chunk_bounds,
    grid_of,
    points_per_job,
)


@pytest.mark.parametrize("shape", [(7,), (3, 4), (2, 3, 4), (1, 5, 1, 3), (4, 1)])
def test_slabs_cover_every_range_once_in_c_order(shape):
    n = int(np.prod(shape))
    numbers = np.arange(n).reshape(shape)
    for a in range(n + 1):
        for b in range(a, n + 1):
            covered = []
            blocks = _slabs(shape, a, b)
            for first, block in blocks:
                idx = numbers[block].ravel()
                assert idx[0] == first
                covered += idx.tolist()
            assert covered == list(range(a, b))
            assert len(blocks) <= 2 * len(shape) - 1


def test_grid_slabs_offsets_are_positions_in_the_chunk():
    g = grid_of({"axes": {"chi": [1, 2, 3], "alpha_m2": [0, 1, 2, 3]}})
    flat = np.arange(12).reshape(3, 4)
    for offset, block in g.slabs(5, 11):
        assert flat[block].ravel()[0] == 5 + offset


def test_product_parameters_in_c_order_with_fixed_values():
    g = grid_of(
        {
            "axes": {"chi": [1, 2, 3], "alpha_m2": {"start": 0, "stop": 1, "num": 2}},
            "fixed": {"alpha_M": 2},
        }
    )
    assert g.dims == ("chi", "alpha_m2") and g.shape == (3, 2) and g.size == 6
    p = g.parameters(1, 5)
    assert p["chi"].tolist() == [1, 2, 2, 3]
    assert p["alpha_m2"].tolist() == [1, 0, 1, 0]
    assert set(p["alpha_M"]) == {2.0} and set(p["alpha_L"]) == {1.0}
    assert g.fixed == {"alpha_m1": 1.0, "alpha_M": 2.0, "alpha_L": 1.0}


def test_joint_vary_is_one_dimension_named_after_the_first_parameter():
    g = grid_of({"vary": ["alpha_m1", "alpha_m2"], "values": [0.1, 0.2]})
    assert g.dims == ("alpha_m1",)
    assert g.coords == {"alpha_m1": "alpha_m1", "alpha_m2": "alpha_m1"}
    p = g.parameters()
    assert p["alpha_m1"].tolist() == p["alpha_m2"].tolist() == [0.1, 0.2]


def test_evenly_spaced_values_are_the_decimal_ones():
    v = axis_values({"start": 0.0, "stop": 1.0, "num": 11})
    assert 0.3 in v and 0.7 in v and v[-1] == 1.0
    assert np.allclose(v, np.linspace(0, 1, 11), rtol=1e-12, atol=0)


def test_spec_hash_changes_with_the_grid_only():
    a = grid_of({"axes": {"chi": {"start": 1, "stop": 2, "num": 3}}})
    b = grid_of({"axes": {"chi": {"start": 1, "stop": 2, "num": 3}}})
    c = grid_of({"axes": {"chi": {"start": 1, "stop": 2, "num": 4}}})
    assert a.spec_hash() == b.spec_hash() != c.spec_hash()


def test_automatic_chunk_size_keeps_jobs_in_the_tens():
    assert points_per_job("auto", 10) == AUTO_MIN_POINTS
    assert points_per_job(250, 10**6) == 250
    for n in (10**4, 10**5, 10**6, 10**7):
        jobs = len(chunk_bounds(n, points_per_job("auto", n)))
        assert jobs <= AUTO_JOBS_PER_MODEL
    assert chunk_bounds(5, 2) == [(0, 2), (2, 4), (4, 5)]
