"""Compiled (numba) kernels: numbers and arrays in, numbers and arrays out, SI units.

- ``types``: the NamedTuples that bundle the kernels' arguments;
- ``quasi_static``: Eq. 20-22 (ring approach, ball loads, N_LZ) and its phase table;
- ``equations``: the equations of motion of every formulation, one dispatch;
- ``rk4``: classical RK4 of those equations (the explicit and direct loops);
- ``linear_map``: the fast path, each RK4 step applied as its tabulated linear map;
- ``finite``: the guard's one-pass test of a chunk's samples.
"""
