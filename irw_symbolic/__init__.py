"""irw-symbolic: equations of motion of a railway independently rotating wheelset (IRW).

Derived with SymPy from the Lagrangian of Jia, Yin & Wang, "Dynamic Modeling, Dynamic
Characteristics, and Slight Self-Guidance Ability at High Speeds of Independently Rotating
Wheelset for Railway Vehicles", Appl. Sci. 2024, 14, 1548.

Importing the package is cheap and does not import SymPy. Build-time modules (SymPy): symbols,
truncation, kinematics, energies, virtual_work, forces, lagrange, models, steady_state,
linearisation, paper, conformance, display, printers, generate. Run-time modules (NumPy, SciPy,
CasADi, reading ``generated/`` only): loader, parameters, simulate, classify, stability, sweep,
scenarios, reproduce, plotting, files, cli, benchmark.
"""

__version__ = "0.1.0"
