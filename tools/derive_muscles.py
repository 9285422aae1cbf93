"""Derive the sagittal muscle strands (``lumbar_fmu/parameters/data/muscle_strands.csv``) from MyoTorso.

Source: ``lumbar_fmu/parameters/data/myotorso/`` (MyoTorso, Walia et al. 2025, a MuJoCo conversion of the
Christophy et al. 2012 OpenSim lumbar model; Apache-2.0, attribution in its NOTICE.md).

Procedure (documented in the CSV header too):

1. Each MyoTorso spatial tendon (right side; the left mirrors it) is a fascicle. Its first and last
   sites are its origin and insertion; via-points and wrapping are dropped (straight lines).
2. Fascicle prefix -> the study's 11 groups: EO -> EXTOBL, IO -> INTOBL, rect_abd -> RECTABD,
   MF -> LUMULT, LTpL -> LOPLU, IL_L1..L4 -> ILPLU, LTpT -> LOPTH, IL_R5..R12 -> ILPTH, Ps -> PSOAS,
   QL -> QULUM. MyoTorso has no thoracic multifidus: THMULT is constructed (see below).
3. MyoTorso bodies -> model bodies: sacrum (pelvis) -> Sacrum; lumbar5..lumbar1 -> L5..L1; torso
   (thorax, T1-T12 and ribs) -> T11, which carries the upper torso ("strands that insert above T12
   attach to the torso mass"); the abdominal-wall helper body Abdomen -> Sacrum (the aponeurosis and
   linea alba carry that pull to the pubis).
4. Sites move with their body: each body keeps its MyoTorso offset from an anchor that both models
   share (pelvis and Abdomen: the L5/S1 disc centre; lumbarN: its inferior disc centre; torso: the
   T12/L1 disc centre), in the sacrum frame of the standing posture (x anterior, z superior).
5. The lateral coordinate is kept (``y``: right of the midline) so that the sagittal projection of a
   strand's force is F * L_sagittal / L_3D, and the female ischium breadth can widen the pelvic sites.
6. The rectus abdominis runs on the anterior abdominal wall: its pelvic end is a via point
   RA_VIA_ANTERIOR in front of the L3/L4 disc (fixed to the pelvis), the rest a constant length.
7. Fascicles of the same group between the same two bodies are lumped into one strand at their
   force-weighted mean attachment points; ``weight`` is the share of the group's MyoTorso maximal
   force it carries (the group PCSA of muscle_groups.csv is split by it).

Thoracic multifidus (THMULT), constructed: fascicles from the T11 spinous process (5 cm posterior,
1 cm inferior of the T11 body centre) to the L1 and L2 mamillary processes (3.5 cm posterior of their
body centres), 1.5 cm lateral; thoracic multifidus fascicles span two to four segments (Macintosh,
Valencia and Bogduk 1986, Clin Biomech 1:196).

Run from the repository root: python tools/derive_muscles.py
"""
from __future__ import annotations

import csv
import math
import re
import xml.etree.ElementTree as ET
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MYO = ROOT / "lumbar_fmu" / "parameters" / "data" / "myotorso"
OUT = ROOT / "lumbar_fmu" / "parameters" / "data" / "muscle_strands.csv"
GEOM = ROOT / "lumbar_fmu" / "parameters" / "data" / "spine_geometry.csv"

BODY = {"sacrum": "Sacrum", "Abdomen": "Sacrum", "lumbar5": "L5", "lumbar4": "L4", "lumbar3": "L3",
        "lumbar2": "L2", "lumbar1": "L1", "torso": "T11"}
#: Rectus abdominis via point: anterior abdominal wall in front of the L3/L4 disc centre (m). RA
#: moment arms at L3/L4 of about 8-11 cm (McGill, Patt and Norman 1988, J Biomech 21:329; Jorgensen
#: et al. 2001, Clin Biomech 16:182).
RA_VIA_ANTERIOR = 0.095
ANCHOR_JOINT = {"sacrum": "L5S1", "Abdomen": "L5S1", "lumbar5": "L5S1", "lumbar4": "L4L5",
                "lumbar3": "L3L4", "lumbar2": "L2L3", "lumbar1": "L1L2", "torso": "T12L1"}


