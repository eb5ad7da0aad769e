"""Parameter sets of the paper, in SI units under the names fixed in DESIGN.md.

Run-time module (no SymPy).

Examples
--------
>>> from irw_symbolic.parameters import TABLE_1
>>> TABLE_1["k_22"], TABLE_1["F_Lz"]
(6000000.0, 50000.0)
"""

from __future__ import annotations

#: Table 1, the full-scale IRW of the simulations (J_Cy = 20 kg·m² is not used by the models).
#: The yaw stiffness and damping are those of a condition (Tables 3-4); here 0.
TABLE_1: dict[str, float] = {
    "m_C": 200.0,
    "m_W": 75.0,
    "J_Cx": 35.0,
    "J_Cz": 30.0,
    "J_Wx": 5.0,
    "J_Wy": 8.0,
    "J_Wz": 5.0,
    "b": 0.72,
    "v": 10.0,
    "r_0": 0.4,
    "lambda": 0.1,
    "k_11": 4.0e6,
    "k_22": 6.0e6,
    "g": 9.81,
    "F_Lz": 50.0e3,
    "F_Rz": 50.0e3,
    "K_psi": 0.0,
    "C_psi": 0.0,
}
