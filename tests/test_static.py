"""Closed-form static deflection (flexarm.physics.static) against the beam FEM
(flexarm.physics.fem).

The FEM's nodal values are exact for these polynomial loads (consistent loads, Hermite
cubics), so closed form and FEM must agree at every node, joint and tip to rounding;
1e-8 relative is the acceptance of issue 3.  Handbook cantilever values: Roark's
Formulas for Stress and Strain, table 8.1 (q L^4/8EI, P L^3/3EI, M L^2/2EI).
"""

import numpy as np
import pytest

from flexarm.physics import fem, static


def _fem_arm(n_elements=(7, 5), **kw):
    """FEM of the SPEC section 5 problem: one chain, link 2 continuing link 1."""
    ld = static.gravity_loads(**kw)
    L1 = kw.get("L1", static.PAPER_BEAM["L1"])
    L2 = kw.get("L2", static.PAPER_BEAM["L2"])
    g = kw.get("g", static.GRAVITY)
    nodes, w, s = fem.static_deflection(
        [ld["EI1"], ld["EI2"]], [L1, L2], list(n_elements),
        distributed_load=[-ld["q1"], -ld["q2"]],               # weights, +w is upward
        end_forces=[-ld["m1"] * g, -ld["m2"] * g])
    return nodes, w, s, L1


CASES = [
    {"E1": E1, "E2": E2} for E1, E2 in static.RIGIDITY_CASES.values()
] + [
    {"E1": 150e9, "E2": 70e9, "alpha_m1": 0.0, "alpha_m2": 3.0, "L2": 0.2},
    {"E1": 70e9, "E2": 210e9, "alpha_m1": 2.5, "alpha_m2": 0.0, "L1": 0.5, "h": 0.005},
]


@pytest.mark.parametrize("kw", CASES)
def test_closed_form_equals_fem_at_nodes(kw):
    nodes, w, _s, L1 = _fem_arm(**kw)
    on1 = nodes <= L1 * (1 + 1e-12)
    w1, w2 = static.deflection(nodes[on1], nodes[~on1] - L1, **kw)
    closed = np.concatenate([w1, w2])
    scale = np.abs(w).max()
    np.testing.assert_allclose(closed, w, rtol=0, atol=1e-8 * scale)
    # Joint and tip separately (relative to their own size).
    joint, tip = static.joint_and_tip(**kw)
    assert joint == pytest.approx(w[on1][-1], rel=1e-8)
    assert tip == pytest.approx(w[-1], rel=1e-8)


@pytest.mark.parametrize("kw", CASES[:3])
def test_slopes_equal_fem_and_are_continuous_at_the_joint(kw):
    # The FEM's nodal slopes are exact too; the closed form's link-1 slope comes from
    # static.cantilever, link 2's from a central difference of static.deflection.
    nodes, _w, s, L1 = _fem_arm(**kw)
    ld = static.gravity_loads(**kw)
    on1 = nodes <= L1 * (1 + 1e-12)
    _, slope1 = static.cantilever(nodes[on1], length=L1, flexural_rigidity=ld["EI1"],
                                  distributed_load=ld["q1"], tip_force=ld["joint_force"],
                                  tip_moment=ld["joint_moment"])
    np.testing.assert_allclose(slope1, s[on1], rtol=0, atol=1e-8 * np.abs(s).max())
    hstep = 1e-5
    _, (wa, wb) = static.deflection(0.0, np.array([0.0, hstep]), **kw)
    _, (wc,) = static.deflection(0.0, np.array([2 * hstep]), **kw)
    one_sided = (-3 * wa + 4 * wb - wc) / (2 * hstep)          # O(h^2) forward difference
    assert one_sided == pytest.approx(slope1[-1], rel=1e-6)


def test_cantilever_handbook_values():
    L, EI = 0.8, 4.0
    for kw, tip, slope in (
        ({"distributed_load": 2.0}, 2.0 * L**4 / (8 * EI), 2.0 * L**3 / (6 * EI)),
        ({"tip_force": 3.0}, 3.0 * L**3 / (3 * EI), 3.0 * L**2 / (2 * EI)),
        ({"tip_moment": 0.5}, 0.5 * L**2 / (2 * EI), 0.5 * L / EI),
    ):
        w, dw = static.cantilever(L, length=L, flexural_rigidity=EI, **kw)
        assert w == pytest.approx(-tip, rel=1e-14)       # positive upward: loads push down
        assert dw == pytest.approx(-slope, rel=1e-14)


