"""lumbar-fmu: a lumbar spine occupant model for vertical impact, packaged as an FMI 2.0
co-simulation FMU. Seat-pan acceleration in; intervertebral joint loads (T11/T12 ... L5/S1) and
spinal injury risk out.

Python API::

    from lumbar_fmu import run, sacral_displacement
    r = run("faa-25.562-b1", subject="M50")
    r.peak["T12L1"]["Fz"], r.risk_t12l1, r.driz
"""
__version__ = "0.1.0"

from .experiments import sacral_displacement  # noqa: E402
from .simulate import run  # noqa: E402

__all__ = ["run", "sacral_displacement", "__version__"]
