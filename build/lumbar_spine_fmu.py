"""FMU entry script of LumbarSpine.fmu (pythonfmu 0.7, FMI 2.0 co-simulation).

Thin on purpose: the model, its Numba kernels, its FMI behaviour and its variable table live in the
``lumbar_fmu`` package (Numba kernels defined here would segfault the host at fmi2Instantiate).
The FMU carries a copy of the packages in its resources (see ``lumbar_fmu_bootstrap``).
"""
from lumbar_fmu_bootstrap import import_packages, pin_globals

pin_globals(globals())  # pythonfmu 0.7 over-releases this dict: see lumbar_fmu_bootstrap
_pkg, _SOURCE = import_packages(__file__)

from lumbar_fmu.fmu_slave import OccupantFmuCore  # noqa: E402
from lumbar_fmu.pythonfmu_slave import GuardedSlave  # noqa: E402


class LumbarSpine(GuardedSlave):
    description = ("Planar lumbar spine occupant model for vertical impact (T11-sacrum, seven "
                   "viscoelastic joints): seat-pan acceleration in, joint loads and injury risk out")
    core_class = OccupantFmuCore
