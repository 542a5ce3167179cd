"""Direct integration of the modal equations (31)-(32): the numerical check of the slow flow.

A sweep of the detuning, continued from chunk to chunk through small state files
(:func:`simulate_sweep`; the files' text: :func:`sweep_state_json`,
:func:`sweep_state_from_json`; written and read by :mod:`flexarm.studies.io`), its
comparison with the perturbation amplitudes (:func:`compare_with_perturbation`) and the
escape from the paper's stated initial state (:func:`escape_check`).  SPEC.md section 6;
convention: :mod:`flexarm.physics.resonance`.
"""

from __future__ import annotations

import json
import math
from typing import NamedTuple

import numpy as np
import xarray as xr
from scipy.integrate import solve_ivp

from flexarm.physics.resonance.projection import (
    DEFAULT_A0,
    DEFAULT_DAMPING,
    DEFAULT_EPSILON,
    PAPER_U1_0,
    derived_coefficients,
    escape_amplitude,
)
from flexarm.physics.resonance.slowflow import (
    _positive,
    detuning_error,
    duffing_frequency,
    modulation_constants,
    steady_amplitudes,
)

__all__ = [
    "compare_with_perturbation",
    "escape_check",
    "initial_state",
    "simulate_sweep",
    "sweep_state",
    "sweep_state_from_json",
    "sweep_state_json",
]

# ---------------------------------------------------------------------------------------
# Direct integration of eqs. (31)-(32): a sweep of the detuning
# ---------------------------------------------------------------------------------------


class _BudgetExceeded(RuntimeError):
    """Raised inside the right-hand side when the evaluation budget is spent."""


def _link1_period(state, O1, a1):
    """Period of link 1 from its energy (link 1 is autonomous), or NaN if it escapes."""
    u, v = state[0], state[1]
    E = 0.5 * v * v + 0.5 * O1 * O1 * u * u - 0.25 * a1 * u**4
    if a1 > 0:
        if E >= O1**4 / (4 * a1) or abs(u) >= O1 / math.sqrt(a1):
            return math.nan, math.nan
        A2 = (O1 * O1 - math.sqrt(O1**4 - 4 * a1 * E)) / a1
    elif a1 < 0:
        A2 = (-O1 * O1 + math.sqrt(O1**4 - 4 * a1 * E)) / (-a1)
    else:
        A2 = 2 * E / O1**2
    A = math.sqrt(max(A2, 0.0))
    return 2 * math.pi / float(duffing_frequency(A, O1, a1)), A


def initial_state(sigma, coeffs, *, a0=DEFAULT_A0, mu2=DEFAULT_DAMPING,
                  epsilon=DEFAULT_EPSILON, branch="lower"):
    """First-order state (tau = 0) on a steady branch, to start a sweep near it.

    ``u1 = eps a0 cos(omega tau)`` (released from rest, phase 0) and
    ``u2 = eps [b cos(3 omega tau - varphi) + k a0 cos(omega tau)]`` (module convention)
    with (b, varphi) the steady state of (57)-(58) at ``sigma`` on ``branch``
    (``"lower"``: smallest stable b, ``"upper"``: largest stable b).  The integration
    then settles to the true steady state; starting close only shortens the transient.
    Returns ``{"tau": 0.0, "y": [u1, u1', u2, u2']}``.
    """
    if branch not in ("lower", "upper"):
        raise ValueError(f"branch must be 'lower' or 'upper', got {branch!r}")
    roots, stable = steady_amplitudes(float(sigma), coeffs, a=a0, mu2=mu2)
    cand = roots[stable]
    if cand.size == 0:
        raise ValueError(f"no stable steady state at sigma={sigma!r}")
    b = float(cand.min() if branch == "lower" else cand.max())
    m = modulation_constants(coeffs, a=a0, mu2=mu2)
    # varphi from f sin(varphi) = mu2 b and f cos(varphi) = -b (sigma - s0 + K b^2)
    Z = float(sigma) - float(m["s0"]) + float(m["K"]) * b * b
    f = float(m["f"])
    phi = math.atan2(float(m["mu2"]) * b / f, -b * Z / f)
    O1, a1 = float(coeffs["Omega1"]), float(coeffs["alpha1"])
    w = float(duffing_frequency(epsilon * a0, O1, a1))
    k = float(derived_coefficients(coeffs)["k"])
    y = [epsilon * a0, 0.0, epsilon * (b * math.cos(phi) + k * a0),
         epsilon * 3 * w * b * math.sin(phi)]
    return {"tau": 0.0, "y": y}


