"""Numerical integrators: the compiled DOP853 seam of the spatial right-hand side and the switched-control integrator."""
