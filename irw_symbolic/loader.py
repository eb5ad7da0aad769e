"""Load a generated model from ``generated/`` — run time, no SymPy.

``load_model("g2_irw", backend="python")`` imports ``generated/g2_irw.py`` (NumPy only);
``backend="casadi"`` loads the ``casadi.Function`` pair from ``generated/g2_irw.casadi`` when the
installed CasADi is the version that wrote it (see ``manifest.json``) and rebuilds it from
``generated/g2_irw_casadi.py`` otherwise. Before anything is loaded, every file the backend reads
is checked against the SHA-256 the manifest records, so a hand-edited or partly regenerated
``generated/`` is refused with an error that says what to run.

The folder is ``generated/`` beside the package (a source checkout or an editable install), or
the folder named by the environment variable ``IRW_GENERATED``, or the ``generated_dir``
argument.

Examples
--------
>>> from irw_symbolic.loader import load_model
>>> model = load_model("classical_irw")
>>> model.states
('y', 'y_dot', 'psi', 'psi_dot', 'theta_dot')
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

BACKENDS = ("python", "casadi")


class GeneratedCodeError(RuntimeError):
    """``generated/`` is missing, incomplete or stale against its manifest."""


def generated_directory(generated_dir: str | os.PathLike | None = None) -> Path:
    """The folder the generated code is read from (argument, ``IRW_GENERATED``, or the default)."""
    if generated_dir is not None:
        return Path(generated_dir)
    if os.environ.get("IRW_GENERATED"):
        return Path(os.environ["IRW_GENERATED"])
    return Path(__file__).resolve().parent.parent / "generated"


def read_manifest(generated_dir: str | os.PathLike | None = None) -> dict:
    """The parsed ``manifest.json``; :class:`GeneratedCodeError` when it is missing or broken."""
    folder = generated_directory(generated_dir)
    path = folder / "manifest.json"
    if not path.is_file():
        raise GeneratedCodeError(f"no generated code: {path} is missing (run `make generate`)")
    try:
        return json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise GeneratedCodeError(f"{path} is not valid JSON ({exc}); run `make generate`") from None


def _verified(folder: Path, entry: dict, filename: str) -> Path:
    path = folder / filename
    expected = entry["files"].get(filename)
    if expected is None:
        raise GeneratedCodeError(f"{filename} is not listed in {folder / 'manifest.json'}")
    if not path.is_file():
        raise GeneratedCodeError(f"{path} is missing (run `make generate`)")
    if hashlib.sha256(path.read_bytes()).hexdigest() != expected:
        raise GeneratedCodeError(
            f"{path} is stale: it does not match {folder / 'manifest.json'} "
            "(edited by hand or partly regenerated; run `make generate`)"
        )
    return path


def _import(path: Path, module_name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@dataclass
class GeneratedModel:
    """A generated model, ready to evaluate: ``rhs(x, p)`` and ``jacobian(x, p)``.

    ``x`` has the order of :attr:`states`, ``p`` that of :attr:`parameters`; both accept one
    point (shape (n,)) or a batch (shape (n, N)). For the CasADi backend, :attr:`function` and
    :attr:`jacobian_function` are the ``casadi.Function`` objects (for integrators, MPC and
    observers) and :attr:`casadi_route` tells whether they were ``"deserialized"`` or
    ``"rebuilt"``.
    """

    name: str
    description: str
    backend: str
    states: tuple[str, ...]
    parameters: tuple[str, ...]
    equations_sha256: str
    effects: dict = field(default_factory=dict)
    module: ModuleType | None = None
    function: Any = None
    jacobian_function: Any = None
    casadi_route: str | None = None
    _index: dict[str, int] = field(default_factory=dict, repr=False)

    def __post_init__(self):
        self._index = {n: i for i, n in enumerate(self.states)}

    @property
    def creep_at_wheel_speed(self) -> bool:
        """True when the creepages divide by each wheel's speed v ± bψ̇ (Eq. 4), not by v."""
        return self.effects.get("creep_speed") == "wheel"

    def state_index(self, name: str) -> int:
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"model {self.name} has no state {name!r}: {self.states}") from None

    def parameter_vector(self, values: dict[str, float]) -> np.ndarray:
        """Parameters in this model's order from a mapping by name (extra names are ignored)."""
        missing = [n for n in self.parameters if n not in values]
        if missing:
            raise ValueError(f"model {self.name} needs parameters {missing}")
        return np.array([float(values[n]) for n in self.parameters])

    def rhs(self, x, p) -> np.ndarray:
        """dx/dt = f(x, p)."""
        if self.module is not None:
            return self.module.rhs(x, p)
        out = np.asarray(self.function(_column_major(x), _column_major(p)))
        return out[:, 0] if np.ndim(x) == 1 and np.ndim(p) == 1 else out

    def jacobian(self, x, p) -> np.ndarray:
        """df/dx, shape (n, n), or (n, n, N) for a batch."""
        if self.module is not None:
            return self.module.jacobian(x, p)
        n = len(self.states)
        out = np.asarray(self.jacobian_function(_column_major(x), _column_major(p)))
        if out.shape == (n, n):
            return out
        return out.reshape(n, -1, n).transpose(0, 2, 1)