def simulate_sweep(
    sigmas,
    coeffs,
    *,
    a0=DEFAULT_A0,
    epsilon=DEFAULT_EPSILON,
    mu2=DEFAULT_DAMPING,
    state=None,
    window_periods=30,
    samples_per_period=32,
    tol=3e-4,
    min_windows=4,
    max_windows=60,
    rtol=1e-9,
    escape_factor=2.0,
    max_nfev=20_000_000,
    driver="compiled",
):
    """Integrate eqs. (31)-(32) over a sweep of detunings and measure b per detuning.

    For each sigma in the given order (continuation: each run starts from the final
    state of the previous one) link 2's natural frequency is set to
    ``Omega2 = 3 Omega1 - eps^2 sigma`` (the definition of sigma, paper eq. 56) and

        u1'' + Omega1^2 u1 - alpha1 u1^3 = 0
        u2'' + alpha2 u1'' + Omega2^2 u2 - alpha3 u2^3 + 2 eps^2 mu2 u2' = 0

    is integrated with DOP853 (``rtol`` = 1e-9 by default: b changes by < 1e-4
    relative against 1e-10; ``atol = rtol * eps * 1e-3``) in windows of
    ``window_periods`` periods of link 1 (measured from its energy at the start of the
    sweep, then carried in the state, so that a sweep split into chunks gives the same
    numbers as in one piece).  Link 1 is undamped (mu1 = 0): it is held at
    its amplitude ``eps a0`` as the frequency response assumes.  Per window the complex
    Fourier coefficients of u1 and u2 at the link-1 frequency omega (exact,
    :func:`duffing_frequency`) and at 3 omega are computed (uniform samples over whole
    periods, spectrally exact for a periodic signal); the run stops when the 3 omega
    coefficient of u2 changes by less than ``tol * eps * b`` (relative) between two
    windows (after ``min_windows``), or after ``max_windows`` (``converged`` False, b
    from the last window).

    Escape (SPEC section 6): a terminal event stops the integration when ``|u1|`` or
    ``|u2|`` exceeds ``escape_factor`` times the larger of its escape amplitude
    (:func:`escape_amplitude`) and its initial value; that point and the remaining
    ones are NaN with ``escaped`` True.  A budget of ``max_nfev`` right-hand-side
    evaluations per sigma also bounds the run (``converged`` False, NaN).

    Parameters
    ----------
    sigmas : sequence of float
        Detunings, in sweep order [-].
    coeffs : mapping
        ``Omega1, Omega2, alpha1, alpha2, alpha3`` (:func:`coefficients`); Omega2 is
        replaced per sigma as above.
    a0 : float
        Link-1 amplitude of this module's convention [-]: ``u1(0) = eps a0`` when
        ``state`` is None.
    epsilon, mu2 : float
        Small parameter and link-2 damping [-].
    state : dict, optional
        ``{"tau": float, "y": [u1, u1', u2, u2']}`` to continue from (the
        ``final_state`` of a previous chunk, e.g. via its state file
        (:func:`flexarm.studies.io.write_sweep_state`, ``read_sweep_state``) or
        :func:`sweep_state`); default: ``u1 = eps a0``, rest elsewhere.  A state with
        ``"escaped": True`` (a previous chunk escaped) gives all points NaN and
        ``escaped`` True without integrating.  A previous chunk's state also holds
        ``"period"`` (link 1's period, measured from ``y`` when absent or None) and
        ``"position"`` (detunings swept before, default 0: the first ``order``).
    driver : {"compiled", "scipy"}
        ``"compiled"`` (default): scipy's DOP853 algorithm compiled with numba
        (:mod:`flexarm.physics.resonance._dop853`, about 200x faster); ``"scipy"``:
        ``scipy.integrate.solve_ivp`` per window, the same steps to rounding (the
        baseline of ``benchmarks/bench_resonance.py``).

    Returns
    -------
    results : xarray.Dataset
        On dimension ``sigma``: ``b`` (|3 omega coefficient of u2| / eps), ``b_phase``,
        ``a`` (|omega coefficient of u1| / eps), ``k_measured`` (omega coefficient of
        u2 over that of u1), ``converged``, ``escaped``, ``tau_run``, ``nfev``, and
        the coordinate ``order`` (position in the whole sweep).  The attrs (all
        NetCDF-safe) include the final state as ``final_tau``, ``final_y`` (4 floats),
        ``final_escaped`` (0/1), ``final_period`` and ``final_position``:
        :func:`sweep_state`.
    final_state : dict
        JSON-ready state to continue the sweep in another job (``escaped`` flag);
        Python's JSON writes floats exactly, so a chunked sweep continues bit-exactly.
    """
    sig, eps, mu2, a0 = _sweep_arguments(sigmas, epsilon, mu2, a0, window_periods,
                                         samples_per_period, min_windows, max_windows)
    settle = _settle_driver(driver)
    O1, a1, a2, a3 = (float(coeffs[n]) for n in ("Omega1", "alpha1", "alpha2", "alpha3"))
    c2 = 2 * eps**2 * mu2
    tau, y, T1, position = _start_state(state, eps, a0)
    esc1 = float(escape_amplitude(O1, a1))
    bound1 = escape_factor * max(esc1, abs(y[0]))
    atol = rtol * eps * 1e-3
    n = sig.size
    out = {k: np.full(n, np.nan) for k in ("b", "b_phase", "a", "k_measured", "tau_run")}
    conv = np.zeros(n, bool)
    escaped = np.zeros(n, bool)
    nfev = np.zeros(n, int)
    prior_escape = bool(state is not None and state.get("escaped", False))
    if T1 is None:
        T1, _ = _link1_period(y, O1, a1)
    lost = not np.isfinite(T1)  # link 1 is beyond its escape energy
    for i, s in enumerate(sig):
        if prior_escape:
            escaped[:] = True    # a previous chunk escaped: nothing left to integrate
            lost = True
            break
        O2 = 3 * O1 - eps**2 * s
        if lost:
            escaped[i:] = True
            if i == 0:  # integrate once to show (and time) the escape, then stop
                _, _, tau_escape = _run_until_escape(
                    y, tau, O1, a1, a2, a3, O2, c2, bound1, escape_factor, rtol, atol, max_nfev)
                out["tau_run"][0] = tau_escape
            break
        run = settle(
            y, tau, T1, (O1, a1, a2, a3, O2, c2), eps=eps, bound1=bound1,
            escape_factor=escape_factor, window_periods=window_periods,
            samples_per_period=samples_per_period, tol=tol, min_windows=min_windows,
            max_windows=max_windows, rtol=rtol, atol=atol, max_nfev=max_nfev)
        nfev[i] = run.nfev
        out["tau_run"][i] = run.tau - tau
        tau, y = run.tau, run.y
        if run.status in ("escaped", "failed"):
            escaped[i:] = run.status == "escaped"
            lost = True
            break
        if run.harmonics is None or run.status == "budget":
            continue                          # no full window: NaN, converged False
        c1_u1, c1_u2, c3_u2 = run.harmonics
        conv[i] = run.converged
        out["b"][i] = abs(c3_u2) / eps
        out["b_phase"][i] = float(np.angle(c3_u2))
        out["a"][i] = abs(c1_u1) / eps
        out["k_measured"][i] = abs(c1_u2) / abs(c1_u1)
    ds = _sweep_dataset(sig, position, out, conv, escaped, nfev, attrs={
        "a0": a0,
        "epsilon": eps,
        "mu2": mu2,
        "rtol": rtol,
        "tol": tol,
        "window_periods": int(window_periods),
        "convention": "u1 = eps a cos, b = |u2(3w)|/eps",
        "escape_amplitude_u1": esc1,
    })
    final = {"tau": float(tau), "y": [float(v) for v in y], "escaped": bool(lost and escaped.any()),
             "period": float(T1) if math.isfinite(T1) else None, "position": position + n}
    ds.attrs.update(final_tau=final["tau"], final_y=np.array(final["y"]),
                    final_escaped=int(final["escaped"]), final_period=float(T1),
                    final_position=final["position"])
    return ds, final


