"""The IRW models as compositions of effects, and their first-order form ẋ = f(x, p).

Build-time module. A model is a set of :class:`Effects` switched on or off; its equations come
from the Euler–Lagrange engine (Eq. 27) applied to the energies of :mod:`irw_symbolic.energies`
and the generalized forces of :mod:`irw_symbolic.forces`.

* ``g2_irw`` — the G2-IRW of Eqs. (28)–(31): per-wheel creep, gravitational restoring force and
  moment, gyroscopic moment, yaw spring and damper, on the full T of Eq. (24).
* ``classical_irw`` — the classical model of Eq. (48): creep at the carrier speed, no
  gravitational terms, no gyroscopic moment, lumped mass and inertia; linearised about centred
  rolling ω = v/r_0 and written in θ̇ = (ω_L − ω_R)/2.
* ablations of the G2-IRW, each with one effect changed: ``g2_irw_no_gyroscopic``,
  ``g2_irw_no_gravitational``, ``g2_irw_carrier_creep``.

Examples
--------
>>> from irw_symbolic.models import derive
>>> m = derive("classical_irw")
>>> m.states
('y', 'y_dot', 'psi', 'psi_dot', 'theta_dot')
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cache

import sympy as sp

from . import energies, forces
from . import symbols as s
from .lagrange import euler_lagrange
from .truncation import truncate


@dataclass(frozen=True)
class Effects:
    """Which physical effects a model contains. Each can be switched off on its own.

    Attributes
    ----------
    creep_speed : {'wheel', 'carrier'}
        Reference speed of each wheel's creepages: its own v ± bψ̇ (Eq. 4) or the carrier's v
        (Eq. 3).
    gravitational_restoring : bool
        The lateral components of the normal forces and their yaw moment (Eqs. 6–7).
    gyroscopic : bool
        The gyroscopic yaw moment of the spinning wheels (Eq. 16).
    roll_inertia : bool
        The roll constraint in the kinetic energy: the λ² terms of Eqs. (17) and (21). Off,
        the bodies only translate and yaw (the lumped m and I of Eq. 48).
    yaw_spring, yaw_damper : bool
        The yaw suspension to the virtual joint (Eqs. 25–26).
    """

    creep_speed: str = "wheel"
    gravitational_restoring: bool = True
    gyroscopic: bool = True
    roll_inertia: bool = True
    yaw_spring: bool = True
    yaw_damper: bool = True

    def __post_init__(self):
        if self.creep_speed not in forces.CREEP_SPEEDS:
            raise ValueError(
                f"unknown creep speed {self.creep_speed!r}: expected one of {forces.CREEP_SPEEDS}"
            )


@dataclass(frozen=True)
class ModelSpec:
    """A named model: its effects, and whether it is linearised in the classical θ̇ form."""

    name: str
    description: str
    effects: Effects
    classical_form: bool = False


G2 = Effects()
CLASSICAL = Effects(
    creep_speed="carrier", gravitational_restoring=False, gyroscopic=False, roll_inertia=False
)

MODELS: dict[str, ModelSpec] = {
    spec.name: spec
    for spec in (
        ModelSpec("g2_irw", "G2-IRW, Eqs. (28)-(31)", G2),
        ModelSpec("classical_irw", "classical IRW, Eq. (48)", CLASSICAL, classical_form=True),
        ModelSpec(
            "g2_irw_no_gyroscopic",
            "G2-IRW without the gyroscopic moment (Eq. 16)",
            replace(G2, gyroscopic=False),
        ),
        ModelSpec(
            "g2_irw_no_gravitational",
            "G2-IRW without the gravitational restoring force and moment (Eqs. 6-7)",
            replace(G2, gravitational_restoring=False),
        ),
        ModelSpec(
            "g2_irw_carrier_creep",
            "G2-IRW with creep at the carrier speed v (Eq. 3)",
            replace(G2, creep_speed="carrier"),
        ),
    )
}

ABLATIONS = ("g2_irw_no_gyroscopic", "g2_irw_no_gravitational", "g2_irw_carrier_creep")


def model_spec(name: str) -> ModelSpec:
    """The :class:`ModelSpec` called ``name``; a one-line error naming the known ones otherwise."""
    try:
        return MODELS[name]
    except KeyError:
        raise ValueError(f"unknown model {name!r}: expected one of {', '.join(MODELS)}") from None


@dataclass(frozen=True)
class DerivedModel:
    """A derived model: implicit equations (= 0) and the first-order form ẋ = f(x, p).

    All expressions are in the state symbols of :mod:`irw_symbolic.symbols` and the parameters.
    """

    name: str
    description: str
    effects: Effects
    states: tuple[str, ...]
    state_symbols: tuple[sp.Symbol, ...]
    accelerations: tuple[sp.Symbol, ...]
    equations: tuple[sp.Expr, ...]
    rhs: tuple[sp.Expr, ...]
    parameters: tuple[str, ...] = field(default=())

    def parameter_symbols(self) -> tuple[sp.Symbol, ...]:
        return tuple(s.P[n] for n in self.parameters)


def generalized_forces(effects: Effects) -> dict[sp.Expr, sp.Expr]:
    """Q_i of Eq. (27) for each coordinate: the generalized forces of the effects switched on."""
    parts = [forces.creep_generalized_forces(effects.creep_speed)]
    if effects.gravitational_restoring:
        parts.append(forces.gravitational_generalized_forces())
    if effects.gyroscopic:
        parts.append(forces.gyroscopic_generalized_forces())
    return {q: sp.Add(*(p.get(q, 0) for p in parts)) for q in s.COORDINATES}


@cache
def lagrange_equations(effects: Effects) -> tuple[sp.Expr, ...]:
    """Eq. (27) for (y, ψ, θ_L, θ_R) with the energies and forces of ``effects``, in state symbols.

    For the G2 effects these are Eqs. (28)–(31) as the paper prints them (= 0).
    """
    T = energies.kinetic_energy(roll=effects.roll_inertia)
    V = energies.potential_energy(yaw_spring=effects.yaw_spring)
    D = energies.dissipation_function(yaw_damper=effects.yaw_damper)
    eqs = euler_lagrange(T, V, D, generalized_forces(effects), s.COORDINATES, s.t)
    return tuple(s.snapshot(e) for e in eqs)


# Deviation of the mean wheel speed from v/r_0 in the classical linearisation (it decouples).
_sigma, _sigma_dot = sp.symbols("sigma sigma_dot", real=True)


def classical_form(equations: tuple[sp.Expr, ...]) -> tuple[sp.Expr, ...]:
    """Linearise about centred rolling and rewrite in θ̇ = (ω_L − ω_R)/2 (Eq. 48).

    ω_L = v/r_0 + θ̇ + σ, ω_R = v/r_0 − θ̇ + σ, with θ̇ and the mean deviation σ first order;
    each equation is kept to first order. The lateral and yaw equations and half the difference
    of the wheel equations (normalised, like Eq. 48, by I_W) do not contain σ, whose own
    equation decouples and is dropped.
    """
    centred = s.v / s.r_0
    sub = {
        s.omega_L: centred + s.theta_dot + _sigma,
        s.omega_R: centred - s.theta_dot + _sigma,
        s.omega_L_dot: s.theta_ddot + _sigma_dot,
        s.omega_R_dot: -s.theta_ddot + _sigma_dot,
    }
    small = (
        s.y,
        s.y_dot,
        s.y_ddot,
        s.psi,
        s.psi_dot,
        s.psi_ddot,
        s.theta_dot,
        s.theta_ddot,
        _sigma,
        _sigma_dot,
    )
    eq_y, eq_psi, eq_L, eq_R = (truncate(e.xreplace(sub), small, order=1) for e in equations)
    result = (eq_y, eq_psi, sp.expand((eq_L - eq_R) / 2))
    leaked = set().union(*(e.free_symbols for e in result)) & {_sigma, _sigma_dot}
    if leaked:
        raise ValueError(f"the mean wheel speed does not decouple: {sorted(map(str, leaked))}")
    return result


G2_STATES = ("y", "y_dot", "psi", "psi_dot", "omega_L", "omega_R")
CLASSICAL_STATES = ("y", "y_dot", "psi", "psi_dot", "theta_dot")


KINEMATIC_RATES = {s.y: s.y_dot, s.psi: s.psi_dot}
"""States whose rate is another state; every other state's rate is a solved acceleration."""


