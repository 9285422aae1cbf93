"""Every scalar model parameter, with its source. SI units unless the name says otherwise.

Tables live in ``lumbar_fmu/parameters/data/*.csv`` (each opens with a ``#`` line naming its source); scalars
live here. The model re-creates Cox's dissertation (Cox, C. A., *Computational Modeling of the Lumbar
Spine: Active Musculature and Intra-abdominal Pressure in Compressive Loading*, PhD dissertation,
Department of Biomedical Engineering, Duke University). Values marked *chosen* fill a gap the study
leaves open: each names the published value it rests on and is a named parameter that can be varied.

Frames and signs (Cox): sagittal plane, x anterior, z superior, pitch positive in flexion
(the top of a body moves anterior). The model origin is the sacrum CG.
"""
from __future__ import annotations

import math

from seats.parameters import GRAVITY_MAX, STANDARD_GRAVITY  # noqa: F401 (GRAVITY_MAX re-exported)

DEG = math.pi / 180.0

# --------------------------------------------------------------------------------------------------
# General
# --------------------------------------------------------------------------------------------------
#: Standard gravity (m/s^2), Cox (its one home is ``seats.parameters``, which the
#: seat models share); accepted gravity: the seated occupant GRAVITY_RANGE, the standing and potted
#: models and the seats alone 0-GRAVITY_MAX m/s^2.
GRAVITY = STANDARD_GRAVITY
#: Gravity the seated occupant accepts (m/s^2): LumbarSpine.fmu's ``gravity`` parameter range and the
#: API's check (``model.assembly.build_model``). Every variant (M50/F50/F85 x muscles x iap, activation
#: none/relaxed/tensed) must initialise at every value inside it, and does not near 0 or 30:
#: ``tools/gravity_range.py`` measured (0.05 m/s^2 grid, edges bisected) that the FMU's
#: initialisation (``fmi.native.occupant_engine.occupant_init``) succeeds for every variant on
#: 0.11-19.50 m/s^2 (the API's ``Simulation``, with its baseline fallback, on 0.06-19.50), and checked
#: every 0.01 m/s^2 of 0.5-19.5 with no refusal. Low edge: the seat contact is compression only;
#: at 0 it carries nothing, the occupant floats and its static posture is indeterminate (singular
#: tangent stiffness); below ~0.1 m/s^2 it is pressed in by microns, which one Newton step lifts off
#: (the tensed M50 and F85). High edge: with no active muscle (the IAP baseline, solved for every
#: activation) the trunk sags into flexion (F50 T11 8 deg at 18, 11 deg at 19.5 m/s^2), out of reach
#: of the static solve from the upright posture from 19.51 m/s^2 (F50, IAP on; the equilibrium
#: exists, stable, found by continuation); the bare spine buckles (tangent stiffness through zero)
#: at 22.7-26.1 m/s^2. Rounded inward with margin: 1-18 m/s^2 (0.1-1.8 g; the Moon's 1.62 and
#: Mars's 3.71 inside). Not a model constant: no model value was changed to widen it.
GRAVITY_RANGE = (1.0, 18.0)
#: Time a run lasts beyond its pulse unless told otherwise, so that late peaks are caught (s);
#: *Chosen*: a product default, not a model constant (`--duration` overrides it).
RUN_TAIL = 0.150

# --------------------------------------------------------------------------------------------------
# Upper torso (head, arms, thorax), Cox
# --------------------------------------------------------------------------------------------------
#: Upper torso point mass (kg), rigidly tied to T11. Cox (70 kg male, Zatsiorsky fractions).
TORSO_MASS = 18.94
#: Upper torso CG, anterior of the sacrum CG (m). Cox.
TORSO_X = 0.027
#: Upper torso CG, superior of the sacrum CG (m). Cox.
TORSO_Z = 0.45
#: Upper torso pitch inertia about its CG (kg m^2). *Chosen*: composite of de Leva (1996) male
#: segments (upper trunk 15.96 %, head+neck 6.94 %, both arms 9.88 % of 70 kg; sagittal radii of
#: gyration 50.5 %, 30.3 % and ~28 % of segment length; parallel-axis terms for the head CG ~0.20 m
#: above and the arm CGs ~0.10 m below the composite CG) gives 0.40 kg m^2 for 22.9 kg; scaled to the
#: study's 18.94 kg: 0.33 kg m^2.
TORSO_PITCH_INERTIA = 0.33

