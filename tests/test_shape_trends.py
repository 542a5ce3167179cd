"""The paper's statements about Figs. 5-7, measured on the drawn mode shapes."""

import numpy as np
import pytest

from flexarm.studies.figures import mode_shape_dataset
from flexarm.studies.shape_trends import SHAPE_CLAIMS, shape_measures, shape_trend_table

PARAMS = ("alpha_m1", "alpha_m2", "alpha_M", "alpha_L", "chi")


def family(vary, values):
    g = {k: np.ones(len(values)) for k in PARAMS}
    for v in vary:
        g[v] = np.asarray(values, dtype=float)
    return tuple(vary), mode_shape_dataset(g, varies=list(vary))


@pytest.fixture(scope="module")
def rows():
    data = {"fig5": family(["alpha_m1", "alpha_m2"], [0.5, 1, 5]),
            "fig6": family(["chi"], [0.5, 1, 2]), "fig7": family(["alpha_M"], [0.5, 1, 2])}
    return shape_trend_table(data)


def test_every_claim_is_measured(rows):
    assert len(rows) == len(SHAPE_CLAIMS)
    for r in rows:
        assert r["verdict"] in ("yes", "no", "depends on the normalisation")
        assert r["quote"] and r["reading"]


def test_fig5_payload_amplitude(rows):
    r = next(r for r in rows if r["figure"] == "Fig. 5" and r["measure"] == "tip")
    drawn = dict((n, v) for n, v, _ in r["per_normalisation"]["as drawn ($\\max|w| = 1$)"]["modes"])
    # mode 2's normalised tip amplitude rises from 0.08 to 0.33 with mass (against the text)
    assert drawn[2][0] == pytest.approx(0.089, abs=0.005)
    assert drawn[2][-1] == pytest.approx(0.335, abs=0.005)
    assert drawn[1] == pytest.approx([1, 1, 1], abs=1e-4)      # mode 1 peaks at the tip
    unit = dict((n, (v, ok)) for n, v, ok in r["per_normalisation"]["per unit modal mass"]["modes"])
    assert unit[1][1] and np.all(np.diff(unit[1][0]) < 0)    # mode 1 does fall per unit mass
    assert r["verdict"] == "no"


def test_measures_are_what_they_say():
    _, ds = family(["chi"], [0.5, 1, 2])
    m = shape_measures(ds)
    w = ds.displacement.values
    np.testing.assert_allclose(m["tip"]["drawn"], np.abs(w[..., -1]))
    np.testing.assert_allclose(m["spread"], (w.max(0) - w.min(0)).max(-1))
    # a uniform scaling changes neither the width nor the per-unit-mass amplitude
    ds2 = ds.copy()
    ds2["displacement"] = ds.displacement * 3.0
    ds2["modal_mass"] = ds.modal_mass * 9.0
    m2 = shape_measures(ds2)
    np.testing.assert_allclose(m2["width"], m["width"], rtol=1e-12)
    np.testing.assert_allclose(m2["tip"]["unit_mass"], m["tip"]["unit_mass"], rtol=1e-12)


def test_a_claim_that_holds_by_construction_is_detected():
    # a family whose payload amplitude per unit mass falls with a growing payload
    data = {"x": family(["alpha_m1", "alpha_m2"], [0.5, 1, 5, 10])}
    claim = dict(SHAPE_CLAIMS[0], modes=[1])
    (row,) = shape_trend_table(data, claims=[claim])
    assert row["per_normalisation"]["per unit modal mass"]["holds"]
    assert not row["per_normalisation"]["as drawn ($\\max|w| = 1$)"]["holds"]
    assert row["verdict"] == "depends on the normalisation"
