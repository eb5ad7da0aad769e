"""Sweeps over conditions: every V × S × C of Tables 2–4 by default, in parallel, resumable.

Run-time module (no SymPy). Each condition is one :func:`irw_symbolic.runtime.simulate.simulate` run
(10 s from the paper's 5 mm step, with the validity limits) and its classified motion; one CSV
row is written and flushed as each condition finishes, so an interrupted sweep keeps what it
has done and ``resume=True`` skips the conditions already in the file.

Conditions run on any :class:`concurrent.futures.Executor` — by default a process pool (see
``make bench`` for the measured choice), or a ``dask.distributed``/Ray executor to spread a
large sweep over a cluster. A condition is a small picklable :class:`Condition`; the work
function :func:`run_condition` loads the generated model once per process.
"""

from __future__ import annotations

import csv
import json
import os
import signal
import sys
import threading
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from pathlib import Path

from irw_symbolic.runtime import roles
from irw_symbolic.runtime.derailment import NADAL_DURATION
from irw_symbolic.runtime.errors import InputError
from irw_symbolic.runtime.parameters import (
    SPEEDS,
    YAW_DAMPINGS,
    YAW_STIFFNESSES,
    condition_name,
    condition_values,
    resolve,
)
from irw_symbolic.runtime.simulate import ATOL, RTOL

COMMON_COLUMNS = (
    "condition",
    "v",
    "K_psi",
    "C_psi",
    "model",
    "backend",
    "status",
    "motion",
    "t_end",
    "contact_time",
    "flange_contacts",
    "max_y_over_q",
    "max_abs_y",
    "delta_omega_final",
    "seconds",
)


@dataclass(frozen=True)
class Condition:
    """One sweep point: a label and the speed and yaw suspension (SI)."""

    label: str
    v: float
    K_psi: float
    C_psi: float


def table_conditions(v_idx=range(1, 11), s_idx=range(1, 11), c_idx=range(1, 11)) -> list[Condition]:
    """The conditions of Tables 2–4 (all 1000 by default), V slowest-varying."""
    return [
        Condition(
            condition_name(i, j, k), SPEEDS[i - 1], YAW_STIFFNESSES[j - 1], YAW_DAMPINGS[k - 1]
        )
        for i in v_idx
        for j in s_idx
        for k in c_idx
    ]


def named_conditions(names: Iterable[str]) -> list[Condition]:
    """Conditions by name (``V10-S6-C6``); each must give V, S and C."""
    out = []
    for name in names:
        values = condition_values(name.strip())
        if set(values) != {"v", "K_psi", "C_psi"}:
            raise SweepInputError(f"condition {name!r} must name V, S and C (e.g. V10-S6-C6)")
        out.append(Condition(name.strip().upper(), values["v"], values["K_psi"], values["C_psi"]))
    return out


def value_conditions(
    speeds: Sequence[float], stiffnesses: Sequence[float], dampings: Sequence[float]
) -> list[Condition]:
    """A grid of given values (m/s, N·m/rad, N·m·s/rad)."""
    return [
        Condition(f"v={v:g},K={k:g},C={c:g}", float(v), float(k), float(c))
        for v in speeds
        for k in stiffnesses
        for c in dampings
    ]


_LOCAL = threading.local()


@dataclass(frozen=True)
class Settings:
    """Everything besides the condition that decides a sweep row; recorded in the file."""

    model: str
    backend: str = "casadi"
    t_end: float = 10.0
    y0: float = 0.005
    base: str | dict = "table1"
    flange_lead: float = 0.0
    rtol: float = RTOL
    atol: float = ATOL
    generated_dir: str | None = None
    track: dict | None = None
    """The profile pair and track (:class:`~irw_symbolic.geometry.tabulated.TrackGeometry` as a
    mapping) to run the model on; None for the model as it is."""
    creep: str = "linear"
    """The creep law (``linear``, the paper's, ``shen-hedrick-elkins`` or ``polach``)."""
    nadal_duration: float = NADAL_DURATION
    """s that Y/Q must stay above Nadal's limit for a flange climb (real profiles)."""
    layout: dict | None = None
    """The curve and irregularities (:class:`~irw_symbolic.runtime.track.inputs.TrackLayout` as
    a mapping) the model runs on, through its track counterpart; None for the straight track."""

    def record(self) -> dict:
        """The settings as written into the file (the folder of the generated code excepted)."""
        out = asdict(self)
        out.pop("generated_dir")
        return out


