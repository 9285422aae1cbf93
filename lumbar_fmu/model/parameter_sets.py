"""The model's tunable parameter sets, with the constants as defaults: what the sensitivity study
varies (``study_parameters``) and what the calibration solves for."""
from __future__ import annotations

from dataclasses import dataclass

from ..parameters import constants as C


@dataclass(frozen=True)
class JointParameters:
    """Tunable joint-law parameters (defaults from ``constants``); the sensitivity study varies them."""

    k_compression_qs: float = C.K_COMPRESSION_QS_T12L1
    compression_toe: float = C.COMPRESSION_TOE
    com_sf: float = C.COM_SF
    tension_ratio: float = C.TENSION_RATIO
    shear_sf: float = C.SHEAR_SF
    k_bend_upper: float = C.K_BEND_UPPER_NM_PER_DEG / C.DEG  # N m/rad, T11/T12 ... L4/L5
    bend_sf: float = C.BEND_SF
    dmpt_sf: float = C.DMPT_SF
    dmpr_sf: float = C.DMPR_SF


@dataclass(frozen=True)
class MuscleParameters:
    """Tunable muscle, tissue and IAP parameters (defaults from ``constants``)."""

    pcsa_sf: float = C.PCSA_SF
    isostress_sf: float = C.ISOSTRESS_SF
    edotmax: float = C.EDOTMAX
    fvml: float = C.FV_MAX_LENGTHENING
    fvsh: float = C.FV_SHAPE
    sk: float = C.FL_SHAPE_SK
    pass_stiff_sf: float = C.PASS_STIFF_SF
    elr_sf: float = C.ELR_SF
    disp_sf: tuple = (1.0, 1.0, 1.0)
    iap_baseline: float = C.IAP_BASELINE


@dataclass(frozen=True)
class BodyParameters:
    """Body mass and geometry knobs of the sensitivity study (Cox, chapter 4): offsets of the
    vertebral CGs in X (m, anterior positive; ``cg_dx`` per body Sacrum, L5 ... L1, T12, T11: the
    bone's mass point moves, the joints and attachments stay), of the upper torso CG (m), and scale
    factors on the vertebral masses and pitch inertias."""

    cg_dx: tuple = (0.0,) * 8
    torso_dx: float = 0.0
    torso_dz: float = 0.0
    vmass_sf: float = 1.0
    inert_sf: float = 1.0
