"""The model's bodies, joints and muscle groups by name (Cox), in kernel order.

Body ``j`` and ``j + 1`` meet at joint ``j`` (the lower body first); the FMU contract lists the
joints top down (``CONTRACT_JOINTS``). ``kernels.layout`` gives each name its array index.
"""
from __future__ import annotations

#: Bodies, bottom up: the sacrum/pelvis, the vertebrae, T11 with the upper torso, the abdominal
#: contents (Cox).
BODY_NAMES = ("Sacrum", "L5", "L4", "L3", "L2", "L1", "T12", "T11", "Abdomen")
#: Intervertebral joints, bottom up (kernel order).
JOINT_NAMES = ("L5S1", "L4L5", "L3L4", "L2L3", "L1L2", "T12L1", "T11T12")
#: The same joints top down, as the FMU contract and the JSON outputs list them.
CONTRACT_JOINTS = tuple(reversed(JOINT_NAMES))
#: The eleven muscle groups of the study (Cox), in the contract's order.
GROUPS = ("EXTOBL", "INTOBL", "RECTABD", "THMULT", "LUMULT", "LOPLU", "ILPLU", "LOPTH", "ILPTH",
          "PSOAS", "QULUM")