def run_condition(task: tuple) -> dict:
    """Simulate and classify one condition; returns its CSV row (a dict)."""
    from irw_symbolic.geometry.tabulated import TrackGeometry
    from irw_symbolic.runtime.classify import classify
    from irw_symbolic.runtime.on_profiles import model_on_profiles
    from irw_symbolic.runtime.simulate import simulate

    condition, settings = task
    # one model per thread: CasADi Functions are not to be shared between threads
    loaded = _LOCAL.__dict__.setdefault("models", {})
    track = None if settings.track is None else TrackGeometry(**settings.track)
    key = (settings.model, settings.backend, settings.generated_dir, track, settings.creep)
    if key not in loaded:
        kind = "casadi" if settings.backend == "casadi" else "python"
        loaded[key] = model_on_profiles(
            settings.model, track, kind, settings.generated_dir, settings.creep
        )
    model = loaded[key]
    inputs, output_step = None, None
    if settings.layout is not None:
        from irw_symbolic.runtime.track.inputs import TrackLayout, model_on_track, output_step_for

        layout = TrackLayout(**settings.layout)
        model = loaded.setdefault((key, "track"), model_on_track(model))
        inputs = layout.track_input(condition.v, settings.t_end).inputs_of(model, condition.v)
        output_step = output_step_for(layout, condition.v, settings.t_end)
    varied = (roles.FORWARD_SPEED, roles.YAW_STIFFNESS, roles.YAW_DAMPING)
    names = [roles.require_parameter(model, r) for r in varied]
    values = (condition.v, condition.K_psi, condition.C_psi)
    params = resolve(settings.base, overrides=dict(zip(names, values, strict=True)))
    started = time.perf_counter()
    run = simulate(
        model,
        params,
        x0={model.states[roles.require_state(model, roles.LATERAL_DISPLACEMENT)]: settings.y0},
        t_end=settings.t_end,
        backend=settings.backend,
        flange_lead=settings.flange_lead,
        nadal_duration=settings.nadal_duration,
        rtol=settings.rtol,
        atol=settings.atol,
        inputs=inputs,
        output_step=output_step,
    )
    motion = classify(run).motion
    seconds = time.perf_counter() - started
    dw = run.delta_omega
    row = {
        "condition": condition.label,
        "v": condition.v,
        "K_psi": condition.K_psi,
        "C_psi": condition.C_psi,
        "model": model.name,
        "backend": settings.backend,
        "status": run.status,
        "motion": motion,
        "t_end": run.t_end,
        "contact_time": _contact_time(run),
        "flange_contacts": len(run.flange_contacts),
        "max_y_over_q": _max_y_over_q(run),
        "max_abs_y": float(abs(run.lateral).max()),
        "delta_omega_final": "" if dw is None else float(dw[-1]),
        "seconds": seconds,
    }
    row.update({f"final_{k}": v for k, v in run.final.items()})
    if settings.layout is not None:
        from irw_symbolic.runtime.track.response import response_statistics

        for name, stats in response_statistics(run, model).items():
            row.update({f"{name}_{k}": v for k, v in stats.items()})
    return row


def _max_y_over_q(run) -> float | str:
    """The largest Y/Q of either wheel over the run ('' for a model without the outputs)."""
    return max(run.peak_y_over_q.values(), default="")


def _contact_time(run) -> float | str:
    """When flange contact began: the stop on the cone, the first contact on real profiles."""
    if run.flange_contacts:
        return run.flange_contacts[0]["t_start"]
    return run.t_end if run.status == "flange_contact" else ""