# --------------------------------------------------------------------------------------------------
# Trunk soft tissue (abdominal contents), Cox
# --------------------------------------------------------------------------------------------------
# The study carries ~8.6 kg of trunk soft tissue in finite-element solids. Here it is one lumped
# abdominal mass (2 translational DOF) anterior of the lumbar spine, tied through the passive tissue
# (mesentery, peritoneum, abdominal wall) by spring-dampers to each lumbar vertebra T12-L5 and, through
# the pelvic floor, to the pelvis. Its weight is therefore shared between the spine (via the ties) and
# the pelvis (via the pelvic floor), and it lags the skeleton in an impact as a wobbling mass.
#: Initial abdominal volume (m^3) and its fluid's density (kg/m^3): Cox (95 % water,
#: 5 % air). The abdominal contents are that fluid.
IAP_VOLUME = 8.67e-3
IAP_DENSITY = 993.36
#: Abdominal soft-tissue mass (kg): the IAP fluid, 8.67e-3 m^3 x 993.36 kg/m^3 = 8.612 kg (Cox),
#: the study's "about 8.6 kg of abdominal contents".
ABDOMEN_MASS = IAP_VOLUME * IAP_DENSITY
#: Abdominal-contents centroid (m, model frame). *Chosen*: the abdominal cavity centroid lies about
#: 7 cm anterior of the lumbar vertebral bodies (L3 CG x = 0.0174) and midway between the pelvic floor
#: and the diaphragm (T12/L1 level), i.e. near the L2/L3 disc height. Its height places the body
#: but changes no output: the ties act at the vertebral CGs and keep their rest vectors, and the
#: mass carries no moment (tests/unit/model/test_assembly.py shows the invariance).
ABDOMEN_X = 0.09
ABDOMEN_Z = 0.10
#: Vertical natural frequency of the abdominal mass on its ties (Hz). *Chosen*: the visceral mode of
#: the seated human body near 4-5 Hz in whole-body vibration (Kitazaki and Griffin 1997, J Sound Vib
#: 200:83-103; Mansfield 2005, Human Response to Vibration).
ABDOMEN_FREQUENCY_HZ = 4.5
#: Damping ratio of that mode. *Chosen*: apparent-mass fits of the seated body give ~0.3-0.5 for the
#: principal resonance (Kitazaki and Griffin 1997); 0.4.
ABDOMEN_DAMPING_RATIO = 0.4
#: Share of the tie stiffness carried by the pelvic floor; the rest is shared equally by the ties to
#: T12, L1, L2, L3, L4, L5. *Chosen*: half, as the viscera rest in the pelvic bowl.
ABDOMEN_PELVIC_FLOOR_SHARE = 0.5
#: Vertebrae the abdominal ties attach to (body names).
ABDOMEN_TIE_LEVELS = ("L5", "L4", "L3", "L2", "L1", "T12")

#: Paraspinal and psoas passive muscle carried by each lumbar vertebra, T12 ... L5 (kg), in the seated
#: occupant. The study's trunk soft tissue is passive muscle plus ~8.6 kg of abdominal contents
#: (Cox). *Chosen*: lumbar muscle cross-sections (Marras 2001 / McGill 1988 regressions: erector
#: spinae ~2 x 20 cm^2, multifidus ~2 x 8, quadratus lumborum ~2 x 5, psoas ~2 x 15; ~96 cm^2 in
#: all) over the 18 cm from T12 to S1 at 1.06 g/cm^3 (passive_muscle.csv) give ~1.8 kg, i.e. 0.3 kg
#: per level, tied rigidly to the vertebra it surrounds.
MUSCLE_MASS_PER_LEVEL = 0.30
#: AP offset of that muscle mass from the vertebral-body CG (m): the erector spinae lie ~5-6 cm
#: posterior and psoas ~2-3 cm anterolateral; weighted by cross-section about 3 cm posterior.
MUSCLE_MASS_X = -0.03
#: Pitch inertia of that mass about its own CG (kg m^2): a 0.3 kg slab ~10 cm deep and 3 cm high.
MUSCLE_MASS_PITCH_INERTIA = 0.30 * (0.10 ** 2 + 0.03 ** 2) / 12.0
#: Levels carrying it (body names).
MUSCLE_MASS_LEVELS = ("L5", "L4", "L3", "L2", "L1", "T12")