def _sweep_arguments(sigmas, epsilon, mu2, a0, window_periods, samples_per_period,
                     min_windows, max_windows):
    """Checked (sigmas as a 1-D array, epsilon, mu2, a0) of :func:`simulate_sweep`."""
    sig = np.atleast_1d(np.asarray(sigmas, dtype=float))
    if sig.ndim != 1 or not np.all(np.isfinite(sig)):
        raise ValueError("sigmas must be a finite 1-D sequence")
    eps = float(_positive("epsilon", epsilon))
    mu2 = float(_positive("mu2", mu2, allow_zero=True))
    a0 = float(_positive("a0", a0))
    for name, v in (
        ("window_periods", window_periods),
        ("samples_per_period", samples_per_period),
        ("min_windows", min_windows),
        ("max_windows", max_windows),
    ):
        if int(v) != v or v < 1:
            raise ValueError(f"{name} must be a positive integer, got {v!r}")
    if samples_per_period < 8:
        raise ValueError(f"samples_per_period must be >= 8, got {samples_per_period!r}")
    return sig, eps, mu2, a0


def _start_state(state, eps, a0):
    """(tau, y, period, position) to start from: ``state``, or u1 = eps a0, rest elsewhere.

    ``period`` is None when the state does not carry link 1's period.
    """
    if state is None:
        return 0.0, np.array([eps * a0, 0.0, 0.0, 0.0]), None, 0
    tau, y = float(state["tau"]), np.array(state["y"], dtype=float)
    if y.shape != (4,) or not np.all(np.isfinite(y)):
        raise ValueError("state['y'] must be 4 finite numbers")
    period, position = _state_period_position(state, "state")
    return tau, y, period, position


