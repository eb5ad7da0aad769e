"""Sweeps over conditions: every V × S × C of Tables 2–4 by default, in parallel, resumable.

Run-time module (no SymPy). Each condition is one :func:`irw_symbolic.simulate.simulate` run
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
import os
import signal
import sys
import threading
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from .parameters import (
    SPEEDS,
    YAW_DAMPINGS,
    YAW_STIFFNESSES,
    condition_name,
    condition_values,
    resolve,
)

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
            raise ValueError(f"condition {name!r} must name V, S and C (e.g. V10-S6-C6)")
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


def run_condition(task: tuple) -> dict:
    """Simulate and classify one condition; returns its CSV row (a dict)."""
    from .classify import classify
    from .loader import load_model
    from .simulate import simulate

    condition, model_name, backend, t_end, y0, base, flange_lead = task
    # one model per thread: CasADi Functions are not to be shared between threads
    loaded = _LOCAL.__dict__.setdefault("models", {})
    key = (model_name, backend)
    if key not in loaded:
        loaded[key] = load_model(model_name, "casadi" if backend == "casadi" else "python")
    model = loaded[key]
    params = resolve(
        base, overrides={"v": condition.v, "K_psi": condition.K_psi, "C_psi": condition.C_psi}
    )
    started = time.perf_counter()
    run = simulate(
        model, params, x0={"y": y0}, t_end=t_end, backend=backend, flange_lead=flange_lead
    )
    motion = classify(run).motion
    seconds = time.perf_counter() - started
    row = {
        "condition": condition.label,
        "v": condition.v,
        "K_psi": condition.K_psi,
        "C_psi": condition.C_psi,
        "model": model_name,
        "backend": backend,
        "status": run.status,
        "motion": motion,
        "t_end": run.t_end,
        "contact_time": run.t_end if run.status == "flange_contact" else "",
        "max_abs_y": float(abs(run["y"]).max()),
        "delta_omega_final": float(run.delta_omega[-1]),
        "seconds": seconds,
    }
    row.update({f"final_{k}": v for k, v in run.final.items()})
    return row


def finished_conditions(path: Path, model: str) -> set[str]:
    """Labels already in a sweep file for ``model`` (complete rows only)."""
    if not path.is_file():
        return set()
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        done = set()
        for row in reader:
            if row.get("model") == model and row.get("seconds") not in (None, ""):
                done.add(row["condition"])
        return done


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
    model: str = "g2_irw",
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
) -> list[dict]:
    """Run ``conditions``; write rows to ``out`` as they finish; return the rows of this run.

    With ``resume``, conditions already in ``out`` are skipped (their rows stay in the file).
    ``executor`` may be any ``concurrent.futures.Executor``; by default a process pool of
    ``workers`` processes (``os.cpu_count()``), or the calling process when ``workers == 1``.
    """
    if t_end <= 0:
        raise ValueError(f"t_end must be positive, got {t_end}")
    path = Path(out) if out is not None else None
    skip = finished_conditions(path, model) if (path and resume) else set()
    if path and path.exists() and not resume:
        path.unlink()
    todo = [c for c in conditions if c.label not in skip]
    tasks = [(c, model, backend, t_end, y0, base, flange_lead) for c in todo]
    bar = _Progress(len(tasks)) if progress else None
    rows: list[dict] = []
    writer_state: dict = {}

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
    """Append one row (header first for a new file) and flush it to disk."""
    new = not path.exists() or path.stat().st_size == 0
    if "fields" not in state:
        if new:
            state["fields"] = list(COMMON_COLUMNS) + sorted(
                k for k in row if k.startswith("final_")
            )
        else:
            with path.open(newline="") as fh:
                state["fields"] = next(csv.reader(fh))
    with path.open("a", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=state["fields"], extrasaction="ignore")
        if new:
            writer.writeheader()
        writer.writerow(row)
        fh.flush()


def read_rows(path: str | Path) -> list[dict]:
    """The rows of a sweep file (numbers as floats where they parse)."""
    out = []
    with Path(path).open(newline="") as fh:
        for row in csv.DictReader(fh):
            parsed = {}
            for k, v in row.items():
                try:
                    parsed[k] = float(v)
                except (TypeError, ValueError):
                    parsed[k] = v
            out.append(parsed)
    return out
