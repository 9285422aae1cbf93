"""Seat models for the lumbar occupant: rigid, cushion, stroking (energy-absorbing), suspension.

``parameters`` holds the parameter sets (values, units, ranges, sources), ``elements`` the force
kernels, ``alone`` a seat on its own (the seat FMUs' numerics), ``interface`` the seat FMUs'
variables and ``fmu_slave`` their behaviour. The coupled seat-occupant solve is
``lumbar_fmu.simulate.run(..., seat=...)``.
"""
from .parameters import KINDS, SeatError, describe, seat_parameters, values

__all__ = ["KINDS", "SeatError", "describe", "seat_parameters", "values"]
