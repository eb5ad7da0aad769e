"""The roller rig of Section 5: the model's predictions against what the paper observed (run time).

The G2-IRW on the rig's rollers (``g2_irw_roller``) with ``--params scaled_rig_roller``
(:mod:`irw_symbolic.runtime.rig`: Hertz–Kalker creep coefficients on the rollers, the yaw
suspension a documented Froude-scaled S6-C6) is run against each observation of Sections 5.1–5.3
and 6.2. Where the two disagree the table says so, and :func:`needed` finds how far one
parameter would have to move for the model to agree — nothing is tuned in the set itself.
``python -m irw_symbolic.reproduction.rig_study [--out FILE.md]`` prints the table.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from irw_symbolic.runtime.classify import classify
from irw_symbolic.runtime.loader import load_model
from irw_symbolic.runtime.parameters import NAMED_SETS, resolve
from irw_symbolic.runtime.rig import TOLERANCE, speed_of_wheel_rpm, tolerance_inputs, wheel_rpm
from irw_symbolic.runtime.simulate import simulate
from irw_symbolic.runtime.stability import stability_report

MODEL = "g2_irw_roller"
NO_SUSPENSION = {"K_psi": 0.0, "C_psi": 0.0}


def rig_parameters(**overrides) -> dict:
    return resolve(file=NAMED_SETS["scaled_rig_roller"], overrides=overrides or None,
                   required=load_model(MODEL, "python").parameters)  # fmt: skip


def onset_rpm(model: str = MODEL, **overrides) -> float | None:
    """The wheels' r/min at which the oscillatory pair crosses into the right half-plane."""
    p = rig_parameters(**overrides)
    report = stability_report(load_model(model, "python"), p, (0.05, 10.0))
    v = report["hunting_onset_speed"]
    return None if v is None else wheel_rpm(v, p["r_0"])


def critical_rpm(v_end: float, **overrides) -> float | None:
    """The nonlinear critical speed in r/min: a hunting cycle started above the linear onset,
    the speed ramped down in 0.05-m/s steps (12 r/min) until it dies
    (:func:`irw_symbolic.runtime.critical_speed.critical_speed_report`)."""
    from irw_symbolic.runtime.critical_speed import critical_speed_report

    p = rig_parameters(**overrides)
    report = critical_speed_report(load_model(MODEL, "casadi"), p, v_end, None, step=0.05)
    v = report["nonlinear_critical_speed"]
    return None if v is None else wheel_rpm(v, p["r_0"])


def run_at(rpm: float, t_end: float = 20.0, **overrides):
    p = rig_parameters(**overrides)
    p["v"] = speed_of_wheel_rpm(rpm, p["r_0"])
    run = simulate(MODEL, p, y0=0.005, t_end=t_end)
    return run, classify(run)


def needed(target_rpm: float, name: str, low: float, high: float, **fixed) -> float | None:
    """The value of parameter ``name`` (the others as in the set, or ``fixed``) at which the
    onset is ``target_rpm``, by bisection on [low, high] (None without a sign change)."""

    def gap(value):
        rpm = onset_rpm(**{**fixed, name: value})
        return (rpm if rpm is not None else 1e9) - target_rpm

    a, b = low, high
    ga, gb = gap(a), gap(b)
    if ga * gb > 0:
        return None
    for _ in range(40):
        m = math.sqrt(a * b) if a > 0 else 0.5 * (a + b)
        gm = gap(m)
        if ga * gm <= 0:
            b, gb = m, gm
        else:
            a, ga = m, gm
    return math.sqrt(a * b)