def test_paper_beam_loads_by_hand():
    # b h = 9e-5 m^2, rho A = 0.702 kg/m, I = 6.75e-11 m^4, EI = 13.5 N m^2 (200 GPa),
    # m1 = m2 = rho A L1 = 0.2457 kg; joint force 3 x 0.2457 x 9.81 N,
    # joint moment (0.2457 x 0.35 + 0.702 x 0.35^2 / 2) x 9.81 N m.
    ld = static.gravity_loads()
    assert ld["EI1"] == pytest.approx(13.5) and ld["m2"] == pytest.approx(0.2457)
    assert ld["joint_force"] == pytest.approx(3 * 0.2457 * 9.81)
    assert ld["joint_moment"] == pytest.approx((0.2457 * 0.35 + 0.702 * 0.35**2 / 2) * 9.81)
    joint, _ = static.joint_and_tip()
    hand = -(0.702 * 9.81 * 0.35**4 / 8 + ld["joint_force"] * 0.35**3 / 3
             + ld["joint_moment"] * 0.35**2 / 2) / 13.5
    assert joint == pytest.approx(hand, rel=1e-12)


def test_rigidity_cases_ordering():
    # Link 1's rigidity alone sets the joint deflection (E1 halved -> doubled); the tip
    # sags most with the soft link 1, and more with a soft link 2 than with equal links.
    res = {name: static.joint_and_tip(E1=E1, E2=E2)
           for name, (E1, E2) in static.RIGIDITY_CASES.items()}
    j_gt, t_gt = res["E1I1 > E2I2"]
    j_eq, t_eq = res["E1I1 = E2I2"]
    j_lt, t_lt = res["E1I1 < E2I2"]
    assert j_gt == pytest.approx(j_eq, rel=1e-14)
    assert j_lt == pytest.approx(2 * j_eq, rel=1e-14)
    assert t_lt < t_gt < t_eq < j_eq < 0                      # positive upward


def test_deflection_is_downward_and_monotone():
    x = np.linspace(0, 0.35, 50)
    w1, w2 = static.deflection(x, x)
    assert w1[0] == 0 and np.all(np.diff(w1) < 0) and np.all(np.diff(w2) < 0)
    assert w2[0] == w1[-1]                                    # continuity at the joint


def test_broadcasting_over_cases():
    E1 = np.array([200e9, 200e9, 100e9])[:, None]
    E2 = np.array([100e9, 200e9, 200e9])[:, None]
    x = np.linspace(0, 0.35, 11)
    w1, w2 = static.deflection(x, x, E1=E1, E2=E2)
    assert w1.shape == w2.shape == (3, 11)
    _, w2_single = static.deflection(x, x, E1=100e9, E2=200e9)
    np.testing.assert_array_equal(w2[2], w2_single)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"E1": 0.0}, "E1"), ({"alpha_m2": -1.0}, "alpha_m2"), ({"h": -0.003}, "h"),
     ({"rho": np.nan}, "rho")],
)
def test_invalid_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        static.deflection(0.1, 0.1, **kwargs)


def test_positions_outside_links():
    with pytest.raises(ValueError, match="x1"):
        static.deflection(0.4, 0.1)
    with pytest.raises(ValueError, match="x2"):
        static.deflection(0.1, -0.01)


def test_eq24_statement_names_each_discrepancy():
    # The report quotes this text: it must name the typo and each wrong coefficient.
    text = " ".join(static.EQ24_DIFFERENCES)
    for phrase in ("E_1 A_1", "2 m_2", r"2 \rho_2 A_2 L_2", r"\rho_1 A_1 L_1^2 / 2", "2 E_2 I_2",
                   "2 E_1 I_1"):
        assert phrase in text
    assert "E_1 A_1" in static.EQ24_PRINTED and "E_1 I_1" in static.EQ24_DERIVED[0]
    # one formula per link, neither ending in a separator
    assert [t.split("=")[0].strip() for t in static.EQ24_DERIVED] == ["w_1(x)", "w_2(x)"]
    assert not any(t.rstrip().endswith((",", ";")) for t in static.EQ24_DERIVED)