# --------------------------------------------------------------------------------------------------
# Trunk postural stiffness of the seated occupant
# --------------------------------------------------------------------------------------------------
# The bare osteoligamentous spine barely holds the torso (Crisco and Panjabi 1992: the bare lumbar
# spine buckles under ~90 N); in vivo the trunk muscles' tone and reflexes and the passive trunk
# tissues hold the seated posture. With the spine alone the seated model's lowest mode, the torso
# pitching forward on the lumbar chain, sits at 0.4 Hz (with the study's 6.77 N m/deg at every level
# it is unstable). This element is a rotational spring-damper between the pelvis and the T11/torso
# body that stands for that postural stiffness: it carries moment only, so every axial and shear
# load still passes through the spine; it lifts the pitch mode to 0.8 Hz.
#: Rotational stiffness (N m/rad). *Chosen*: 100 N m/rad (1.75 N m/deg), the order of the in-vivo
#: passive flexion stiffness of the relaxed lumbar torso (McGill et al. 1994, Spine 19:696, about
#: 1-2 N m/deg near neutral), well below the effective trunk stiffness of active subjects
#: (Moorhouse and Granata 2007, J Biomech 40:2177: several hundred N m/rad and more).
POSTURE_STIFFNESS = 100.0
#: Rotational damping (N m s/rad). *Chosen*: damping ratio ~0.3 of the seated torso's pitch mode
#: (torso pitch inertia about the pelvis ~ 4 kg m^2 on the stiffness above): 2*0.3*sqrt(100*4) = 12.
POSTURE_DAMPING = 12.0

# --------------------------------------------------------------------------------------------------
# Pelvis, buttocks and thighs of the seated occupant (the study leaves these open)
# --------------------------------------------------------------------------------------------------
#: Mass rigidly carried by the sacrum/pelvis body in the seated occupant (kg), besides the sacrum bone.
#: *Chosen*: de Leva (1996) male lower trunk 11.17 % of 70 kg (7.82 kg) plus half of both thighs
#: (14.16 % each: 9.91 kg), the share of thigh mass borne by the seat rather than the knees and feet.
PELVIS_MASS = 17.73
#: CG of that mass relative to the sacrum CG (m). *Chosen*: lower-trunk CG ~5 cm anterior, 6 cm below
#: S2; thigh CG 17 cm anterior of the hip (de Leva 41 % of a 0.42 m thigh), thighs horizontal.
PELVIS_X = 0.145
PELVIS_Z = -0.071
#: Pitch inertia of that mass about its own CG (kg m^2). *Chosen*: pelvis segment (de Leva r 0.1 m)
#: plus half-thigh masses and their parallel-axis terms, rounded.
PELVIS_PITCH_INERTIA = 0.30

# --------------------------------------------------------------------------------------------------
# Buttock/thigh soft-tissue contact with the seat pan (compression only; the occupant can lift off)
# --------------------------------------------------------------------------------------------------
#: Contact points relative to the sacrum CG (m): ischial tuberosities and mid-thigh.
#: *Chosen*: ischial tuberosities ~10 cm below and 5 cm anterior of S2 in sitting; thigh support
#: ~25 cm anterior (mid-thigh on the seat cushion front).
CONTACT_POINTS = ((0.05, -0.10), (0.25, -0.09))
#: Total normal stiffness (N/m). Van Toen et al. 2012 (buttock tissue under vertical impact, 85-305
#: kN/m): midpoint 195 kN/m. Shared between the points in proportion to their static load, so that
#: the occupant sinks evenly into the tissue under gravity (no initial pitch).
CONTACT_STIFFNESS = 195.0e3
#: Total normal damping (N s/m). Van Toen et al. 2012 (1.75-5.25 kN s/m): midpoint.
CONTACT_DAMPING = 3.5e3
#: Total fore-aft (shear) stiffness and damping of the tissue restraint (N/m, N s/m). *Chosen*:
#: soft-tissue shear stiffness about a quarter of the normal stiffness (Vannah and Childress 1996
#: indentor data on buttock tissue give shear moduli ~ 1/4-1/3 of the compressive response).
CONTACT_SHEAR_STIFFNESS = 50.0e3
CONTACT_SHEAR_DAMPING = 1.0e3
#: Coulomb limit of the fore-aft restraint: |F_shear| <= mu * F_normal. *Chosen*: skin/clothing on a
#: seat pan, mu ~0.4-0.6 (Zhang and Mak 1999); 0.5.
CONTACT_FRICTION = 0.5