def _state_period_position(state, where):
    """The optional ``period`` (positive float, or None: not known) and ``position`` (int >= 0).

    A NaN period (link 1 beyond its escape energy) reads as None: measured again, NaN again.
    """
    period = state.get("period")
    if period is not None:
        period = float(period)
        if math.isnan(period):
            period = None
        elif not 0 < period < math.inf:
            raise ValueError(f"{where}: 'period' must be a positive number, got {period!r}")
    position = state.get("position", 0)
    if isinstance(position, bool) or int(position) != position or position < 0:
        raise ValueError(f"{where}: 'position' must be an integer >= 0, got {position!r}")
    return period, int(position)


def _settle_driver(driver):
    """The function that settles one detuning: compiled (numba) or the solve_ivp loop."""
    if driver == "compiled":
        return _settle_compiled
    if driver == "scipy":
        return _settle
    raise ValueError(f"driver must be 'compiled' or 'scipy', got {driver!r}")


class _Settled(NamedTuple):
    """Outcome of :func:`_settle` at one detuning."""

    tau: float          # end of the last complete window
    y: np.ndarray       # state there
    harmonics: tuple | None  # (u1 at omega, u2 at omega, u2 at 3 omega) of that window
    converged: bool
    nfev: int
    status: str         # "ok", "budget" (evaluations spent), "escaped" or "failed"


def _settle_compiled(y, tau, T1, system, *, eps, bound1, escape_factor, window_periods,
                     samples_per_period, tol, min_windows, max_windows, rtol, atol, max_nfev):
    """:func:`_settle` with the compiled driver (:func:`.resonance._dop853.settle`)."""
    from flexarm.physics.resonance import _dop853  # numba: only where a sweep runs

    O2, a3 = system[4], system[3]
    bound2 = escape_factor * max(float(escape_amplitude(O2, a3)), abs(y[2]))
    status, tau, y, harmonics, converged, nfev = _dop853.settle(
        y, tau, T1, system, eps=eps, bound1=bound1, bound2=bound2,
        samples_per_period=samples_per_period, window_periods=window_periods, tol=tol,
        min_windows=min_windows, max_windows=max_windows, rtol=rtol, atol=atol,
        max_nfev=max_nfev)
    return _Settled(tau, y, harmonics, converged, nfev, _dop853.STATUS[status])


