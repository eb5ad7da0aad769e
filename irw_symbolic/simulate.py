"""Integrators for the generated models: SciPy Radau (analytic Jacobian) and CasADi CVODES.

Run-time module: it reads ``generated/`` through :mod:`irw_symbolic.loader` and never imports
SymPy. The systems are stiff — the creep terms put eigenvalues near −3·10⁴ s⁻¹ at 1 m/s beside
slow modes near −10⁻³ s⁻¹ — so both backends are implicit and use the generated Jacobian (SciPy
passes ``jacobian`` to Radau; CVODES differentiates the generated ``casadi.Function``).

Validity limits, each a terminal event located on the trajectory (not at an output point):

* ``flange_contact`` — |y| reaches the flange clearance (32 mm by default, the two-point contact
  of the Table 1 wheel/rail pair, Fig. 7). The model holds in single-point tread contact only,
  so the run stops there and never integrates past it;
* ``creep_singularity`` — a wheel's speed v ± bψ̇, the denominator of its creepages (Eq. 4),
  falls below ``speed_margin``·v (10 % by default): the yaw rate is so large that the linear
  creep model has lost its meaning (only for models with per-wheel creep);
* ``non_finite`` — the state stopped being finite; ``solver_failure`` — the integrator gave up.

Otherwise the status is ``completed``.

Examples
--------
>>> from irw_symbolic.parameters import resolve
>>> from irw_symbolic.simulate import simulate
>>> run = simulate("g2_irw", resolve(condition="V5-S1-C1"), t_end=10.0)
>>> run.status, round(run.t_end, 2)
('flange_contact', 2.65)
"""

from __future__ import annotations

import csv
import math
import threading
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from .files import write_atomically
from .loader import GeneratedModel, load_model

STATUSES = ("completed", "flange_contact", "creep_singularity", "non_finite", "solver_failure")
BACKENDS = ("scipy", "casadi")
FLANGE_CLEARANCE = 0.032  # m, Fig. 7
SPEED_MARGIN = 0.1
DEFAULT_Y0 = 0.005  # m, the paper's initial step input
RTOL = 1e-8
ATOL = 1e-10


@dataclass(frozen=True)
class Event:
    """A terminal event: its kind (a status), its time and the state there."""

    kind: str
    t: float
    state: dict[str, float]


@dataclass
class Trajectory:
    """A simulated run: times, states by name, Δω, the stop reason and the events.

    ``x`` has one row per state (order :attr:`states`) and one column per time of :attr:`t`;
    when the run stopped at an event, the last column is the state at the event.
    """

    model: str
    backend: str
    states: tuple[str, ...]
    t: np.ndarray
    x: np.ndarray
    parameters: dict[str, float]
    status: str
    message: str = ""
    events: list[Event] = field(default_factory=list)
    stats: dict[str, float] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "delta_omega":
            return self.delta_omega
        try:
            return self.x[self.states.index(name)]
        except ValueError:
            raise KeyError(f"no state {name!r} in {self.states} (or 'delta_omega')") from None

    @property
    def delta_omega(self) -> np.ndarray:
        """Δω = ω_L − ω_R (G2 models) or 2θ̇ (classical model), rad/s."""
        if "theta_dot" in self.states:
            return 2 * self["theta_dot"]
        return self["omega_L"] - self["omega_R"]

    @property
    def t_end(self) -> float:
        """Time the run ended: t_end as asked, or the time of the stopping event."""
        return float(self.t[-1])

    @property
    def final(self) -> dict[str, float]:
        """The last state by name."""
        return {name: float(self.x[i, -1]) for i, name in enumerate(self.states)}

    def to_csv(self, path: str | Path) -> None:
        """Write t, the states and Δω as CSV (complete or not at all)."""

        def write(tmp: Path) -> None:
            with tmp.open("w", newline="") as fh:
                writer = csv.writer(fh)
                writer.writerow(["t", *self.states, "delta_omega"])
                dw = self.delta_omega
                for k in range(len(self.t)):
                    writer.writerow([repr(float(v)) for v in (self.t[k], *self.x[:, k], dw[k])])

        write_atomically(path, write)