# --------------------------------------------------------------------------------------------------
# Backrest: an upright seat back in contact with the torso (compression only, with friction)
# --------------------------------------------------------------------------------------------------
#: Contact point on the back (m): at the height of the upper torso's CG, this far behind the line
#: of the thoracic vertebral bodies. *Chosen*: vertebral body centre to posterior wall ~1.5 cm, canal
#: ~1.7 cm, lamina and spinous process ~3-4 cm (Panjabi et al. 1991, Spine 16:888, thoracic
#: dimensions), skin and muscle over the spinous processes ~1-2 cm: 8 cm.
BACKREST_DEPTH = 0.08
BACKREST_GAP = 0.0  # gap between the back and the backrest at rest (m): touching, carrying nothing
#: Thigh point's share of the seat contact of an occupant leaning on the backrest (CG behind the
#: ischia). *Chosen*: leaning back, the ischial tuberosities carry nearly all of it.
LEAN_THIGH_SHARE = 0.05
#: Normal stiffness and damping of the back on the backrest (N/m, N s/m). *Chosen*: the occupant's
#: soft tissue on a rigid seat surface, the same law as the buttocks' contact (Van Toen et al. 2012,
#: midpoints of 85-305 kN/m and 1.75-5.25 kN s/m): the 14 CFR 25.562 test seat and military vehicle
#: seats have rigid or thinly padded backs.
BACKREST_STIFFNESS = 195.0e3
BACKREST_DAMPING = 3.5e3
#: Friction coefficient of the back on the backrest: clothing on a seat surface, as the seat contact
#: (Zhang and Mak 1999: 0.4-0.6).
BACKREST_FRICTION = 0.5
BACKREST_GAP_RANGE = (0.0, 0.10)  # accepted ranges: gap (m), stiffness (N/m), damping (N s/m), friction
BACKREST_STIFFNESS_RANGE = (10.0e3, 1.0e6)
BACKREST_DAMPING_RANGE = (0.0, 2.0e4)
BACKREST_FRICTION_RANGE = (0.0, 1.0)