def _settle(y, tau, T1, system, *, eps, bound1, escape_factor, window_periods,
            samples_per_period, tol, min_windows, max_windows, rtol, atol, max_nfev):
    """Integrate at one detuning, window by window, until link 2's 3 omega harmonic settles.

    ``system`` is ``(Omega1, alpha1, alpha2, alpha3, Omega2, c2)`` with ``c2 = 2 eps^2 mu2``;
    the settings are those of :func:`simulate_sweep`.  One ``solve_ivp`` call per window
    and a Python right-hand side: the reference algorithm of the compiled driver
    (:func:`_settle_compiled`) and the baseline of ``benchmarks/bench_resonance.py``.
    """
    O1, a1, a2, a3, O2, c2 = system
    bound2 = escape_factor * max(float(escape_amplitude(O2, a3)), abs(y[2]))
    counter = [0]

    def rhs(t, z):
        counter[0] += 1
        if counter[0] > max_nfev:
            raise _BudgetExceeded
        u1, v1, u2, v2 = z
        acc1 = a1 * u1 * u1 * u1 - O1 * O1 * u1
        return [v1, acc1, v2, -a2 * acc1 - O2 * O2 * u2 + a3 * u2 * u2 * u2 - c2 * v2]

    def escape(t, z):
        return 1.0 - max(abs(z[0]) / bound1, abs(z[2]) / bound2)

    escape.terminal = True
    escape.direction = -1
    M = int(samples_per_period)
    N = int(window_periods)
    omega = 2 * math.pi / T1
    prev = harmonics = None
    status, converged = "ok", False
    for wdx in range(int(max_windows)):
        t_eval = tau + T1 * np.arange(N * M + 1) / M
        try:
            sol = solve_ivp(
                rhs,
                (tau, t_eval[-1]),
                y,
                method="DOP853",
                t_eval=t_eval,
                rtol=rtol,
                atol=atol,
                events=escape,
            )
        except _BudgetExceeded:
            status = "budget"
            break
        if sol.status == 1 or not sol.success:
            status = "escaped" if sol.status == 1 else "failed"
            break
        tau, y = float(sol.t[-1]), sol.y[:, -1].copy()
        harmonics = _window_harmonics(sol, omega)
        c3_u2 = harmonics[2]
        if (prev is not None and wdx + 1 >= min_windows
                and abs(c3_u2 - prev) <= tol * max(abs(c3_u2), 1e-3 * eps)):
            converged = True
            break
        prev = c3_u2
    return _Settled(tau, y, harmonics, converged, counter[0], status)


def _window_harmonics(sol, omega):
    """Complex Fourier coefficients of one window: u1 and u2 at omega, u2 at 3 omega.

    Uniform samples over whole periods (the last sample, which repeats the first, left
    out): spectrally exact for a periodic signal.
    """
    tt = sol.t[:-1]
    ph = np.exp(-1j * omega * tt)
    c1_u1 = 2 * np.mean(sol.y[0, :-1] * ph)
    c1_u2 = 2 * np.mean(sol.y[2, :-1] * ph)
    c3_u2 = 2 * np.mean(sol.y[2, :-1] * ph**3)
    return c1_u1, c1_u2, c3_u2


def _sweep_dataset(sig, position, out, conv, escaped, nfev, attrs):
    """The result dataset of :func:`simulate_sweep` on dimension ``sigma``."""
    return xr.Dataset(
        {
            "b": (
                "sigma",
                out["b"],
                {"long_name": "link-2 amplitude at 3 omega / eps (numerical)", "units": "1"},
            ),
            "b_phase": (
                "sigma",
                out["b_phase"],
                {"long_name": "phase of the 3 omega coefficient", "units": "rad"},
            ),
            "a": (
                "sigma",
                out["a"],
                {"long_name": "link-1 amplitude at omega / eps", "units": "1"},
            ),
            "k_measured": (
                "sigma",
                out["k_measured"],
                {"long_name": "u2/u1 amplitude ratio at omega (k of eq. 51)", "units": "1"},
            ),
            "converged": ("sigma", conv, {"long_name": "3 omega coefficient settled to tol",
                                          "units": "1"}),
            "escaped": ("sigma", escaped, {"long_name": "escape detected (|u| beyond bound)",
                                         "units": "1"}),
            "tau_run": ("sigma", out["tau_run"], {"long_name": "integrated time", "units": "1"}),
            "nfev": ("sigma", nfev, {"long_name": "right-hand-side evaluations", "units": "1"}),
        },
        coords={
            "sigma": ("sigma", sig, {"long_name": "detuning sigma", "units": "1"}),
            "order": ("sigma", position + np.arange(sig.size),
                      {"long_name": "position in the sweep", "units": "1"}),
        },
        attrs=attrs,
    )