#: MyoTorso fascicle-name pattern -> group (step 2 of the module docstring)
GROUP_PATTERNS = ((r"EO", "EXTOBL"), (r"IO", "INTOBL"), (r"rect_abd", "RECTABD"), (r"MF", "LUMULT"),
                  (r"LTpL", "LOPLU"), (r"LTpT", "LOPTH"), (r"IL_L\d", "ILPLU"), (r"IL_R\d", "ILPTH"),
                  (r"Ps", "PSOAS"), (r"QL", "QULUM"))


def group_of(name: str) -> str | None:
    """The study's group of a MyoTorso fascicle, or None for a fascicle it does not use."""
    return next((g for pat, g in GROUP_PATTERNS if re.match(pat, name)), None)


def _rot(a, v):
    c, s = math.cos(a), math.sin(a)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def body_frames(root):
    """World (sacrum-frame) origin and rotation of every MyoTorso body, and each site's 3D place."""
    frames = {}
    sites = {}

    def walk(b, p, ang):
        name = b.get("name")
        frames[name] = (p, ang)
        for s in b.findall("site"):
            x, y, z = (float(t) for t in s.get("pos").split())
            wx, wy = _rot(ang, (x, y))
            sites[s.get("name")] = (name, p[0] + wx, p[1] + wy, z)
        for c in b.findall("body"):
            pos = [float(t) for t in c.get("pos").split()]
            d = _rot(ang, (pos[0], pos[1]))
            e = c.get("euler")
            walk(c, (p[0] + d[0], p[1] + d[1]), ang + (float(e.split()[2]) if e else 0.0))

    for b in root.findall("body"):
        walk(b, (0.0, 0.0), 0.0)
    return frames, sites


