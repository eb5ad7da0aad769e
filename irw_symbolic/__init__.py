"""irw-symbolic: equations of motion of a railway independently rotating wheelset (IRW).

Derived with SymPy from the Lagrangian of Jia, Yin & Wang, "Dynamic Modeling, Dynamic
Characteristics, and Slight Self-Guidance Ability at High Speeds of Independently Rotating
Wheelset for Railway Vehicles", Appl. Sci. 2024, 14, 1548.

Importing the package is cheap and does not import SymPy: the build-time modules (symbols,
kinematics, energies, forces, lagrange, models, paper, conformance) are imported by name.
"""

__version__ = "0.1.0"
