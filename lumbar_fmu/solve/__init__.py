"""Solving the model: the finite-difference tangent, static equilibrium, the stable internal step,
the simulation core (``simulation.Simulation``), the input table and the SciPy reference."""
