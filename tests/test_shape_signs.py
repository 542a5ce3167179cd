"""Signs of the mode shapes: continuous within a family, not set by a near-node tip."""

import numpy as np

from flexarm.physics import shapes
from flexarm.studies.figures import mode_shape_dataset

PARAMS = ("alpha_m1", "alpha_m2", "alpha_M", "alpha_L", "chi")


def family(vary, values):
    g = {k: np.ones(len(values)) for k in PARAMS}
    for v in vary:
        g[v] = np.asarray(values, dtype=float)
    return mode_shape_dataset(g, varies=list(vary))


def overlaps(ds):
    w = ds.displacement.values
    return np.einsum("cmp,cmp->cm", w[1:], w[:-1])


def test_fig6_mode2_is_not_mirrored():
    # chi = 2, mode 2: the tip (-0.012) is nearly a node; the tip rule flipped it
    ds = family(["chi"], [0.5, 1.0, 2.0])
    raw = shapes.arm_shapes(chi=np.array([0.5, 1.0, 2.0]))
    assert raw.displacement[2, 1, -1] > 0 and np.dot(raw.displacement[2, 1],
                                                    raw.displacement[1, 1]) < 0
    assert np.all(overlaps(ds) > 0)
    assert abs(ds.displacement.values[2, 1, -1]) < 0.02
    # the joint of every mode-2 curve moves the same way
    assert np.all(ds.displacement.values[:, 1, 100] > 0.9)


def test_every_family_of_the_figures_is_continuous():
    for vary, vals in ((["alpha_m1", "alpha_m2"], [0.5, 1, 5]), (["alpha_M"], [0.5, 1, 2]),
                       (["chi"], [0.25, 0.5, 0.75, 1, 1.5, 2, 3])):
        assert np.all(overlaps(family(vary, vals)) > 0), vary


def test_align_signs_undoes_arbitrary_flips_and_keeps_the_anchor():
    ds = family(["chi"], [0.5, 1.0, 2.0])
    w = ds.displacement.values
    flips = np.array([[1, -1, 1, -1], [-1, -1, 1, 1], [1, 1, -1, -1]], float)
    signs = shapes.align_signs(w * flips[..., None])
    np.testing.assert_array_equal(signs * flips, np.ones_like(flips) * (signs * flips)[0])
    fixed = w * flips[..., None] * signs[..., None]
    # the curve with the largest |tip| of each mode has its tip positive
    for m in range(w.shape[1]):
        a = int(np.argmax(np.abs(fixed[:, m, -1])))
        assert fixed[a, m, -1] > 0


def test_order_follows_the_parameter_not_the_storage():
    ds = family(["chi"], [2.0, 0.5, 1.0])           # stored out of order
    assert np.all(np.einsum("mp,mp->m", ds.displacement.values[0, :, :],
                            ds.displacement.values[2, :, :]) > 0)   # 2.0 next to 1.0


def test_single_curve_keeps_the_tip_rule():
    ds = family(["alpha_m2"], [1.0])
    assert np.all(ds.displacement.values[0, :, -1] > 0)


def test_bad_input():
    import pytest

    with pytest.raises(ValueError, match="shape"):
        shapes.align_signs(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="permutation"):
        shapes.align_signs(np.zeros((2, 1, 5)), order=[0, 0])
