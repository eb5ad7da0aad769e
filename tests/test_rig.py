"""The scaled rig's parameters: Hertz–Kalker on the rollers, the shipped set, r/min at the edge.

References: Hertz's circular contact in closed form, a = (3 N R_e/(4 E*))^(1/3) (Johnson,
*Contact Mechanics*, 1985, Eq. 4.22), where the crown makes the curvatures equal; the r/min of
the paper's Section 5 (roller 0-300 r/min ↔ wheels 0-2250 r/min, the ratio R_r/r_0 = 7.5); and
the paper's own observations at 200 r/min (Section 5.1).
"""

from __future__ import annotations

import json
import math

import pytest

from irw_symbolic.cli import main
from irw_symbolic.geometry import hertz
from irw_symbolic.runtime import rig
from irw_symbolic.runtime.parameters import NAMED_SETS, SCALED_RIG, load_parameter_file


def test_the_rig_contact_is_hertz_circular_where_the_curvatures_are_equal():
    r0, R = SCALED_RIG["r_0"], SCALED_RIG["R_r"]
    crown = 1 / (1 / r0 + 1 / R)  # B = A: a circle
    a, b = rig.rig_contact_ellipse(SCALED_RIG, crown)
    N = ((SCALED_RIG["m_C"] + 2 * SCALED_RIG["m_W"]) * 9.81 + 5 * 9.81) / 2
    E_star = hertz.contact_modulus(hertz.STEEL["E"], hertz.STEEL["nu"])
    radius = (3 * N * crown / (4 * E_star)) ** (1 / 3)  # R_e = 1/(2A) = crown
    assert a == pytest.approx(radius, rel=1e-6) and b == pytest.approx(radius, rel=1e-6)


def test_the_shipped_set_holds_the_values_its_comments_say_where_they_come_from():
    """A consistency check, not physics: the TOML's numbers are those of the functions named."""
    values = load_parameter_file(NAMED_SETS["scaled_rig_roller"])["parameters"]
    k11, k22 = rig.rig_creep_coefficients()
    K, C = rig.scaled_suspension()
    assert values["k_11"] == pytest.approx(k11, rel=1e-6)
    assert values["k_22"] == pytest.approx(k22, rel=1e-6)
    assert values["K_psi"] == pytest.approx(K, rel=1e-3)
    assert values["C_psi"] == pytest.approx(C, rel=1e-3)
    assert values["v"] == pytest.approx(rig.speed_of_wheel_rpm(200.0, 0.04), rel=1e-6)


def test_the_paper_speeds_in_r_per_min():
    # the roller at 300 r/min turns the wheels at 2250 r/min (Section 5): the surface speeds agree
    roller_surface = 300 * 2 * math.pi / 60 * SCALED_RIG["R_r"]
    assert rig.wheel_rpm(roller_surface, SCALED_RIG["r_0"]) == pytest.approx(2250.0)
    assert rig.speed_of_wheel_rpm(rig.wheel_rpm(1.7, 0.04), 0.04) == pytest.approx(1.7)


def test_the_rig_runs_from_its_set_alone_and_reports_r_per_min(capsys):
    base = ["--model", "g2_irw_roller", "--params", "scaled_rig_roller", "--json"]
    assert main(["stability", *base]) == 0
    report = json.loads(capsys.readouterr().out)
    onset = report["hunting_onset_speed"]
    assert report["hunting_onset_speed_wheel_rpm"] == pytest.approx(
        onset / 0.04 * 60 / (2 * math.pi)
    )
    # Section 5.1: at 200 r/min without the yaw suspension the IRW runs to the flange
    assert main(["simulate", "V1", *base, "--wheel-rpm", "200", "--k-psi", "0", "--c-psi", "0",
                 "--t-end", "5"]) == 0  # fmt: skip
    run = json.loads(capsys.readouterr().out)
    assert run["motion"] == "derailment"
    # ... and with it, it does not
    assert main(["simulate", "V1", *base, "--wheel-rpm", "200", "--t-end", "5"]) == 0
    assert json.loads(capsys.readouterr().out)["motion"] != "derailment"


def test_speed_twice_is_a_usage_error(capsys):
    assert main(["simulate", "V1", "--params", "scaled_rig_roller", "--v", "1",
                 "--wheel-rpm", "200"]) != 0  # fmt: skip
    assert "--v or --wheel-rpm" in capsys.readouterr().err


def test_the_rig_set_runs_its_own_model_and_critical_speed_reports_r_per_min(capsys, tmp_path):
    assert main(["simulate", "V1", "--params", "scaled_rig_roller", "--t-end", "2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["model"] == "g2_irw_roller"
    argv = ["critical-speed", "--params", "scaled_rig_roller", "--v-end", "2", "--step", "0.2",
            "--json"]  # fmt: skip
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["model"] == "g2_irw_roller"
    for key in ("linear_onset_speed", "nonlinear_critical_speed"):
        assert report[f"{key}_wheel_rpm"] == pytest.approx(rig.wheel_rpm(report[key], 0.04))
    bad = tmp_path / "bad.toml"
    bad.write_text("model = 3\n")
    assert main(["simulate", "V1", "--params", str(bad)]) != 0
    assert "model must be a model's name" in capsys.readouterr().err
