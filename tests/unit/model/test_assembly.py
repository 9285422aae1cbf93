"""Model assembly: where the constants put the bodies, and what does not depend on them."""
import dataclasses

import numpy as np

from lumbar_fmu.kernels import layout as L
from lumbar_fmu.model.assembly import build_model
from lumbar_fmu.solve.simulation import Simulation


def test_the_abdomens_height_changes_no_output():
    # moving the abdominal centroid up 5 cm (reference posture, tie rest vectors rebuilt) leaves
    # every output of a seated impact run unchanged: the ties act at the vertebral CGs with their
    # rest vectors, and the abdomen carries no moment
    from lumbar_fmu.model import assembly

    base = build_model("M50", "seated", muscles=True, iap=True, activation=np.full(11, 0.02))
    q = base.q_ref.copy()
    q[3 * L.ABDOMEN + 1] += 0.05
    moved = dataclasses.replace(base, q_ref=q, ties=assembly._abdominal_ties(base.mass, q))
    ain = np.zeros((2001, 2))
    ain[:, 0] = 98.0665 * np.sin(np.pi * np.arange(2001) * 5e-5 / 0.05) * (np.arange(2001) * 5e-5 < 0.05)
    outs = []
    for m in (base, moved):
        sim = Simulation(m)
        rec = np.zeros((2000, L.NOUT))
        assert sim.advance(ain, rec=rec) == 0
        outs.append(rec)
    loads = slice(L.OUT_FZ, L.OUT_MY + L.NJ)
    assert np.max(np.abs(outs[0][:, loads] - outs[1][:, loads])) < 1e-6 * np.max(np.abs(outs[0][:, loads]))
    assert np.max(np.abs(outs[0][:, L.OUT_IAP] - outs[1][:, L.OUT_IAP])) < 1e-6 * np.max(outs[0][:, L.OUT_IAP])


def test_the_upper_torso_sits_where_the_study_puts_it():
    # 18.94 kg, 2.7 cm anterior and 45 cm superior of the sacrum CG (Cox), lumped into T11
    m = build_model("M50", "seated")
    t11 = m.q_ref[3 * L.T11:3 * L.T11 + 2]
    torso = t11 + m.opt[L.OPT_TORSO_RX:L.OPT_TORSO_RZ + 1]
    assert np.allclose(torso, [0.027, 0.45], atol=1e-12)
