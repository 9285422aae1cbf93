"""A seat FMU that is not one of ours: a single-DOF sprung pan written from scratch as a pythonfmu
slave, with its own port names and units (kN, g, mm), for the bring-your-own-seat tests.

The pan (mass ``mass``) rides on a linear spring and damper on the floor; the spring is preloaded
so that the pan rests at z = 0 under ``preload`` (kN) and its own weight. With z the pan's travel
relative to the floor (m, up positive) and F the occupant's force on it (down positive):
    mass (a_floor + z'') = -stiffness z - damping z' + preload + mass g - F - mass g
integrated with a semi-implicit Euler step of at most 10 us inside each communication step.
The floor acceleration comes in g and the occupant's force in kN; outputs: the pan's absolute
(kinematic) acceleration a_floor + z'' in g, and z in mm.
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

G0 = 9.80665
SUBSTEP = 1e-5


class PanSeat(Fmi2Slave):
    author = "lumbar-fmu tests"
    description = "single-DOF sprung seat pan (test FMU from a different source)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.base_acc = 0.0
        self.occupant_load = 0.0
        self.pan_acc = 0.0
        self.pan_disp = 0.0
        self.mass = 10.0
        self.stiffness = 20000.0
        self.damping = 400.0
        self.preload = 0.6
        self._z = 0.0
        self._v = 0.0
        self.register_variable(Real("base_acc", causality=Fmi2Causality.input))
        self.register_variable(Real("occupant_load", causality=Fmi2Causality.input))
        self.register_variable(Real("pan_acc", causality=Fmi2Causality.output))
        self.register_variable(Real("pan_disp", causality=Fmi2Causality.output))
        for name in ("mass", "stiffness", "damping", "preload"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed))

    def _relative_acceleration(self, z, v):
        force = -self.stiffness * z - self.damping * v + 1000.0 * (self.preload - self.occupant_load)
        return force / self.mass - self.base_acc * G0

    def do_step(self, current_time, step_size):
        n = max(1, int(round(step_size / SUBSTEP)))
        h = step_size / n
        z, v = self._z, self._v
        for _ in range(n):
            v += h * self._relative_acceleration(z, v)
            z += h * v
        self._z, self._v = z, v
        self.pan_acc = (self.base_acc * G0 + self._relative_acceleration(z, v)) / G0
        self.pan_disp = 1000.0 * z
        return True
