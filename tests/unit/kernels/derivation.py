"""An independent derivation of the planar occupant's equations of motion, for the tests.

Written from the model's physical description (Cox, the assembly's documented
element laws), not from the kernels: every body is a sympy.physics.mechanics rigid body in the
sagittal plane with coordinates (x, z, pitch) of its CG; every element (the seven joints in their
lower body's tilted joint frame, the postural spring, the abdominal ties, the buttock contacts with
their Coulomb-limited restraint, gravity) is a load on points and frames; Kane's method forms the
mass matrix and the forcing. The seat's pan is a particle on its element over the moving floor
(Newton's second law in the floor's frame). Numbers (masses, levers, stiffnesses) come from an
assembled model's arrays; the equations are sympy's.
"""
from __future__ import annotations

import numpy as np
import sympy as sp
from sympy.physics import mechanics as me

from lumbar_fmu.kernels import layout as L

_CACHE: dict = {}


def _axial(delta, kc, toe, kt):
    """Axial joint law: linear tension (kt); a toe over ``toe`` whose tangent ramps kt -> kc; linear."""
    return sp.Piecewise((kt * delta, delta <= 0),
                        (kt * delta + (kc - kt) * delta ** 2 / (2 * toe), delta < toe),
                        (kc * delta - (kc - kt) * toe / 2, True))


def _bend(phi, kb, kb0, phiref):
    """Bending law: linear, or k0 phi + (k - k0) phi^3 / (3 phi_ref^2) at L5/S1."""
    if phiref <= 0:
        return kb * phi
    return kb0 * phi + (kb - kb0) * phi ** 3 / (3 * phiref ** 2)


