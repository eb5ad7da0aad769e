"""Quasi-static curving: the steady state of a track model in a constant curve (run time).

In a circle of radius R with cant h the track inputs are constant (κ = 1/R, φ_c = asin(h/s₀),
κ̇ = y_a = 0), and the wheelset settles, if it can, where its equations of motion ẋ = f(x, u, p)
vanish: ẏ = ψ̇ = 0, each wheel's speed steady, and the lateral and yaw forces balanced. This is
the quasi-static curving of Wickens (*Fundamentals of Rail Vehicle Dynamics*, 2003, §5) and
Garg & Dukkipati (1984, §6), solved here on the generated model itself (Newton's method —
SciPy's MINPACK ``hybrj`` with the generated analytic Jacobian), by continuation from the
straight track: κ and φ_c grow in steps from 0 to the curve's, each step starting from the last.

Two closed forms hold the result (``tests/test_curving.py``): the solid wheelset on a cone
settles near its pure-rolling offset y = −b r₀ κ/λ (Wickens 2003, Eq. 5.3; towards the outer
rail), where both wheels roll without longitudinal creep over rails of lengths in the ratio
(1 + κb)/(1 − κb); the IRW, whose wheels turn freely and so carry no longitudinal creep force, has
no such offset: it settles where the gravitational restoring force balances the unbalanced
lateral force, W λ y/b = W (φ_c − v²κ/g) on the cone — centred at the balancing speed.

Examples
--------
>>> from irw_symbolic.runtime.loader import load_model
>>> from irw_symbolic.runtime.parameters import resolve
>>> from irw_symbolic.runtime.track.curving import steady_curving
>>> sw = load_model("solid_wheelset_track", "python")
>>> c = steady_curving(sw, resolve("table1", overrides={"v": 10.0}), radius=600.0)
>>> round(c.y * 1e3, 2)   # −b r₀/(λR) = −0.72·0.4/(0.1·600) = −4.8 mm
-4.8
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from irw_symbolic.runtime import roles
from irw_symbolic.runtime.errors import InputError
from irw_symbolic.runtime.track.curves import GRAVITY, RUNNING_CIRCLES
from irw_symbolic.runtime.track.inputs import TrackInput, constant_curve, track_input_indices

CONTINUATION_STEPS = 20
"""Steps of the continuation from the straight track to the curve."""
RESIDUAL_TOLERANCE = 1e-9
"""Largest |ẋ| (in the states' units per second) accepted as a steady state."""
FLANGE_CLEARANCE = 0.032
"""|y| at which the cone models' flange contact begins, m (Fig. 7; as in simulations)."""
FLANGE_TAN_DELTA = 1.0
"""tan δ above which a wheel on a real profile is in flange contact (as in simulations)."""


class CurvingError(InputError):
    """A curve or model for which no quasi-static curving can be computed."""


@dataclass
class CurvingState:
    """The steady state in a constant curve, and what the field reads off it."""

    model: str
    curve_radius: float
    cant: float
    v: float
    state: dict[str, float]
    outputs: dict[str, float]
    output_roles: dict[str, str] = field(repr=False)
    flange_contact: bool = False
    beyond_validity: bool = False
    residual: float = 0.0
    cant_deficiency: float = 0.0
    unbalanced_acceleration: float = 0.0

    def _role(self, role: str) -> dict[str, float]:
        return {n: v for n, v in self.outputs.items() if self.output_roles[n] == role}

    @property
    def y(self) -> float:
        return self.outputs[self._first(roles.LATERAL_DISPLACEMENT)]

    @property
    def psi(self) -> float:
        """The yaw angle against the track tangent: the angle of attack."""
        return self.outputs[self._first(roles.YAW_ANGLE)]

    def _first(self, role: str) -> str:
        return next(n for n, r in self.output_roles.items() if r == role)

    @property
    def wear_number(self) -> float:
        """Tγ of the two wheels together, N."""
        return float(sum(self._role(roles.WEAR_NUMBER).values()))

    @property
    def peak_y_over_q(self) -> float:
        values = self._role(roles.DERAILMENT_QUOTIENT).values()
        return float(max(values, key=abs)) if values else math.nan

    def to_json(self) -> dict:
        """What the field reads off a steady state, under the roles of its quantities (the CLI
        adds the contract's names for y and ψ)."""
        delta = self._role(roles.WHEEL_SPEED_DIFFERENCE)
        return {
            "model": self.model,
            "curve_radius": self.curve_radius,
            "cant": self.cant,
            "v": self.v,
            "state": self.state,
            "flange_contact": self.flange_contact,
            "beyond_validity": self.beyond_validity,
            "angle_of_attack": self.psi,
            "wheel_speed_difference": next(iter(delta.values()), None),
            "creep_forces": self._role(roles.CREEP_FORCE),
            "wear_number": self.wear_number,
            roles.DERAILMENT_QUOTIENT: self._role(roles.DERAILMENT_QUOTIENT),
            "cant_deficiency": self.cant_deficiency,
            "unbalanced_acceleration": self.unbalanced_acceleration,
            "residual": self.residual,
        }


def _solve(model, x0, u, p):
    from scipy.optimize import root

    def f(x):
        return np.asarray(model.rhs(x, u, p), dtype=float)

    def jac(x):
        return np.asarray(model.jacobian(x, u, p), dtype=float)

    sol = root(f, x0, jac=jac, method="hybr", options={"xtol": 1e-13})
    return sol.x, float(np.max(np.abs(f(sol.x))))


def steady_curving(
    model, parameters, radius: float, cant: float = 0.0, steps: int = CONTINUATION_STEPS
) -> CurvingState:
    """The quasi-static curving of the track model ``model`` (a loaded model) at the parameter
    set ``parameters`` in the circle of ``radius`` (m, > 0 turning towards +y) and ``cant`` (m).
    """
    index = track_input_indices(model)
    curve = constant_curve(radius, cant)  # a one-line error on a non-physical curve
    p = model.parameter_vector(parameters)
    v = float(parameters[roles.require_parameter(model, roles.FORWARD_SPEED)])
    full = TrackInput(curve=curve).values(v, 0.0)
    x = np.asarray(model.reference_state(p), dtype=float)
    u = model.input_vector({})
    residual = math.inf
    for fraction in np.linspace(0.0, 1.0, steps + 1)[1:]:
        for role in (roles.TRACK_CURVATURE, roles.TRACK_ROLL):
            u[index[role]] = fraction * float(full[role])
        x, residual = _solve(model, x, u, p)
        if not np.all(np.isfinite(x)):
            break
    if not residual <= RESIDUAL_TOLERANCE * max(1.0, float(np.max(np.abs(x)))):
        raise CurvingError(
            f"no steady curving of {model.name} found in R = {radius} m, cant {cant} m at "
            f"v = {v} m/s (residual {residual:.3g}): the wheelset does not settle there"
        )
    lateral = float(x[roles.require_state(model, roles.LATERAL_DISPLACEMENT)])
    if model.has_contact:
        data = model.contact_data
        quantities = [q for q in data.coefficients if q.startswith("tan_delta")]
        flange = any(float(data.value(q, np.array([lateral]))[0]) > FLANGE_TAN_DELTA
                     for q in quantities)  # fmt: skip
        beyond = abs(lateral) >= model.climb_limit
    else:
        flange = beyond = abs(lateral) >= FLANGE_CLEARANCE
    with np.errstate(divide="ignore", invalid="ignore"):
        y_out = np.asarray(model.outputs(x, u, p), dtype=float)
    g = float(parameters.get("g", GRAVITY))
    a_q = v**2 / abs(radius) - g * abs(float(full[roles.TRACK_ROLL]))  # the roll input is sin φ
    return CurvingState(
        model=model.name,
        curve_radius=float(radius),
        cant=float(cant),
        v=v,
        state={n: float(value) for n, value in zip(model.states, x, strict=True)},
        outputs={n: float(value) for n, value in zip(model.outputs_names, y_out, strict=True)},
        output_roles=dict(zip(model.outputs_names, model.output_roles, strict=True)),
        flange_contact=bool(flange),
        beyond_validity=bool(beyond),
        residual=residual,
        cant_deficiency=RUNNING_CIRCLES * a_q / g,
        unbalanced_acceleration=a_q,
    )