def initial_state(model: GeneratedModel, parameters: Mapping[str, float], y0=DEFAULT_Y0, **given):
    """Centred rolling displaced laterally by ``y0``: ω_L = ω_R = v/r_0 (θ̇ = 0).

    ``given`` sets other states by name.
    """
    omega = parameters["v"] / parameters["r_0"]
    values = {
        "y": y0,
        "y_dot": 0.0,
        "psi": 0.0,
        "psi_dot": 0.0,
        "omega_L": omega,
        "omega_R": omega,
        "theta_dot": 0.0,
    }
    for key, value in given.items():
        if key not in model.states:
            raise ValueError(f"model {model.name} has no state {key!r}: {model.states}")
        values[key] = float(value)
    return np.array([values[s] for s in model.states])


class _Limits:
    """The terminal event functions g(x) (a sign change from + to − stops the run)."""

    def __init__(self, model, parameters, clearance, speed_margin, lead=0.0):
        self.iy = model.state_index("y")
        self.ipsi = model.state_index("psi")
        self.ipd = model.state_index("psi_dot")
        self.clearance = clearance
        v, b = parameters["v"], parameters["b"]
        if lead:
            flange = lambda x: clearance - np.abs(x[self.iy]) - lead * np.abs(x[self.ipsi])  # noqa: E731
        else:
            flange = lambda x: clearance - np.abs(x[self.iy])  # noqa: E731
        kinds = [("flange_contact", flange)]
        self.lead, self.margin = lead, speed_margin
        self.creep = model.creep_at_wheel_speed
        self.key = (clearance, lead, speed_margin, self.creep)
        if model.creep_at_wheel_speed:
            floor = speed_margin * v
            kinds += [
                ("creep_singularity", lambda x: v + b * x[self.ipd] - floor),
                ("creep_singularity", lambda x: v - b * x[self.ipd] - floor),
            ]
        self.kinds = kinds

    def values(self, x):
        """The margins g(x), one row per limit (x may be one state or a block of columns)."""
        return np.array([g(x) for _, g in self.kinds])

    def inside_symbolic(self, x, p, model):
        """A CasADi condition: x is short of the freezing region beyond the limits.

        The wheel speeds v ± bψ̇ are read from the parameter vector ``p`` (their symbols), so one
        integrator serves every parameter set.
        """
        import casadi as ca

        y, psi, psi_dot = x[self.iy], x[self.ipsi], x[self.ipd]
        inside = ca.fabs(y) + self.lead * ca.fabs(psi) < 1.1 * self.clearance
        if self.creep:
            v, b = p[model.parameters.index("v")], p[model.parameters.index("b")]
            floor = 0.5 * self.margin * v
            inside = ca.logic_and(
                inside, ca.logic_and(v + b * psi_dot > floor, v - b * psi_dot > floor)
            )
        return inside


def _output_grid(t_end: float, output_step: float | None) -> np.ndarray:
    if output_step is None:
        output_step = min(0.005, t_end / 2000) if t_end <= 100 else min(0.05, t_end / 10000)
    n = max(2, math.ceil(t_end / output_step - 1e-9) + 1)
    return np.linspace(0.0, t_end, n)


