"""Assemble the flat parameter arrays the kernels take, for one subject and boundary condition.

Three boundary conditions share the same equations (Cox, chapters 3 and 5):

- ``seated``: the occupant. Sacrum/pelvis (with the pelvis, buttock and thigh mass), T12-L5
  vertebrae, T11 with the upper torso rigidly tied to it, and the abdominal contents on their ties.
  The pelvis rests on a compression-only soft-tissue contact with a seat pan whose motion is the
  driver (seat-pan acceleration input), or with a seat (``seats``) over a floor that is the driver.
- ``potted``: the study's osteoligamentous experiment. T12 (and T11 above it) fixed, the sacrum
  driven axially by the driver (no AP motion, no rotation), L1-L5 free, no torso, no soft tissue.
- ``standing``: the activation-optimisation setup (Cox, chapter 3): sacrum fixed, every other
  body free in the sagittal plane, gravity, no seat.

With ``muscles`` the 11 Hill-type groups (``muscles.py``, targets ``activation``) and the passive
trunk tissue (``tissue.py``) join; with ``iap`` the intra-abdominal pressure (``iap.py``).

All positions are in the reference (unloaded) configuration with every pitch zero, so a body
frame starts aligned with the world frame; body-frame levers are world offsets from the body CG.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from seats.parameters import SeatError, check_kind, seat_parameters

from .. import checks
from ..errors import InputError, seat_error
from ..kernels.layout import (
    ABDOMEN, CP_CN, CP_CT, CP_KN, CP_KT, CP_RX, CP_RZ, CP_X0, CP_Z0, IP_ON, JG_ALPHA, JG_CA,
    JG_RLO_X, JG_RLO_Z, JG_RUP_X, JG_RUP_Z, JG_SA, L5, MODE_POTTED, MODE_SEATED, MP_CTL_LUMBAR,
    MP_CTL_TORSO, MP_U, NB, NCP, NG, NJ, NJG, NOPT, NQ, NST, NTI, NTS, OPT_ACCEL_INPUT, OPT_BACK_C,
    OPT_BACK_GAP, OPT_BACK_K, OPT_BACK_MU, OPT_BACK_ON, OPT_BACK_RX, OPT_BACK_RZ, OPT_BACK_X0,
    OPT_CTL_DELAY, OPT_CTL_KD, OPT_CTL_KP, OPT_CTL_ON, OPT_DOSE_END, OPT_G, OPT_MAX_ACCELERATION,
    OPT_MAX_DEFORMATION, OPT_MIN_IAP, OPT_MODE, OPT_MU, OPT_POSTURE_C, OPT_POSTURE_K, OPT_SACRUM_Z0,
    OPT_TORSO_RX, OPT_TORSO_RZ, SACRUM, ST_ABD, ST_BI, ST_F0, ST_GROUP, T11, T12, TI_BODY, TI_C,
    TI_D0X, TI_D0Z, TI_K, TI_RX, TI_RZ,
)
from ..parameters import constants as C
from ..parameters.anatomy import BODY_NAMES, GROUPS, JOINT_NAMES
from ..parameters.subjects import Subject, get_subject
from ..parameters.tables import read_table
from .iap import iap_array
from .joints import joint_laws
from .muscles import moment_arms, muscle_parameters, strand_array
from .parameter_sets import BodyParameters, JointParameters, MuscleParameters
from .tissue import tissue_array

BOUNDARIES = ("seated", "potted", "standing")


@dataclass(frozen=True)
class Model:
    """Flat arrays of one assembled model. Kernels take these arrays, never this object."""

    subject: Subject
    boundary: str
    mass: np.ndarray  # (3 NB,) m, m, I per body (kg, kg, kg m^2)
    free: np.ndarray  # (3 NB,) 1 free, 0 fixed or driven
    imass: np.ndarray  # (3 NB,) free / mass: what the kernels divide by
    jg: np.ndarray  # (NJ, NJG) joint geometry
    jl: np.ndarray  # (NJ, NJL) joint laws
    ties: np.ndarray  # (n, NTI) abdominal ties
    cps: np.ndarray  # (n, NCP) seat contact points
    opt: np.ndarray  # (NOPT,) options
    strands: np.ndarray  # (n, NST) muscle strands (none without muscles)
    mus: np.ndarray  # (NMP,) muscle parameters and the 11 target activations
    tissue: np.ndarray  # (n, NTS) passive tissue columns (none without muscles)
    iap: np.ndarray  # (NIP,) intra-abdominal pressure
    q_ref: np.ndarray  # (3 NB,) reference positions
    bone_cg: np.ndarray  # (8, 2) vertebral bone CGs at reference (m)
    muscles: bool = False
    seat: np.ndarray | None = None  # (NSP,) seat parameters, None: the driver is the seat pan
    seat_kind: str = "rigid"
    seat_s0: float = 0.0  # pan displacement at static equilibrium (m), set by equilibrium.py

    @property
    def full(self) -> bool:
        """Muscles, passive tissue or IAP present."""
        return bool(self.strands.shape[0] or self.tissue.shape[0] or self.iap[IP_ON] != 0.0)

    @property
    def extras(self) -> tuple:
        """(strands, mus, tissue, iap), or four None for the bare spine: the kernels compile the
        None case without the musculature's code."""
        return (self.strands, self.mus, self.tissue, self.iap) if self.full else (None,) * 4

    @property
    def arrays(self) -> tuple:
        """The kernel argument tuple (mass, imass, jg, jl, ties, cps, opt, strands, mus, tissue, iap,
        seat)."""
        return ((self.mass, self.imass, self.jg, self.jl, self.ties, self.cps, self.opt) + self.extras
                + (self.seat,))

    def seat_state(self) -> np.ndarray:
        """The seat states (layout SEAT_*) at static equilibrium."""
        return np.array([self.seat_s0, 0.0, 0.0, 0.0])

    @property
    def targets(self) -> np.ndarray:
        """The 11 target activations."""
        return self.mus[MP_U:MP_U + NG].copy()

    def with_targets(self, targets: np.ndarray) -> "Model":
        """The same model with other target activations."""
        mus = self.mus.copy()
        mus[MP_U:MP_U + NG] = targets
        return dataclasses.replace(self, mus=mus)

    @property
    def total_mass(self) -> float:
        """Mass of the free bodies (kg)."""
        m = self.mass[0::3]
        f = np.maximum(self.free[0::3], self.free[1::3])
        return float(np.sum(m * f))