def sweep_state(ds):
    """The final state of a :func:`simulate_sweep` result, from its attrs (also reopened).

    Returns ``{"tau", "y", "escaped", "period", "position"}`` with plain floats, bool and
    int (``period`` None when link 1 escaped: NaN in the attrs), to pass as ``state`` to
    the next chunk; equal to the ``final_state`` the sweep returned.
    """
    a = ds.attrs
    try:
        tau, y, esc = a["final_tau"], a["final_y"], a["final_escaped"]
        period, position = a["final_period"], a["final_position"]
    except KeyError as exc:
        raise ValueError(f"not a simulate_sweep result (no {exc.args[0]!r} attribute)") from None
    period = float(period)
    return {"tau": float(tau), "y": [float(v) for v in np.atleast_1d(y)], "escaped": bool(esc),
            "period": period if math.isfinite(period) else None, "position": int(position)}


def sweep_state_json(state):
    """A sweep state (``final_state``, :func:`initial_state`) as the text of its small JSON
    file (:func:`flexarm.studies.io.write_sweep_state` writes it atomically).

    Floats are written by :func:`json.dumps` (shortest repr, exact round trip).
    ``escaped`` defaults to False, ``period`` to None (JSON null, also for a NaN period:
    measured again by the next chunk), ``position`` to 0.
    """
    y = [float(v) for v in state["y"]]
    if len(y) != 4 or not all(math.isfinite(v) for v in y):
        raise ValueError("state['y'] must be 4 finite numbers")
    period, position = _state_period_position(state, "state")
    out = {"tau": float(state["tau"]), "y": y, "escaped": bool(state.get("escaped", False)),
           "period": period, "position": position}
    return json.dumps(out, indent=1, sort_keys=True) + "\n"


def sweep_state_from_json(text, source="state"):
    """The state in a text written by :func:`sweep_state_json`; ``source`` (the file) names
    it in an error.

    Returns ``{"tau", "y", "escaped", "period", "position"}`` (``period`` None when the
    text holds none).
    """
    d = json.loads(text)
    y = [float(v) for v in d["y"]]
    if len(y) != 4 or not all(math.isfinite(v) for v in y):
        raise ValueError(f"{source}: 'y' must be 4 finite numbers")
    period, position = _state_period_position(d, source)
    return {"tau": float(d["tau"]), "y": y, "escaped": bool(d.get("escaped", False)),
            "period": period, "position": position}


def _run_until_escape(
    y, tau, O1, a1, a2, a3, O2, c2, bound1, factor, rtol, atol, max_nfev, tau_max=1e4
):
    """Integrate from ``y`` until the escape event; return (status, tau_end, tau_escape)."""
    bound2 = factor * max(float(escape_amplitude(O2, a3)), abs(y[2]))
    counter = [0]

    def rhs(t, z):
        counter[0] += 1
        if counter[0] > max_nfev:
            raise _BudgetExceeded
        u1, v1, u2, v2 = z
        acc1 = a1 * u1**3 - O1 * O1 * u1
        return [v1, acc1, v2, -a2 * acc1 - O2 * O2 * u2 + a3 * u2**3 - c2 * v2]

    def escape(t, z):
        return 1.0 - max(abs(z[0]) / bound1, abs(z[2]) / bound2)

    escape.terminal = True
    escape.direction = -1
    try:
        sol = solve_ivp(
            rhs, (tau, tau + tau_max), y, method="DOP853", rtol=rtol, atol=atol, events=escape
        )
    except _BudgetExceeded:
        return -2, math.nan, math.nan
    t_esc = float(sol.t_events[0][0]) - tau if sol.t_events[0].size else math.nan
    return sol.status, float(sol.t[-1]), t_esc

# ---------------------------------------------------------------------------------------
# Numerical check: comparison and escape
# ---------------------------------------------------------------------------------------