def simulate(
    model: str | GeneratedModel,
    parameters: Mapping[str, float],
    x0: Sequence[float] | Mapping[str, float] | None = None,
    t_end: float = 10.0,
    backend: str = "casadi",
    *,
    y0: float = DEFAULT_Y0,
    flange_clearance: float = FLANGE_CLEARANCE,
    flange_lead: float = 0.0,
    speed_margin: float = SPEED_MARGIN,
    rtol: float = RTOL,
    atol: float = ATOL,
    output_step: float | None = None,
) -> Trajectory:
    """Integrate ``model`` from ``x0`` over [0, ``t_end``] with the validity limits.

    Parameters
    ----------
    model : str or GeneratedModel
        A model name (loaded with :func:`irw_symbolic.loader.load_model`) or a loaded model.
    parameters : mapping
        Parameter values by name (at least the model's :attr:`parameters`).
    x0 : sequence or mapping, optional
        Initial state in the model's order, or by name (missing names from the default); by
        default centred rolling with y = ``y0`` (the paper's 5 mm step).
    t_end : float
        End time, s.
    backend : {'scipy', 'casadi'}
        CasADi CVODES (the default, fastest) or SciPy Radau with the generated analytic
        Jacobian.
    flange_clearance : float
        |y| at which flange contact begins, m.
    flange_lead : float
        Longitudinal distance (m) ahead of the axle at which the leading flange would touch
        the rail. With a positive lead, flange contact begins at |y| + lead·|ψ| = clearance:
        a yawed wheelset reaches the rail earlier. 0 by default (the paper's |y| criterion,
        Fig. 7).
    speed_margin : float
        Fraction of v below which a wheel speed v ± bψ̇ stops the run.
    rtol, atol : float
        Integrator tolerances.
    output_step : float, optional
        Spacing of the output times; by default 2000 intervals up to 10 s, 5 ms, 10000 beyond.
    """
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}: expected one of {', '.join(BACKENDS)}")
    if not t_end > 0:
        raise ValueError(f"t_end must be positive, got {t_end}")
    if not flange_clearance > 0:
        raise ValueError(f"the flange clearance must be positive, got {flange_clearance}")
    if not flange_lead >= 0:
        raise ValueError(f"the flange lead must not be negative, got {flange_lead}")
    loaded = (
        load_model(model, "casadi" if backend == "casadi" else "python")
        if isinstance(model, str)
        else model
    )
    if backend == "casadi" and loaded.function is None:
        loaded = load_model(loaded.name, "casadi")
    p = loaded.parameter_vector(parameters)
    if isinstance(x0, Mapping):
        given = dict(x0)
        start = initial_state(loaded, parameters, given.pop("y", y0), **given)
    elif x0 is None:
        start = initial_state(loaded, parameters, y0)
    else:
        start = np.asarray(x0, dtype=float)
        if start.shape != (len(loaded.states),):
            raise ValueError(
                f"x0 must have {len(loaded.states)} entries {loaded.states}, got {start.shape}"
            )
    limits = _Limits(loaded, parameters, flange_clearance, speed_margin, flange_lead)
    if np.any(limits.values(start) <= 0):
        raise ValueError(
            f"the initial state is outside the model's validity: |y| < {flange_clearance} m "
            "and wheel speeds v ± bψ̇ above the margin are required"
        )
    grid = _output_grid(t_end, output_step)
    run = _scipy if backend == "scipy" else _casadi
    t, x, status, message, stats = run(loaded, p, start, grid, limits, rtol, atol)
    events = []
    if status in ("flange_contact", "creep_singularity"):
        events.append(
            Event(
                status,
                float(t[-1]),
                {s: float(v) for s, v in zip(loaded.states, x[:, -1], strict=True)},
            )
        )
    return Trajectory(
        model=loaded.name,
        backend=backend,
        states=loaded.states,
        t=t,
        x=x,
        parameters={k: float(parameters[k]) for k in loaded.parameters},
        status=status,
        message=message,
        events=events,
        stats=stats,
    )


def _scipy(model, p, start, grid, limits, rtol, atol):
    def rhs(_t, x):
        return model.rhs(x, p)

    def jac(_t, x):
        return model.jacobian(x, p)

    def make_event(g):
        def event(_t, x):
            return g(x)

        event.terminal = True
        event.direction = -1
        return event

    events = [make_event(g) for _, g in limits.kinds]
    sol = solve_ivp(
        rhs,
        (0.0, grid[-1]),
        start,
        method="Radau",
        jac=jac,
        t_eval=grid,
        events=events,
        rtol=rtol,
        atol=atol,
    )
    t, x = sol.t, sol.y
    stats = {"nfev": int(sol.nfev), "njev": int(sol.njev), "nlu": int(sol.nlu)}
    if sol.status == 1:
        k = next(i for i, te in enumerate(sol.t_events) if len(te))
        t_event, x_event = float(sol.t_events[k][0]), sol.y_events[k][0]
        keep = t < t_event
        t, x = np.append(t[keep], t_event), np.column_stack([x[:, keep], x_event])
        return t, x, limits.kinds[k][0], "", stats
    if sol.status == -1:
        finite = np.all(np.isfinite(x)) if x.size else True
        return t, x, ("solver_failure" if finite else "non_finite"), sol.message, stats
    if not np.all(np.isfinite(x)):
        return t, x, "non_finite", "the state stopped being finite", stats
    return t, x, "completed", "", stats


