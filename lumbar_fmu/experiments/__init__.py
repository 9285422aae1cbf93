"""Experiments and their protocols: pulses, the seated run (``seated.run``), the study's potted
spine (``potted.sacral_displacement``), the activation optimisation, the calibration, the seat
comparison and the full-activation Weibayes analysis."""