def compare_with_perturbation(results, coeffs, *, a0=None, mu2=None):
    """Add the perturbation amplitudes to a :func:`simulate_sweep` result.

    For each sigma the stable steady amplitudes of (57)-(58) (:func:`steady_amplitudes`)
    are computed and the one nearest the numerical b is taken (the branch the sweep is
    on).  Adds ``b_perturbation``, ``relative_error`` ((b - b_pert)/b_pert) and
    ``n_stable`` (number of stable perturbation states at that sigma), and the same
    against the curve moved by the neglected next-order link-1 frequency shift,
    ``b_perturbation_shifted`` at ``sigma + detuning_error(a0)`` (:func:`detuning_error`),
    ``relative_error_shifted``: with it the residual falls from a few percent to well
    under one percent, which locates the disagreement in the first-order frequency of
    link 1 (an O(eps^2 alpha1^2 a0^4) term beyond the expansion), not in a coefficient
    of (57)-(58).
    """
    a0 = float(results.attrs["a0"] if a0 is None else a0)
    mu2 = float(results.attrs["mu2"] if mu2 is None else mu2)
    sig = results["sigma"].values
    roots, stable = steady_amplitudes(sig, coeffs, a=a0, mu2=mu2)
    cand = np.where(stable, roots, np.nan)
    bn = results["b"].values
    with np.errstate(invalid="ignore"):
        dist = np.abs(cand - bn[:, None])
    dist = np.where(np.isnan(dist), np.inf, dist)
    j = np.argmin(dist, axis=-1)
    bp = np.take_along_axis(cand, j[:, None], -1)[:, 0]
    out = results.copy()
    out["b_perturbation"] = ("sigma", bp, {"long_name": "nearest stable b of eqs. (57)-(58)",
                                           "units": "1"})
    out["relative_error"] = ("sigma", (bn - bp) / bp, {"long_name": "(b - b_pert) / b_pert",
                                                       "units": "1"})
    out["n_stable"] = ("sigma", stable.sum(-1), {"long_name": "stable perturbation states",
                                                   "units": "1"})
    shift = float(detuning_error(a0, coeffs, epsilon=float(results.attrs["epsilon"])))
    roots_s, stable_s = steady_amplitudes(sig + shift, coeffs, a=a0, mu2=mu2)
    cand_s = np.where(stable_s, roots_s, np.nan)
    with np.errstate(invalid="ignore"):
        dist_s = np.abs(cand_s - bn[:, None])
    j_s = np.argmin(np.where(np.isnan(dist_s), np.inf, dist_s), axis=-1)
    bps = np.take_along_axis(cand_s, j_s[:, None], -1)[:, 0]
    out["b_perturbation_shifted"] = (
        "sigma", bps, {"long_name": "nearest stable b of (57)-(58) at sigma + detuning_error",
                       "units": "1"})
    out["relative_error_shifted"] = ("sigma", (bn - bps) / bps,
                                     {"long_name": "(b - b_pert_shifted) / b_pert_shifted",
                                      "units": "1"})
    out.attrs["detuning_error"] = shift
    return out


def escape_check(coeffs, *, u1_0=PAPER_U1_0, epsilon=DEFAULT_EPSILON, mu2=DEFAULT_DAMPING,
                 sigma=0.0, tau_max=1e4, rtol=1e-10, escape_factor=2.0):
    """Integrate eqs. (31)-(32) from the paper's initial state and report escape.

    Starts at ``u1 = u1_0``, ``u1' = u2 = u2' = 0`` (paper Sec. 4.3) and integrates up
    to ``tau_max`` with the escape event of :func:`simulate_sweep`.  Returns a dict:
    ``u1_escape`` (:func:`escape_amplitude` of link 1), ``escapes_analytically``
    (released beyond the escape amplitude), ``escaped`` (event fired), ``tau_escape``
    (time at which |u1| or |u2| passed ``escape_factor`` times its bound), ``status``.
    """
    O1, a1, a2, a3 = (float(coeffs[n]) for n in ("Omega1", "alpha1", "alpha2", "alpha3"))
    y = np.array([float(u1_0), 0.0, 0.0, 0.0])
    esc1 = float(escape_amplitude(O1, a1))
    bound1 = escape_factor * max(esc1, abs(y[0]))
    c2 = 2 * epsilon**2 * mu2
    status, t_end, t_esc = _run_until_escape(y, 0.0, O1, a1, a2, a3, 3 * O1 - epsilon**2 * sigma,
                                             c2, bound1, escape_factor, rtol,
                                             rtol * epsilon * 1e-3, 5_000_000, tau_max=tau_max)
    return {"u1_0": float(u1_0), "u1_escape": esc1, "a_escape": esc1 / epsilon,
            "escapes_analytically": bool(abs(u1_0) >= esc1), "escaped": bool(status == 1),
            "tau_escape": t_esc, "tau_end": t_end, "status": int(status)}