SETTINGS_PREFIX = "# irw sweep settings: "


class SweepFileError(InputError):
    """A sweep file that cannot be resumed: other settings, or not a sweep file."""


def read_settings(path: Path) -> dict | None:
    """The settings recorded in the first line of a sweep file (None for an empty file)."""
    with path.open(newline="") as fh:
        first = fh.readline()
    if not first:
        return None
    if not first.startswith(SETTINGS_PREFIX):
        raise SweepFileError(f"{path} records no sweep settings: it was not written by irw sweep")
    try:
        return json.loads(first[len(SETTINGS_PREFIX) :])
    except json.JSONDecodeError:
        raise SweepFileError(f"{path}: its settings line is not valid JSON") from None


def finished_conditions(path: Path, settings: Settings | str) -> set[str]:
    """Labels already in a sweep file written with ``settings`` (complete rows only).

    ``settings`` may be a model name, for the default settings of :func:`sweep`.

    A file written with other settings (model, backend, duration, initial offset, flange
    lead, tolerances, parameter set) is refused: its rows would not be comparable.
    """
    if isinstance(settings, str):
        settings = Settings(settings)
    path = Path(path)
    if not path.is_file():
        return set()
    recorded = read_settings(path)
    if recorded is None:
        return set()
    wanted = settings.record()
    differ = sorted(k for k in wanted.keys() | recorded.keys() if wanted.get(k) != recorded.get(k))
    if differ:
        details = ", ".join(f"{k} {recorded.get(k)!r} (now {wanted.get(k)!r})" for k in differ)
        raise SweepFileError(
            f"{path} was written with other settings: {details}; use another --out"
        )
    return {row["condition"] for row in _rows(path) if row.get("seconds") not in (None, "")}


class _Progress:
    """A progress bar on stderr (a line per 10 % when stderr is not a terminal)."""

    def __init__(self, total: int, stream=None):
        self.total, self.done, self.started = total, 0, time.perf_counter()
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.last_decile = -1

    def step(self, label: str = "") -> None:
        self.done += 1
        elapsed = time.perf_counter() - self.started
        eta = elapsed / self.done * (self.total - self.done)
        bar = "#" * int(30 * self.done / max(1, self.total))
        line = f"[{bar:<30}] {self.done}/{self.total}  {elapsed:6.1f} s  ETA {eta:5.1f} s  {label}"
        decile = 10 * self.done // max(1, self.total)
        if self.tty:
            self.stream.write("\r" + line[:110].ljust(110))
            if self.done == self.total:
                self.stream.write("\n")
        elif decile != self.last_decile or self.done == self.total:
            self.stream.write(line + "\n")
        self.last_decile = decile
        self.stream.flush()