def equations(model) -> dict:
    """Lambdified generalized accelerations of ``model`` (an assembled ``Model``) and the joint
    loads, as functions of (q, u, driver (z, vz, x, vx), driver acceleration)."""
    key = id(model)
    if key in _CACHE:
        return _CACHE[key]
    nb = L.NB
    q = me.dynamicsymbols(f"q0:{3 * nb}")
    u = me.dynamicsymbols(f"u0:{3 * nb}")
    drv = sp.symbols("dz dvz dx dvx")
    a_drv = sp.Symbol("adrv")
    N = me.ReferenceFrame("N")  # x anterior, z superior, y = z x x (lateral); flexion about +y
    O = me.Point("O")
    O.set_vel(N, 0)
    frames, cgs, bodies = [], [], []
    potted = model.opt[L.OPT_MODE] == L.MODE_POTTED
    for b in range(nb):
        f = N.orientnew(f"B{b}", "Axis", [q[3 * b + 2], N.y])
        f.set_ang_vel(N, u[3 * b + 2] * N.y)
        p = O.locatenew(f"G{b}", q[3 * b] * N.x + q[3 * b + 1] * N.z)
        p.set_vel(N, u[3 * b] * N.x + u[3 * b + 1] * N.z)
        frames.append(f)
        cgs.append(p)
        m, inertia = float(model.mass[3 * b]), float(model.mass[3 * b + 2])
        bodies.append(me.RigidBody(f"body{b}", p, f, m, (me.inertia(f, 1, inertia, 1), p)))
    loads = []
    g = float(model.opt[L.OPT_G])
    for b in range(nb):
        loads.append((cgs[b], -float(model.mass[3 * b]) * g * N.z))

    def point_on(b, lever, name):
        """The point of body b at its body-frame lever (x, z)."""
        p = cgs[b].locatenew(name, lever[0] * frames[b].x + lever[1] * frames[b].z)
        p.v2pt_theory(cgs[b], N, frames[b])
        return p

    def coincident(b, where, name):
        """The point of body b that coincides with the point ``where`` now."""
        p = cgs[b].locatenew(name, where.pos_from(cgs[b]))
        p.v2pt_theory(cgs[b], N, frames[b])
        return p

    qd_subs = {sp.diff(q[i], me.dynamicsymbols._t): u[i] for i in range(3 * nb)}
    joint_loads = []
    for j in range(L.NJ):
        lo, up = j, j + 1
        jg, jl = model.jg[j], model.jl[j]
        p_lo = point_on(lo, (jg[L.JG_RLO_X], jg[L.JG_RLO_Z]), f"Plo{j}")
        p_up = point_on(up, (jg[L.JG_RUP_X], jg[L.JG_RUP_Z]), f"Pup{j}")
        jf = frames[lo].orientnew(f"J{j}", "Axis", [float(jg[L.JG_ALPHA]), frames[lo].y])
        d = p_up.pos_from(p_lo)
        ux, uz = d.dot(jf.x), d.dot(jf.z)
        uxd = sp.diff(ux, me.dynamicsymbols._t).subs(qd_subs)
        uzd = sp.diff(uz, me.dynamicsymbols._t).subs(qd_subs)
        phi = q[3 * up + 2] - q[3 * lo + 2] - float(jl[L.JL_PHI0])
        fz = _axial(-uz, jl[L.JL_KC], jl[L.JL_TOE], jl[L.JL_KT]) - jl[L.JL_CAX] * uzd
        fx = jl[L.JL_KS] * ux + jl[L.JL_CS] * uxd
        my = _bend(phi, jl[L.JL_KB], jl[L.JL_KB0], jl[L.JL_PHIREF]) + jl[L.JL_CB] * (u[3 * up + 2] - u[3 * lo + 2])
        force = fz * jf.z - fx * jf.x  # on the upper body, at its joint point
        loads += [(p_up, force), (coincident(lo, p_up, f"Q{j}"), -force),
                  (frames[up], -my * N.y), (frames[lo], my * N.y)]
        joint_loads += [fz, fx, my]
    # postural stiffness between pelvis and T11
    mp = (model.opt[L.OPT_POSTURE_K] * (q[3 * L.T11 + 2] - q[3 * L.SACRUM + 2])
          + model.opt[L.OPT_POSTURE_C] * (u[3 * L.T11 + 2] - u[3 * L.SACRUM + 2]))
    loads += [(frames[L.T11], -mp * N.y), (frames[L.SACRUM], mp * N.y)]
    # abdominal ties: a spring-damper from a point of body b to the abdomen's CG, rest vector d0
    a = L.ABDOMEN
    for k, t in enumerate(model.ties):
        b = int(t[L.TI_BODY])
        p = point_on(b, (t[L.TI_RX], t[L.TI_RZ]), f"T{k}")
        e = cgs[a].pos_from(p) - (t[L.TI_D0X] * N.x + t[L.TI_D0Z] * N.z)
        ed = cgs[a].vel(N) - p.vel(N)
        f = t[L.TI_K] * e + t[L.TI_C] * ed
        loads += [(cgs[a], -f), (p, f)]
    # the buttock contacts: compression only, Coulomb-limited fore-aft restraint
    pan_z = drv[0] + sp.Symbol("s_seat")
    pan_v = drv[1] + sp.Symbol("v_seat")
    seat_fz = 0
    if not potted:
        for k, c in enumerate(model.cps):
            p = point_on(L.SACRUM, (c[L.CP_RX], c[L.CP_RZ]), f"C{k}")
            pz, px = p.pos_from(O).dot(N.z), p.pos_from(O).dot(N.x)
            vz, vx = p.vel(N).dot(N.z), p.vel(N).dot(N.x)
            pen = c[L.CP_Z0] + pan_z - pz
            fn_raw = c[L.CP_KN] * pen + c[L.CP_CN] * (pan_v - vz)
            fn = sp.Piecewise((sp.Max(fn_raw, 0), pen > 0), (0, True))
            ft_raw = -(c[L.CP_KT] * (px - c[L.CP_X0] - drv[2]) + c[L.CP_CT] * (vx - drv[3]))
            lim = model.opt[L.OPT_MU] * fn
            ft = sp.Piecewise((0, pen <= 0), (sp.Min(sp.Max(ft_raw, -lim), lim), True))
            loads.append((p, ft * N.x + fn * N.z))
            seat_fz += fn
    # passive tissue: two columns from a pelvis point to a T11 point, tension F = k_inf (L - L0) plus
    # the Prony branch forces (states, given as the symbols pr0, pr1)
    prony = sp.symbols("pr0 pr1")
    for k, col in enumerate(model.tissue):
        pa = point_on(int(col[L.TS_BA]), (col[L.TS_AX], col[L.TS_AZ]), f"Ta{k}")
        pb = point_on(int(col[L.TS_BB]), (col[L.TS_BX], col[L.TS_BZ]), f"Tb{k}")
        d = pb.pos_from(pa)
        length = sp.sqrt(d.dot(d))
        f = col[L.TS_KINF] * (length - col[L.TS_L0]) + prony[k]
        loads += [(pa, f * d / length), (pb, -f * d / length)]
    # intra-abdominal pressure: V = A h - lambda T_abd, p = p_ref + kv (V_ref - V), pushing the
    # diaphragm (on T11) and the pelvic floor (on the sacrum) apart with p A along their line
    t_abd = sp.Symbol("t_abd")
    iap = model.iap
    if model.full and iap[L.IP_ON] != 0:
        pd = point_on(L.T11, (iap[L.IP_DX], iap[L.IP_DZ]), "Dia")
        pf = point_on(L.SACRUM, (iap[L.IP_FX], iap[L.IP_FZ]), "Flo")
        d = pd.pos_from(pf)
        h = sp.sqrt(d.dot(d))
        pressure = iap[L.IP_PREF] + iap[L.IP_KV] * (iap[L.IP_VREF] - (iap[L.IP_AREA] * h - iap[L.IP_LAMBDA] * t_abd))
        loads += [(pd, pressure * iap[L.IP_AREA] * d / h), (pf, -pressure * iap[L.IP_AREA] * d / h)]
    else:
        pressure = sp.Integer(0)
    kd = [sp.diff(q[i], me.dynamicsymbols._t) - u[i] for i in range(3 * nb)]
    km = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    km.kanes_equations(bodies, loads)
    mm = km.mass_matrix  # diagonal here: each body's coordinates are its own CG's
    forcing = km.forcing
    args = (q, u, drv, a_drv, sp.Symbol("s_seat"), sp.Symbol("v_seat"), prony, t_abd)
    out = {"mass_matrix": sp.lambdify(args, mm, "numpy"), "forcing": sp.lambdify(args, forcing, "numpy"),
           "joint_loads": sp.lambdify(args, sp.Matrix(joint_loads), "numpy"),
           "seat_fz": sp.lambdify(args, seat_fz, "numpy"), "iap": sp.lambdify(args, pressure, "numpy"),
           "potted": potted}
    _CACHE[key] = out
    return out


