"""Index layout of the lane kernels (``lane_dynamics``, ``lane_integrator``): LANES cases of one
model structure side by side, every per-case quantity a row of LANES values.

Two flat float64 arrays per block of LANES cases, row ``r`` of lane ``b`` at ``r * LANES + b``
(structure of arrays: the loops over the lanes are innermost and LLVM vectorises them):

- the slab ``S`` (written): the integrator state of every lane in the single-case layout (``y``
  NSTATE rows, ``acc`` NQ, ``out`` NOUT, ``track`` NTRACK: rows 0 ... NCORE), the force kernel's
  work (the bodies' cos and sin), the velocity estimate, temporaries, the state each lane ended
  in (S_FIN ...), its state at rest (S_REST ...), its status and its last step;
- the parameters ``P`` (read only): each lane's model arrays (``model.assembly.Model.arrays``) as
  rows, the fixed-size ones at the P_* rows below, the tables (ties, contact points, strands,
  tissue columns, the Prony factors) after them at offsets of their own (``off``, OFF_*).

One flat array each, with rows at fixed multiples of the (compile-time) lane count: LLVM then sees
every access of a loop as one object at constant distances, so that it vectorises the lane loops
with a single overlap check against ``P``. LANES is at least 16: LLVM does not vectorise a loop of
fewer constant iterations when it needs such a check.
"""
from __future__ import annotations

from seats.parameters import NSP

from .layout import NB, NG, NJ, NJG, NJL, NMP, NOPT, NOUT, NPRONY, NQ, NSTATE, NTRACK, NIP

#: cases per block (the vectorised loops' trip count); chosen by ``benchmarks/bench_lanes.py``
LANES = 16

# the slab
S_Y = 0
S_ACC = S_Y + NSTATE
S_OUT = S_ACC + NQ
S_TRACK = S_OUT + NOUT
NCORE = S_TRACK + NTRACK          # a lane's whole integrator state: rows 0 ... NCORE
S_CS = NCORE                      # cos (NB), then sin (NB) of every body's pitch
S_VP = S_CS + 2 * NB              # the velocity estimate the dampers see (NQ)
S_TMP = S_VP + NQ                 # temporaries of one loop (NTMP)
NTMP = 16
S_FIN = S_TMP + NTMP              # the state each lane ended in (NCORE)
S_REST = S_FIN + NCORE            # each lane's state at rest (NCORE), to park a finished lane
S_STATUS = S_REST + NCORE         # 0: running or ended normally; k: left the valid range at step k
S_END = S_STATUS + 1              # the lane's last step (a lane whose END is 0 holds no case)
S_DONE = S_END + 1                # 1 once the lane has ended (its state is in S_FIN)
NSLAB = S_DONE + 1

# the parameters: the fixed-size arrays
P_MASS = 0
P_IMASS = P_MASS + NQ
P_JG = P_IMASS + NQ               # NJ x NJG, row-major
P_JL = P_JG + NJ * NJG            # NJ x NJL
P_OPT = P_JL + NJ * NJL
P_MUS = P_OPT + NOPT
P_IAP = P_MUS + NMP
P_FACTORS = P_IAP + NIP           # exp(-dt/tau_act), exp(-dt/tau_deact), exp(-dt NLAG/delay)
P_SEAT = P_FACTORS + 3            # NSP
P_AREA = P_SEAT + NSP             # each joint's endplate area (JL_AREA), rows in joint order
NPFIXED = P_AREA + NJ

# the gathered kinematics ``K`` (rows of LANES, read only while the forces are summed): the
# positions, velocity estimates, cos and sin of the pitches, and activations, copied from the slab
# so that a loop that reads a body chosen at run time never writes the array it reads from (LLVM
# does not vectorise a loop that writes rows of an array it reads at distances unknown to it)
K_Q = 0
K_V = K_Q + NQ
K_C = K_V + NQ
K_S = K_C + NB
K_ACT = K_S + NB
NK = K_ACT + NG

# an element's contributions ``X`` (rows of LANES): a two-point element's force and the moments on
# its two bodies, in the order the generalized forces take them (fx, fz, moment on a; fx, fz,
# moment on b), then scratch
X_A = 0
X_B = 3
X_F = 6
X_W = 7   # scratch rows X_W ... NX
NX = 24

# the tables' offsets (rows of P) and sizes, in ``off``
(OFF_TIES, OFF_CPS, OFF_STRANDS, OFF_TISSUE, OFF_DECAY, OFF_GAIN, OFF_NTIES, OFF_NCPS, OFF_NSTRANDS,
 OFF_NTISSUE, OFF_ROWS) = range(11)
NOFF = 11

# the structure every lane of a batch shares, in ``flags``
FL_FULL, FL_SEAT, FL_POTTED, FL_BACK, FL_CONTROL, FL_IAP = range(6)
NFLAGS = 6

assert NTMP >= 12 and NPRONY * 2 <= 2 * NTMP and NG < NTMP