def _column_major(a):
    a = np.asarray(a, dtype=float)
    return a.reshape(-1, 1) if a.ndim == 1 else a


def load_model(
    name: str, backend: str = "python", generated_dir: str | os.PathLike | None = None
) -> GeneratedModel:
    """Load model ``name`` from the generated code, checked against the manifest.

    Raises
    ------
    ValueError
        For an unknown backend or a model the manifest does not list.
    GeneratedCodeError
        When ``generated/`` or one of the backend's files is missing or stale.
    """
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}: expected one of {', '.join(BACKENDS)}")
    folder = generated_directory(generated_dir)
    manifest = read_manifest(folder)
    try:
        entry = manifest["models"][name]
    except KeyError:
        known = ", ".join(manifest.get("models", {}))
        raise ValueError(f"unknown model {name!r}: generated models are {known}") from None
    common = {
        "name": name,
        "description": entry["description"],
        "backend": backend,
        "states": tuple(entry["states"]),
        "parameters": tuple(entry["parameters"]),
        "equations_sha256": entry["equations_sha256"],
        "effects": dict(entry.get("effects", {})),
    }
    if backend == "python":
        module = _import(_verified(folder, entry, f"{name}.py"), f"irw_generated_{name}")
        _check_module(module, entry, folder / f"{name}.py")
        return GeneratedModel(module=module, **common)

    import casadi as ca

    if ca.__version__ == manifest.get("casadi"):
        path = _verified(folder, entry, f"{name}.casadi")
        function, jacobian_function = ca.FileDeserializer(str(path)).unpack()
        route = "deserialized"
    else:
        path = _verified(folder, entry, f"{name}_casadi.py")
        module = _import(path, f"irw_generated_{name}_casadi")
        _check_module(module, entry, path)
        function, jacobian_function = module.build()
        route = "rebuilt"
    return GeneratedModel(
        function=function, jacobian_function=jacobian_function, casadi_route=route, **common
    )


def load_analysis(generated_dir: str | os.PathLike | None = None) -> ModuleType:
    """``generated/analysis.py``: the derived closed forms (Eqs. 34–47, divergence boundary)."""
    folder = generated_directory(generated_dir)
    manifest = read_manifest(folder)
    entry = manifest.get("analysis")
    if entry is None:
        raise GeneratedCodeError(
            f"{folder / 'manifest.json'} lists no analysis module: run `make generate`"
        )
    return _import(
        _verified(folder, {"files": {entry["file"]: entry["sha256"]}}, entry["file"]),
        "irw_generated_analysis",
    )


def _check_module(module: ModuleType, entry: dict, path: Path) -> None:
    if (
        module.EQUATIONS_SHA256 != entry["equations_sha256"]
        or list(module.STATES) != entry["states"]
    ):
        raise GeneratedCodeError(f"{path} does not match manifest.json: run `make generate`")