# --------------------------------------------------------------------------------------------------
# Postural control: closed-loop activation on top of the activation state (seated, with muscles)
# --------------------------------------------------------------------------------------------------
#: Proportional and derivative gains of the trunk's posture feedback (activation per rad, per rad/s):
#: Geyer and Herr 2010 (IEEE Trans Neural Syst Rehabil Eng 18:263, the stance leg's trunk (HAT)
#: posture control, k_p = 1/(30 deg), k_d = 0.2 s), extensors up and flexors down, bounded 0-1.
POSTURE_KP = 1.0 / math.radians(30.0)
POSTURE_KD = 0.2
#: Neural delay of the feedback (s). Radebold et al. 2000 (Spine 25:947): trunk muscles of healthy
#: subjects switched on 70 ms after a sudden load release (the agonists switched off at 53 ms).
POSTURE_DELAY = 0.070
# --------------------------------------------------------------------------------------------------
# Shock dose (ISO 2631-5:2004 from the model's own lumbar compressive stress; analysis.dose)
# --------------------------------------------------------------------------------------------------
#: An excursion of dynamic compressive stress ends, and its peak enters the dose, when the stress has
#: fallen to this fraction of its peak (or below zero). *Chosen*: ISO 2631-5 ends a peak at the
#: response's zero crossing, but a spine loaded by its muscles returns to its static load slowly and
#: from above, so that slams seconds apart would merge into one peak; at a tenth of the peak the
#: excursion's contribution to the sixth-power sum is complete to 1e-6.
DOSE_END_FRACTION = 0.1
# --------------------------------------------------------------------------------------------------
# Intervertebral joints (Cox), seven: L5S1, L4L5, L3L4, L2L3, L1L2, T12L1, T11T12
# --------------------------------------------------------------------------------------------------
#: Rate scale factor of the compressive stiffness (Cox: Brinckmann 1988 scaled by ~2 to
#: blast rates; sensitivity_ranges.csv ComSF 1.5-2.5).
COM_SF = 2.0
#: Per-level compressive stiffness follows E*A/L of subject_scaling.csv (Brinckmann 1988), M50 column,
#: T12/L1 ... L4/L5. L5/S1, absent there, is slightly softer than the upper levels (Cox):
#: *chosen* 0.9 x L4/L5. T11/T12, also absent, is *chosen* as T12/L1 x 0.93, the endplate-area step
#: per level at the thoracolumbar junction (Panjabi et al. 1992, Spine 17:299).
L5S1_AXIAL_FACTOR = 0.9
T11T12_AREA_FACTOR = 0.93
#: Quasi-static linear-region compressive stiffness of the T12/L1 joint (N/m), before COM_SF.
#: CALIBRATED (Cox, chapter 5) so that the potted-spine experiment gives T12/L1 peaks of 924 N at
#: D = 3 mm and 4809 N with 34.5 J at the failure D. See ``lumbar_fmu/calibration.py`` for the
#: procedure and the values it reached; the rest of the levels scale with REL_COMPRESSION_STIFFNESS.
K_COMPRESSION_QS_T12L1 = 3.420e6
#: Toe region of the compressive law (m): stiffness ramps from the tension stiffness at zero to the
#: linear-region stiffness over this compression. *Chosen*: 0.5 mm, the low-load toe of lumbar
#: motion-segment compression curves (Brinckmann et al. 1988; Markolf 1972: stiffening over the
#: first ~0.5 mm, up to a few hundred N).
COMPRESSION_TOE = 0.5e-3
#: Tensile stiffness as a fraction of the compressive linear-region stiffness. *Chosen*: Cox
#: ("much softer than compression"); lumbar FSU tensile stiffness is roughly an order of
#: magnitude below compressive (Markolf 1972, J Bone Joint Surg 54A:511; Pintar et al. 1992).
TENSION_RATIO = 0.1
#: Axial and AP-shear damper (N s/m). *Chosen*: the translational joint damper of the de Jager
#: (1996) cervical multibody model, which the study's DMPtSF scales (sensitivity_ranges.csv).
C_AXIAL = 1000.0
C_SHEAR = 1000.0
#: AP shear stiffness (N/m): Cox, scaled from a cervical model by endplate area.
#: Cervical C4-C5 anterior shear stiffness 62 N/mm (Moroney et al. 1988, J Biomech 21:769) over a
#: cervical endplate of ~2.0 cm^2 (Panjabi et al. 1991, Spine 16:861): 31 N/mm per cm^2 of endplate.
K_SHEAR_PER_AREA = 62.0e3 / 2.0  # N/m per cm^2
SHEAR_SF = 1.0
#: Endplate areas per joint: subject_scaling.csv (Brinckmann 1988), M50 column, T12/L1 ... L4/L5.
#: L5/S1: *chosen* equal to L4/L5 (S1 and L5 endplates are of similar size); T11/T12: T12/L1 x
#: T11T12_AREA_FACTOR.
#: Flexion/extension stiffness of L5/S1 (N m/deg): the combined Adams 1980/1991/1994 value, M50
#: (Cox, subject_scaling.csv).
K_BEND_NM_PER_DEG = 6.77
#: Flexion/extension stiffness of T11/T12 ... L4/L5 (N m/deg), linear. The study gives no value for
#: these levels. CALIBRATED (calibration.py): with 6.77 N m/deg at every level the lordotic chain bows
#: under the sacral push and its force-displacement response softens, which cannot meet both
#: failure targets (4809 N with 34.5 J). The calibrated value is of the order of a disc's rotational
#: stiffness from its rate-scaled axial stiffness spread over the endplate (k_axial x depth^2 / 12
#: ~ 7e6 N/m x 1e-4 m^2 ~ 12 N m/deg) plus the ligaments' Adams stiffness, and consistent with the
#: rise of flexion stiffness under compressive preload (Janevic et al. 1991, Spine 16:206).
K_BEND_UPPER_NM_PER_DEG = 32.30
BEND_SF = 1.0
#: L5/S1 bending is nonlinear (Cox, after Adams): M = k0 phi + (k - k0) phi^3 / (3 phi_ref^2),
#: so the tangent stiffness rises from k0 in the neutral zone to the Adams stiffness k at phi_ref.
#: *Chosen*: k0 = 0.25 k and phi_ref = 10 deg, the flexion at which Adams et al. (1980, Spine 5:245)
#: loaded lumbar joints to their elastic limit.
L5S1_NEUTRAL_ZONE_FRACTION = 0.25
L5S1_PHI_REF = 10.0 * DEG
#: Rotational damper (N m s/rad). *Chosen*: the axial joint's viscous time constant (C_AXIAL over the
#: linear-region axial stiffness, ~0.15 ms) times the upper-level bending stiffness (~1800 N m/rad):
#: each joint then behaves as one Kelvin-Voigt material in all three directions.
C_BEND = 0.25
DMPT_SF = 1.0
DMPR_SF = 1.0