def main() -> None:
    chain = ET.parse(MYO / "myotorso_chain.xml").getroot()
    assets = ET.parse(MYO / "myotorso_assets.xml").getroot()
    frames, sites = body_frames(chain)
    joints = {r["name"]: (float(r["x"]), float(r["z"])) for r in csv.DictReader(
        ln for ln in GEOM.read_text().splitlines() if not ln.startswith("#")) if r["kind"] == "joint"}
    bodies_xyz = {r["name"]: (float(r["x"]), float(r["z"])) for r in csv.DictReader(
        ln for ln in GEOM.read_text().splitlines() if not ln.startswith("#")) if r["kind"] == "body"}
    # MyoTorso anchors (world): pelvis/Abdomen: lumbar5 origin; lumbarN: own origin; torso: T12 mesh
    tf_p, tf_a = frames["torso"]
    t12 = [g for g in chain.iter("geom") if g.get("mesh") == "torso_geom_1_thoracic12_s"][0]
    lx, ly = (float(t) for t in t12.get("pos").split()[:2])
    d = _rot(tf_a, (lx, ly))
    myo_anchor = {"sacrum": frames["lumbar5"][0], "Abdomen": frames["lumbar5"][0],
                  "torso": (tf_p[0] + d[0], tf_p[1] + d[1])}
    for n in ("lumbar5", "lumbar4", "lumbar3", "lumbar2", "lumbar1"):
        myo_anchor[n] = frames[n][0]

    def model_point(site):
        body, wx, wy, wz = sites[site]
        ax, ay = myo_anchor[body]
        jx, jz = joints[ANCHOR_JOINT[body]]
        return BODY[body], jx + (wx - ax), jz + (wy - ay), wz

    forces = {g.get("tendon").replace("_tendon", ""): float(g.get("gainprm").split()[2])
              for g in assets.iter("general") if g.get("tendon")}
    lumps = defaultdict(list)
    extra = defaultdict(float)
    for sp in assets.iter("spatial"):
        name = sp.get("name").replace("_tendon", "")
        if not name.endswith("_r") and not name.endswith("_R"):
            continue
        grp = group_of(name)
        if grp is None:
            continue
        ss = [el.get("site") for el in sp if el.tag == "site"]
        o, i = model_point(ss[0]), model_point(ss[-1])
        if o[0] == i[0]:
            continue  # both ends on one model body: no action between bodies
        # order the pair bottom-up so lumping is independent of the source's site order
        order = ["Sacrum", "L5", "L4", "L3", "L2", "L1", "T12", "T11"]
        if order.index(o[0]) > order.index(i[0]):
            o, i = i, o
        lumps[(grp, o[0], i[0])].append((forces[name], o, i, name))

    # rectus abdominis: MyoTorso's straight pubis-ribcage line passes ~6.5 cm anterior of L3/L4 here,
    # but the muscle lies on the anterior abdominal wall. Its pelvic end becomes a via point on the
    # wall, RA_VIA_ANTERIOR in front of the L3/L4 disc centre (fixed to the pelvis, which takes the
    # pull through the rectus sheath); the via-to-pubis segment adds a constant length.
    key = ("RECTABD", "Sacrum", "T11")
    (f, o, i, n), = lumps[key]
    jx, jz = joints["L3L4"]
    via = ("Sacrum", jx + RA_VIA_ANTERIOR, jz, o[3])
    extra[key] = math.dist((o[1], o[2]), (via[1], via[2]))
    lumps[key] = [(f, via, i, n)]

    # constructed thoracic multifidus (see module docstring)
    t11 = bodies_xyz["T11"]
    for lev in ("L1", "L2"):
        b = bodies_xyz[lev]
        lumps[("THMULT", lev, "T11")].append(
            (1.0, (lev, b[0] - 0.035, b[1], 0.015), ("T11", t11[0] - 0.05, t11[1] - 0.01, 0.015),
             f"constructed_{lev}"))

    totals = defaultdict(float)
    for (grp, _, _), fas in lumps.items():
        totals[grp] += sum(f for f, *_ in fas)
    rows = []
    for (grp, bo, bi), fas in sorted(lumps.items()):
        w = sum(f for f, *_ in fas)
        mean = lambda k, e: sum(f * x[e][k] for f, *x in [(f, o, i) for f, o, i, _ in fas]) / w
        ox = sum(f * o[1] for f, o, i, _ in fas) / w
        oz = sum(f * o[2] for f, o, i, _ in fas) / w
        oy = sum(f * abs(o[3]) for f, o, i, _ in fas) / w
        ix = sum(f * i[1] for f, o, i, _ in fas) / w
        iz = sum(f * i[2] for f, o, i, _ in fas) / w
        iy = sum(f * abs(i[3]) for f, o, i, _ in fas) / w
        _ = mean
        rows.append([grp, bo, f"{ox:.5f}", f"{oz:.5f}", f"{oy:.5f}", bi, f"{ix:.5f}", f"{iz:.5f}",
                     f"{iy:.5f}", f"{extra[(grp, bo, bi)]:.5f}", f"{w / totals[grp]:.5f}", len(fas),
                     " ".join(n for *_, n in fas)])
    with OUT.open("w", newline="") as f:
        f.write("# Sagittal muscle strands of the 11 groups, derived from MyoTorso (Walia et al. 2025; "
                "Christophy et al. 2012; Apache-2.0, see myotorso/NOTICE.md) by tools/derive_muscles.py "
                "(procedure in its docstring). Right side; each strand stands for the bilateral pair. "
                "Origin/insertion in the model frame at the reference posture (m): x anterior, z superior "
                "of the sacrum CG, y lateral (right). extra_length: constant path length beyond the "
                "sagittal strand (RA via point). weight: share of the group's MyoTorso maximal force.\n")
        w = csv.writer(f)
        w.writerow(["group", "origin_body", "ox", "oz", "oy", "insertion_body", "ix", "iz", "iy",
                    "extra_length", "weight", "fascicles", "myotorso_names"])
        w.writerows(rows)
    print(f"{len(rows)} strands from {sum(len(v) for v in lumps.values())} fascicles")
    for g in sorted(totals):
        print(f"  {g}: MyoTorso maximal force {totals[g]:.0f} N per side")


if __name__ == "__main__":
    main()
