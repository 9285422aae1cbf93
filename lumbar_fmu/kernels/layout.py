"""Index layout of the flat arrays the kernels work on. Module-level ints are compile-time
constants for Numba.

Bodies (planar: x, z, pitch each), from the bottom up (``parameters.anatomy`` names them). Joint
``j`` joins body ``j`` (lower) and body ``j + 1`` (upper); its loads are expressed in the lower
body's joint frame.
"""
from __future__ import annotations

from seats.elements import NSTATE as NSEAT
from seats.elements import ST_E, ST_P, ST_S, ST_V

from ..parameters.anatomy import BODY_NAMES, GROUPS, JOINT_NAMES

# Bodies
SACRUM, L5, L4, L3, L2, L1, T12, T11, ABDOMEN = range(9)
NB = 9

# Joints, bottom up (kernel order)
NJ = 7
J_L5S1, J_T12L1 = 0, 5
assert len(BODY_NAMES) == NB and len(JOINT_NAMES) == NJ and JOINT_NAMES[J_T12L1] == "T12L1"

# Joint geometry columns: lever from lower CG to joint centre, lever from upper CG to joint centre
# (both in body frames at reference pitch 0), joint-frame axial tilt alpha (rad, anterior positive).
JG_RLO_X, JG_RLO_Z, JG_RUP_X, JG_RUP_Z, JG_ALPHA, JG_CA, JG_SA = range(7)  # CA/SA: cos, sin alpha
NJG = 7

# Joint law columns (PHI0: rest angle of the bending law, set by the posture hold of equilibrium.py;
# AREA: the endplate area (m^2) the compressive stress of the shock dose is taken over)
(JL_KC, JL_TOE, JL_KT, JL_CAX, JL_KS, JL_CS, JL_KB, JL_KB0, JL_PHIREF, JL_CB, JL_PHI0, JL_AREA) = range(12)
NJL = 12

# Abdominal ties: body index, lever on that body (body frame), rest vector abdomen - attachment,
# stiffness, damping.
TI_BODY, TI_RX, TI_RZ, TI_D0X, TI_D0Z, TI_K, TI_C = range(7)
NTI = 7

# Seat contact points on the pelvis: lever (body frame), normal k and c, shear k and c, seat-surface
# height and fore-aft anchor at rest (world, with the seat pan at its rest position).
CP_RX, CP_RZ, CP_KN, CP_CN, CP_KT, CP_CT, CP_Z0, CP_X0 = range(8)
NCP = 8

# Options vector
(OPT_G, OPT_MODE, OPT_MU, OPT_TORSO_RX, OPT_TORSO_RZ, OPT_SACRUM_Z0, OPT_ACCEL_INPUT,
 OPT_POSTURE_K, OPT_POSTURE_C) = range(9)
# the model's valid range (constants.JOINT_DEFORMATION_LIMIT, IAP_MIN, BODY_ACCELERATION_LIMIT)
OPT_MAX_DEFORMATION, OPT_MIN_IAP, OPT_MAX_ACCELERATION = 9, 10, 11
# Backrest (seated): on (1/0), contact lever on the T11/torso body (body frame, m), surface position
# (world x at rest, m; NaN until ``integrator.start_state`` places it at the rest posture, then
# the backrest carries nothing at rest), gap at rest (m), normal stiffness and damping, friction.
(OPT_BACK_ON, OPT_BACK_RX, OPT_BACK_RZ, OPT_BACK_X0, OPT_BACK_GAP, OPT_BACK_K, OPT_BACK_C,
 OPT_BACK_MU) = range(12, 20)
# Postural control (seated, with the musculature): on (1/0), proportional gain (1/rad), derivative
# gain (s/rad), neural delay (s)
OPT_CTL_ON, OPT_CTL_KP, OPT_CTL_KD, OPT_CTL_DELAY = range(20, 24)
# the shock dose: the fraction of its peak at which an excursion of stress ends (analysis.dose)
OPT_DOSE_END = 24
NOPT = 25
MODE_SEATED, MODE_POTTED = 0, 1

# Work buffer of the force kernel: cos and sin of every body's pitch
NWORK = 2 * NB

# Muscle groups (Cox), in the contract's order
NG = 11
assert len(GROUPS) == NG

