"""What a formulation is: one set of equations of motion with its load path and force law.

A formulation is one module of this package: a :class:`Formulation` record (name, the
integer code the compiled dispatch in ``kernels/equations.py`` uses, what it supports), its
compiled ``coefficients`` (its force law: c0, c1, c2 from Eq. 22's solution), its
``load_path`` (the constants of the one generic form of the equations of motion), its rest
state and stiffness matrix. It is chosen with the ``formulation`` parameter.
"""

from __future__ import annotations

from dataclasses import dataclass

#: integration paths a formulation can declare (Simulator(method=...))
LINEAR_MAP = "linear_map"   # the fast path: each RK4 step as its tabulated linear map
EXPLICIT = "explicit"       # classical RK4 on the tabulated quasi-static coefficients
DIRECT = "direct"           # classical RK4 with Eq. 22 solved at every stage (reference)


@dataclass(frozen=True)
class Formulation:
    name: str
    code: int
    summary: str
    supports: frozenset[str]
    #: True for a formulation kept to reproduce the paper's figures rather than physics
    paper_replication: bool = False