def first_order_form(equations, state_symbols, accelerations):
    """ẋ = f(x, p): the accelerations solved from the implicit equations (Eqs. 28–31 or 48).

    The equations are linear in the accelerations; with a diagonal mass matrix (all the models
    here) each acceleration is its equation's remainder over its own coefficient. The rates are
    returned in the order of ``state_symbols``: y → y_dot, ψ → psi_dot, and the solved
    accelerations, in order, for the other states.
    """
    M, rest = sp.linear_eq_to_matrix(list(equations), list(accelerations))
    if M.is_diagonal():
        solved = [rest[i] / M[i, i] for i in range(M.rows)]
    else:
        solved = list(M.LUsolve(rest))
    remaining = iter(solved)
    return tuple(KINEMATIC_RATES.get(x) or next(remaining) for x in state_symbols)


@cache
def derive(name: str) -> DerivedModel:
    """Derive the model ``name`` (see :data:`MODELS`): Eqs. (28)–(31) or (48) and ẋ = f(x, p)."""
    spec = model_spec(name)
    eqs = lagrange_equations(spec.effects)
    if spec.classical_form:
        eqs = classical_form(eqs)
        states = CLASSICAL_STATES
        accelerations = (s.y_ddot, s.psi_ddot, s.theta_ddot)
    else:
        states = G2_STATES
        accelerations = (s.y_ddot, s.psi_ddot, s.omega_L_dot, s.omega_R_dot)
    state_symbols = tuple(sp.Symbol(n, real=True) for n in states)
    rhs = first_order_form(eqs, state_symbols, accelerations)
    used = set().union(*(e.free_symbols for e in rhs))
    parameters = tuple(n for n in s.CONTRACT_PARAMETERS if s.P[n] in used)
    unknown = used - set(state_symbols) - {s.P[n] for n in parameters}
    if unknown:
        raise ValueError(f"model {name}: unexpected symbols {sorted(map(str, unknown))}")
    return DerivedModel(
        name=name,
        description=spec.description,
        effects=spec.effects,
        states=states,
        state_symbols=state_symbols,
        accelerations=accelerations,
        equations=tuple(eqs),
        rhs=rhs,
        parameters=parameters,
    )