# Muscle strands: origin body and lever, insertion body and lever (body frames), lateral offset
# squared, constant extra path length, F0 (both sides), 1/optimal length, 1/vmax, group, abdominal
(ST_BO, ST_OX, ST_OZ, ST_BI, ST_IX, ST_IZ, ST_DY2, ST_EXTRA, ST_F0, ST_INV_L0, ST_INV_VMAX,
 ST_GROUP, ST_ABD) = range(13)
NST = 13

# Muscle parameters vector: Winters/Thelen/Millard shape parameters, time constants, target
# activations of the 11 groups
(MP_SK, MP_FVML, MP_FVSH, MP_KPE, MP_E0, MP_DAMP, MP_TAU_ACT, MP_TAU_DEACT, MP_INV_SK,
 MP_INV_FVSH, MP_KPE_E0, MP_INV_PE) = range(12)  # the last four: derived, for the kernel's speed
MP_U = 12
# the postural controller's weight of its torso and lumbar channels on each group's activation
# (+1: the group corrects a flexion error, -1: an extension error, 0: not on that channel)
MP_CTL_TORSO = MP_U + NG
MP_CTL_LUMBAR = MP_CTL_TORSO + NG
NMP = MP_CTL_LUMBAR + NG

# Passive tissue columns: end a (body, lever), end b (body, lever), rest length, long-term stiffness,
# five Prony stiffnesses and rates
(TS_BA, TS_AX, TS_AZ, TS_BB, TS_BX, TS_BZ, TS_L0, TS_KINF) = range(8)
TS_K = 8
TS_BETA = 13
NTS = 18
NPRONY = 5

# Intra-abdominal pressure parameters
(IP_ON, IP_KV, IP_AREA, IP_DX, IP_DZ, IP_FX, IP_FZ, IP_VREF, IP_LAMBDA, IP_PREF) = range(10)
NIP = 10

# State vector: positions (3 NB), velocities (3 NB), driver (z, vz, x, vx), DRI oscillator (x, v)
NQ = 3 * NB
IQ, IV = 0, NQ
IDRV = 2 * NQ
DRV_Z, DRV_VZ, DRV_X, DRV_VX = IDRV, IDRV + 1, IDRV + 2, IDRV + 3
IDRI = IDRV + 4
IACT = IDRI + 2                     # NG activations
ITIS = IACT + NG                    # 2 x NPRONY Prony branch forces (N)
ITIS_L = ITIS + 2 * NPRONY          # 2 column lengths at the last step (m)
IMC = ITIS_L + 2                    # muscle cache: generalized forces (NQ), group tensions (NG),
NMC = NQ + NG + 1                   #   abdominal-wall tension, from the last strand evaluation
ISTEP = IMC + NMC                   # internal steps since the last strand evaluation
ISEAT = ISTEP + 1                   # seat: the state of seats.elements (pan displacement rel.
#                                     floor (m, up), its rate, plastic stroke (m, down), energy (J))
SEAT_S, SEAT_V, SEAT_P, SEAT_E = ISEAT + ST_S, ISEAT + ST_V, ISEAT + ST_P, ISEAT + ST_E
# postural control: the delayed commands of its two channels (torso pitch, lumbar curvature), each
# through NLAG first-order stages, then the reference torso pitch and curvature (rad, the rest posture)
ICTL = ISEAT + NSEAT
NLAG = 4
ICTL_REF = ICTL + 2 * NLAG
NCTL = 2 * NLAG + 2
NSTATE = ICTL + NCTL
IXS = IACT                          # the extra states the force kernel reads

# Instantaneous outputs: joint loads (Fz, Fx, My for each joint, kernel order), then the rest
OUT_FZ, OUT_FX, OUT_MY = 0, NJ, 2 * NJ
OUT_SEAT_FZ = 3 * NJ
OUT_TORSO_AZ = OUT_SEAT_FZ + 1
OUT_PELVIS_AZ = OUT_SEAT_FZ + 2
OUT_DRIVER_Z = OUT_SEAT_FZ + 3
OUT_ENERGY = OUT_SEAT_FZ + 4
OUT_DRI_X = OUT_SEAT_FZ + 5
OUT_COMPRESSION = OUT_SEAT_FZ + 6  # NJ: joint compression (m)
OUT_MUSCLE = OUT_COMPRESSION + NJ  # NG: group tension (N, both sides)
OUT_IAP = OUT_MUSCLE + NG          # intra-abdominal pressure (Pa, gauge)
OUT_TISSUE = OUT_IAP + 1           # 2: passive column tension (N)
OUT_SEAT = OUT_TISSUE + 2          # seat: pan displacement (m), pan rate (m/s), pan absolute
(OUT_SEAT_S, OUT_SEAT_V, OUT_PAN_AZ, OUT_SEAT_FEL, OUT_STROKE, OUT_EABS, OUT_BOTTOM,
 OUT_SEAT_ACC) = range(OUT_SEAT, OUT_SEAT + 8)  # acceleration, element force (N), stroke, energy, bottomed, rel. acc.
