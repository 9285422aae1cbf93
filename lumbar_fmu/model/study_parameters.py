"""How each of the sensitivity study's 28 variables (``parameters.study_variables``) sets the
model's parameter sets (``JointParameters``, ``MuscleParameters``, ``BodyParameters``)."""
from __future__ import annotations

import dataclasses

from ..errors import InputError
from ..parameters import constants as C
from ..parameters.anatomy import BODY_NAMES
from ..parameters.study_variables import study_variables
from .parameter_sets import BodyParameters, JointParameters, MuscleParameters

#: variable -> (parameter set, field); the CG variables move one body (see BodyParameters)
_JOINTS = {"ComSF": "com_sf", "BendSF": "bend_sf", "ShearSF": "shear_sf", "DMPtSF": "dmpt_sf",
           "DMPrSF": "dmpr_sf"}
_MUSCLES = {"PCSASF": "pcsa_sf", "edotmax": "edotmax", "fvml": "fvml", "fvsh": "fvsh", "sk": "sk",
            "PassStiffSF": "pass_stiff_sf", "ELR": "elr_sf", "IAPinit": "iap_baseline"}
_CG = {"CGL5": "L5", "CGL4": "L4", "CGL3": "L3", "CGL2": "L2", "CGL1": "L1", "CGT12": "T12",
       "CGT11": "T11"}
#: the table gives the maximum isometric stress in Pa; the model scales its SIGMA_MAX
_ISOSTRESS = "IsostressSF"


def model_parameters(values: dict[str, float]) -> tuple[JointParameters, MuscleParameters,
                                                          BodyParameters]:
    """Parameter sets for the study-variable ``values`` (any subset; the rest stay nominal)."""
    table = {v.name: v for v in study_variables()}
    unknown = sorted(set(values) - set(table))
    if unknown:
        raise InputError(f"unknown study variable(s) {', '.join(unknown)}: accepted {', '.join(table)}")
    joints: dict = {}
    muscles: dict = {}
    cg_dx = [0.0] * 8
    body: dict = {}
    disp = [1.0, 1.0, 1.0]
    for name, value in values.items():
        value = float(value)
        if name in _JOINTS:
            joints[_JOINTS[name]] = value
        elif name in _MUSCLES:
            muscles[_MUSCLES[name]] = value
        elif name == _ISOSTRESS:
            muscles["isostress_sf"] = value / C.SIGMA_MAX
        elif name in _CG:
            cg_dx[BODY_NAMES.index(_CG[name])] = value - table[name].nominal
        elif name in ("dispSFx", "dispSFy", "dispSFz"):
            disp["xyz".index(name[-1])] = value
        elif name == "torsox":
            body["torso_dx"] = value
        elif name == "torsoz":
            body["torso_dz"] = value
        elif name == "VmassSF":
            body["vmass_sf"] = value
        elif name == "InertSF":
            body["inert_sf"] = value
    muscles["disp_sf"] = tuple(disp)
    return (dataclasses.replace(JointParameters(), **joints),
            dataclasses.replace(MuscleParameters(), **muscles),
            dataclasses.replace(BodyParameters(), cg_dx=tuple(cg_dx), **body))