def _geometry(scale: float) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    bodies, joints = {}, {}
    for r in read_table("spine_geometry"):
        p = np.array([float(r["x"]), float(r["z"])]) * scale
        (bodies if r["kind"] == "body" else joints)[r["name"]] = p
    return bodies, joints


def _vertebrae(subject: Subject) -> dict[str, tuple[float, float]]:
    """Bare-bone mass (kg) and pitch inertia Iyy (kg m^2) per vertebra (vertebrae_inertia.csv)."""
    out = {}
    for r in read_table("vertebrae_inertia"):
        m = float(r["mass"]) * subject.vertebral_mass
        i = float(r["Iyy"]) * subject.vertebral_mass * subject.geometry ** 2
        out[r["body"]] = (m, i)
    return out


def _composite(parts: list[tuple[float, np.ndarray, float]]) -> tuple[float, np.ndarray, float]:
    """Mass, CG and pitch inertia about the CG of point-like parts (mass, position, own inertia)."""
    m = sum(p[0] for p in parts)
    cg = sum(p[0] * p[1] for p in parts) / m
    inertia = sum(p[2] + p[0] * float(np.sum((p[1] - cg) ** 2)) for p in parts)
    return m, cg, inertia


def seated_gravity(value: object) -> float:
    """The seated occupant's gravity (m/s^2): inside ``constants.GRAVITY_RANGE``, where the static
    posture of every subject, musculature and activation initialises; else InputError naming it."""
    try:
        return checks.in_range("gravity", value, *C.GRAVITY_RANGE, "m/s2")
    except InputError as exc:
        raise InputError(f"{exc} of the seated occupant: outside it the static posture does not "
                         "initialise for every subject, musculature and activation "
                         "(parameters.constants.GRAVITY_RANGE)") from None


#: the backrest's parameters a user may set: name -> (default, accepted range, unit)
BACKREST_PARAMETERS = {
    "gap": (C.BACKREST_GAP, C.BACKREST_GAP_RANGE, "m"),
    "stiffness": (C.BACKREST_STIFFNESS, C.BACKREST_STIFFNESS_RANGE, "N/m"),
    "damping": (C.BACKREST_DAMPING, C.BACKREST_DAMPING_RANGE, "N s/m"),
    "friction": (C.BACKREST_FRICTION, C.BACKREST_FRICTION_RANGE, ""),
}


