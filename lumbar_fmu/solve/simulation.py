"""The simulation core: one occupant model, its integrator state and its running peaks.

The Python API (``experiments.seated.run``), the studies and the FMU all drive this class; none of
them integrates anything itself. The state is plain arrays, so it can be saved, restored and
serialised (FMI get/set/serialise FMU state) exactly.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..kernels.integrator import advance, copy_state, max_compression, prime, track_update
from ..kernels.layout import (
    IQ, ISEAT, IV, IXS, NJ, NOUT, NQ, NSEAT, NSTATE, NTRACK, OPT_ACCEL_INPUT, OPT_G, OUT_COMPRESSION,
    OUT_FX, OUT_FZ, OUT_IAP, OUT_MY, OUT_PELVIS_AZ, OUT_TORSO_AZ, TR_MAX_COMPRESSION, TR_MAX_FX,
    TR_MAX_MY, TR_MIN_FX, TR_MIN_FZ, TR_MIN_IAP, TR_MIN_MY, TR_PEAK_FZ, TR_PEAK_IAP,
)
from ..errors import ModelRangeError
from ..model.assembly import Model
from ..parameters.anatomy import JOINT_NAMES
from ..parameters import constants as C
from .equilibrium import rest_states, static_equilibrium
from .timestep import check_step, default_step


@dataclass
class CoreState:
    """A complete snapshot of the integrator (what FMI get/set FMU state saves)."""

    t: float
    y: np.ndarray
    track: np.ndarray
    acc: np.ndarray
    out: np.ndarray

    #: length of ``flat()``
    SIZE = 1 + NSTATE + NTRACK + NQ + NOUT

    def copy(self) -> "CoreState":
        return CoreState(self.t, self.y.copy(), self.track.copy(), self.acc.copy(), self.out.copy())

    def flat(self) -> np.ndarray:
        """All of it in one float64 array (t, y, track, acc, out), for serialisation."""
        return np.concatenate([[self.t], self.y, self.track, self.acc, self.out])

    @classmethod
    def from_flat(cls, a: np.ndarray) -> "CoreState":
        """The inverse of ``flat``; ValueError for an array of the wrong size."""
        a = np.asarray(a, dtype=float)
        if a.shape != (cls.SIZE,):
            raise ValueError(f"a state of this model has {cls.SIZE} values, got {a.size}")
        cut = np.cumsum([1, NSTATE, NTRACK, NQ])
        t, y, track, acc, out = np.split(a, cut)
        return cls(float(t[0]), y.copy(), track.copy(), acc.copy(), out.copy())


class Simulation:
    """An occupant model at static equilibrium, advanced by the Numba integrator.

    ``dt`` is the internal step (s): by default the model's own (``timestep.default_step``); a
    given one is checked against the model's stable limit (``timestep.check_step``) unless
    ``check_dt`` is off (a study whose step was checked for the stiffest of its cases).
    ``advance`` takes any whole number of steps with an input table, ``advance_hold`` takes one host
    communication step with the input held constant.
    """

    def __init__(self, model: Model, dt: float | None = None, check_dt: bool = True):
        self.q_static, self.model = static_equilibrium(model)
        if dt is None:
            dt = default_step(self.model, self.q_static)
        elif check_dt:
            dt = check_step(self.model, self.q_static, dt)
        self.dt = float(dt)
        self.accelerometer_input = bool(model.opt[OPT_ACCEL_INPUT])
        self.gravity = float(model.opt[OPT_G])
        self._hold = np.zeros((1, 2))
        self._no_rec = np.zeros((0, NOUT))
        self.reset()

    # -- state -------------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to t = 0 at static equilibrium, running peaks at their static values."""
        y = np.zeros(NSTATE)
        y[IQ:IQ + NQ] = self.q_static
        y[IV:IV + NQ] = 0.0
        y[IXS:ISEAT] = rest_states(self.model, self.q_static)[:ISEAT - IXS]
        y[ISEAT:ISEAT + NSEAT] = self.model.seat_state()
        acc = np.zeros(NQ)
        out = np.zeros(NOUT)
        prime(y, acc, out, 0.0, *self.model.arrays)
        track = np.zeros(NTRACK)
        track[TR_PEAK_FZ:TR_PEAK_FZ + NJ] = -np.inf
        track[TR_MAX_COMPRESSION:TR_MAX_COMPRESSION + NJ] = -np.inf
        track[TR_PEAK_IAP] = -np.inf
        track[TR_MIN_IAP] = np.inf
        for lo, hi in ((TR_MIN_FZ, np.inf), (TR_MAX_FX, -np.inf), (TR_MIN_FX, np.inf),
                       (TR_MAX_MY, -np.inf), (TR_MIN_MY, np.inf)):
            track[lo:lo + NJ] = hi
        track_update(track, out, 0.0, 0.0, 0.0)
        fresh = CoreState(0.0, y, track, acc, out)
        if getattr(self, "state", None) is None:
            self.state = fresh
        else:  # keep the same array objects: hosts may hold views of them
            self.restore_from(fresh)
        self.static_out = out.copy()

    @property
    def t(self) -> float:
        return self.state.t

    @property
    def out(self) -> np.ndarray:
        """Instantaneous outputs at the current time (layout OUT_*)."""
        return self.state.out

    @property
    def track(self) -> np.ndarray:
        """Running peaks since t = 0 (layout TR_*)."""
        return self.state.track

    # -- stepping ----------------------------------------------------------------------------
    def kinematic(self, az: float | np.ndarray) -> float | np.ndarray:
        """Seat input as kinematic acceleration (0 at rest): removes gravity for accelerometer input."""
        return az - self.gravity if self.accelerometer_input else az

    def advance(self, ain: np.ndarray, dt: float | None = None, rec: np.ndarray | None = None,
                rec_stride: int = 1, n_steps: int | None = None) -> int:
        """Advance ``len(ain) - 1`` steps; ``ain[k]`` = (az, ax) kinematic, at the step times
        (or ``n_steps`` steps holding a one-row ``ain``).

        Returns 0, or the 1-based step where the state left the model's valid range
        (``range_error`` says how).
        """
        dt = self.dt if dt is None else dt
        n = ain.shape[0] - 1 if n_steps is None else n_steps
        s = self.state
        if rec is None:
            rec = self._no_rec
        status = advance(s.y, s.track, s.acc, s.out, s.t, dt, n, ain, *self.model.arrays,
                         C.DRI_OMEGA, C.DRI_ZETA, rec, rec_stride)
        s.t = s.t + (status or n) * dt  # a run that left the valid range stopped there
        return int(status)

    def advance_hold(self, h: float, az: float, ax: float) -> int:
        """One communication step of ``h`` seconds with the inputs held (zero-order hold).

        The step is split into the fewest equal internal steps no longer than ``dt``.
        """
        n = max(1, math.ceil(h / self.dt - 1e-9))
        self._hold[0, 0] = az
        self._hold[0, 1] = ax
        t_end = self.state.t + h
        status = self.advance(self._hold, h / n, n_steps=n)
        if not status:
            self.state.t = t_end  # exactly, whatever the rounding of n steps
        return status

    def restore_from(self, other: CoreState) -> None:
        s = self.state
        copy_state(s.y, s.track, s.acc, s.out, other.y, other.track, other.acc, other.out)
        s.t = other.t

    def range_error(self, status: int) -> ModelRangeError:
        """The error of a run that left the valid range at internal step ``status``: when, what,
        which bound (read from the state the run stopped in; the checks of
        ``kernels.integrator.out_of_range``, in this order)."""
        out, q = self.state.out, self.state.y[IQ:IQ + NQ]
        lim = C.JOINT_DEFORMATION_LIMIT
        text = None
        for j in range(NJ):
            c = float(out[OUT_COMPRESSION + j])
            if not all(np.isfinite(out[k + j]) for k in (OUT_COMPRESSION, OUT_FZ, OUT_FX, OUT_MY)):
                text = f"the state stopped being finite at joint {JOINT_NAMES[j]}"
            elif c > lim:
                text = (f"joint {JOINT_NAMES[j]} compressed {c * 1e3:.1f} mm, past the disc height of "
                        f"{lim * 1e3:g} mm (the endplates would meet; the spine has long fractured)")
            elif c < -lim:
                text = (f"joint {JOINT_NAMES[j]} pulled apart {-c * 1e3:.1f} mm, past the {lim * 1e3:g} mm "
                        "the disc and ligaments hold")
            if text:
                break
        a = C.BODY_ACCELERATION_LIMIT
        if text is None and self.model.full and not out[OUT_IAP] >= C.IAP_MIN:
            text = f"the intra-abdominal pressure fell to {out[OUT_IAP]:.4g} Pa, below vacuum ({C.IAP_MIN:g} Pa gauge)"
        for key, body in ((OUT_TORSO_AZ, "torso"), (OUT_PELVIS_AZ, "pelvis")):
            if text is None and not abs(out[key]) <= a:
                text = (f"the {body} accelerated at {out[key]:.4g} m/s2, beyond the {a:.4g} m/s2 (5000 g) any "
                        "input explains")
        if text is None:
            text = "the state stopped being finite" if not np.all(np.isfinite(q)) else "the state left the valid range"
        return ModelRangeError(f"at t = {self.state.t:.6g} s (internal step {status}) {text}: the input is beyond "
                               "what the model describes")

    def max_compression(self) -> float:
        """Largest compression any joint has reached since t = 0 (m)."""
        return float(max_compression(self.state.track))
