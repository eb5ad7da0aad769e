"""Linear stability about centred running: eigenvalues, named modes, critical speeds, maps.

Run-time module (NumPy, the generated Jacobian and ``generated/analysis.py``; no SymPy). The
state matrix is the generated analytic Jacobian at y = ψ = ẏ = ψ̇ = 0, ω_L = ω_R = v/r_0
(θ̇ = 0); batches of parameter sets are evaluated at once.

The eigenvalues are named by the mode they belong to:

* ``creep`` — the n − 3 fast real roots, of order k/(m v): the creep forces damping the lateral
  and wheel-spin motions (near −3·10⁴ s⁻¹ at 1 m/s);
* ``slow`` — the real root nearest zero: the steady convergent process (compare η of Eq. 44);
  it is zero in models without the gravitational restoring force;
* ``oscillatory`` — the remaining complex pair, when the two remaining roots are complex: the
  lateral–yaw oscillation, hunting when its real part is positive;
* ``divergence`` — otherwise, the larger of the two remaining real roots: the derailment
  tendency of Section 2.2 when positive. (Where the slow root is itself positive, as below the
  divergence stiffness at high speed, it is reported as a divergence too.)

The hunting onset speed is the lowest speed of the search range at which the oscillatory pair
crosses into the right half-plane, bracketed on a grid and refined by Brent's method to a
relative tolerance of 1e-6.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .loader import GeneratedModel, load_analysis, load_model

SEARCH_RANGE = (0.5, 100.0)  # m/s
GRID_POINTS = 240
SPEED_RTOL = 1e-6
_COMPLEX = 1e-9  # |Im| below this (relative) counts as real


@dataclass(frozen=True)
class Modes:
    """The eigenvalues of one state matrix, named (see the module docstring)."""

    eigenvalues: np.ndarray
    creep: np.ndarray
    slow: float
    oscillatory: complex | None
    divergence: float | None

    @property
    def hunting_growth_rate(self) -> float | None:
        """Real part of the oscillatory pair (positive: hunting), or None without a pair."""
        return None if self.oscillatory is None else float(self.oscillatory.real)

    @property
    def divergent(self) -> bool:
        """A positive real root: the divergence root, or a positive slow root.

        Positive beyond round-off: more than 1e-10 of the fastest root (a model without the
        gravitational restoring force has an exact zero root that round-off may make ±1e-13).
        """
        floor = 1e-10 * float(np.max(np.abs(self.eigenvalues)))
        return (self.divergence is not None and self.divergence > floor) or self.slow > floor


def _model(model: str | GeneratedModel) -> GeneratedModel:
    return load_model(model) if isinstance(model, str) else model


def centred_state(
    model: GeneratedModel, parameters: Mapping[str, np.ndarray | float]
) -> np.ndarray:
    """The centred-running state (one column per parameter set in a batch)."""
    v = np.asarray(parameters["v"], dtype=float)
    omega = v / np.asarray(parameters["r_0"], dtype=float)
    rows = [omega if s in ("omega_L", "omega_R") else np.zeros_like(omega) for s in model.states]
    return np.array(rows)


def state_matrices(model, parameters: Mapping[str, np.ndarray | float]) -> np.ndarray:
    """A = ∂f/∂x at centred running: shape (n, n), or (N, n, n) for batched parameters."""
    m = _model(model)
    values = [np.asarray(parameters[k], dtype=float) for k in m.parameters]
    shape = np.broadcast_shapes(*(a.shape for a in values))
    p = np.array([np.broadcast_to(a, shape) for a in values])
    x = centred_state(m, {"v": np.broadcast_to(parameters["v"], shape), "r_0": parameters["r_0"]})
    jac = m.jacobian(x, p)
    return jac if jac.ndim == 2 else np.moveaxis(jac, -1, 0)


def name_modes(eigenvalues: np.ndarray) -> Modes:
    """Name the eigenvalues of one state matrix (rules in the module docstring)."""
    ev = np.asarray(eigenvalues, dtype=complex)
    order = np.argsort(-np.abs(ev))
    n_fast = len(ev) - 3
    creep = ev[order[:n_fast]].real
    rest = ev[order[n_fast:]]
    scale = max(1.0, float(np.max(np.abs(rest))))
    is_real = np.abs(rest.imag) <= _COMPLEX * scale
    if is_real.sum() == 1:  # one real (the slow root) and a complex pair
        slow = float(rest[is_real][0].real)
        pair = rest[~is_real]
        oscillatory = complex(pair[np.argmax(pair.imag)])
        return Modes(ev, creep, slow, oscillatory, None)
    reals = np.sort(rest.real)
    k = int(np.argmin(np.abs(reals)))
    slow = float(reals[k])
    others = np.delete(reals, k)
    return Modes(ev, creep, slow, None, float(np.max(others)))


def modes(model, parameters: Mapping[str, float]) -> Modes:
    """The named modes of ``model`` at centred running with ``parameters``."""
    return name_modes(np.linalg.eigvals(state_matrices(model, parameters)))


def modes_batch(model, parameters: Mapping[str, np.ndarray | float]) -> list[Modes]:
    """Named modes for a batch: every value of ``parameters`` may be an array (broadcast)."""
    shape = np.broadcast_shapes(*(np.shape(v) for v in parameters.values()))
    batch = {
        k: np.broadcast_to(np.asarray(v, dtype=float), shape).ravel() for k, v in parameters.items()
    }
    A = state_matrices(model, batch)
    if A.ndim == 2:
        A = A[None]
    return [name_modes(ev) for ev in np.linalg.eigvals(A)]


def _growth(model, parameters, v) -> float:
    rate = modes(model, dict(parameters, v=v)).hunting_growth_rate
    return np.nan if rate is None else rate


def hunting_onset_speed(
    model,
    parameters: Mapping[str, float],
    search_range: Sequence[float] = SEARCH_RANGE,
    rtol: float = SPEED_RTOL,
) -> float | None:
    """Lowest speed in ``search_range`` where the oscillatory pair enters the right half-plane.

    None when the pair stays in the left half-plane (or does not exist) over the whole range.
    """
    m = _model(model)
    v_lo, v_hi = (float(x) for x in search_range)
    if not 0 < v_lo < v_hi:
        raise ValueError(f"the search range must satisfy 0 < v_min < v_max, got {search_range}")
    speeds = np.geomspace(v_lo, v_hi, GRID_POINTS)
    batch = {k: (speeds if k == "v" else float(val)) for k, val in parameters.items()}
    batch.setdefault("v", speeds)
    growth = np.array(
        [
            np.nan if md.hunting_growth_rate is None else md.hunting_growth_rate
            for md in modes_batch(m, batch)
        ]
    )
    unstable = np.flatnonzero(growth > 0)
    if unstable.size == 0:
        return None
    k = int(unstable[0])
    if k == 0:
        return float(speeds[0])
    a, b = float(speeds[k - 1]), float(speeds[k])
    if np.isfinite(growth[k - 1]):
        return float(brentq(lambda v: _growth(m, parameters, v), a, b, xtol=rtol * a, rtol=rtol))
    # the pair is born (from two real roots) already unstable: bisect on "complex and unstable"
    while b - a > rtol * a:
        mid = 0.5 * (a + b)
        a, b = (a, mid) if _growth(m, parameters, mid) > 0 else (mid, b)
    return b


def divergence_speeds(
    model, parameters: Mapping[str, float], search_range: Sequence[float] = SEARCH_RANGE
) -> list[tuple[float, float]]:
    """Speed intervals of ``search_range`` (on the search grid) where a real root is positive."""
    speeds = np.geomspace(*search_range, GRID_POINTS)
    batch = dict(parameters, v=speeds)
    flags = np.array([md.divergent for md in modes_batch(model, batch)])
    intervals, start = [], None
    for v, flag in zip(speeds, flags, strict=True):
        if flag and start is None:
            start = v
        if not flag and start is not None:
            intervals.append((float(start), float(v)))
            start = None
    if start is not None:
        intervals.append((float(start), float(speeds[-1])))
    return intervals


def stability_report(
    model, parameters: Mapping[str, float], search_range: Sequence[float] = SEARCH_RANGE
) -> dict:
    """What ``irw stability`` prints: onset speed, divergence, and the closed-form boundary."""
    m = _model(model)
    report = {
        "model": m.name,
        "K_psi": float(parameters["K_psi"]),
        "C_psi": float(parameters["C_psi"]),
        "search_range": [float(search_range[0]), float(search_range[1])],
        "hunting_onset_speed": hunting_onset_speed(m, parameters, search_range),
        "hunting_from_range_start": False,
        "divergence": [list(iv) for iv in divergence_speeds(m, parameters, search_range)],
    }
    onset = report["hunting_onset_speed"]
    report["hunting_from_range_start"] = onset is not None and onset <= float(search_range[0])
    if m.effects.get("gravitational_restoring"):
        k_star = float(load_analysis().divergence_stiffness(parameters))
        report["divergence_stiffness"] = k_star
        report["divergent_at_every_speed"] = bool(parameters["K_psi"] < k_star)
    else:
        report["divergence_stiffness"] = None
        report["divergent_at_every_speed"] = False
    return report


def stability_map(model, parameters: Mapping[str, float], speeds, stiffnesses, dampings) -> dict:
    """Named modes over a V × K × C grid, vectorised: arrays of shape (len(V), len(K), len(C)).

    ``growth`` is the real part of the oscillatory pair (NaN without one), ``divergent`` marks a
    positive real root, ``slow`` is the slow root.
    """
    V, K, C = np.meshgrid(
        np.asarray(speeds, float),
        np.asarray(stiffnesses, float),
        np.asarray(dampings, float),
        indexing="ij",
    )
    batch = dict(parameters, v=V.ravel(), K_psi=K.ravel(), C_psi=C.ravel())
    named = modes_batch(model, batch)
    shape = V.shape
    growth = np.array(
        [np.nan if md.hunting_growth_rate is None else md.hunting_growth_rate for md in named]
    )
    return {
        "speeds": np.asarray(speeds, float),
        "stiffnesses": np.asarray(stiffnesses, float),
        "dampings": np.asarray(dampings, float),
        "growth": growth.reshape(shape),
        "divergent": np.array([md.divergent for md in named]).reshape(shape),
        "slow": np.array([md.slow for md in named]).reshape(shape),
    }


def root_loci(model, parameters: Mapping[str, float], speeds) -> np.ndarray:
    """Eigenvalues against speed: shape (len(speeds), n), each row sorted by |λ|."""
    A = state_matrices(model, dict(parameters, v=np.asarray(speeds, float)))
    ev = np.linalg.eigvals(A if A.ndim == 3 else A[None])
    return np.take_along_axis(ev, np.argsort(-np.abs(ev), axis=1), axis=1)
