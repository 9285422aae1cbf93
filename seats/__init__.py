"""Seat models for the lumbar occupant: rigid, cushion, stroking (energy-absorbing), suspension.

Seat physics and parameter sets only (nothing here imports ``lumbar_fmu``): ``parameters`` holds
the parameter sets (values, units, ranges, sources), ``elements`` the force kernels and the one
integrator step of the seat DOF, ``alone`` a seat on its own. The coupled seat-occupant solve is
``lumbar_fmu.run(..., seat=...)``; the seat FMUs are ``lumbar_fmu.fmi.seat``.
"""
from .parameters import KINDS, SeatError, describe, seat_parameters, values

__all__ = ["KINDS", "SeatError", "describe", "seat_parameters", "values"]