# --------------------------------------------------------------------------------------------------
# Active muscles (Cox): Hill-type strands of data/muscle_strands.csv, groups of
# data/muscle_groups.csv. F = F0 [a f_l f_v + f_pe + d v/vmax], F0 = PCSA sigma_max (both sides).
# --------------------------------------------------------------------------------------------------
#: Maximal isometric stress (Pa). Cox (sensitivity_ranges.csv IsostressSF 0.25-0.75 MPa).
SIGMA_MAX = 0.5e6
#: Activation time constants (s), first-order dynamics. Cox, Table 5.
TAU_ACTIVATION = 0.015
TAU_DEACTIVATION = 0.040
#: Winters-type force-length: f_l = exp(-((L/L0 - 1)/sk)^2). sk: sensitivity_ranges.csv (Winters).
FL_SHAPE_SK = 0.4
#: Force-velocity (Winters; Hill hyperbola): shortening f_v = (1 + v~)/(1 - v~/fvsh), v~ = v/vmax,
#: zero at v = -vmax; lengthening f_v = (1 + fvml v~/fvsh)/(1 + v~/fvsh), rising to fvml.
#: fvml 1.5, fvsh 0.3: sensitivity_ranges.csv (Winters).
FV_MAX_LENGTHENING = 1.5
FV_SHAPE = 0.3
#: Maximal shortening velocity in optimal lengths per second. The study's edotmax = 0.5 "1/s" cannot
#: be a strain rate of 0.5 L0/s: Winters-type models give 4-10 L0/s for skeletal muscle (Winters and
#: Stark 1985, IEEE TBME 32:826; Winters 1990). Read as 0.5 m/s over the study's ~0.1 m muscle
#: elements it is 5 L0/s, which is what we use: vmax = EDOTMAX * EDOTMAX_LENGTH_SCALE * L0.
EDOTMAX = 0.5
EDOTMAX_LENGTH_SCALE = 10.0  # 1/m: 1 / (0.1 m reference element length)
#: Optimal length: the strand length in the reference (upright, unloaded) posture, as trunk models
#: commonly set it (Stokes and Gardner-Morse 1999; Christophy et al. 2012 at neutral).
#: Passive force-length (Thelen 2003, J Biomech Eng 125:70): f_pe = (exp(kpe (l~-1)/e0) - 1) /
#: (exp(kpe) - 1) for l~ > 1, kpe 4, e0 0.6.
FPE_KPE = 4.0
FPE_E0 = 0.6
#: Parallel fibre damping, in F0 per vmax (Millard et al. 2013, J Biomech Eng 135:021005: 0.1).
FIBRE_DAMPING = 0.1
PCSA_SF = 1.0
ISOSTRESS_SF = 1.0
#: The strands are evaluated every MUSCLE_UPDATE_EVERY internal steps and their forces held in
#: between (multirate): at the 50 us seated step, every 100 us, a 10 kHz update of forces whose
#: activation changes over 15-40 ms and whose lengths change over milliseconds. It halves the cost
#: of the musculature; the tests bound its effect against the continuous SciPy reference.
MUSCLE_UPDATE_EVERY = 2

# --------------------------------------------------------------------------------------------------
# Passive trunk tissue (Cox): Ogden rubber with a five-term Prony series
# (passive_muscle.csv, Hedenstierna and Halldin 2008), lumped into two columns in parallel with the
# spine between the pelvis and the T11/torso body: posterior (paraspinal muscle) and anterior
# (abdominal wall). Each column: axial stiffness k = 3 G A / L (incompressible, nu 0.49 ~ 0.5) per
# relaxation term, with G_inf the Ogden initial shear modulus mu = mu1 alpha1 / 2 = 96.7 kPa.
# --------------------------------------------------------------------------------------------------
OGDEN_MU1 = 13337.0
OGDEN_ALPHA1 = 14.5
#: Cross-sections of the two columns (m^2). *Chosen*: lumbar paraspinal muscle (erector spinae,
#: multifidus, quadratus lumborum) ~2 x 25 cm^2 at L3 (Marras et al. 2001); abdominal wall (rectus,
#: obliques, transversus) ~2 x 15 cm^2 (McGill et al. 1988).
TISSUE_AREA_POSTERIOR = 50e-4
TISSUE_AREA_ANTERIOR = 30e-4
#: Column end points on the pelvis and on the T11/torso body (m, model frame, reference posture).
#: *Chosen*: posterior over the erector spinae mass 5 cm behind the vertebral bodies, from the sacral
#: crest to T11; anterior from the pubic crest to the lower ribs along the abdominal wall.
TISSUE_POSTERIOR = ((-0.05, 0.02), (-0.07, 0.24))
TISSUE_ANTERIOR = ((0.09, -0.06), (0.11, 0.26))
PASS_STIFF_SF = 1.0
ELR_SF = 1.0  # scales the viscous (Prony) terms: energy loss ratio