def sweep(
    conditions: Sequence[Condition],
    model: str,
    *,
    t_end: float = 10.0,
    y0: float = 0.005,
    backend: str = "casadi",
    base: str | dict = "table1",
    out: str | Path | None = None,
    resume: bool = False,
    executor: Executor | None = None,
    workers: int | None = None,
    progress: bool = True,
    flange_lead: float = 0.0,
    rtol: float = RTOL,
    atol: float = ATOL,
    generated_dir: str | None = None,
    track=None,
    creep: str = "linear",
    nadal_duration: float = NADAL_DURATION,
    layout=None,
) -> list[dict]:
    """Run ``conditions``; write rows to ``out`` as they finish; return the rows of this run.

    With ``resume``, conditions already in ``out`` are skipped (their rows stay in the file);
    the file must have been written with the same settings. ``executor`` may be any
    ``concurrent.futures.Executor`` — a ``dask.distributed`` client's ``get_executor()`` among
    them; by default a process pool of ``workers`` processes (``os.cpu_count()``), or the
    calling process when ``workers == 1``. ``track`` (a :class:`~irw_symbolic.geometry.
    tabulated.TrackGeometry`) runs the model on that profile pair (its profile counterpart);
    ``layout`` (a :class:`~irw_symbolic.runtime.track.inputs.TrackLayout`) in that curve and on
    those irregularities (its track counterpart; the rows then add the response statistics).
    """
    if not t_end > 0:
        raise SweepInputError(f"t_end must be positive, got {t_end}")
    settings = Settings(model, backend, float(t_end), float(y0), base, float(flange_lead),
                        rtol, atol, generated_dir,
                        None if track is None else track.describe(), creep,
                        float(nadal_duration),
                        None if layout is None else layout.record())  # fmt: skip
    path = Path(out) if out is not None else None
    skip = finished_conditions(path, settings) if (path and resume) else set()
    if path and path.exists() and not resume:
        path.unlink()
    todo = [c for c in conditions if c.label not in skip]
    tasks = [(c, settings) for c in todo]
    bar = _Progress(len(tasks)) if progress else None
    rows: list[dict] = []
    writer_state: dict = {"settings": settings.record()}

    def record(row: dict) -> None:
        rows.append(row)
        if path is not None:
            _append(path, row, writer_state)
        if bar:
            bar.step(f"{row['condition']}: {row['motion']}")

    workers = workers or os.cpu_count() or 1
    with _interruptible() as interrupted:
        if executor is None and workers == 1:
            for task in tasks:
                record(run_condition(task))
                if interrupted.is_set():
                    raise KeyboardInterrupt
            return rows
        own = executor is None
        pool = executor or ProcessPoolExecutor(max_workers=workers)
        try:
            futures: list[Future] = [pool.submit(run_condition, task) for task in tasks]
            for future in as_completed(futures):
                record(future.result())
                if interrupted.is_set():
                    raise KeyboardInterrupt
        finally:
            if own:
                pool.shutdown(wait=True, cancel_futures=True)
    return rows


class SweepInputError(InputError):
    """A sweep request that cannot be met."""


@contextmanager
def _interruptible():
    """Turn Ctrl-C (SIGINT) into a flag checked between conditions.

    CasADi catches a KeyboardInterrupt raised inside its integrators and reports it as a failed
    evaluation, so the interrupt is taken at a condition boundary instead: the rows written so
    far are complete, and ``--resume`` carries on from them.
    """
    flag = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return
    previous = signal.signal(signal.SIGINT, lambda *_: flag.set())
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)


def _append(path: Path, row: dict, state: dict) -> None:
    """Append one row (settings and header first for a new file) and flush it to disk."""
    new = not path.exists() or path.stat().st_size == 0
    if "fields" not in state:
        if new:
            state["fields"] = list(COMMON_COLUMNS) + sorted(
                k for k in row if k not in COMMON_COLUMNS
            )
        else:
            with path.open(newline="") as fh:
                fh.readline()  # the settings
                state["fields"] = next(csv.reader(fh))
    missing = sorted(k for k in row if k not in state["fields"])
    if missing:
        raise SweepFileError(f"{path} has no columns {missing} for this row")
    with path.open("a", newline="") as fh:
        if new:
            fh.write(SETTINGS_PREFIX + json.dumps(state["settings"], sort_keys=True) + "\n")
        writer = csv.DictWriter(fh, fieldnames=state["fields"])
        if new:
            writer.writeheader()
        writer.writerow(row)
        fh.flush()


def _rows(path: Path) -> list[dict]:
    with path.open(newline="") as fh:
        first = fh.readline()
        if not first.startswith(SETTINGS_PREFIX):
            fh.seek(0)
        return list(csv.DictReader(fh))


def read_rows(path: str | Path) -> list[dict]:
    """The rows of a sweep file (numbers as floats where they parse)."""
    out = []
    for row in _rows(Path(path)):
        parsed = {}
        for k, v in row.items():
            try:
                parsed[k] = float(v)
            except (TypeError, ValueError):
                parsed[k] = v
        out.append(parsed)
    return out
