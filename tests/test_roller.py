"""The wheel on a roller: the rig model becomes the track model as the roller grows, and its
contact geometry is that of a cone touching a circle.

References: the G2-IRW itself (the limit R_r → ∞, symbolically), and a different algorithm for
the geometry — the contact found numerically as the rim point of least gap to the cone (the
first to touch as the wheel is lowered onto the roller), at a finite yaw — from which the yaw
moment of the normal forces is summed by hand.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import minimize_scalar

from irw_symbolic.wheelset import roller
from irw_symbolic.wheelset import symbols as s
from irw_symbolic.wheelset.models import derive

R_r = s.P["R_r"]


def test_the_rig_model_becomes_the_track_model_as_the_roller_grows():
    rig, track = derive("g2_irw_roller"), derive("g2_irw")
    assert rig.state_names == track.state_names
    assert rig.input_names == (*track.input_names, "e_L", "e_R")  # the rollers' radius errors
    for a, b in zip(rig.rhs, track.rhs, strict=True):
        assert sp.simplify(sp.limit(a, R_r, sp.oo) - b) == 0
    assert "R_r" in rig.parameter_names


def _numerical_contact(side: str, psi: float, r: float, R: float, lam: float):
    """The rim point (angle θ from the roller's top) of least gap to the yawed cone, and the
    cone's outward normal there; wheel centre at the origin, z down, rim under the wheel."""
    c = -(1 if side == "R" else -1) * lam
    axle = np.array([-math.sin(psi), math.cos(psi), 0.0])

    def rim(arc):  # the rim point at the arc length ``arc`` from the roller's top
        theta = arc / R
        return np.array([R * math.sin(theta), 0.0, r + R * (1 - math.cos(theta))])

    def gap(arc):
        x = rim(arc)
        eta = x @ axle
        radial = np.linalg.norm(x - eta * axle)
        return radial - (r + c * eta)  # < 0 inside the wheel: the rim point first to touch

    arc = minimize_scalar(gap, bounds=(-0.01, 0.01), method="bounded",
                          options={"xatol": 1e-13}).x  # fmt: skip
    theta, x = arc / R, rim(arc)
    eta = x @ axle
    radial = (x - eta * axle) / np.linalg.norm(x - eta * axle)
    normal = radial - c * axle
    return theta, x[0], normal / np.linalg.norm(normal)


@pytest.mark.parametrize("side", ["L", "R"])
def test_the_contact_on_the_roller_is_where_the_rim_first_touches_the_cone(side):
    r, R, lam, psi = 0.04, 0.3, 0.1, 2e-3
    theta, x_c, _ = _numerical_contact(side, psi, r, R, lam)
    values = {s.r_0: r, R_r: R, s.lam: lam, s.psi_t: psi}
    derived = roller.contact_on_roller(side)
    # first order in ψ: the numerical contact differs by O(ψ²)
    assert theta == pytest.approx(float(derived["theta"].xreplace(values)), rel=2e-3)
    assert x_c == pytest.approx(float(derived["x_c"].xreplace(values)), rel=2e-3)


def test_the_yaw_moment_of_the_normal_forces_on_the_rollers():
    r, R, lam, psi, b, W = 0.04, 0.3, 0.1, 2e-3, 0.083, 150.0
    moment = 0.0
    for side, y in (("L", -b), ("R", b)):
        _, x_rig, n = _numerical_contact(side, psi, r, R, lam)
        _, x_rail, _ = _numerical_contact(side, psi, r, 1e9, lam)  # a straight rail
        force = -(W / 2) * n / n[2]  # on the wheel, its vertical part the wheel load W/2
        # what the roller changes: the normal's lean, and the contact's shift from the rail's
        moment += -y * force[0] + (x_rig - x_rail) * force[1]
    values = {s.lam: lam, s.r_0: r, R_r: R, s.b: b, s.psi: psi, s.g: 1.0, s.m_C: W, s.m_W: 0,
              s.F_Lz: 0, s.F_Rz: 0}  # fmt: skip
    derived = s.snapshot(roller.roller_generalized_forces()[s.psi_t])
    assert float(derived.xreplace(values)) == pytest.approx(moment, rel=5e-3)
    # it takes the share r_0/(R_r + r_0) off Eq. (7)'s W λ b ψ (and W λ² ψ r_0²/(R_r + r_0))
    assert moment == pytest.approx(-W * lam * psi * r * (b - lam * r) / (R + r), rel=5e-3)


def test_a_roller_radius_error_moves_the_surface_under_its_wheel():
    """A left roller larger by e runs its surface at v(1 + e/R_r): the free left wheel rolls
    without creep at ω_L = v(1 + e/R_r)/r_0 (centred), and nothing else moves."""
    import numpy as np

    from irw_symbolic.runtime.loader import load_model
    from irw_symbolic.runtime.parameters import NAMED_SETS, resolve
    from irw_symbolic.runtime.rig import tolerance_inputs

    model = load_model("g2_irw_roller", "python")
    p = resolve(file=NAMED_SETS["scaled_rig_roller"], required=model.parameters)
    e = 1e-4
    x = dict(zip(model.states, model.reference_state(model.parameter_vector(p)), strict=True))
    x["omega_L"] = p["v"] * (1 + e / p["R_r"]) / p["r_0"]
    u = model.input_vector({"e_L": e})
    rates = model.rhs(np.array(list(x.values())), u, model.parameter_vector(p))
    assert np.allclose(rates, 0.0, atol=1e-9)
    # the once-per-revolution input: the roller turns at v/R_r
    u_of = tolerance_inputs(model, p["v"], p["R_r"], e, (0.0, math.pi))
    period = 2 * math.pi * p["R_r"] / p["v"]
    left = model.input_roles.index("roller_radius_error_left")
    right = model.input_roles.index("roller_radius_error_right")
    assert u_of(0.0)[left] == pytest.approx(e) and u_of(0.0)[right] == pytest.approx(-e)
    assert u_of(period)[left] == pytest.approx(e)
