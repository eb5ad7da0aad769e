"""Model composition, first-order form and the contracts of DESIGN.md."""

import pytest
import sympy as sp

from irw_symbolic import models
from irw_symbolic import symbols as s
from irw_symbolic.models import Effects, derive

CONTRACT_STATES = {
    "g2_irw": ("y", "y_dot", "psi", "psi_dot", "omega_L", "omega_R"),
    "classical_irw": ("y", "y_dot", "psi", "psi_dot", "theta_dot"),
}


@pytest.mark.parametrize("name", list(models.MODELS))
def test_first_order_form_solves_the_equations(name):
    m = derive(name)
    rates = dict(zip(m.state_symbols, m.rhs, strict=True))
    solved = {}
    for x, acc in zip(
        [x for x in m.state_symbols if x not in models.KINEMATIC_RATES],
        m.accelerations,
        strict=True,
    ):
        solved[acc] = rates[x]
    for eq in m.equations:
        assert sp.simplify(eq.xreplace(solved)) == 0
    assert rates[s.y] == s.y_dot and rates[s.psi] == s.psi_dot


@pytest.mark.parametrize("name", list(models.MODELS))
def test_states_and_parameters_follow_the_contract(name):
    m = derive(name)
    assert m.states == CONTRACT_STATES.get(name, CONTRACT_STATES["g2_irw"])
    order = [s.CONTRACT_PARAMETERS.index(p) for p in m.parameters]
    assert order == sorted(order)
    used = set().union(*(e.free_symbols for e in m.rhs)) - set(m.state_symbols)
    assert used == set(m.parameter_symbols())


def test_g2_uses_every_contract_parameter_and_classical_no_gravity():
    assert derive("g2_irw").parameters == s.CONTRACT_PARAMETERS
    classical = set(derive("classical_irw").parameters)
    assert not classical & {"g", "F_Lz", "F_Rz", "J_Cx", "J_Wx"}


def test_unknown_model_and_effect_are_named():
    with pytest.raises(ValueError, match="unknown model 'g3'"):
        derive("g3")
    with pytest.raises(ValueError, match="unknown creep speed 'rail'"):
        Effects(creep_speed="rail")


def test_switching_off_the_suspension_removes_it():
    eqs = models.lagrange_equations(Effects(yaw_spring=False, yaw_damper=False))
    assert not {s.K_psi, s.C_psi} & eqs[1].free_symbols
    assert {s.K_psi, s.C_psi} <= models.lagrange_equations(Effects())[1].free_symbols


def test_centred_rolling_is_an_equilibrium():
    centred = {
        s.y: 0,
        s.y_dot: 0,
        s.psi: 0,
        s.psi_dot: 0,
        s.omega_L: s.v / s.r_0,
        s.omega_R: s.v / s.r_0,
        s.theta_dot: 0,
    }
    for name in models.MODELS:
        assert all(sp.simplify(f.xreplace(centred)) == 0 for f in derive(name).rhs)