class _CasadiIntegrators:
    """CVODES over the whole output grid, over a chunk of it, and over a scaled sub-interval.

    Beyond the validity limits the dynamics are frozen (ẋ = 0) a little past each limit — past
    the flange clearance by 10 %, or below half the wheel-speed margin. Nothing integrated
    there is kept (the run stops at the limit, located with the true dynamics before it), but
    it keeps CVODES from grinding into the creep singularity after a flange contact.
    """

    def __init__(self, model, n_p, dt, steps, rtol, atol, total_steps, limits):
        import casadi as ca

        n = len(model.states)
        x = ca.SX.sym("x", n)
        p = ca.SX.sym("p", n_p)
        opts = {
            "abstol": atol,
            "reltol": rtol,
            "max_num_steps": 20000,
            "disable_internal_warnings": True,
            "show_eval_warnings": False,
        }
        ode = ca.if_else(limits.inside_symbolic(x, p, model), model.function(x, p), 0)
        dae = {"x": x, "p": p, "ode": ode}
        grid = dt * np.arange(1, total_steps + 1)
        self.whole = ca.integrator("whole", "cvodes", dae, 0.0, grid, opts)
        self.chunk = ca.integrator("chunk", "cvodes", dae, 0.0, grid[:steps], opts)
        tau = ca.SX.sym("tau")
        scaled = {"x": x, "p": ca.vertcat(p, tau), "ode": tau * ode}
        self.partial = ca.integrator("partial", "cvodes", scaled, 0.0, 1.0, opts)

    def across(self, x, p):
        """The whole output grid in one CVODES call (one start-up of the multistep method)."""
        return np.asarray(self.whole(x0=x, p=p)["xf"])

    def advance(self, x, p):
        return np.asarray(self.chunk(x0=x, p=p)["xf"])

    def within(self, x, p, duration):
        return np.asarray(self.partial(x0=x, p=np.append(p, duration))["xf"]).ravel()

    def within_or_none(self, x, p, duration):
        """The state after ``duration``, or None where CVODES fails (beyond a singularity)."""
        try:
            return self.within(x, p, duration)
        except RuntimeError:
            return None


_CACHE = threading.local()


def _integrators(model, n_p, dt, steps, rtol, atol, total_steps, limits) -> _CasadiIntegrators:
    """CVODES integrators, built once per thread, model, output step, chunk and tolerances.

    Per thread: a CasADi Function must not be evaluated from two threads at once.
    """
    cache = _CACHE.__dict__.setdefault("integrators", {})
    key = (
        model.name,
        model.equations_sha256,
        n_p,
        float(dt),
        steps,
        rtol,
        atol,
        total_steps,
        limits.key,
    )
    if key not in cache:
        cache[key] = _CasadiIntegrators(model, n_p, dt, steps, rtol, atol, total_steps, limits)
    return cache[key]


def _casadi(model, p, start, grid, limits, rtol, atol, steps_per_chunk=100):
    """CVODES over the output grid, stopping at the first validity limit.

    First the whole grid in one call — a multistep method restarted at every chunk spends most
    of its steps starting up again. The states past the first output step outside the validity
    region are discarded, and the limit is located from the last valid output step. Where
    CVODES cannot integrate the whole grid (a singularity beyond a limit), the run is retaken
    chunk by chunk.
    """
    dt = grid[1] - grid[0]
    n_steps = len(grid) - 1
    integrators = _integrators(model, len(p), dt, steps_per_chunk, rtol, atol, n_steps, limits)
    try:
        block = integrators.across(start, p)
    except RuntimeError:
        return _casadi_chunks(integrators, p, start, grid, limits, steps_per_chunk)
    return _settle(
        integrators, p, limits, list(grid[:1]), [start[:, None]], block, grid, 0, n_steps, dt
    )


