"""Benchmarks (``make bench``): the cost of the generated code and of generating it.

Not part of the test suite: these machines are shared and noisy, so figures are medians of
repeated runs in one process, reported rather than asserted. Writes a JSON file (default
``out/bench.json``) and prints a table.

Measured:

* ``make generate`` — the generator run in a fresh interpreter into a temporary folder;
* one ``rhs`` call of ``g2_irw`` for each backend: plain Python on one point (floats) and on a
  batch of 1000 points, CasADi on one point and on a batch of 1000, and the CasADi-generated C
  compiled with the system's C compiler and loaded through ``casadi.external``.
"""

from __future__ import annotations

import argparse
import json
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import timeit
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from .loader import generated_directory, load_model
from .parameters import TABLE_1

MODEL = "g2_irw"


def _per_call(fn, repeat: int = 7, min_time: float = 0.2) -> float:
    """Median seconds per call over ``repeat`` runs of an auto-sized loop."""
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    number = max(1, int(number * min_time / 0.2))
    return statistics.median(t / number for t in timer.repeat(repeat=repeat, number=number))


def time_generate(repeat: int = 3) -> float:
    """Median wall time of the generator in a fresh interpreter (imports included)."""
    times = []
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            started = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "irw_symbolic.generate", str(Path(tmp) / "g")],
                check=True,
                capture_output=True,
            )
            times.append(time.perf_counter() - started)
    return statistics.median(times)


def time_rhs(batch: int = 1000) -> dict[str, float]:
    """Seconds per ``rhs`` call of the generated G2-IRW, per backend."""
    py = load_model(MODEL, "python")
    cas = load_model(MODEL, "casadi")
    params = dict(TABLE_1, v=45.0, K_psi=5e4, C_psi=500.0)
    p = py.parameter_vector(params)
    w = params["v"] / params["r_0"]
    x = np.array([0.005, 0.01, 0.001, 0.002, w * 1.001, w * 0.999])
    rng = np.random.default_rng(0)
    X = x[:, None] * rng.uniform(0.9, 1.1, size=(6, batch))
    x_list = x.tolist()
    f = cas.function
    results = {
        "python_float": _per_call(lambda: py.rhs(x_list, p)),
        f"python_batch_{batch}": _per_call(lambda: py.rhs(X, p)),
        "casadi_point": _per_call(lambda: f(x, p)),
        f"casadi_batch_{batch}": _per_call(lambda: f(X, p)),
    }
    compiler = shutil.which("gcc") or shutil.which("cc")
    if compiler:
        import casadi as ca

        with tempfile.TemporaryDirectory() as tmp:
            library = Path(tmp) / f"{MODEL}.so"
            source = generated_directory() / f"{MODEL}.c"
            subprocess.run(
                [compiler, "-O2", "-shared", "-fPIC", str(source), "-o", str(library)], check=True
            )
            compiled = ca.external(MODEL, str(library))
            results["casadi_compiled_c_point"] = _per_call(lambda: compiled(x, p))
            results[f"casadi_compiled_c_batch_{batch}"] = _per_call(lambda: compiled(X, p))
    return results


def run(out: Path) -> dict:
    report = {
        "date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": f"{platform.machine()}, {platform.processor() or 'cpu'}, "
        f"Python {platform.python_version()}",
        "make_generate_s": time_generate(),
        "rhs_call_s": time_rhs(),
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(report, indent=2) + "\n")
    tmp.replace(out)
    return report


def format_report(report: dict) -> str:
    lines = [f"irw-symbolic benchmarks, {report['date']} ({report['machine']})", ""]
    lines.append(f"{'make generate (all models)':<36} {report['make_generate_s']:9.2f} s")
    lines.append("")
    lines.append(f"{'one rhs call of g2_irw':<36} {'median':>12}")
    for key, seconds in report["rhs_call_s"].items():
        lines.append(f"  {key:<34} {seconds * 1e6:9.2f} µs")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m irw_symbolic.benchmark")
    parser.add_argument("--out", type=Path, default=Path("out/bench.json"))
    args = parser.parse_args(argv)
    report = run(args.out)
    print(format_report(report))
    print(f"\nwritten to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