# --------------------------------------------------------------------------------------------------
# Intra-abdominal pressure (Cox)
# --------------------------------------------------------------------------------------------------
#: The abdominal volume and fluid density (IAP_VOLUME, IAP_DENSITY) are given with the abdominal
#: mass above.
#: Elastic compliance of the abdomen from E and nu (Cox): bulk modulus K = E/(3(1-2 nu)).
IAP_E = 78.96e3
IAP_NU = 0.33
#: Baseline pressure (Pa), equilibrated before any dynamic load: Cox (IAPinit 933.26).
IAP_BASELINE = 933.26
#: Diaphragm and pelvic-floor centres (m, model frame): the pressure pushes them apart along the
#: line between them with area A = V0 / H. *Chosen*: 6 cm anterior of the spine, the diaphragm dome
#: at T11/T12 (z 0.22) and the pelvic floor 2 cm below the sacrum CG: H = 0.24 m, A = 0.036 m^2, within
#: the 250-400 cm^2 cross-section of the adult abdominal cavity (Cobb et al. 2005 report 933 Pa).
IAP_DIAPHRAGM = (0.06, 0.22)
IAP_FLOOR = (0.06, -0.02)
#: Abdominal-wall coupling: the volume the wall takes in per newton of abdominal muscle tension
#: (EO, IO, RA), set so that every abdominal group fully active at optimal length raises IAP by
#: IAP_MAX_RISE. *Chosen*: 8 kPa, the order of the IAP of maximal abdominal bracing (Cholewicki,
#: Juluru and McGill 1999, J Biomech 32:13; Hodges et al. 2005, J Biomech 38:1873: 5-15 kPa).
IAP_MAX_RISE = 8.0e3

# --------------------------------------------------------------------------------------------------
# Potted-spine experiment (Cox, chapter 5)
# --------------------------------------------------------------------------------------------------
#: Sacral displacement pulse d(t) = D sin^2(pi t / T) for 0 <= t <= T (Cox, chapter 5).
POTTED_PULSE_DURATION = 0.024
#: Sub-failure case: D = 3 mm (Cox, chapter 5).
POTTED_SUBFAILURE_D = 3.0e-3
#: Failure case: D reaching the study's failure peak of 4809 N (CALIBRATED, see calibration.py).
POTTED_FAILURE_D = 12.818e-3
#: Calibration targets (Cox, chapter 5): the study's values, which the calibration reached.
TARGET_SUBFAILURE_PEAK = 924.0
TARGET_FAILURE_PEAK = 4809.0
TARGET_FAILURE_ENERGY = 34.5
TARGET_FAILURE_RISK = 0.41
#: The study's per-level trend of the sub-failure peaks: compression rises from T12/L1 to L5/S1,
#: "about 930-1200 N" (Cox, chapter 5).
STUDY_SUBFAILURE_LEVEL_RANGE = (930.0, 1200.0)
#: The study's whole-model sub-failure predictions (Cox, chapter 5.3.2):
#: T12/L1 peaks of M50 relaxed, M50 tensed, F85 relaxed, and the M50 relaxed value the study sets
#: the F85 one against (N). Validation references, not calibration targets.
STUDY_SUBFAILURE_RELAXED = 245.0
STUDY_SUBFAILURE_TENSED = 2487.0
STUDY_SUBFAILURE_F85_RELAXED = 1266.0
STUDY_SUBFAILURE_M50_RELAXED_VS_F85 = 258.0
#: T12/L1 compression of the tensed M50 under gravity alone, standing (Cox, chapter 7, via issue
#: 13): 2623 N, a 7 % risk.
STUDY_GRAVITY_TENSED_T12L1 = 2623.0

