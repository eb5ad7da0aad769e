"""Build time and run time stay apart; the derivation never reads the paper's transcription."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "irw_symbolic"
DERIVATION = [
    "symbols",
    "truncation",
    "kinematics",
    "energies",
    "virtual_work",
    "forces",
    "lagrange",
    "models",
]
RUN_TIME = [
    "irw_symbolic",
    "irw_symbolic.cli",
    "irw_symbolic.loader",
    "irw_symbolic.parameters",
    "irw_symbolic.simulate",
    "irw_symbolic.classify",
    "irw_symbolic.plotting",
    "irw_symbolic.scenarios",
    "irw_symbolic.reproduce",
    "irw_symbolic.files",
]


def _imports(module: str) -> set[str]:
    tree = ast.parse((PACKAGE / f"{module}.py").read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            names.add(base)
            names.update(f"{base}.{a.name}" if base else a.name for a in node.names)
        elif isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
    return names


@pytest.mark.parametrize("module", DERIVATION)
def test_derivation_modules_do_not_import_the_transcription(module):
    assert not any("paper" in n or "conformance" in n for n in _imports(module))


def test_deriving_both_models_leaves_the_transcription_unimported():
    code = (
        "import sys; from irw_symbolic.models import derive; "
        "derive('g2_irw'); derive('classical_irw'); "
        "print('irw_symbolic.paper' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("module", RUN_TIME)
def test_run_time_modules_do_not_import_sympy(module):
    code = f"import sys, {module}; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_a_simulation_does_not_import_sympy():
    code = (
        "import sys; from irw_symbolic.parameters import resolve; "
        "from irw_symbolic.simulate import simulate; from irw_symbolic.classify import classify; "
        "classify(simulate('g2_irw', resolve(condition='V5-S6-C6'), t_end=1.0, backend='casadi')); "
        "classify(simulate('g2_irw', resolve(condition='V5-S6-C6'), t_end=1.0, backend='scipy')); "
        "print('sympy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