def rows() -> list[dict]:
    p = rig_parameters()
    out = []
    run, result = run_at(200.0, **NO_SUSPENSION)
    out.append({"observation": "5.1: 200 r/min, no yaw suspension: runs to the flange",
                "model": f"{result.motion} ({run.status} at {run.t_end:.2f} s)",
                "agrees": result.motion == "derailment"})  # fmt: skip
    run, result = run_at(200.0)
    out.append({"observation": "5.1: 200 r/min, with the yaw suspension: converges",
                "model": f"{result.motion} (|y| {abs(run.lateral[0]) * 1e3:.1f} → "
                         f"{abs(run.lateral[-1]) * 1e3:.2f} mm in {run.t_end:.0f} s)",
                "agrees": result.motion != "derailment"})  # fmt: skip
    run, result = run_at(895.0, **NO_SUSPENSION)
    out.append({"observation": "5.2: 895 r/min, no yaw suspension: hunts",
                "model": f"{result.motion} ({run.status} at {run.t_end:.2f} s)",
                "agrees": result.motion == "hunting"})  # fmt: skip
    with_suspension, without = onset_rpm(), onset_rpm(**NO_SUSPENSION)
    on_rails = onset_rpm("g2_irw", **NO_SUSPENSION)
    out.append({"observation": "5.2: with the yaw suspension the critical speed is 800 r/min, "
                               "lower than without",
                "model": f"onset {with_suspension:.0f} r/min with, {without:.0f} r/min without "
                         f"({on_rails:.0f} on rails)",
                "agrees": abs(with_suspension - 800) < 40
                          and with_suspension < without})  # fmt: skip
    ramp_with, ramp_without = critical_rpm(2.0), critical_rpm(0.5, **NO_SUSPENSION)
    within = ramp_with < 800 < with_suspension
    out.append({"observation": "5.2, the same as the nonlinear critical speed (the lowest speed "
                               "a hunting cycle survives, ramping down)",
                "model": f"{ramp_with:.0f} r/min with, {ramp_without:.0f} r/min without: 800 lies "
                         f"in the suspended rig's band {ramp_with:.0f}-{with_suspension:.0f}, "
                         "but it is higher than without",
                "agrees": ("partly: 800 in the band; not lower than without" if within
                           else False)})  # fmt: skip
    slope = 2 * p["lambda"] * speed_of_wheel_rpm(575.0, p["r_0"]) / p["r_0"] ** 2
    out.append(
        {
            "observation": "5.3: steady-state slope 301.1 at 575 r/min (measured 9.4 % off)",
            "model": f"{slope:.1f} (rad/s)/m (Eq. 47)",
            "agrees": abs(slope - 301.1) < 0.2,
        }
    )
    slope620 = 2 * p["lambda"] * speed_of_wheel_rpm(620.0, p["r_0"]) / p["r_0"] ** 2
    ripple = 0.5 * 2 * math.pi / 60 / slope620
    out.append(
        {
            "observation": "6.2: 0.5 r/min of Δω ripple ↔ 0.162 mm at 620 r/min",
            "model": f"{ripple * 1e3:.3f} mm",
            "agrees": abs(ripple * 1e3 - 0.162) < 0.002,
        }
    )
    amplitudes = {
        label: tolerance_ripple(620.0, phases)
        for label, phases in (("opposite", (0.0, math.pi)), ("in phase", (0.0, 0.0)))
    }
    out.append({"observation": "6.2: the ±0.1 mm roller tolerance ↔ the ≈ 0.5 r/min Δω ripple of "
                               "Figs. 26 and 29 (620 r/min)",
                "model": "; ".join(f"{v:.2f} r/min ({k})" for k, v in amplitudes.items()),
                "agrees": 0.25 <= max(amplitudes.values()) <= 1.0})  # fmt: skip
    return out


def tolerance_ripple(rpm: float, phases, t_end: float = 12.0) -> float:
    """The Δω ripple (half its peak-to-peak over the last 4 s, r/min) of the rig at ``rpm`` with
    the yaw suspension, centred, its rollers ±0.1 mm out of round once per revolution."""
    p = rig_parameters()
    p["v"] = speed_of_wheel_rpm(rpm, p["r_0"])
    model = load_model(MODEL, "casadi")
    u = tolerance_inputs(model, p["v"], p["R_r"], TOLERANCE, phases)
    run = simulate(model, p, y0=0.0, t_end=t_end, inputs=u, output_step=1e-3)
    late = run.t >= t_end - 4.0
    delta = run.delta_omega[late] * 60 / (2 * math.pi)
    return float((delta.max() - delta.min()) / 2)


def markdown(table: list[dict], extra: list[str]) -> str:
    lines = ["| paper (Section: observation) | model | agrees |", "|---|---|---|"]
    for r in table:
        agrees = r["agrees"] if isinstance(r["agrees"], str) else ("yes" if r["agrees"] else "no")
        lines.append(f"| {r['observation']} | {r['model']} | {agrees} |")
    return "\n".join(lines) + "\n\n" + "\n".join(f"- {e}" for e in extra) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m irw_symbolic.reproduction.rig_study")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    table = rows()
    p = rig_parameters()
    c_800 = needed(800.0, "C_psi", 1e-4, 1.0, K_psi=p["K_psi"])
    k_scale = needed(895.0, "k_22", p["k_22"] * 0.05, p["k_22"] * 20.0, **NO_SUSPENSION)
    extra = [
        f"onset with the suspension at 800 r/min: C_psi = {c_800:.4g} N·m·s/rad "
        f"(the set's {p['C_psi']:.4g}) at K_psi = {p['K_psi']:.4g} N·m/rad"
        if c_800
        else "no C_psi in 1e-4-1 N·m·s/rad gives an onset at 800 r/min",
        f"onset without suspension at 895 r/min: k_22 = {k_scale:.4g} N "
        f"({k_scale / p['k_22']:.3g} × the Hertz-Kalker value)"
        if k_scale
        else "no k_22 in 0.05-20 × the Hertz-Kalker value moves the onset without "
        "suspension to 895 r/min",
    ]
    ripple = float(table[-1]["model"].split(" r/min")[0])
    if ripple > 0:  # the response is linear in the roller's small radius error
        needed_mm = TOLERANCE * 0.5 / ripple * 1e3
        extra.append(
            f"a Δω ripple of 0.5 r/min at 620 r/min: rollers out of round by ±{needed_mm:.2f} mm "
            f"in opposite phase (±{TOLERANCE * 1e3:.1f} mm gives {ripple:.2f} r/min)"
        )
    text = markdown(table, extra)
    print(text)
    if args.out:
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