def backrest_options(overrides: dict | None = None) -> dict[str, float]:
    """The backrest's parameters (``BACKREST_PARAMETERS``) with ``overrides`` checked against their
    ranges; InputError naming an unknown one or a value out of range."""
    overrides = dict(overrides or {})
    unknown = sorted(set(overrides) - set(BACKREST_PARAMETERS))
    if unknown:
        raise InputError(f"unknown backrest parameter {unknown[0]!r}: accepted "
                         f"{', '.join(BACKREST_PARAMETERS)}")
    return {name: checks.in_range(f"backrest {name}", overrides.get(name, default), *bounds, unit)
            for name, (default, bounds, unit) in BACKREST_PARAMETERS.items()}


def control_channels(strands: np.ndarray, body_cg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each group's weight on the postural controller's torso and lumbar channels: a group whose
    strands (F0-weighted) mostly insert on T11 and the torso acts on the torso channel, the rest on
    the lumbar one; +1 for an extensor (its F0-weighted moment arms about the vertebrae it spans,
    L5 to T12, posterior: it corrects a flexion error), -1 for a flexor."""
    arms: dict[str, float] = {}
    for b in range(L5, T11):
        for name, arm in moment_arms(strands, body_cg, body_cg[b]).items():
            arms[name] = arms.get(name, 0.0) + arm
    torso = np.zeros(NG)
    lumbar = np.zeros(NG)
    for g, name in enumerate(GROUPS):
        rows = strands[strands[:, ST_GROUP] == g]
        if rows.shape[0] == 0 or name not in arms:
            continue
        on_torso = float(np.sum(rows[rows[:, ST_BI] == T11, ST_F0])) >= 0.5 * float(np.sum(rows[:, ST_F0]))
        sign = 1.0 if arms[name] > 0.0 else -1.0
        (torso if on_torso else lumbar)[g] = sign
    return torso, lumbar


def build_model(subject: "str | int | Subject" = "M50", boundary: str = "seated", *,
                gravity: float = C.GRAVITY, accelerometer_input: bool = False,
                joints: JointParameters = JointParameters(), muscles: bool = False,
                iap: bool = False, activation: object = None,
                muscle_params: MuscleParameters = MuscleParameters(), seat: str = "rigid",
                seat_params: dict | None = None, body: BodyParameters = BodyParameters(),
                backrest: bool = False, backrest_params: dict | None = None,
                posture_control: bool = False) -> Model:
    """Assemble the model arrays for ``subject`` under ``boundary`` (``seated``, ``potted`` or
    ``standing``). ``activation``: the 11 target activations (0-1) when ``muscles`` is on.
    ``joints``, ``muscle_params``, ``body``: the tunable parameters (defaults: the constants).
    ``seat`` (seated only): the seat the occupant sits on (``seats``: rigid, cushion, stroking,
    suspension) with ``seat_params`` overriding its parameters; the driver is then the floor.
    ``gravity`` (m/s^2): seated within ``constants.GRAVITY_RANGE`` (``seated_gravity``), standing and
    potted 0-GRAVITY_MAX. ``backrest`` (seated): an upright seat back touching the torso at rest,
    ``backrest_params`` overriding its gap, stiffness, damping and friction (``backrest_options``).
    ``posture_control`` (seated, with the musculature): the closed-loop activation of
    ``kernels.integrator.advance_control`` on top of ``activation``."""
    subject = get_subject(subject)
    if boundary not in BOUNDARIES:
        raise InputError(f"unknown boundary {boundary!r}: accepted {', '.join(BOUNDARIES)}")
    seated = boundary == "seated"
    gravity = seated_gravity(gravity) if seated else checks.gravity(gravity)
    standing = boundary == "standing"
    s = subject.geometry
    bone, joint_pos = _geometry(s)
    vert = _vertebrae(subject)

    mass = np.ones(3 * NB)
    free = np.zeros(3 * NB)
    q_ref = np.zeros(NQ)
    bone_cg = np.array([bone[n] for n in BODY_NAMES[:8]])

    bodies: dict[int, tuple[float, np.ndarray, float]] = {}
    for b, name in enumerate(BODY_NAMES[:8]):
        m_v, i_v = vert[name]
        bodies[b] = (m_v * body.vmass_sf, bone[name] + np.array([body.cg_dx[b], 0.0]), i_v * body.inert_sf)
    torso_pos = np.array([C.TORSO_X, C.TORSO_Z]) * s + np.array([body.torso_dx, body.torso_dz])
    if seated or standing:
        mr = subject.mass
        pelvis = (C.PELVIS_MASS * mr, np.array([C.PELVIS_X, C.PELVIS_Z]) * s,
                  C.PELVIS_PITCH_INERTIA * mr * s * s)
        bodies[SACRUM] = _composite([bodies[SACRUM], pelvis])
        torso = (C.TORSO_MASS * mr, torso_pos, C.TORSO_PITCH_INERTIA * mr * s * s)
        bodies[T11] = _composite([bodies[T11], torso])
        bodies[ABDOMEN] = (C.ABDOMEN_MASS * mr, np.array([C.ABDOMEN_X, C.ABDOMEN_Z]) * s, 1.0)
    if seated or standing or muscles:
        # the paraspinal and psoas muscle mass rides on each lumbar vertebra (the potted spine of
        # the study's potted spine is bare bone; with the musculature it carries its muscles)
        mr = subject.mass
        for name in C.MUSCLE_MASS_LEVELS:
            b = BODY_NAMES.index(name)
            muscle = (C.MUSCLE_MASS_PER_LEVEL * mr, bone[name] + np.array([C.MUSCLE_MASS_X * s, 0.0]),
                      C.MUSCLE_MASS_PITCH_INERTIA * mr * s * s)
            bodies[b] = _composite([bodies[b], muscle])
    for b, (m, cg, inertia) in bodies.items():
        mass[3 * b:3 * b + 3] = (m, m, inertia)
        q_ref[3 * b:3 * b + 2] = cg
    if seated:
        free[:3 * 8] = 1.0
        free[3 * ABDOMEN:3 * ABDOMEN + 2] = 1.0
    elif standing:
        free[3:3 * 8] = 1.0
        free[3 * ABDOMEN:3 * ABDOMEN + 2] = 1.0
    else:
        for b in range(1, T12):  # L5 ... L1
            free[3 * b:3 * b + 3] = 1.0

    # joints: centre between the two bodies, axial direction along the line of the two bone CGs
    jg = np.zeros((NJ, NJG))
    for j, name in enumerate(JOINT_NAMES):
        lo, up = j, j + 1
        c = joint_pos[name]
        jg[j, JG_RLO_X:JG_RLO_Z + 1] = c - q_ref[3 * lo:3 * lo + 2]
        jg[j, JG_RUP_X:JG_RUP_Z + 1] = c - q_ref[3 * up:3 * up + 2]
        axis = bone_cg[up] - bone_cg[lo]
        jg[j, JG_ALPHA] = math.atan2(axis[0], axis[1])
        jg[j, JG_CA] = math.cos(jg[j, JG_ALPHA])
        jg[j, JG_SA] = math.sin(jg[j, JG_ALPHA])
    jl = joint_laws(subject, joints)

    ties = np.zeros((0, NTI))
    cps = np.zeros((0, NCP))
    if seated or standing:
        ties = _abdominal_ties(mass, q_ref)
    if seated:
        cps = _contact(mass, free, q_ref, s, bool(backrest))

    # muscles, passive tissue, IAP
    body_cg = q_ref.reshape(-1, 3)[:, :2]
    mp = muscle_params
    targets = np.zeros(NG) if activation is None else np.asarray(activation, dtype=float)
    if targets.shape != (NG,) or not np.all(np.isfinite(targets)) or np.any(targets < 0) or np.any(targets > 1):
        raise InputError(f"activations must be {NG} values in 0-1, got {activation!r}")
    if muscles:
        strands = strand_array(subject, body_cg, s, mp.pcsa_sf, mp.isostress_sf, mp.edotmax,
                               mp.disp_sf)
        tissue = tissue_array(body_cg, s, mp.pass_stiff_sf, mp.elr_sf)
    else:
        strands = np.zeros((0, NST))
        tissue = np.zeros((0, NTS))
    mus = muscle_parameters(targets, mp.sk, mp.fvml, mp.fvsh)
    wall = strands if muscles else strand_array(subject, body_cg, s)  # wall coupling of the IAP
    abd_f0 = float(np.sum(wall[:, ST_F0] * wall[:, ST_ABD]))
    iap_arr = iap_array(iap, body_cg, s, abd_f0, mp.iap_baseline)

    opt = np.zeros(NOPT)
    opt[OPT_G] = gravity
    opt[OPT_MODE] = MODE_SEATED if seated else MODE_POTTED
    opt[OPT_MU] = C.CONTACT_FRICTION
    opt[OPT_TORSO_RX:OPT_TORSO_RZ + 1] = torso_pos - q_ref[3 * T11:3 * T11 + 2]
    opt[OPT_SACRUM_Z0] = q_ref[3 * SACRUM + 1]
    opt[OPT_ACCEL_INPUT] = 1.0 if accelerometer_input else 0.0
    opt[OPT_MAX_DEFORMATION] = C.JOINT_DEFORMATION_LIMIT
    opt[OPT_MIN_IAP] = C.IAP_MIN
    opt[OPT_MAX_ACCELERATION] = C.BODY_ACCELERATION_LIMIT
    opt[OPT_DOSE_END] = C.DOSE_END_FRACTION
    if seated and not muscles:
        # the bare spine's stand-in for muscle tone; with the musculature the muscles hold posture
        opt[OPT_POSTURE_K] = C.POSTURE_STIFFNESS
        opt[OPT_POSTURE_C] = C.POSTURE_DAMPING
    if (backrest or backrest_params) and not seated:
        raise InputError(f"a backrest needs the seated boundary, not {boundary}")
    if backrest:
        back = backrest_options(backrest_params)
        lever = np.array([bone["T11"][0] - C.BACKREST_DEPTH * s, torso_pos[1]]) - q_ref[3 * T11:3 * T11 + 2]
        opt[OPT_BACK_ON] = 1.0
        opt[OPT_BACK_RX:OPT_BACK_RZ + 1] = lever
        opt[OPT_BACK_X0] = math.nan  # placed at the rest posture by integrator.start_state
        opt[OPT_BACK_GAP] = back["gap"]
        opt[OPT_BACK_K] = back["stiffness"]
        opt[OPT_BACK_C] = back["damping"]
        opt[OPT_BACK_MU] = back["friction"]
    if posture_control:
        if not (seated and muscles):
            raise InputError("posture control needs the seated occupant with its musculature "
                             f"(boundary {boundary}, muscles {'on' if muscles else 'off'})")
        opt[OPT_CTL_ON] = 1.0
        opt[OPT_CTL_KP] = C.POSTURE_KP
        opt[OPT_CTL_KD] = C.POSTURE_KD
        opt[OPT_CTL_DELAY] = C.POSTURE_DELAY
        mus[MP_CTL_TORSO:MP_CTL_TORSO + NG], mus[MP_CTL_LUMBAR:MP_CTL_LUMBAR + NG] = control_channels(
            strands, body_cg)
    try:
        kind = check_kind(seat)
        if kind != "rigid" and not seated:
            raise InputError(f"a {kind} seat needs the seated boundary, not {boundary}")
        # validates the overrides; the derived defaults rest on the design occupant (M50)
        seat_arr = seat_parameters(kind, None if kind == "rigid" else design_occupant_mass(),
                                   **(seat_params or {}))
    except SeatError as exc:
        raise seat_error(exc) from None
    if kind == "rigid":
        seat_arr = None  # the pan moves with the floor: the driver is the pan (the fast kernel)
    return Model(subject, boundary, mass, free, free / mass, jg, jl, ties, cps, opt, strands, mus,
                 tissue, iap_arr, q_ref, bone_cg, muscles, seat_arr, kind)


def sacral_drive(model: Model, q: np.ndarray) -> Model:
    """The potted boundary of the study's full-model experiment (Cox, chapter 5) on a ``standing``
    ``model`` at its gravity equilibrium ``q``: T12 and T11 (with the torso) fixed where the
    preload put them, the sacrum driven axially from its place, L1-L5 and the abdomen free. Every
    force stays as it was, so ``q`` is still the static equilibrium of the free bodies."""
    if model.boundary != "standing":
        raise InputError(f"the sacral drive starts from the standing model, not {model.boundary}")
    free = np.zeros(3 * NB)
    for b in range(SACRUM + 1, T12):  # L5 ... L1
        free[3 * b:3 * b + 3] = 1.0
    free[3 * ABDOMEN:3 * ABDOMEN + 2] = 1.0
    opt = model.opt.copy()
    opt[OPT_MODE] = MODE_POTTED
    opt[OPT_SACRUM_Z0] = q[3 * SACRUM + 1]
    return dataclasses.replace(model, boundary="potted", free=free, imass=free / model.mass, opt=opt)


def _abdominal_ties(mass: np.ndarray, q_ref: np.ndarray) -> np.ndarray:
    """Spring-dampers from the abdominal mass to T12-L5 (at their CGs) and to the pelvic floor."""
    m = mass[3 * ABDOMEN]
    k_total = m * (2.0 * math.pi * C.ABDOMEN_FREQUENCY_HZ) ** 2
    c_total = 2.0 * C.ABDOMEN_DAMPING_RATIO * math.sqrt(k_total * m)
    share_floor = C.ABDOMEN_PELVIC_FLOOR_SHARE
    levels = [BODY_NAMES.index(n) for n in C.ABDOMEN_TIE_LEVELS]
    pa = q_ref[3 * ABDOMEN:3 * ABDOMEN + 2]
    rows = []
    for b in levels:
        share = (1.0 - share_floor) / len(levels)
        r = np.zeros(2)
        d0 = pa - q_ref[3 * b:3 * b + 2] - r
        rows.append((b, r[0], r[1], d0[0], d0[1], share * k_total, share * c_total))
    # pelvic floor: directly below the abdominal centroid, at the sacrum CG height
    floor = np.array([pa[0], 0.0])
    r = floor - q_ref[3 * SACRUM:3 * SACRUM + 2]
    d0 = pa - floor
    rows.append((SACRUM, r[0], r[1], d0[0], d0[1], share_floor * k_total, share_floor * c_total))
    t = np.array(rows, dtype=float)
    out = np.zeros((len(rows), NTI))
    out[:, [TI_BODY, TI_RX, TI_RZ, TI_D0X, TI_D0Z, TI_K, TI_C]] = t
    return out


def _contact(mass: np.ndarray, free: np.ndarray, q_ref: np.ndarray, s: float, backrest: bool) -> np.ndarray:
    """Seat contact points, stiffness shared in proportion to the static load on each point. With a
    backrest an occupant whose CG lies behind the ischia leans on it (``solve.equilibrium``): the
    thigh point then takes ``constants.LEAN_THIGH_SHARE``."""
    pts = np.array(C.CONTACT_POINTS) * s
    m = mass[0::3]
    x = q_ref[0::3]
    w = m * np.maximum(free[0::3], free[1::3])
    x_cg = float(np.sum(w * x) / np.sum(w))
    xa, xb = pts[0, 0], pts[1, 0]
    share_b = (x_cg - xa) / (xb - xa)
    if backrest and share_b <= C.LEAN_THIGH_SHARE:
        share_b = C.LEAN_THIGH_SHARE
    if not 0.0 < share_b < 1.0:
        raise InputError(f"occupant CG x = {x_cg:.3f} m lies outside the seat contact points "
                         f"({xa:.3f}-{xb:.3f} m): the seated occupant would tip over")
    shares = (1.0 - share_b, share_b)
    cps = np.zeros((2, NCP))
    for k in range(2):
        cps[k, CP_RX:CP_RZ + 1] = pts[k] - q_ref[3 * SACRUM:3 * SACRUM + 2]
        cps[k, CP_KN] = C.CONTACT_STIFFNESS * shares[k]
        cps[k, CP_CN] = C.CONTACT_DAMPING * shares[k]
        cps[k, CP_KT] = C.CONTACT_SHEAR_STIFFNESS * shares[k]
        cps[k, CP_CT] = C.CONTACT_SHEAR_DAMPING * shares[k]
        cps[k, CP_Z0] = pts[k, 1]
        cps[k, CP_X0] = pts[k, 0]
    return cps


@lru_cache(maxsize=1)
def design_occupant_mass() -> float:
    """The seats' design occupant (kg): the seat-borne mass of the seated M50 model (pelvis and
    thighs, spine, abdomen, upper torso), which the stroking seat's limit load and the suspension's
    tuning default to (``seats.parameters``)."""
    return build_model("M50", "seated").total_mass
