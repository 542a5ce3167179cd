"""The compiled driver of the numerical check against the solve_ivp driver it replaces.

Both integrate eqs. (31)-(32) with scipy's DOP853 algorithm; the compiled one must take the
same steps (same number of right-hand-side evaluations, same windows, same stop) and give
the same results to rounding, in the normal case and at each way a run can end early.
"""

import os
import subprocess
import sys

import numpy as np
import pytest

from flexarm.physics import resonance as res

A0 = 0.02
MU2 = 0.1


@pytest.fixture(scope="module")
def coeffs():
    return res.coefficients()


def _both(coeffs, sigmas, **kw):
    return [res.simulate_sweep(sigmas, coeffs, a0=A0, mu2=MU2, driver=d, **kw)
            for d in ("scipy", "compiled")]


def _same(a, b, rtol=1e-9):
    for v in ("converged", "escaped", "nfev", "tau_run"):
        np.testing.assert_array_equal(a[v].values, b[v].values, err_msg=v)
    for v in ("b", "a", "k_measured"):
        np.testing.assert_allclose(b[v].values, a[v].values, rtol=rtol, atol=0, err_msg=v)
    np.testing.assert_allclose(b.b_phase.values, a.b_phase.values, rtol=0, atol=1e-9)


def test_sweep_on_both_branches_steps_as_solve_ivp(coeffs):
    # continuation over the jump-down (2.4 -> 2.5 upper, then 1.5 lower), short windows,
    # stopped at max_windows (not converged) and once converged
    st = res.initial_state(2.4, coeffs, a0=A0, mu2=MU2, branch="upper")
    (old, f_old), (new, f_new) = _both(coeffs, [2.4, 2.5, 1.5], state=st, window_periods=10,
                                       min_windows=2, max_windows=3)
    _same(old, new)
    assert np.all(old.nfev.values > 10_000) and np.all(np.isfinite(new.b.values))
    assert f_new["tau"] == f_old["tau"] and not f_new["escaped"]
    np.testing.assert_allclose(f_new["y"], f_old["y"], rtol=1e-9, atol=1e-15)
    # from a settled state (the compiled driver's) both stop after a few windows
    _, settled = res.simulate_sweep([1.5], coeffs, a0=A0, mu2=MU2,
                                   state=res.initial_state(1.5, coeffs, a0=A0, mu2=MU2))
    (old, _), (new, _) = _both(coeffs, [1.5], state=settled, window_periods=10, min_windows=2)
    assert bool(old.converged[0]) and list(old.nfev.values) == list(new.nfev.values)
    assert 2 * 10 * 11.4 < float(old.tau_run[0]) < 6 * 10 * 11.7      # T1 = 11.65
    _same(old, new)


def test_budget_escape_and_bad_driver_end_runs_alike(coeffs):
    st = res.initial_state(2.4, coeffs, a0=A0, mu2=MU2, branch="upper")
    (old, f_old), (new, f_new) = _both(coeffs, [2.4, 2.5], state=st, max_nfev=5000)
    _same(old, new)                             # budget spent: NaN, not converged, state kept
    assert list(new.nfev.values) == [5001, 5001] and np.all(np.isnan(new.b.values))
    assert f_new == f_old and f_new["y"] == st["y"] and f_new["position"] == 2
    # link 2 released beyond its escape energy: the event ends the run in the first window
    esc = {"tau": 3.0, "y": [2 * 0.1 * A0, 0.0, 0.16, 0.3]}
    (old, f_old), (new, f_new) = _both(coeffs, [2.0, 2.1], state=esc, window_periods=5)
    _same(old, new)
    assert bool(new.escaped.all()) and f_new["escaped"] and f_new == f_old
    assert 0 < new.nfev.values[0] < 1000
    with pytest.raises(ValueError, match="driver"):
        res.simulate_sweep([2.0], coeffs, driver="fortran")


_PROBE = """
import warnings
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    from flexarm.physics.resonance import _dop853
for w in caught:
    print("warned:", w.message)
r = _dop853.settle([0.002, 0.0, 0.0, 0.0], 0.0, 11.6, (0.54, 3375.0, 1.0, 90.0, 1.6, 0.002),
                   eps=0.1, bound1=0.02, bound2=1.0, samples_per_period=8, window_periods=1,
                   tol=3e-4, min_windows=1, max_windows=1, rtol=1e-9, atol=1e-13,
                   max_nfev=10**6)
print("status", r[0], "cache", type(_dop853._window._cache).__name__)
"""


@pytest.mark.slow
def test_compiled_driver_caches_where_it_can_and_runs_where_it_cannot(tmp_path):
    # each case compiles the kernel afresh in a subprocess (about 3 CPU-s)
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}

    def probe(**extra):
        return subprocess.Popen([sys.executable, "-c", _PROBE], env={**env, **extra},
                                stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)

    def output(proc):
        out, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err
        return out

    # the two cases side by side: NUMBA_CACHE_DIR (e.g. for a read-only installation)
    # takes the cache; with no writable location at all (only the user-provided one
    # allowed, none given) the kernel is compiled without a cache, with a warning that
    # says what to do
    cached = probe(NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    uncached = probe(NUMBA_CACHE_LOCATOR_CLASSES="UserProvidedCacheLocator")
    out = output(cached)
    assert "warned" not in out and "status 0 cache FunctionCache" in out, out
    assert any((tmp_path / "cache").rglob("_dop853._window-*.nbi"))
    out = output(uncached)
    assert "warned: flexarm: numba cannot cache" in out and "NUMBA_CACHE_DIR" in out, out
    assert "status 0 cache NullCache" in out, out