def strand_forces(model, q, v, act) -> tuple[np.ndarray, np.ndarray, float]:
    """The muscle strands by direct geometry: generalized forces (3 NB), group tensions (N, both
    sides) and the abdominal-wall tension (N). Each strand pulls its origin and insertion points
    toward each other along their sagittal line with the sagittal share L_sag / L_3D of its Hill
    tension F0 [a f_l f_v + f_pe + d v~] (>= 0), the lateral offset kept in the 3D length."""
    mus = model.mus
    sk, fvml, fvsh, kpe, e0, damp = (mus[i] for i in (L.MP_SK, L.MP_FVML, L.MP_FVSH, L.MP_KPE, L.MP_E0, L.MP_DAMP))
    gen = np.zeros(L.NQ)
    groups = np.zeros(L.NG)
    wall = 0.0

    def world(b, rx, rz):
        th = q[3 * b + 2]
        r = np.array([rx * np.cos(th) + rz * np.sin(th), -rx * np.sin(th) + rz * np.cos(th)])
        pos = q[3 * b:3 * b + 2] + r
        vel = v[3 * b:3 * b + 2] + v[3 * b + 2] * np.array([r[1], -r[0]])  # omega y x r
        return r, pos, vel

    for s in model.strands:
        bo, bi = int(s[L.ST_BO]), int(s[L.ST_BI])
        ro, po, vo = world(bo, s[L.ST_OX], s[L.ST_OZ])
        ri, pi, vi = world(bi, s[L.ST_IX], s[L.ST_IZ])
        d, dd = pi - po, vi - vo
        l3 = np.sqrt(d @ d + s[L.ST_DY2])
        l_rel = (l3 + s[L.ST_EXTRA]) * s[L.ST_INV_L0]
        v_rel = (d @ dd) / l3 * s[L.ST_INV_VMAX]
        fl = np.exp(-(((l_rel - 1.0) / sk) ** 2))
        if v_rel < 0:
            fv = max(0.0, (1.0 + v_rel) / (1.0 - v_rel / fvsh))
        else:
            fv = (1.0 + fvml * v_rel / fvsh) / (1.0 + v_rel / fvsh)
        fpe = (np.exp(kpe * (l_rel - 1.0) / e0) - 1.0) / (np.exp(kpe) - 1.0) if l_rel > 1.0 else 0.0
        g = int(s[L.ST_GROUP])
        f = max(0.0, act[g] * fl * fv + fpe + damp * v_rel) * s[L.ST_F0]
        groups[g] += f
        wall += f * s[L.ST_ABD]
        force = f * d / l3  # on the origin; the opposite on the insertion
        for b, r, fvec in ((bo, ro, force), (bi, ri, -force)):
            gen[3 * b:3 * b + 2] += fvec
            gen[3 * b + 2] += r[1] * fvec[0] - r[0] * fvec[1]
    return gen, groups, wall