def _settle(integrators, p, limits, times, blocks, block, grid, k, steps, dt):
    """Append the valid part of ``block`` (output steps k+1...); locate a crossed limit.

    Returns the finished run when the block left the validity region or ended early, None
    when the whole block was valid and complete.
    """
    finite = np.all(np.isfinite(block), axis=0)
    inside = finite & np.all(limits.values(block) > 0, axis=0)
    first_bad = int(np.argmin(inside)) if not inside.all() else block.shape[1]
    if first_bad:
        blocks.append(block[:, :first_bad])
        times.extend(grid[k + 1 : k + 1 + first_bad])
    x = np.hstack(blocks)
    if first_bad == block.shape[1] == steps:
        return None if k + steps < len(grid) - 1 else _finish(times, [x], "completed", "")
    if first_bad < block.shape[1] and not finite[first_bad]:
        return _finish(times, [x], "non_finite", "the state stopped being finite")
    failed = first_bad == block.shape[1]  # CVODES stopped before the end of the block
    return _locate(integrators, p, limits, times, [x], dt, failed=failed)


def _casadi_chunks(integrators, p, start, grid, limits, steps_per_chunk):
    dt = grid[1] - grid[0]
    times, blocks = list(grid[:1]), [start[:, None]]
    k, x = 0, start
    while True:
        steps = min(steps_per_chunk, len(grid) - 1 - k)
        try:
            block = integrators.advance(x, p)[:, :steps]
        except RuntimeError:
            block = _step_by_step(integrators, x, p, dt, steps)
        done = _settle(integrators, p, limits, times, blocks, block, grid, k, steps, dt)
        if done is not None:
            return done
        x = block[:, -1]
        k += steps


def _step_by_step(integrators, x, p, dt, steps) -> np.ndarray:
    """A chunk CVODES could not integrate in one go, retaken one output step at a time.

    Returns the steps it could integrate (possibly fewer than asked: the run then ends there).
    """
    out = []
    for _ in range(steps):
        x = integrators.within_or_none(x, p, dt)
        if x is None:
            break
        out.append(x)
        if not np.all(np.isfinite(x)):
            break
    return np.column_stack(out) if out else np.empty((len(x) if x is not None else 0, 0))


def _locate(integrators, p, limits, times, columns, dt, failed=False):
    """Find the first limit crossed within the next output step, to the integrator's accuracy.

    ``columns`` holds the trajectory so far as one (n, len(times)) array. Where CVODES cannot
    integrate the whole step (``failed``), a duration it cannot reach counts as beyond every
    limit; if no limit is reached before that, the run is a ``solver_failure``.
    """
    x = columns[-1]
    x_a = x[:, -1]

    def margins(duration):
        state = integrators.within_or_none(x_a, p, duration)
        return np.full(len(limits.kinds), -1.0) if state is None else limits.values(state)

    end = margins(dt)
    hits = []
    for i in np.flatnonzero(end <= 0):
        tau = brentq(lambda d, i=i: margins(d)[i], 0.0, dt, xtol=1e-9, rtol=1e-12)
        hits.append((tau, i))
    if not hits:
        return _finish(times, [x], "solver_failure", "CVODES could not continue")
    tau, i = min(hits)
    x_event = integrators.within_or_none(x_a, p, tau)
    scale = max(1e-12, abs(limits.values(x_a)[i]))
    reached = x_event is not None and limits.values(x_event)[i] <= 1e-6 * scale
    if failed and not reached:
        # what stopped the search was CVODES failing, not a limit being reached
        return _finish(times, [x], "solver_failure", "CVODES could not continue")
    if x_event is None:
        return _finish(times, [x], "solver_failure", "CVODES could not continue")
    return _finish(
        [*times, times[-1] + tau], [np.column_stack([x, x_event])], limits.kinds[i][0], ""
    )


def _finish(times, columns, status, message):
    x = columns[0] if len(columns) == 1 and np.ndim(columns[0]) == 2 else np.column_stack(columns)
    return np.asarray(times), x, status, message, {}