# Load paths (NJ each): the axial force that crosses the cut at each joint through the muscle
# strands, the passive tissue columns, the intra-abdominal pressure and the abdominal ties, on the
# part above the cut (bodies j + 1 ... T11; the abdomen counts below), along the joint's axis,
# compression positive (a strand in tension pulls the upper part down: a negative share). With the
# joint's own Fz they sum to the whole axial load across the cut (kernels/dynamics.py).
OUT_PATH_MUSCLE = OUT_SEAT + 8
OUT_PATH_TISSUE = OUT_PATH_MUSCLE + NJ
OUT_PATH_IAP = OUT_PATH_TISSUE + NJ
OUT_PATH_ABDOMEN = OUT_PATH_IAP + NJ
OUT_PATH_TOTAL = OUT_PATH_ABDOMEN + NJ  # NJ: the sum of the five, the whole axial load across the cut
# the backrest's force on the torso (normal, forward positive; friction, up positive; N) and the
# postural controller's delayed commands (activation change of a flexion-correcting group; torso
# and lumbar channels)
OUT_BACK_FN = OUT_PATH_TOTAL + NJ
OUT_BACK_FT = OUT_BACK_FN + 1
OUT_CTL_TORSO = OUT_BACK_FN + 2
OUT_CTL_LUMBAR = OUT_BACK_FN + 3
NOUT = OUT_BACK_FN + 4

# Running quantities since t = 0 (the FMU's peaks, risk, DRIz come from these)
TR_PEAK_FZ = 0               # NJ: max compression
TR_T_FZ = NJ                 # NJ: time of it
TR_PEAK_FX = 2 * NJ          # NJ: shear of largest magnitude (signed)
TR_PEAK_MY = 3 * NJ          # NJ: moment of largest magnitude (signed)
TR_DRI_XMAX = 4 * NJ         # max DRI compression (m)
TR_ENERGY = TR_DRI_XMAX + 1  # work of T12/L1 compression over the driver displacement (J)
TR_ENERGY_AT_PEAK = TR_DRI_XMAX + 2
TR_MAX_COMPRESSION = TR_DRI_XMAX + 3  # NJ: largest compression of each joint (m)
TR_PEAK_IAP = TR_MAX_COMPRESSION + NJ
TR_MIN_IAP = TR_PEAK_IAP + 1
TR_SEAT_FEL = TR_MIN_IAP + 1       # largest seat element force (N)
TR_BOTTOM = TR_SEAT_FEL + 1        # 1 once the seat bottomed or reached an end stop
TR_MIN_FZ = TR_BOTTOM + 1          # NJ: min axial force (largest tension, N)
TR_MAX_FX = TR_MIN_FZ + NJ         # NJ: max and min shear (N), max and min moment (N m)
TR_MIN_FX = TR_MAX_FX + NJ
TR_MAX_MY = TR_MIN_FX + NJ
TR_MIN_MY = TR_MAX_MY + NJ
TR_T_FX = TR_MIN_MY + NJ           # NJ: time of the shear of largest magnitude (s)
TR_T_MY = TR_T_FX + NJ             # NJ: time of the moment of largest magnitude (s)
TR_TORSO_AZ = TR_T_MY + NJ         # torso vertical acceleration of largest magnitude (signed, m/s^2)
TR_T_TORSO = TR_TORSO_AZ + 1       # its time (s)
TR_PELVIS_AZ = TR_T_TORSO + 1      # pelvis vertical acceleration of largest magnitude (signed)
# the shock dose (analysis.dose): per joint its axial force at rest (N), the sum of the sixth powers
# of the completed peaks of dynamic compressive stress (MPa^6) and the peak of the current one (MPa)
TR_FZ_REST = TR_PELVIS_AZ + 1
TR_DOSE6 = TR_FZ_REST + NJ
TR_DOSE_PEAK = TR_DOSE6 + NJ
NTRACK = TR_DOSE_PEAK + NJ