# --------------------------------------------------------------------------------------------------
# Injury risk and criteria (Cox)
# --------------------------------------------------------------------------------------------------
#: T12/L1 Weibull, M50: P = 1 - exp(-(F/s)^k). 50 % risk at 5237 N.
RISK_SHAPE_M50 = 3.199
RISK_SCALE_M50 = 5873.0
#: The study's 50 % T12/L1 force (N), the activation optimisation's compression limit (Cox,
#: chapter 3).
T12L1_COMPRESSION_LIMIT = 5237.0
#: DRIz single-DOF model (Cox).
DRI_OMEGA = 52.9
DRI_ZETA = 0.224
#: DRIz levels: 18 is about 5 % spinal injury risk; NATO AEP-55 limit 17.7.
DRI_5PCT = 18.0
DRI_AEP55_LIMIT = 17.7
#: 14 CFR 25.562 lumbar criterion: pelvis-lumbar compression at most 6672 N (1500 lbf).
FAA_LUMBAR_LIMIT = 6672.0

# --------------------------------------------------------------------------------------------------
# Muscle activation optimisation (Cox, chapter 3)
# --------------------------------------------------------------------------------------------------
#: Torso CG AP displacement allowed at the optimised posture (m): Cox, chapter 3.
TORSO_AP_LIMIT = 3.0e-3
#: Start and bounds of the relaxed (min sum a^2) and tensed (max sum F) optimisations: Cox, chapter 3.
RELAXED_START, RELAXED_BOUNDS = 0.15, (0.001, 0.25)
TENSED_START, TENSED_BOUNDS = 0.01, (0.001, 1.0)

# --------------------------------------------------------------------------------------------------
# Numerics and validity
# --------------------------------------------------------------------------------------------------
#: Fraction of the critical step an internal step may take (``solve/timestep.py``: the critical step
#: of the integrator's exact linear step map at the model's stiffest tangents). *Chosen*: 0.9, the
#: default time-step scale factor of explicit finite-element codes (LS-DYNA *CONTROL_TIMESTEP
#: TSSFAC = 0.9). Every model gets the largest of NICE_STEPS within it (M50 relaxed seated: 50 us
#: of a 62.5 us critical step; M50 bare potted: 20 us of 25.2 us).
STEP_SAFETY = 0.9
#: Steps offered (s): they divide 1 ms, so a 1 ms communication step is a whole number of steps.
NICE_STEPS = (1e-4, 5e-5, 4e-5, 2.5e-5, 2e-5, 1e-5, 5e-6, 4e-6, 2.5e-6, 2e-6, 1e-6)
#: Accepted internal step (s).
DT_RANGE = (1e-7, 2e-4)
#: Longest run accepted (s).
MAX_DURATION = 60.0
#: Largest seat acceleration magnitude accepted (m/s^2): 500 g, beyond any survivable seat pulse
#: (ejection seats and crash pulses stay under ~50 g; blast seat-pan peaks reach a few hundred g).
MAX_SEAT_ACCELERATION = 500.0 * GRAVITY
#: Joint compression beyond which the lumped joint law is outside its data (m): past 6 mm of the
#: ~10 mm disc height the law is extrapolated (a warning, and the FMU's ``valid`` output).
MAX_JOINT_COMPRESSION = 6.0e-3

# --------------------------------------------------------------------------------------------------
# The model's valid range: a state beyond it is an error at onset (kernels.integrator.out_of_range)
# --------------------------------------------------------------------------------------------------
#: Largest joint compression or distraction (m): the height of a lumbar disc, ~10 mm (Pooni,
#: Hukins, Harris et al. 1986, Spine 11:57: lumbar disc heights 8-12 mm). Compressed that far the
#: endplates meet (the vertebrae fracture first: the study's 50 % T12/L1 load needs ~1 mm); pulled
#: that far the disc and ligaments have torn.
JOINT_DEFORMATION_LIMIT = 10.0e-3
#: Lowest intra-abdominal pressure (Pa, gauge): vacuum, one standard atmosphere below ambient.
IAP_MIN = -101325.0
#: Largest body acceleration (m/s^2): ten times the largest accepted seat input (500 g). A body the
#: seat drives through soft tissue and viscoelastic joints cannot exceed it while the model holds.
BODY_ACCELERATION_LIMIT = 10.0 * MAX_SEAT_ACCELERATION
