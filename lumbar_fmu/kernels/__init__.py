"""Numba kernels on flat arrays (``layout``): the joint laws, muscle strands, passive tissue and
intra-abdominal pressure, the equations of motion (``dynamics.evaluate``) and the integrator
(``integrator.advance``). Kernels take arrays, never objects."""