def accelerations(model, q, v, drv, drv_acc, seat_state=(0.0, 0.0), prony=(0.0, 0.0),
                  act=None) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Generalized accelerations (3 NB) of the free DOF (zero on fixed ones; the driven sacrum's
    axial acceleration is the driver's in the potted experiment), the joint loads (Fz, Fx, My per
    joint), the seat force and the intra-abdominal pressure, from the derived equations; ``prony``:
    the tissue columns' branch-force sums (N); ``act``: the 11 activations (default the model's)."""
    eq = equations(model)
    gen, wall = np.zeros(L.NQ), 0.0
    if model.strands.shape[0]:
        gen, _, wall = strand_forces(model, q, v, model.targets if act is None else act)
    args = (list(q), list(v), list(drv), drv_acc, seat_state[0], seat_state[1], list(prony), wall)
    mm = np.array(eq["mass_matrix"](*args), float)
    f = np.array(eq["forcing"](*args), float).ravel() + gen
    acc = np.linalg.solve(mm, f) * (model.imass != 0)
    if eq["potted"]:
        acc[3 * L.SACRUM + 1] = drv_acc
    loads = np.array(eq["joint_loads"](*args), float).ravel()
    return acc, loads, float(eq["seat_fz"](*args)), float(eq["iap"](*args))


def pan_acceleration(seat, s: float, v: float, p: float, seat_fz: float, floor_az: float, g: float) -> float:
    """The pan's acceleration relative to the floor (m/s^2), from Newton's law in the floor's frame
    with the seat element laws written out from their description (``seats.parameters``)."""
    from seats.parameters import (
        CUSHION, SP_AREA, SP_C, SP_E, SP_EPSB, SP_EPSD, SP_K, SP_KB, SP_KIND, SP_LIMIT, SP_LOWER, SP_MASS,
        SP_NEXP, SP_STOP_C, SP_STOP_K, SP_STROKE, SP_THICK, SP_UPPER, STROKING, SUSPENSION,
    )

    kind = int(seat[SP_KIND])
    if kind == CUSHION:  # foam sigma = E eps (1 + (eps/eps_d)^n), fully densified past eps_b
        def stress(eps):
            return seat[SP_E] * eps if eps <= 0 else seat[SP_E] * eps * (1 + (eps / seat[SP_EPSD]) ** seat[SP_NEXP])
        x = -s
        eps = x / seat[SP_THICK]
        if eps < seat[SP_EPSB]:
            f = seat[SP_AREA] * stress(eps)
        else:
            f = seat[SP_AREA] * stress(seat[SP_EPSB]) + seat[SP_KB] * (x - seat[SP_EPSB] * seat[SP_THICK])
        f -= seat[SP_C] * v
    elif kind == STROKING:  # elastic up to the limit load, plastic stroke p, end stop past the stroke
        f = min(seat[SP_K] * (-s - p), seat[SP_LIMIT])
        if -s > seat[SP_STROKE]:
            f += seat[SP_STOP_K] * (-s - seat[SP_STROKE]) - seat[SP_STOP_C] * v
    elif kind == SUSPENSION:  # spring, damper and elastomer stops at the travel's ends
        f = -seat[SP_K] * s - seat[SP_C] * v
        if s < seat[SP_LOWER]:
            f += seat[SP_STOP_K] * (seat[SP_LOWER] - s) - seat[SP_STOP_C] * v
        elif s > seat[SP_UPPER]:
            f -= seat[SP_STOP_K] * (s - seat[SP_UPPER]) + seat[SP_STOP_C] * v
    else:
        return 0.0
    m = seat[SP_MASS]
    return (f - seat_fz - m * g) / m - floor_az
